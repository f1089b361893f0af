#!/usr/bin/env python3
"""A restarted supervisor resumes the schedule, a restarted recorder appends (issue 16,
docs/robustness.md): one realtime `swarm launch --restart` over real DDS on loopback, during
which this script SIGKILLs the supervisor (in phase A, before phase B's command is published)
and then the recorder.

    restart.py --swarm BIN --scenario YAML --out DIR --domain D [--dds V]

Asserted:
  - the launch exits 0; summary.json counts both SIGKILLs (dds.faults) and both restarts
    (dds.restarts); the supervisor log says it resumed the same run id;
  - the swarm reaches the next phases on schedule: in the recording every agent's first state
    of phase B is at t_start(B) (within one step) and likewise for phase C; the commands in the
    record carry the sequence numbers 1, 2, 3 once each per phase (no new numbering);
  - the one recording holds the states from before the recorder's kill and after it (counted
    around the kill time), `swarm info` opens it (swarm.appends = 1) and `swarm analyze` works.
"""
import argparse
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time

FAILURES = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        FAILURES.append(what)


# The process table of scripts/proctree.py: one reader of /proc.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                                "scripts"))
from proctree import child_with_word as find  # noqa: E402


def wait_for_line(path, text, timeout):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if os.path.exists(path):
            with open(path, errors="replace") as f:
                if text in f.read():
                    return time.monotonic()
        time.sleep(0.05)
    return None


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--swarm", required=True)
    p.add_argument("--scenario", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--domain", type=int, required=True)
    p.add_argument("--dds", default="cyclonedds")
    a = p.parse_args()
    if os.path.isdir(a.out):
        shutil.rmtree(a.out)
    os.makedirs(a.out)
    run = os.path.join(a.out, "run")
    t_b, t_c, duration, kill_sup, kill_rec = 7.0, 11.0, 14.0, 3.0, 5.0
    cmd = [a.swarm, "launch", a.scenario, "--out", run, "--domain", str(a.domain), "--dds",
           a.dds, "--agents", "4", "--seed", "1", "--duration", str(duration), "--set",
           f"phases[1].t_start={t_b}", "--set", f"phases[2].t_start={t_c}", "--no-progress",
           "--restart"]
    print("$ " + " ".join(cmd), flush=True)
    log = open(os.path.join(a.out, "launch.log"), "w")
    proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)
    try:
        # The epoch: the supervisor's "run N: ... epoch in X s" line; sim time 0 is X s later.
        sup_log = os.path.join(run, "supervisor.log")
        seen = wait_for_line(sup_log, "epoch in", 120)
        check(seen is not None, "the supervisor published the epoch")
        if seen is None:
            return
        with open(sup_log) as f:
            line = next(x for x in f if "epoch in" in x)
        run_id = line.split("run ", 1)[1].split(":", 1)[0]
        epoch = seen + float(line.split("epoch in ", 1)[1].split(" s", 1)[0])
        time.sleep(max(0.0, epoch + kill_sup - time.monotonic()))
        sup = find(proc.pid, "supervisor")
        check(sup is not None, "the supervisor is running at the kill time")
        if sup:
            os.kill(sup, signal.SIGKILL)
            print(f"SIGKILL supervisor (pid {sup}) at t = {time.monotonic() - epoch:.2f} s")
        time.sleep(max(0.0, epoch + kill_rec - time.monotonic()))
        rec = find(proc.pid, "record")
        check(rec is not None, "the recorder is running at its kill time")
        if rec:
            os.kill(rec, signal.SIGKILL)
            t_rec_kill = time.time()
            print(f"SIGKILL recorder (pid {rec}) at t = {time.monotonic() - epoch:.2f} s")
        rc = proc.wait(timeout=duration + 120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        log.close()
    check(rc == 0, f"the launch exits 0 ({rc})")
    with open(os.path.join(run, "summary.json")) as f:
        dds = json.load(f)["dds"]
    faults = dds.get("faults", {})
    check((faults.get("supervisor") or {}).get("signal") == 9 and
          (faults.get("recorder") or {}).get("signal") == 9,
          f"summary counts both SIGKILLs ({faults})")
    check(dds.get("restarts") == {"supervisor": 1, "recorder": 1},
          f"summary counts both restarts ({dds.get('restarts')})")
    with open(os.path.join(run, "supervisor.log")) as f:
        text = f.read()
    check(f"run {run_id}: resumed (restart 1)" in text,
          f"the supervisor resumed run {run_id}")

    rec_file = os.path.join(run, "record.swrec")
    info = subprocess.run([a.swarm, "info", rec_file, "--json"], capture_output=True, text=True,
                          timeout=60)
    check(info.returncode == 0, f"swarm info opens the recording (exit {info.returncode})")
    meta = json.loads(info.stdout).get("metadata", {}) if info.returncode == 0 else {}
    check(meta.get("swarm.appends") == "1", f"the recording was appended to once "
          f"(swarm.appends {meta.get('swarm.appends')})")
    csv_dir = os.path.join(a.out, "csv")
    ex = subprocess.run([a.swarm, "export", rec_file, "--csv", csv_dir], capture_output=True,
                        text=True, timeout=120)
    check(ex.returncode == 0, f"swarm export (exit {ex.returncode})")
    with open(os.path.join(csv_dir, "swarm_state.csv")) as f:
        states = list(csv.DictReader(f))
    ts_col = next(k for k in states[0] if k.startswith("reception"))
    before = sum(1 for s in states if int(s[ts_col]) < t_rec_kill * 1e9)
    after = len(states) - before
    print(f"states in the recording: {len(states)}: {before} before the recorder's kill, "
          f"{after} after it")
    # 4 agents x 50 Hz: about 200 states/s; the kill is at t = 5 s of 14.
    check(before >= 4 * 50 * 3, f"the states from before the kill are there ({before})")
    check(after >= 4 * 50 * 6, f"the states from after the restart are there ({after})")
    dt = 1.0 / 50
    for phase, t_start in ((1, t_b), (2, t_c)):
        for i in range(4):
            first = min((float(s["t_s"]) for s in states
                         if int(s["id"]) == i and int(s["phase"]) == phase), default=None)
            check(first is not None and abs(first - t_start) <= dt + 1e-9,
                  f"agent {i} switched to phase {phase} at t = {first} (scheduled {t_start})")
    with open(os.path.join(csv_dir, "swarm_command.csv")) as f:
        cmds = list(csv.DictReader(f))
    by_seq = {}
    for c in cmds:
        by_seq.setdefault(int(c["seq"]), set()).add(int(c["phase"]))
    check(by_seq == {1: {0}, 2: {1}, 3: {2}},
          f"phase i's command has seq i + 1 across the restart ({by_seq})")
    an = subprocess.run([a.swarm, "analyze", rec_file, "--out", os.path.join(a.out, "analyze")],
                        capture_output=True, text=True, timeout=120)
    check(an.returncode == 0, f"swarm analyze of the appended recording (exit {an.returncode})")


if __name__ == "__main__":
    main()
    print("PASS" if not FAILURES else f"FAILED: {len(FAILURES)} check(s)")
    sys.exit(1 if FAILURES else 0)
