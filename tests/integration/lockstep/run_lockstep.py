#!/usr/bin/env python3
"""Integration tests of the lockstep time mode (issue 5): real `swarm launch --time lockstep`
runs (supervisor as time master, one process per agent, DDS on loopback) and real `swarm sim`
runs, compared by the hash of every state of every step (summary.json "states", computed by
the time master from what it received and by the in-process engine from its own states).

    run_lockstep.py --swarm BIN --scenario YAML --case CASE --domain D --out DIR

Cases:
  determinism_<vendor>   two lockstep runs of one (scenario, seed) are bit-identical and equal
                         `swarm sim`; with 30 % loss and 200 ms latency too; another seed differs
  kill                   an agent SIGKILLed mid-run is removed from membership, the rest finish
  master_lost            agents whose time master dies stop with an error, not a hang
  mode_mismatch          a lockstep agent under a realtime supervisor stops with a clear error
  interest_<vendor>      with interest management: equal to `swarm sim` with it and, the margin
                         being sufficient, to the run without it
The scenario is Table 2's point-mass schedule shortened to 16 s with the B switch at 8 s, on the
50 Hz control grid (time.dt = 0.02 s, the agents' period), so a phase command and the switch
perturbation are part of every comparison.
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


SHORT = ["--set", "phases[1].t_start=8", "--duration", "16"]
IMPAIRED = ["--set", "network.links.loss=0.3", "--set", "network.links.latency=0.2"]


def summary(out):
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def lockstep(a, out, vendor, seed, extra=(), expect_ok=True, timeout=200, record=False):
    if os.path.isdir(out):
        shutil.rmtree(out)
    cmd = [a.swarm, "launch", a.scenario, "--time", "lockstep", "--dds", vendor, "--domain",
           str(a.domain), "--seed", str(seed), "--out", out, "--no-progress"]
    if not record:
        cmd.append("--no-record")
    cmd += SHORT + list(extra)
    print("$ " + " ".join(cmd), flush=True)
    t0 = time.monotonic()
    rc = subprocess.run(cmd, timeout=timeout).returncode
    if expect_ok:
        check(rc == 0, f"{out}: swarm launch exit code {rc} == 0")
    return rc, time.monotonic() - t0


def sim(a, out, seed, extra=()):
    cmd = [a.swarm, "sim", a.scenario, "--seed", str(seed), "--out", out] + SHORT + list(extra)
    print("$ " + " ".join(cmd), flush=True)
    rc = subprocess.run(cmd, timeout=120).returncode
    check(rc == 0, f"swarm sim exit code {rc} == 0")
    return summary(out)


def states(s):
    st = s.get("states") or {}
    return st.get("count"), st.get("hash")


def case_determinism(a, vendor):
    for label, extra in (("ideal", []), ("impaired", IMPAIRED)):
        runs = []
        for i in range(2):
            out = os.path.join(a.out, f"{label}_{i}")
            lockstep(a, out, vendor, 7, extra, record=(i == 0))
            runs.append(summary(out))
        ref = sim(a, os.path.join(a.out, f"{label}_sim"), 7, extra)
        n_expected = 9 * (800 + 1)
        c0, h0 = states(runs[0])
        c1, h1 = states(runs[1])
        cs, hs = states(ref)
        check(c0 == n_expected and c1 == n_expected,
              f"{label}: every state of every step hashed ({c0}, {c1} of {n_expected})")
        check(h0 is not None and h0 == h1, f"{label}: lockstep runs bit-identical ({h0} == {h1})")
        check(h0 == hs and c0 == cs, f"{label}: lockstep equals swarm sim ({h0} == {hs})")
        recorded = runs[0].get("recording", {}).get("states", {})
        if recorded.get("count") != n_expected:
            # Which states the record lacks (states.csv is the record's, every (id, step)).
            seen = set()
            with open(os.path.join(a.out, f"{label}_0", "states.csv")) as f:
                for r in csv.DictReader(f):
                    seen.add((int(r["id"]), int(r["step"])))
            lost = sorted((i, k) for i in range(9) for k in range(801) if (i, k) not in seen)
            print(f"info {label}: the record lacks (id, step) {lost[:20]}", flush=True)
        check(recorded.get("hash") == h0 and recorded.get("count") == n_expected,
              f"{label}: the record holds every state, same hash ({recorded})")
        lock = runs[0].get("lockstep", {})
        check(lock.get("complete") is True and lock.get("removed") == [],
              f"{label}: complete, nobody removed")
        if label == "impaired":
            links = ref.get("links", {})
            share = links.get("dropped", 0) / max(1, links.get("offered", 1))
            check(abs(share - 0.3) < 0.03, f"impaired: dropped share {share:.3f} ~ 0.3")
            check(ref.get("engine") == "sim-network", "impaired: swarm sim used the network engine")
    # A different seed: a different run (another lockstep run, compared with the first).
    out = os.path.join(a.out, "other_seed")
    lockstep(a, out, vendor, 8)
    check(states(summary(out))[1] != states(summary(os.path.join(a.out, "ideal_0")))[1],
          "seed 8 differs from seed 7")


def case_interest(a, vendor):
    """Interest management in lockstep (issue 14), R = 7 m and the auto margin: the run equals
    `swarm sim` with interest management on, and, the margin being sufficient, the run without
    it (all-to-all); the agents received fewer states than all-to-all."""
    im = ["--set", "network.sensing_radius=7", "--interest", "on"]
    out = os.path.join(a.out, "on")
    lockstep(a, out, vendor, 7, im, record=True)
    on = summary(out)
    off_out = os.path.join(a.out, "off")
    lockstep(a, off_out, vendor, 7, ["--set", "network.sensing_radius=7"])
    off = summary(off_out)
    ref = sim(a, os.path.join(a.out, "sim"), 7,
              ["--set", "network.sensing_radius=7", "--set", "network.interest.enabled=true"])
    n_expected = 9 * (800 + 1)
    c_on, h_on = states(on)
    check(c_on == n_expected, f"every state hashed ({c_on} of {n_expected})")
    check(h_on == states(ref)[1], f"lockstep with interest management equals swarm sim with it "
          f"({h_on} == {states(ref)[1]})")
    check(h_on == states(off)[1], f"sufficient margin: with interest management equals without "
          f"({h_on} == {states(off)[1]})")
    check(ref.get("engine") == "sim-network", "swarm sim used the network engine")
    received, steps = 0, 0
    for i in range(9):
        with open(os.path.join(out, f"agent_{i}.counters.json")) as f:
            c = json.load(f)
        received += c["traffic"]["states_received"]
        steps += c["steps"]
    check(received < 0.9 * 8 * steps, f"{received} states received in all, fewer than "
          f"all-to-all's {8 * steps}")


def case_kill(a):
    out = os.path.join(a.out, "kill")
    lockstep(a, out, "cyclonedds", 7, ["--kill", "3=6", "--member-timeout", "2"])
    s = summary(out)
    lock = s.get("lockstep", {})
    removed = lock.get("removed", [])
    check([r.get("id") for r in removed] == [3], f"agent 3 removed from membership: {removed}")
    check(removed and 6.0 <= removed[0].get("t", 0) <= 8.0,
          f"removed at t = {removed[0].get('t') if removed else None} s, just after the 6 s kill")
    check(lock.get("complete") is True and lock.get("steps") == lock.get("total_steps") == 800,
          f"the others completed the run ({lock.get('steps')} of {lock.get('total_steps')} steps)")
    check(lock.get("final_members") == [0, 1, 2, 4, 5, 6, 7, 8], "8 members at the end")
    check(s["dds"]["killed"] == [3], "launch reports the kill as expected")


def case_master_lost(a):
    """Supervisor + 3 agents started by hand; the supervisor is SIGKILLed mid-run."""
    os.makedirs(a.out, exist_ok=True)
    common = ["--scenario", a.scenario, "--dds", "cyclonedds", "--domain", str(a.domain),
              "--time", "lockstep", "--set", "agents.count=3", "--set", "time.dt=0.02",
              "--duration", "600"]
    logs, agents = [], []
    for i in range(3):
        log = open(os.path.join(a.out, f"agent_{i}.log"), "w")
        logs.append(log)
        agents.append(subprocess.Popen([a.swarm, "agent", "--id", str(i), "--master-timeout",
                                        "3"] + common, stdout=log, stderr=subprocess.STDOUT))
    slog = open(os.path.join(a.out, "supervisor.log"), "w")
    sup = subprocess.Popen([a.swarm, "supervisor", "--wait-agents", "3", "--rtf", "5"] + common,
                           stdout=slog, stderr=subprocess.STDOUT)
    try:
        time.sleep(6)
        check(sup.poll() is None and all(p.poll() is None for p in agents),
              "run under way after 6 s")
        sup.send_signal(signal.SIGKILL)
        sup.wait(10)
        t_kill = time.monotonic()
        codes = []
        for p in agents:
            try:
                codes.append(p.wait(timeout=20))
            except subprocess.TimeoutExpired:
                codes.append(None)
        waited = time.monotonic() - t_kill
        check(all(c == 1 for c in codes), f"agents exit 1 after the time master died: {codes}")
        check(waited < 10, f"they stopped {waited:.1f} s after the kill (master timeout 3 s)")
        for i in range(3):
            with open(os.path.join(a.out, f"agent_{i}.log")) as f:
                text = f.read()
            check("time master lost" in text, f"agent {i} says why it stopped")
    finally:
        for p in agents + [sup]:
            if p.poll() is None:
                p.kill()
                p.wait(5)
        for f in logs + [slog]:
            f.close()


def case_mode_mismatch(a):
    os.makedirs(a.out, exist_ok=True)
    common = ["--scenario", a.scenario, "--dds", "cyclonedds", "--domain", str(a.domain),
              "--set", "agents.count=2", "--duration", "30"]
    with open(os.path.join(a.out, "agent.log"), "w") as log, \
            open(os.path.join(a.out, "supervisor.log"), "w") as slog:
        agent = subprocess.Popen([a.swarm, "agent", "--id", "0", "--time", "lockstep"] + common,
                                 stdout=log, stderr=subprocess.STDOUT)
        sup = subprocess.Popen([a.swarm, "supervisor", "--time", "realtime"] + common,
                               stdout=slog, stderr=subprocess.STDOUT)
        try:
            rc = agent.wait(timeout=30)
        except subprocess.TimeoutExpired:
            rc = None
        finally:
            for p in (agent, sup):
                if p.poll() is None:
                    p.kill()
                    p.wait(5)
    check(rc == 1, f"lockstep agent under a realtime supervisor exits 1 (got {rc})")
    with open(os.path.join(a.out, "agent.log")) as f:
        text = f.read()
    check("realtime mode but this agent was started with --time lockstep" in text,
          "the agent names the mismatch")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--swarm", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--case", required=True)
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    if os.path.isdir(a.out):
        shutil.rmtree(a.out)
    os.makedirs(a.out)
    if a.case.startswith("determinism_"):
        case_determinism(a, a.case[len("determinism_"):])
    elif a.case.startswith("interest_"):
        case_interest(a, a.case[len("interest_"):])
    elif a.case == "kill":
        case_kill(a)
    elif a.case == "master_lost":
        case_master_lost(a)
    elif a.case == "mode_mismatch":
        case_mode_mismatch(a)
    else:
        sys.exit(f"unknown case {a.case}")
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed", flush=True)
        sys.exit(1)


if __name__ == "__main__":
    main()
