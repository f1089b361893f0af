#!/usr/bin/env python3
"""End-to-end checks of `swarm sweep` (issue 7) with --engine sim.

  sweep_check.py SWARM SWEEP_DIR OUT_DIR e2e   small sweep end to end, a no-op rerun, a run
                                              SIGKILLed mid-way and resumed (finished runs are
                                              not redone, the orphaned children die), its
                                              results.csv equal to the uninterrupted one;
                                              SIGINT exits 130 and a resume completes.
  sweep_check.py SWARM SWEEP_DIR OUT_DIR zero  zero impairment equals no impairment.
  sweep_check.py SWARM SWEEP_DIR OUT_DIR lockstep  --engine lockstep (Cyclone DDS, domains
                                              150-151) gives the results.csv of --engine sim.
"""
import csv
import io
import json
import os
import shutil
import signal
import subprocess
import sys
import time

FAILURES = []


def check(cond, what):
    if not cond:
        FAILURES.append(what)
        print("FAIL:", what)


def sweep(swarm, sweep_file, out, *extra, timeout=120):
    cmd = [swarm, "sweep", sweep_file, "--out", out, "--engine", "sim", *extra]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stderr


def rows(out):
    with open(os.path.join(out, "results.csv"), newline="") as f:
        return list(csv.DictReader(f))


def done_markers(out):
    runs = os.path.join(out, "runs")
    found = {}
    if not os.path.isdir(runs):
        return found
    for rid in os.listdir(runs):
        marker = os.path.join(runs, rid, "done")
        if os.path.exists(marker):
            found[rid] = os.stat(marker).st_mtime_ns
    return found


def children_writing_into(out):
    """PIDs of processes whose command line names the directory (orphans of a killed sweep)."""
    pids = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                cmdline = f.read().decode(errors="replace")
        except OSError:
            continue
        if out in cmdline and "sweep_check.py" not in cmdline:
            pids.append(int(pid))
    return pids


def e2e(swarm, sweep_dir, out):
    small = os.path.join(sweep_dir, "small.yaml")
    first = os.path.join(out, "first")
    killed = os.path.join(out, "killed")
    interrupted = os.path.join(out, "interrupted")
    for d in (first, killed, interrupted):
        shutil.rmtree(d, ignore_errors=True)

    # 1. End to end: 2 x 2 axes x 2 seeds = 8 runs, the (0, 0) runs are the references.
    rc, err = sweep(swarm, small, first, "--jobs", "2")
    check(rc == 0, f"first sweep exit code {rc}: {err[-2000:]}")
    r1 = rows(first)
    check(len(r1) == 8, f"8 rows expected, got {len(r1)}")
    check(all(r["status"] == "ok" for r in r1), "every run ok")
    check(len({r["run_id"] for r in r1}) == 8, "unique run ids")
    check({(r["loss"], r["latency"], r["seed"]) for r in r1} ==
          {(l, t, s) for l in ("0", "0.3") for t in ("0", "0.2") for s in ("1", "2")},
          "every axis combination and seed once")
    for r in r1:
        d = os.path.join(first, "runs", r["run_id"])
        for f in ("summary.json", "trajectory.csv", "run.log", "done", "command.txt"):
            check(os.path.exists(os.path.join(d, f)), f"{r['run_id']}/{f} written")
        ref = [x for x in r1 if x["run_id"] == r["reference_id"]]
        check(len(ref) == 1 and ref[0]["seed"] == r["seed"] and ref[0]["loss"] == "0" and
              ref[0]["latency"] == "0", f"{r['run_id']}: reference is the ideal run, same seed")
        check(r["A_energy_end"] != "" and r["A_energy_gap"] != "", "energy and gap present")
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
        check(s["seed"] == int(r["seed"]), f"{r['run_id']}: summary seed")
        check(float(r["A_energy_end"]) == s["phases"][0]["energy_end"],
              f"{r['run_id']}: A_energy_end equals summary.json")
    for f in ("sweep.yaml", "scenario.yaml", "command.txt", "timing.csv"):
        check(os.path.exists(os.path.join(first, f)), f"{f} copied/written into DIR")
    with open(os.path.join(first, "results.csv")) as f:
        csv1 = f.read()

    # 2. A rerun of a finished sweep redoes nothing and writes the same results.csv.
    before = done_markers(first)
    rc, err = sweep(swarm, small, first, "--jobs", "2")
    check(rc == 0, f"no-op rerun exit code {rc}")
    check("8 resumed, 0 to do" in err, "rerun resumes all 8 runs: " + err[-500:])
    check(done_markers(first) == before, "no run redone by the rerun")
    with open(os.path.join(first, "results.csv")) as f:
        check(f.read() == csv1, "results.csv of a no-op rerun is identical")

    # 3. SIGKILL mid-way, then resume: finished runs are kept, the rest done again.
    cmd = [swarm, "sweep", small, "--out", killed, "--engine", "sim", "--jobs", "1"]
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 60
    while time.time() < deadline and len(done_markers(killed)) < 2 and p.poll() is None:
        time.sleep(0.005)
    p.send_signal(signal.SIGKILL)
    p.wait()
    kept = done_markers(killed)
    check(2 <= len(kept) < 8, f"killed mid-way ({len(kept)} of 8 runs done)")
    time.sleep(0.3)
    check(children_writing_into(killed) == [], "no child run survives the killed sweep")
    rc, err = sweep(swarm, small, killed, "--jobs", "2")
    check(rc == 0, f"resumed sweep exit code {rc}: {err[-2000:]}")
    check(f"{len(kept)} resumed, {8 - len(kept)} to do" in err, "resume count: " + err[-500:])
    after = done_markers(killed)
    check(all(after.get(k) == v for k, v in kept.items()), "finished runs were not redone")
    check(len(after) == 8, "every run done after the resume")
    with open(os.path.join(killed, "results.csv")) as f:
        check(f.read() == csv1, "results.csv after kill + resume equals the first sweep's")

    # 4. SIGINT: the children stop, exit 130, results.csv lists what is done; resume completes.
    p = subprocess.Popen(cmd[:4] + [interrupted] + cmd[5:], stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while time.time() < deadline and len(done_markers(interrupted)) < 1 and p.poll() is None:
        time.sleep(0.005)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    if p.returncode == 0:
        print("note: the sweep finished before SIGINT arrived")
    else:
        check(p.returncode == 130, f"SIGINT exit code {p.returncode}: {err[-1000:]}")
        ri = rows(interrupted)
        check(len(ri) == 8 and any(r["status"] == "pending" for r in ri),
              "interrupted results.csv has every run, some pending")
    rc, err = sweep(swarm, small, interrupted)
    with open(os.path.join(interrupted, "results.csv")) as f:
        check(rc == 0 and f.read() == csv1, "resume after SIGINT equals the first sweep")


def zero(swarm, sweep_dir, out):
    d = os.path.join(out, "zero")
    shutil.rmtree(d, ignore_errors=True)
    rc, err = sweep(swarm, os.path.join(sweep_dir, "zero.yaml"), d, "--jobs", "2")
    check(rc == 0, f"zero sweep exit code {rc}: {err[-2000:]}")
    r = {x["run_id"]: x for x in rows(d)}
    check(set(r) == {"seed=3", "range_loss_end=5000+seed=3"}, f"run ids {sorted(r)}")
    plain, impaired = r.get("seed=3"), r.get("range_loss_end=5000+seed=3")
    if not plain or not impaired:
        return
    skip = {"run_id", "range_loss_end", "reference_id", "links_offered", "links_used",
            "links_dropped", "links_delayed", "links_rejected", "links_expired"}
    metric_cols = [c for c in plain if c not in skip]
    for c in metric_cols:
        check(plain[c] == impaired[c], f"column {c}: {plain[c]} (unimpaired) vs {impaired[c]}")
    check(impaired["links_dropped"] in ("", "0"), "no sample dropped")
    with open(os.path.join(d, "runs", "seed=3", "trajectory.csv"), "rb") as f:
        t0 = f.read()
    with open(os.path.join(d, "runs", "range_loss_end=5000+seed=3", "trajectory.csv"), "rb") as f:
        t1 = f.read()
    check(t0 == t1 and len(t0) > 0, "trajectories bit-identical")
    # And the sweep's unimpaired run equals a plain `swarm sim` with no network settings.
    plain_dir = os.path.join(out, "zero_plain")
    p = subprocess.run([swarm, "sim", os.path.join(sweep_dir, "../../../scenarios/"
                                                   "paper_table2_pointmass.yaml"),
                        "--seed", "3", "--out", plain_dir, "--set", "time.duration=20",
                        "--set", "time.dt=0.02",
                        "--set", "phases[1].t_start=10", "--set", "phases[2].t_start=16"],
                       capture_output=True, text=True, timeout=60)
    check(p.returncode == 0, "plain swarm sim ran")
    with open(os.path.join(plain_dir, "trajectory.csv"), "rb") as f:
        check(f.read() == t0, "sweep's run equals a plain swarm sim of the base scenario")


def lockstep(swarm, sweep_dir, out):
    f = os.path.join(sweep_dir, "lockstep.yaml")
    sim_dir, ls_dir = os.path.join(out, "ls_sim"), os.path.join(out, "ls_lockstep")
    for d in (sim_dir, ls_dir):
        shutil.rmtree(d, ignore_errors=True)
    rc, err = sweep(swarm, f, sim_dir)
    check(rc == 0, f"sim sweep exit code {rc}: {err[-1000:]}")
    p = subprocess.run([swarm, "sweep", f, "--out", ls_dir, "--engine", "lockstep", "--jobs", "2",
                        "--domain-base", "150"], capture_output=True, text=True, timeout=240)
    check(p.returncode == 0, f"lockstep sweep exit code {p.returncode}: {p.stderr[-2000:]}")
    a, b = rows(sim_dir), rows(ls_dir)
    check(len(a) == len(b) == 3, f"3 runs each ({len(a)}, {len(b)})")
    # Transport measurements (issue 19) exist only for DDS runs: empty for sim by design.
    skip = {"engine", "vendor", "reproducible", "udp_received", "udp_dropped", "udp_drop_fraction",
            "delivered_fraction", "state_age_p50", "state_age_p99"}
    for ra, rb in zip(a, b):
        check(rb["engine"] == "lockstep" and rb["vendor"] == "cyclonedds", "engine/vendor columns")
        check(ra["states_hash"] != "", "states hash reported")
        for c in ra:
            if c not in skip and not c.startswith("links_"):
                check(ra[c] == rb[c], f"{ra['run_id']} {c}: sim {ra[c]} vs lockstep {rb[c]}")
    for ra, rb in zip(a, b):
        print(ra["run_id"], "states_hash", ra["states_hash"], rb["states_hash"])


def main():
    swarm, sweep_dir, out, what = sys.argv[1:5]
    os.makedirs(out, exist_ok=True)
    {"e2e": e2e, "zero": zero, "lockstep": lockstep}[what](swarm, sweep_dir, out)
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
