#!/usr/bin/env python3
"""SIGKILL of `swarm launch --restart` while it restarts a child leaves no process behind
(issue 16, docs/robustness.md): a realtime launch over real DDS on loopback; this script
SIGKILLs the supervisor (or the recorder) and then, DELAY seconds later, the launcher itself,
for each DELAY of --delays: before the launcher has seen the death, while it forks the new
child, and after the new child runs.

    kill_during_restart.py --swarm BIN --scenario YAML --out DIR --domain D [--dds V]
                           [--victim supervisor|recorder] [--delays 0,0.002,0.01,0.05,0.3]

Asserted for each delay: every descendant of the launch seen at any time (PID and start time,
scripts/proctree.py), the restarted child included, is gone 3 s after the launcher's SIGKILL;
the recording written so far opens with `swarm info`.
"""
import argparse
import os
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                                "scripts"))
from proctree import alive, child_with_word, descendants  # noqa: E402

FAILURES = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        FAILURES.append(what)


def one(a, delay, index):
    run = os.path.join(a.out, f"run{index}")
    cmd = [a.swarm, "launch", a.scenario, "--out", run, "--domain", str(a.domain), "--dds",
           a.dds, "--agents", "4", "--seed", "1", "--duration", "30", "--no-progress",
           "--restart"]
    log = open(os.path.join(a.out, f"launch{index}.log"), "w")
    proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)
    seen = {}
    try:
        t0 = time.monotonic()
        victim = None
        while time.monotonic() - t0 < 60:
            seen.update(descendants(proc.pid))
            victim = child_with_word(proc.pid, "supervisor" if a.victim == "supervisor" else "record")
            agents = [c for c in seen.values() if " agent " in c[1] + " "]
            if victim and len(agents) >= 4 and os.path.exists(os.path.join(run, "record.swrec")):
                break
            time.sleep(0.05)
        check(victim is not None, f"delay {delay}: the {a.victim} runs")
        if victim is None:
            return
        time.sleep(2.0)  # into the run
        seen.update(descendants(proc.pid))
        os.kill(victim, signal.SIGKILL)
        end = time.monotonic() + delay
        while time.monotonic() < end:  # follow the restart as it happens
            seen.update(descendants(proc.pid))
        seen.update(descendants(proc.pid))
        proc.kill()
        proc.wait()
        restarted = [p for p, (_, c) in seen.items()
                     if p != victim and (" supervisor " in c + " " if a.victim == "supervisor"
                                         else " record " in c + " ")]
        time.sleep(3.0)
        left = [(p, c) for p, (s, c) in seen.items() if alive(p, s)]
        check(not left, f"delay {delay}: {len(seen)} descendants seen "
              f"({len(restarted)} restarted {a.victim}), none left 3 s after the launcher's "
              f"SIGKILL {left}")
        info = subprocess.run([a.swarm, "info", os.path.join(run, "record.swrec")],
                              capture_output=True, text=True)
        check(info.returncode == 0, f"delay {delay}: the recording opens ({info.returncode})")
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        log.close()
        for p, (s, _) in seen.items():  # clean up whatever a failure left
            if alive(p, s):
                os.kill(p, signal.SIGKILL)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--swarm", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--dds", default="cyclonedds")
    ap.add_argument("--victim", choices=["supervisor", "recorder"], default="supervisor")
    ap.add_argument("--delays", default="0,0.002,0.01,0.05,0.3")
    a = ap.parse_args()
    if os.path.isdir(a.out):
        shutil.rmtree(a.out)
    os.makedirs(a.out)
    for i, d in enumerate(float(x) for x in a.delays.split(",")):
        one(a, d, i)
    print(f"{len(FAILURES)} failure(s)")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
