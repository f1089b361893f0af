#!/usr/bin/env python3
"""Checks on a netns swarm run's recording, exported as swarm_state.csv (swarm export --csv).

  swarm_check.py STATE_CSV --agents N [--reference TRAJECTORY_CSV] [--cut-length S --cut-ids ...]

- every agent 0..N-1 is in the recording, with states up to the end of the run;
- converged: over the last 2 s of common sim time the agents' distances to the swarm centroid
  (in the x-y plane: phase A's formation plane, k = (0, 0, 1)) change by < 0.3 m, and every
  agent's velocity is within 0.5 m/s of the swarm's mean velocity;
- with --reference (trajectory.csv of `swarm sim` on the same scenario): the same rings at the
  end: every agent's distance to the centroid is within 1.0 m of some agent's in the in-process
  run, and every ring of it (radii closer than 1 m grouped) has an agent within 1.0 m (the
  split of the agents between the rings may differ: distributed asynchrony can send an agent
  to the other ring of the double ring, which comparing sorted radii position by position did
  not allow);
- with --cut-length: the agents in --cut-ids (behind the cut link, away from the recorder) have
  a gap of at least half that length in their recorded states, and kept flying meanwhile: they
  moved forward by at least half of the swarm speed times the gap; every other agent has no
  gap above 0.5 s.
Prints what it measured; exits 1 on the first failed check.
"""
import argparse
import csv
import math
import sys
from collections import defaultdict


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def load(path, cols):
    """Per id, list of (t, x, y, z, vx, vy, vz) sorted by t; cols names the columns."""
    per = defaultdict(dict)
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            i = int(row[cols["id"]])
            t = float(row[cols["t"]])
            per[i].setdefault(t, tuple(float(row[cols[k]]) for k in
                                       ("x", "y", "z", "vx", "vy", "vz")))
    return {i: sorted((t,) + v for t, v in d.items()) for i, d in per.items()}


def at(samples, t):
    """The last sample at or before t."""
    best = None
    for s in samples:
        if s[0] <= t + 1e-9:
            best = s
        else:
            break
    return best


def radii(data, t):
    pts = [at(s, t) for s in data.values()]
    cx = sum(p[1] for p in pts) / len(pts)
    cy = sum(p[2] for p in pts) / len(pts)
    return sorted(math.hypot(p[1] - cx, p[2] - cy) for p in pts), pts


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("states")
    ap.add_argument("--agents", type=int, required=True)
    ap.add_argument("--reference")
    ap.add_argument("--cut-length", type=float, default=0.0)
    ap.add_argument("--cut-ids", type=int, nargs="*", default=[])
    a = ap.parse_args()

    rec = {"id": "id", "t": "t_s", "x": "x_m", "y": "y_m", "z": "z_m",
           "vx": "vx_mps", "vy": "vy_mps", "vz": "vz_mps"}
    data = load(a.states, rec)
    missing = [i for i in range(a.agents) if i not in data]
    if missing:
        fail(f"agents {missing} are not in the recording")
    counts = {i: len(s) for i, s in data.items()}
    print(f"recording: {len(data)} agents, states per agent {min(counts.values())}.."
          f"{max(counts.values())}")
    t_end = min(s[-1][0] for s in data.values())
    t_last = max(s[-1][0] for s in data.values())
    if t_last - t_end > 1.0:
        fail(f"some agent's states stop {t_last - t_end:.2f} s before the others'")

    r_end, pts = radii(data, t_end)
    r_before, _ = radii(data, t_end - 2.0)
    drift = max(abs(x - y) for x, y in zip(r_end, r_before))
    mvx = sum(p[4] for p in pts) / len(pts)
    mvy = sum(p[5] for p in pts) / len(pts)
    mvz = sum(p[6] for p in pts) / len(pts)
    dv = max(math.dist((p[4], p[5], p[6]), (mvx, mvy, mvz)) for p in pts)
    print(f"t_end {t_end:.2f} s: radii {' '.join(f'{r:.2f}' for r in r_end)} m; change over the "
          f"last 2 s {drift:.3f} m; mean velocity ({mvx:.2f}, {mvy:.2f}, {mvz:.2f}) m/s, max "
          f"deviation {dv:.3f} m/s")
    if drift >= 0.3:
        fail(f"not converged: radii still change by {drift:.3f} m over 2 s")
    if dv >= 0.5:
        fail(f"not converged: an agent's velocity is {dv:.3f} m/s off the swarm's")

    if a.reference:
        ref = load(a.reference, {"id": "id", "t": "t", "x": "x", "y": "y", "z": "z",
                                 "vx": "vx", "vy": "vy", "vz": "vz"})
        r_ref, _ = radii(ref, min(t_end, min(s[-1][0] for s in ref.values())))
        rings = []  # the reference's ring radii: clusters of radii closer than 1 m
        for r in r_ref:
            if rings and r - rings[-1][-1] < 1.0:
                rings[-1].append(r)
            else:
                rings.append([r])
        ring_r = [sum(c) / len(c) for c in rings]
        off = max(min(abs(r - q) for q in r_ref) for r in r_end)
        empty = [round(sum(c) / len(c), 2) for c in rings
                 if min(abs(r - q) for r in r_end for q in c) >= 1.0]
        print(f"in-process reference radii {' '.join(f'{r:.2f}' for r in r_ref)} m (rings "
              f"{' '.join(f'{q:.2f}' for q in ring_r)} m); largest distance of an agent's radius to "
              f"the nearest in-process one {off:.3f} m")
        if off >= 1.0:
            fail(f"an agent's radius is {off:.3f} m from every radius of the in-process run")
        if empty:
            fail(f"no agent on the in-process run's ring(s) at {empty} m")

    if a.cut_length:
        # The recorder sits on host 1: during the cut it hears nothing from the cut host, so
        # the cut shows as the largest gap in those agents' recorded states.
        for i in range(a.agents):
            s_ = data[i]
            k = max(range(1, len(s_)), key=lambda j: s_[j][0] - s_[j - 1][0])
            b_, f_ = s_[k - 1], s_[k]
            gap = f_[0] - b_[0]
            if i not in a.cut_ids:
                if gap > 0.5:
                    fail(f"agent {i} (not behind the cut) has a {gap:.2f} s gap at t={b_[0]:.2f}")
                continue
            moved = f_[1] - b_[1]
            print(f"agent {i}: cut from t={b_[0]:.2f} s to t={f_[0]:.2f} s ({gap:.2f} s); moved "
                  f"{moved:.1f} m in x meanwhile")
            if gap < 0.5 * a.cut_length:
                fail(f"agent {i}: no gap of the cut's length ({a.cut_length} s) in its states")
            if moved < 0.5 * mvx * gap:
                fail(f"agent {i} did not keep flying during the cut ({moved:.1f} m in {gap:.1f} s)")
    print("swarm checks passed")


if __name__ == "__main__":
    main()
