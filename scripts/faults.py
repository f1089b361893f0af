#!/usr/bin/env python3
"""Fault campaign (issue 16, docs/robustness.md): real `swarm launch` runs, realtime and
lockstep, during which a seeded schedule of faults hits the launcher's children: SIGKILL, or
SIGSTOP then SIGCONT after a pause, of an agent, the supervisor or the recorder.

    faults.py --swarm BIN --scenario YAML --out DIR --domain D [--seed S] [--runs R]
              [--modes realtime,lockstep] [--dds V] [--agents N] [--duration S] [--faults K]

Every run gets the seed SEED + its index (printed, and in DIR/faults.json), which fixes its
schedule: fault times (wall seconds after every child was seen), targets, kinds, pauses. The
launch runs with `--restart` (unless --no-restart): a killed recorder is restarted and appends
to record.swrec, a killed supervisor (realtime) is restarted and resumes the run's schedule; a
killed agent, or the lockstep time master, ends as its exit code under the launcher's rules.
Checked per run, exit 1 if any fails:
  - the run completes (exit 0) or ends with a named error: exit 1 and an `[error]` line of the
    launcher that names the process or the reason; never a crash, a hang (wall limit) or an
    exit code other than 0 / 1;
  - every recording of the run opens (`swarm info` exits 0);
  - summary.json counts the faults: every stop the launcher's waitpid saw, every kill as the
    child's signal (dds.faults, dds.faults_seen);
  - with --restart: every applied kill of the recorder, and of the supervisor in realtime, is
    counted as a restart (dds.restarts);
  - no orphans: every descendant of the launch seen during the run is gone once it exited.
"""
import argparse
import glob
import json
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time

from proctree import alive, descendants  # scripts/, this file's folder, is sys.path[0]

TARGETS_KILL_WEIGHT = 0.4  # share of faults that are SIGKILL (the rest SIGSTOP + SIGCONT)


def role(cmd):
    """The launcher's name of a child from its command line ("agent 3", "supervisor", ...)."""
    parts = cmd.split()
    if len(parts) < 2:
        return None
    if parts[1] == "agent" and "--id" in parts:
        return "agent " + parts[parts.index("--id") + 1]
    if parts[1] in ("supervisor", "record"):
        return "supervisor" if parts[1] == "supervisor" else "recorder"
    return None


def schedule(rng, n_faults, agents, window):
    """n_faults faults: (wall time after start [s], target, kind, pause [s])."""
    targets = [f"agent {i}" for i in range(agents)] + ["supervisor", "recorder"]
    faults = []
    for _ in range(n_faults):
        t = round(rng.uniform(window[0], window[1]), 2)
        target = rng.choice(targets)
        kind = "kill" if rng.random() < TARGETS_KILL_WEIGHT else "stop"
        pause = round(rng.uniform(0.3, 2.0), 2) if kind == "stop" else 0.0
        faults.append({"t": t, "target": target, "kind": kind, "pause": pause})
    return sorted(faults, key=lambda f: f["t"])


def run_one(a, mode, seed, index):
    rng = random.Random(seed)
    out = os.path.join(a.out, f"{index:02d}-{mode}-seed{seed}")
    if os.path.isdir(out):
        shutil.rmtree(out)
    os.makedirs(out)
    dur = a.duration
    faults = schedule(rng, a.faults, a.agents, (1.0, 0.8 * dur))
    cmd = [a.swarm, "launch", a.scenario, "--out", os.path.join(out, "run"), "--domain",
           str(a.domain), "--dds", a.dds, "--seed", "1", "--agents", str(a.agents),
           "--duration", str(dur), "--no-progress", "--time", mode]
    if mode == "lockstep":
        cmd += ["--rtf", "1"]  # paced at real time, so that the faults land during the run
    if a.restart:
        cmd += ["--restart"]
    print(f"run {index} ({mode}, seed {seed}): $ {' '.join(cmd)}", flush=True)
    for f in faults:
        print(f"  fault at +{f['t']:.2f} s: {f['kind']} {f['target']}"
              + (f" for {f['pause']} s" if f["kind"] == "stop" else ""), flush=True)
    log_path = os.path.join(out, "launch.log")
    t_launch = time.monotonic()
    with open(log_path, "w") as log:
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)
    seen = {}  # pid -> (start, cmd): every descendant ever seen
    by_role = {}  # role -> (pid, start)
    expected = a.agents + 2

    def scan():
        for pid, (start, c) in descendants(proc.pid).items():
            seen.setdefault(pid, (start, c))
            r = role(c)
            # A restarted child (--restart) replaces the dead one as the target of its role.
            if r and (r not in by_role or not alive(*by_role[r])):
                by_role[r] = (pid, start)

    # Time zero of the schedule: every child seen (the supervisor comes last).
    while proc.poll() is None and len(by_role) < expected and time.monotonic() - t_launch < 60:
        scan()
        time.sleep(0.05)
    t0 = time.monotonic()
    pending = list(faults)
    to_continue = []  # (when, pid, start, target)
    applied = []
    limit = dur + 180.0
    while proc.poll() is None and time.monotonic() - t_launch < limit:
        scan()
        now = time.monotonic() - t0
        while pending and pending[0]["t"] <= now:
            f = pending.pop(0)
            pid, start = by_role.get(f["target"], (None, None))
            if pid is None or not alive(pid, start):
                f["applied"] = False
                print(f"  +{now:.2f} s: {f['target']} is not running: fault skipped", flush=True)
                applied.append(f)
                continue
            if f["kind"] == "kill":
                # A stopped process is killed too (SIGKILL needs no SIGCONT); its pending
                # continue then finds it gone.
                os.kill(pid, signal.SIGKILL)
            else:
                os.kill(pid, signal.SIGSTOP)
                to_continue.append((now + f["pause"], pid, start, f["target"]))
            f["applied"] = True
            f["at"] = round(now, 2)
            print(f"  +{now:.2f} s: {f['kind']} {f['target']} (pid {pid})", flush=True)
            applied.append(f)
        for item in list(to_continue):
            if item[0] <= now:
                to_continue.remove(item)
                if alive(item[1], item[2]):
                    os.kill(item[1], signal.SIGCONT)
                    print(f"  +{now:.2f} s: SIGCONT {item[3]}", flush=True)
        time.sleep(0.02)
    for f in pending:  # the run ended before them
        f["applied"] = False
        applied.append(f)
    for _, pid, start, _ in to_continue:  # never leave a stopped process behind
        if alive(pid, start):
            os.kill(pid, signal.SIGCONT)
    hung = proc.poll() is None
    if hung:
        proc.kill()
    rc = proc.wait()
    wall = time.monotonic() - t_launch
    time.sleep(2.0)  # the children's parent-death signal and their exit
    orphans = {pid: c for pid, (start, c) in seen.items() if alive(pid, start)}
    for pid in orphans:  # clean up whatever the campaign found, by PID
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass

    with open(log_path) as f:
        errors = [line.strip() for line in f if "[error]" in line]
    recordings = sorted(glob.glob(os.path.join(out, "run", "*.swrec")))
    opened = {}
    for r in recordings:
        p = subprocess.run([a.swarm, "info", r], capture_output=True, text=True, timeout=60)
        opened[os.path.basename(r)] = p.returncode
    summary_path = os.path.join(out, "run", "summary.json")
    summary = None
    if os.path.exists(summary_path):
        with open(summary_path) as f:
            summary = json.load(f)
    counted = (summary or {}).get("dds", {}).get("faults", {})
    restarts = (summary or {}).get("dds", {}).get("restarts", {})

    def counted_for(target):
        """The launcher's entries of a role: "supervisor", "supervisor (restart 1)", ..."""
        return [v for k, v in counted.items() if k == target or k.startswith(target + " (restart")]

    problems = []
    if hung:
        problems.append(f"launch still running after {limit:.0f} s (killed)")
    if rc not in (0, 1):
        problems.append(f"launch exit {rc} (expected 0, or 1 with a named error)")
    if rc == 1 and not errors:
        problems.append("launch exit 1 without an [error] line naming the cause")
    if not recordings:
        problems.append("no recording")
    problems += [f"{r}: swarm info exit {c}" for r, c in opened.items() if c != 0]
    if summary is None:
        problems.append("no summary.json")
    else:
        for f in applied:
            if not f["applied"]:
                continue
            c = counted_for(f["target"])
            if f["kind"] == "kill" and not any(x.get("signal") == 9 for x in c):
                problems.append(f"summary does not count the SIGKILL of {f['target']} ({c})")
            if f["kind"] == "stop" and not any(x.get("stopped", 0) >= 1 for x in c):
                problems.append(f"summary does not count the SIGSTOP of {f['target']} ({c})")
        if a.restart:
            for target in ("recorder", "supervisor"):
                if target == "supervisor" and mode == "lockstep":
                    continue  # a time master is not restarted (docs/robustness.md)
                kills = sum(1 for f in applied if f["applied"] and f["kind"] == "kill"
                            and f["target"] == target)
                if restarts.get(target, 0) != kills:
                    problems.append(f"{kills} kill(s) of the {target}, "
                                    f"{restarts.get(target, 0)} restart(s) counted")
    if orphans:
        problems.append(f"orphans left: {orphans}")
    outcome = "completed" if rc == 0 else (
        re.sub(r", see \S+$", "", re.sub(r"^.*\[error\] ", "", errors[0])) if errors else f"exit {rc}")
    result = {"index": index, "mode": mode, "seed": seed, "faults": applied, "exit": rc,
              "outcome": outcome, "errors": errors[:5], "wall_s": round(wall, 1),
              "recordings": opened, "faults_counted": counted,
              "faults_seen": (summary or {}).get("dds", {}).get("faults_seen"),
              "restarts": restarts,
              "descendants_seen": len(seen), "orphans": len(orphans), "problems": problems}
    for p in problems:
        print(f"FAIL run {index} ({mode}, seed {seed}): {p}", flush=True)
    print(f"run {index} ({mode}, seed {seed}): exit {rc} in {wall:.1f} s: {outcome}; "
          f"{len(seen)} descendants, {len(orphans)} left; recordings {opened}", flush=True)
    return result


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--swarm", required=True)
    p.add_argument("--scenario", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--domain", type=int, required=True)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--runs", type=int, default=1, help="runs per mode")
    p.add_argument("--modes", default="realtime,lockstep")
    p.add_argument("--dds", default="cyclonedds")
    p.add_argument("--agents", type=int, default=4)
    p.add_argument("--duration", type=float, default=12.0, help="simulated seconds per run")
    p.add_argument("--faults", type=int, default=3, help="faults per run")
    p.add_argument("--no-restart", dest="restart", action="store_false",
                   help="launch without --restart (a killed supervisor or recorder ends the run)")
    a = p.parse_args()
    modes = [m for m in a.modes.split(",") if m]
    for m in modes:
        if m not in ("realtime", "lockstep"):
            sys.exit(f"faults.py: --modes {m}: expected realtime or lockstep")
    if a.runs < 1 or a.faults < 0 or a.agents < 2 or not a.duration > 0:
        sys.exit("faults.py: --runs >= 1, --faults >= 0, --agents >= 2, --duration > 0")
    os.makedirs(a.out, exist_ok=True)
    print(f"fault campaign: seed {a.seed}, {a.runs} run(s) x {modes}, {a.faults} faults each, "
          f"{a.agents} agents over {a.dds}, {a.duration} s", flush=True)
    results = []
    index = 0
    for r in range(a.runs):
        for m in modes:
            results.append(run_one(a, m, a.seed + index, index))
            index += 1
    with open(os.path.join(a.out, "faults.json"), "w") as f:
        json.dump({"seed": a.seed, "args": vars(a), "runs": results}, f, indent=1)
    print("\n| run | mode | seed | faults (applied) | exit | outcome | recordings open | "
          "faults counted | restarts (sup, rec) | orphans |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in results:
        fs = "; ".join(f"+{f['t']} {f['kind']} {f['target']}" + ("" if f["applied"] else " (not running)")
                       for f in r["faults"])
        rec = "yes" if r["recordings"] and all(c == 0 for c in r["recordings"].values()) else "NO"
        print(f"| {r['index']} | {r['mode']} | {r['seed']} | {fs} | {r['exit']} | "
              f"{r['outcome'][:90]} | {rec} | {r['faults_seen']} | "
              f"{r['restarts'].get('supervisor', 0)}, {r['restarts'].get('recorder', 0)} | "
              f"{r['orphans']} |")
    bad = [r for r in results if r["problems"]]
    print(f"\n{len(results)} run(s), {sum(len(r['faults']) for r in results)} faults scheduled, "
          f"{sum(1 for r in results for f in r['faults'] if f['applied'])} applied; "
          f"{len(bad)} run(s) with problems")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
