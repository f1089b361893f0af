#!/usr/bin/env python3
"""Integration tests of the distributed swarm: real `swarm launch` runs (supervisor, agent
processes, DDS on loopback), assertions on the recorded data (the record and what `swarm launch`
derives from it: states.csv, summary.json, link_stats.csv; the agents' counters files), never on
log lines.

    run_case.py --swarm BIN --scenario YAML --case NAME --domain D --out DIR [--inject BIN]

Time compression: the Table 2 schedule (phases at 0/100/200 s, 300 s) is flown SPEEDUP times
faster by multiplying every amplitude of the field (C_h, C_e, C_r) by SPEEDUP: the field
xdot - u_c scales linearly with them, so the trajectories in the moving frame are the same,
traversed SPEEDUP times faster (docs/agent.md).
"""
import argparse
import bisect
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import time
from collections import defaultdict

# The process tree of scripts/proctree.py: one reader of /proc.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                                "scripts"))
from proctree import descendants  # noqa: E402

FAILURES = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        FAILURES.append(what)


def compressed(speedup, t_b, t_c, duration):
    return ["--set", f"phases[0].c_h={1.0 * speedup}", "--set", f"phases[0].c_e={5.0 * speedup}",
            "--set", f"phases[0].c_r={10.0 * speedup}", "--set", f"phases[1].t_start={t_b}",
            "--set", f"phases[2].t_start={t_c}", "--set",
            f"constraints.max_speed_dev={3.8 * speedup}", "--set",
            f"metrics.speed_tol={0.05 * speedup}", "--duration", str(duration)]


def launch(a, out, extra, dds="cyclonedds", agents=None, timeout=150):
    if os.path.isdir(out):
        shutil.rmtree(out)
    cmd = [a.swarm, "launch", a.scenario, "--out", out, "--domain", str(a.domain), "--dds", dds,
           "--seed", "1", "--no-progress"] + extra
    if agents:
        cmd += ["--agents", str(agents)]
    if a.security:
        cmd += ["--security", a.security]
    print("$ " + " ".join(cmd), flush=True)
    return subprocess.Popen(cmd)


def wait(proc, timeout=150):
    try:
        return proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.terminate()
        proc.wait(10)
        return -1


def read_states(out):
    """The states computed by a step (step >= 1). Step-0 states are the announcements before
    the start, whose `neighbours` field is the number of peers seen, not used."""
    rows = []
    with open(os.path.join(out, "states.csv")) as f:
        for r in csv.DictReader(f):
            if int(r["step"]) == 0:
                continue
            rows.append({"t": float(r["t"]), "id": int(r["id"]), "step": int(r["step"]),
                         "phase": int(r["phase"]), "n": int(r["neighbours"]),
                         "p": (float(r["x"]), float(r["y"]), float(r["z"])),
                         "rx": int(r["reception_ns"]) * 1e-9})
    return rows


def counters(out, i):
    with open(os.path.join(out, f"agent_{i}.counters.json")) as f:
        return json.load(f)


def dist(p, q):
    return math.sqrt(sum((a - b) ** 2 for a, b in zip(p, q)))


def case_converge(a, dds):
    """Compressed Table 2, 9 agents: every phase converges to the pattern `swarm sim` finds."""
    s, tb, tc, dur = 5, 20, 40, 60
    out = os.path.join(a.out, "dds")
    rc = wait(launch(a, out, compressed(s, tb, tc, dur), dds=dds))
    check(rc == 0, f"swarm launch --dds {dds} exits 0 (got {rc})")
    ref = os.path.join(a.out, "sim")
    cmd = [a.swarm, "sim", a.scenario, "--seed", "1", "--out", ref] + compressed(s, tb, tc, dur)
    check(subprocess.run(cmd, stdout=subprocess.DEVNULL).returncode == 0, "swarm sim runs")
    with open(os.path.join(out, "summary.json")) as f:
        d = json.load(f)
    with open(os.path.join(ref, "summary.json")) as f:
        r = json.load(f)
    check(d["engine"] == "dds-" + dds, f"engine recorded as dds-{dds}")
    check(d["dds"]["states_logged"] >= 0.95 * 9 * 50 * dur,
          f"states logged: {d['dds']['states_logged']} of {9 * 50 * dur} published")
    # The record of the 9-agent run against the writers' own counters (their sequence numbers
    # count what they sent; the counters files count the steps): every agent's state writer;
    # per writer, stored + missing (the gaps `swarm info` reports) == the sequence range; the
    # writers sent at least one state per step; the state topic is BEST_EFFORT, so under load a
    # few samples can be lost on the wire: at most 2 % (the `states logged` tolerance above is
    # 5 %), and the gaps say exactly which.
    info = json.loads(subprocess.check_output([a.swarm, "info", os.path.join(out, "record.swrec"),
                                               "--json"], timeout=60))
    writers = [w for w in info["writers"] if w["topic"] == "swarm_state"]
    check(len(writers) == 9, f"the record holds 9 state writers ({len(writers)})")
    steps = sum(counters(out, i)["steps"] for i in range(9))
    recorded = sum(w["count"] - w["duplicates"] for w in writers)
    missing = sum(w["missing"] for w in writers)
    check(all(w["count"] - w["duplicates"] + w["missing"] == w["last_seq"] - w["first_seq"] + 1
              for w in writers), "per writer: stored + missing == sequence range "
          f"({[(w['count'], w['missing'], w['first_seq'], w['last_seq']) for w in writers]})")
    check(sum(w["last_seq"] for w in writers) >= steps,
          f"the writers sent >= {steps} states (one per step)")
    check(missing <= 0.02 * (recorded + missing),
          f"the recorder missed {missing} of {recorded + missing} state samples (<= 2 %)")
    for pd, pr in zip(d["phases"], r["phases"]):
        name = pd["name"]
        check(pr["converged"], f"phase {name}: swarm sim converges (reference)")
        # The pattern at phase end (radii and plane, the errata item 8 criteria); the full
        # "converged" flag also needs |v - u_c| <= speed_tol in every later frame, which
        # realtime asynchrony noise can break under load: reported, not asserted.
        check(pd["max_radius_error"] <= 0.5,
              f"phase {name}: every agent on an expected ring at phase end (max radius error "
              f"{pd['max_radius_error']:.3f} <= 0.5 m)")
        print(f"info phase {name}: converged flag {pd['converged']} (sim {pr['converged']})")
        rings_d = [(x["count"], x["radius"]) for x in pd["rings"]]
        rings_r = [(x["count"], x["radius"]) for x in pr["rings"]]
        # The pattern (single or double ring) must be sim's; how a double ring splits the agents
        # between its rings is decided in the transient of the bifurcation, where realtime
        # asynchrony (a peer state one period old) can tip an agent to the other ring: a split
        # different from sim's is reported, not a failure. Each ring's radius depends on its
        # count, so radii are compared with sim's only for the same split; otherwise the
        # max radius error above already holds them to the force-balanced radii of this split.
        check(len(rings_d) == len(rings_r),
              f"phase {name}: {len(rings_d)} ring(s) as sim ({len(rings_r)})")
        on_rings = sum(c for c, _ in rings_d)
        check(on_rings == 9, f"phase {name}: all 9 agents on the rings ({on_rings}; fewer: the "
              "record lacks states of some agents around the phase end, see swarm info gaps)")
        same_split = [c for c, _ in rings_d] == [c for c, _ in rings_r]
        print(f"info phase {name}: rings {rings_d}, sim {rings_r}"
              + ("" if same_split else " (different split)"), flush=True)
        if same_split:
            err = max(abs(x[1] - y[1]) for x, y in zip(rings_d, rings_r))
            check(err <= 0.25, f"phase {name}: ring radii within 0.25 m of sim (max diff {err:.3f})")
            check(pd["min_separation"] >= 0.8 * pr["min_separation"],
                  f"phase {name}: min separation {pd['min_separation']:.2f} m vs sim "
                  f"{pr['min_separation']:.2f} m (>= 80 %)")
        else:
            # Another split spaces the rings differently: hold it to the scenario's separation
            # constraint (wherever sim meets it).
            sep = d["constraints"]["min_separation"]
            if pr["min_separation"] >= sep:
                check(pd["min_separation"] >= sep,
                      f"phase {name}: min separation {pd['min_separation']:.2f} m >= the "
                      f"scenario's {sep} m (sim {pr['min_separation']:.2f} m)")
        check(pd["max_abs_sigma"] <= 0.25, f"phase {name}: |sigma| {pd['max_abs_sigma']:.3g} <= 0.25 m")
        # Reported, not asserted: in realtime mode an agent sometimes steps with a peer state
        # one period old (0.23 m behind at 11.3 m/s), velocity noise that can hold
        # |v - u_c| above speed_tol until late in a phase (docs/agent.md).
        if pd["converged"] and pr["converged"]:
            print(f"info phase {name}: t_converge {pd['t_converge']:.2f} s vs sim "
                  f"{pr['t_converge']:.2f} s", flush=True)


def case_late(a):
    """An agent started during phase B applies phase B at once, then switches to C on time."""
    s, tb, tc, dur, late = 10, 6, 12, 16, 8.0
    out = os.path.join(a.out, "dds")
    rc = wait(launch(a, out, compressed(s, tb, tc, dur) + ["--start-late", f"3={late}"],
                     agents=4))
    check(rc == 0, f"launch exits 0 (got {rc})")
    rows = [r for r in read_states(out) if r["id"] == 3]
    check(len(rows) > 0, "the late agent published states")
    if not rows:
        return
    first = min(rows, key=lambda r: r["t"])
    check(first["t"] >= late - 0.1, f"its first state is at t = {first['t']:.2f} >= {late} s")
    stepped = [r for r in rows if r["t"] > first["t"]]
    wrong = [r for r in stepped if r["phase"] != (1 if r["t"] <= tc else 2)]
    check(len(stepped) > 100 and not wrong,
          f"every state of the late agent applies the phase in force ({len(wrong)} wrong of "
          f"{len(stepped)})")
    c = counters(out, 3)
    check(c["peers_in_table"] == 3 or c["links"][0]["used"] > 0, "the late agent hears its peers")


def case_kill(a):
    """SIGKILL one agent: it expires from its peers' tables; the others keep flying."""
    n, t_kill, dur, stale = 5, 4.0, 10.0, 0.5
    out = os.path.join(a.out, "dds")
    rc = wait(launch(a, out, ["--duration", str(dur), "--kill", f"4={t_kill}",
                              "--set", f"network.stale_timeout={stale}"], agents=n))
    check(rc == 0, f"launch exits 0 with the killed agent expected (got {rc})")
    rows = read_states(out)
    last_killed = max((r["t"] for r in rows if r["id"] == 4), default=0.0)
    check(t_kill - 0.5 <= last_killed <= t_kill + 0.5,
          f"agent 4 stops publishing at the kill (last t = {last_killed:.2f})")
    others = [r for r in rows if r["id"] != 4]
    before = [r for r in others if 1.0 <= r["t"] <= last_killed - 0.1]
    after = [r for r in others if r["t"] >= last_killed + stale + 0.2]
    check(before and all(r["n"] == n - 1 for r in before),
          f"before the kill every agent uses {n - 1} neighbours")
    check(after and all(r["n"] == n - 2 for r in after),
          f"{stale} s after the kill every agent uses {n - 2} neighbours")
    for i in range(n - 1):
        last = max(r["t"] for r in others if r["id"] == i)
        check(last >= dur - 0.1, f"agent {i} keeps flying to the end (last t = {last:.2f})")
        check(counters(out, i)["links"][4]["expired"] >= 1, f"agent {i} counted agent 4 expired")


def case_loss(a):
    """100 % loss: no agent ever uses a neighbour."""
    out = os.path.join(a.out, "dds")
    rc = wait(launch(a, out, ["--duration", "4", "--set", "network.links.loss=1"], agents=4))
    check(rc == 0, f"launch exits 0 (got {rc})")
    rows = read_states(out)
    check(len(rows) > 4 * 150, f"states were recorded ({len(rows)})")
    check(all(r["n"] == 0 for r in rows), "every state reports 0 neighbours")
    for i in range(4):
        c = counters(out, i)
        offered = sum(l["offered"] for l in c["links"])
        used = sum(l["used"] for l in c["links"])
        dropped = sum(l["dropped"] for l in c["links"])
        check(offered > 0 and used == 0 and dropped == offered - sum(
            l["rejected"] for l in c["links"]), f"agent {i}: offered {offered}, dropped "
              f"{dropped}, used {used}")


def case_radius(a):
    """Sensing radius R: no neighbour beyond R is ever used, and R does exclude peers."""
    R, n, dur = 7.0, 9, 8.0
    out = os.path.join(a.out, "dds")
    rc = wait(launch(a, out, ["--duration", str(dur), "--set", f"network.sensing_radius={R}"],
                     agents=n, dds="fastdds"))
    check(rc == 0, f"launch exits 0 (got {rc})")
    for i in range(n):
        m = counters(out, i)["max_neighbour_distance"]
        check(m <= R, f"agent {i}: farthest neighbour used {m:.3f} <= R = {R} m")
    # Recorded data: the neighbours agent i used in step s (reported in its state of step
    # s + 1) lay within R of its position x_s. They were peer states the agent had received
    # before it published that state (at wall time W) and not older than the stale timeout, so
    # at least that many peers have a logged state received in [W - 0.5 s - slack, W + slack]
    # within R + margin of x_s (the logger's reception time stands in for the agent's).
    states = read_states(out)
    own_at = {(r["id"], r["step"]): r["p"] for r in states}
    by_peer = defaultdict(list)
    for r in states:
        by_peer[r["id"]].append((r["rx"], r["p"]))
    for samples in by_peer.values():
        samples.sort()
    margin, slack, checked, partial, bad, unverifiable = 0.5, 0.1, 0, 0, [], 0
    for r in states:
        own = own_at.get((r["id"], r["step"] - 1))
        # The first second is skipped: a peer that started stepping later is still represented
        # by its repeated t = 0 announcements, of which states.csv keeps only the first (older
        # than the window below).
        if own is None or r["t"] < 1.0:
            continue
        w = r["rx"]
        near = 0
        complete = True
        for j, samples in by_peer.items():
            if j == r["id"]:
                continue
            lo = bisect.bisect_left(samples, (w - 0.5 - slack,))
            hi = bisect.bisect_right(samples, (w + slack, (math.inf,) * 3))
            # No recorded state of a flying peer in a 0.7 s window (35 steps): the record has
            # a gap there (BEST_EFFORT loss in the recorder under load), so this state cannot
            # be checked against it.
            complete = complete and hi > lo
            near += any(dist(p, own) <= R + margin for _, p in samples[lo:hi])
        if not complete:
            unverifiable += 1
            continue
        checked += 1
        partial += 0 < r["n"] < n - 1
        if r["n"] > near:
            bad.append((r["id"], r["step"], r["n"], near))
    check(checked > n * 200, f"{checked} states checked against recorded positions "
          f"({unverifiable} skipped: a peer has no recorded state around them)")
    check(not bad, f"no state uses more neighbours than peers within R + {margin} m ({bad[:5]})")
    check(partial > checked // 10, f"the radius excludes peers in {partial} states")


def case_nan(a):
    """NaN / huge / unknown-id samples from a test publisher are rejected and counted."""
    out = os.path.join(a.out, "dds")
    proc = launch(a, out, ["--duration", "8"], agents=3)
    time.sleep(4.0)
    inj = subprocess.run([a.inject, "--dds", "cyclonedds", "--domain", str(a.domain), "--id", "1",
                          "--seconds", "2"], capture_output=True, text=True)
    print(inj.stdout.strip(), inj.stderr.strip(), flush=True)
    check(inj.returncode == 0, "the injector ran")
    rc = wait(proc)
    check(rc == 0, f"launch exits 0: the agents survived (got {rc})")
    stats = defaultdict(dict)
    with open(os.path.join(out, "link_stats.csv")) as f:
        for r in csv.DictReader(f):
            stats[int(r["receiver"])][int(r["sender"])] = r
    for i in (0, 2):
        c = counters(out, i)
        by = c["links"][1]["rejected_by"]
        # The injector shares agent 1's instance, so the reader (KEEP_LAST 1) sees one of
        # the two writers' samples per step: thresholds are a fraction of the 200 injected.
        check(by["non_finite"] >= 10, f"agent {i}: {by['non_finite']} NaN samples rejected")
        check(by["out_of_bounds"] >= 10, f"agent {i}: {by['out_of_bounds']} huge samples rejected")
        check(c["unknown_sender"] >= 40, f"agent {i}: {c['unknown_sender']} unknown-id samples")
        pub = int(stats[i][1]["rejected"]) if 1 in stats[i] else 0
        total = sum(by.values())
        check(20 <= pub <= total,
              f"agent {i}: published LinkStats 1->{i} rejected = {pub} (counters file {total})")
        check(int(stats[i][1]["used"]) > 200 if 1 in stats[i] else False,
              f"agent {i} still uses the real agent 1")
    c1 = counters(out, 1)
    check(c1["links"][1]["rejected_by"]["own_id"] >= 20,
          f"agent 1 rejects samples claiming its own id ({c1['links'][1]['rejected_by']['own_id']})")
    rows = read_states(out)
    check(all(math.isfinite(x) for r in rows for x in r["p"]) and all(r["id"] < 3 for r in rows),
          "states.csv (from the record) holds only the real agents' finite states")
    with open(os.path.join(out, "summary.json")) as f:
        check(json.load(f)["dds"]["states_skipped"] > 0,
              "the analysis of the record counted the skipped samples")


def case_interest(a, dds):
    """Interest management (issue 14): 9 agents spread over a 60 m box, R = 7 m. Counted at
    each agent's state reader (the counters' traffic section: samples taken from DDS, before
    any agent logic): an agent receives none of the full-rate states of an agent that stays
    beyond R + margin + hysteresis of it (writer-side filtering by partition), and an agent
    that comes within R was received before it did (the margin covers the discovery delay)."""
    R, n, dur = 7.0, 9, 20.0
    out = os.path.join(a.out, "dds")
    rc = wait(launch(a, out, ["--duration", str(dur), "--interest", "on",
                              "--set", f"network.sensing_radius={R}",
                              "--set", "agents.init.box_min=[-30,-30,-4]",
                              "--set", "agents.init.box_max=[30,30,4]"], agents=n, dds=dds))
    check(rc == 0, f"launch --dds {dds} --interest on exits 0 (got {rc})")
    tr = [counters(out, i)["traffic"] for i in range(n)]
    im = tr[0]["interest"]
    check(im["enabled"], "counters report interest management on")
    enter, leave = im["enter_radius"], im["leave_radius"]
    # Positions from the record (the recorder reads every partition), step 0 included.
    pos = defaultdict(dict)
    with open(os.path.join(out, "states.csv")) as f:
        for r in csv.DictReader(f):
            pos[int(r["id"])][int(r["step"])] = (float(r["t"]), (float(r["x"]), float(r["y"]),
                                                                 float(r["z"])))
    check(sorted(pos) == list(range(n)), f"the record holds every agent ({sorted(pos)})")
    far, approached, steps_all = 0, 0, 0
    for i in range(n):
        for j in range(n):
            if i == j:
                continue
            common = sorted(set(pos[i]) & set(pos[j]))
            d = [(pos[i][k][0], dist(pos[i][k][1], pos[j][k][1])) for k in common]
            if not d:
                continue
            got = tr[i]["received_from"][j]
            # Slack 0.5 m: the record misses a few states (BEST_EFFORT recorder).
            if min(x for _, x in d) > leave + 0.5:
                far += 1
                check(got == 0, f"agent {i} received {got} states of agent {j}, which stayed "
                      f"beyond {leave:.2f} m (min {min(x for _, x in d):.2f} m)")
            elif d[0][1] > enter and min(x for _, x in d) < R:
                approached += 1
                t_in = next(t for t, x in d if x < R)
                first = tr[i]["first_state_t"][j]
                check(first is not None and first <= t_in,
                      f"agent {i} received agent {j}'s first state at t = {first} s, before it "
                      f"came within R at t = {t_in:.2f} s (it started {d[0][1]:.1f} m away)")
    check(far >= 10, f"{far} directed pairs stayed far apart (the test tests something)")
    check(approached >= 2, f"{approached} directed pairs came from beyond R + margin into R")
    steps = counters(out, 0)["steps"]
    for i in range(n):
        got = tr[i]["states_received"]
        check(got < 0.8 * (n - 1) * steps,
              f"agent {i} received {got} states, less than 80 % of all-to-all "
              f"({(n - 1) * steps})")
        check(tr[i]["beacons_received"] > 0, f"agent {i} received beacons")


def rss_kib(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return None


def case_flood(a, dds):
    """Resource bounds (issue 16): a test writer floods the agents with well-formed states of
    ids outside the scenario at 10x the state rate an agent expects ((N - 1) x 50 Hz), first on
    100 ids (every sample reaches the agents' logic: each id is its own instance of the KEEP_LAST
    1 reader), then on ever new ids (100 000 of them: the readers' instance limit, kMaxAgents =
    1024, is what bounds them). The agents keep their control rate (steps, late steps from their
    counters) and their memory (VmRSS sampled every 0.25 s) stays bounded."""
    n, dur, dt = 5, 26.0, 0.02
    expected = (n - 1) * 50.0  # states per second an agent receives in this swarm
    ids_per_round, rate = 4, 500.0  # 2000 samples/s: 10x
    out = os.path.join(a.out, "dds")
    proc = launch(a, out, ["--duration", str(dur)], agents=n, dds=dds)
    t0 = time.monotonic()
    agents = {}
    while time.monotonic() - t0 < 30 and len(agents) < n:
        agents = {p: c for p, (_, c) in descendants(proc.pid).items() if " agent " in c}
        time.sleep(0.2)
    check(len(agents) == n, f"{n} agent processes found ({len(agents)})")
    samples = []  # (wall s since launch, label, {pid: rss kiB})

    def sample(label):
        samples.append((time.monotonic() - t0, label, {p: rss_kib(p) for p in agents}))

    def inject(label, seconds, first_id, id_space):
        cmd = [a.inject, "--dds", dds, "--domain", str(a.domain), "--flood-ids",
               str(ids_per_round), "--rate", str(rate), "--seconds", str(seconds),
               "--first-id", str(first_id), "--id-space", str(id_space)]
        inj = subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True)
        while inj.poll() is None:
            sample(label)
            time.sleep(0.25)
        text = inj.stdout.read().strip()
        print(f"{label}: {text}", flush=True)
        check(inj.returncode == 0, f"{label}: the injector ran")
        return int(text.split()[1]) if text.startswith("flooded") else 0

    # The agents step from the epoch (discovery + start delay, a few seconds): flood after it.
    while time.monotonic() - t0 < 8.0:
        sample("before")
        time.sleep(0.25)
    injected = inject("flood 100 ids", 6.0, 1000, 100)
    injected_new = inject("flood new ids", 6.0, 2000, 100000)
    check(injected_new >= 0.9 * 6.0 * ids_per_round * rate,
          f"the new-id flood wrote {injected_new} samples (its writer's instances do not bound it)")
    while proc.poll() is None and time.monotonic() - t0 < dur + 60:
        sample("after")
        time.sleep(0.25)
    rc = wait(proc)
    check(rc == 0, f"launch --dds {dds} exits 0 under the flood (got {rc})")
    steps_expected = int(round(dur / dt))
    for i in range(n):
        c = counters(out, i)
        late = c["late_steps"] / max(1, c["steps"])
        print(f"info agent {i}: steps {c['steps']}, late {c['late_steps']} ({100 * late:.2f} %), "
              f"unknown-id samples {c['unknown_sender']}", flush=True)
        check(c["steps"] >= steps_expected - 1, f"agent {i}: {c['steps']} steps of "
              f"{steps_expected} (the control rate held to the end)")
        check(late <= 0.02, f"agent {i}: {100 * late:.2f} % late steps <= 2 %")
        # Delivered, not only written: the agents really were flooded (BEST_EFFORT on
        # loopback loses a few under load).
        check(c["unknown_sender"] >= 0.5 * injected,
              f"agent {i}: {c['unknown_sender']} unknown-id samples taken (>= half of the "
              f"{injected} of the 100-id flood)")
        # The bound: the state reader holds at most kMaxAgents = 1024 instances (qos/), so of
        # the ever new ids only those that found a free instance reach the agent at all.
        check(c["unknown_sender"] <= injected + 1024,
              f"agent {i}: {c['unknown_sender'] - injected} or fewer of the {injected_new} "
              "new-id samples reached the agent (<= 1024: the reader's instance limit)")
    for p in agents:
        before = [s[2][p] for s in samples if s[1] == "before" and s[2].get(p)]
        during = [(s[0], s[2][p]) for s in samples if s[1].startswith("flood") and s[2].get(p)]
        if not before or len(during) < 8:
            check(False, f"agent pid {p}: RSS sampled before and during the flood")
            continue
        base, peak = before[-1], max(r for _, r in during)
        half = [r for w, r in during if w >= during[len(during) // 2][0]]
        growth_late = max(half) - half[0]
        print(f"info agent pid {p}: VmRSS before {base} kiB, peak during the flood {peak} kiB "
              f"(+{peak - base}), growth over the flood's second half {growth_late} kiB",
              flush=True)
        check(peak - base <= 32 * 1024, f"agent pid {p}: the flood grew RSS by "
              f"{peak - base} kiB <= 32 MiB")
        check(growth_late <= 4 * 1024, f"agent pid {p}: RSS grew {growth_late} kiB over the "
              "flood's second half (new ids all the time) <= 4 MiB: bounded")
    with open(os.path.join(out, "flood_rss.json"), "w") as f:
        json.dump({"expected_rate": expected, "flood_rate": ids_per_round * rate,
                   "samples": samples}, f)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--swarm", required=True)
    p.add_argument("--scenario", required=True)
    p.add_argument("--case", required=True)
    p.add_argument("--domain", type=int, required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--inject")
    p.add_argument("--security", help="DDS Security keystore for every process (swarm keys)")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    t0 = time.time()
    cases = {
        "converge_cyclonedds": lambda: case_converge(a, "cyclonedds"),
        "converge_fastdds": lambda: case_converge(a, "fastdds"),
        "converge_mixed": lambda: case_converge(a, "mixed"),
        "late": lambda: case_late(a),
        "kill": lambda: case_kill(a),
        "loss": lambda: case_loss(a),
        "radius": lambda: case_radius(a),
        "nan": lambda: case_nan(a),
        "interest_cyclonedds": lambda: case_interest(a, "cyclonedds"),
        "interest_fastdds": lambda: case_interest(a, "fastdds"),
        "interest_mixed": lambda: case_interest(a, "mixed"),
        "flood_cyclonedds": lambda: case_flood(a, "cyclonedds"),
        "flood_fastdds": lambda: case_flood(a, "fastdds"),
    }
    cases[a.case]()
    print(f"{a.case}: {len(FAILURES)} failure(s) in {time.time() - t0:.1f} s")
    sys.exit(1 if FAILURES else 0)


if __name__ == "__main__":
    main()
