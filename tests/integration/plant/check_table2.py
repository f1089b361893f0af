#!/usr/bin/python3
"""Checks a `swarm sim scenarios/paper_table2.yaml` run of the 6-DOF swarm against the paper's
claims (Sec. IV.C): the three patterns form (A: double ring in x-y, B: ring in x-y, C: ring in
y-z), the desired speed deviation |xdot_d - u_c| stays within ~3.8 m/s, the minimum separation
is >= 2 m, and the surfaces stay within their limits. Prints the saturation fractions.

Usage: check_table2.py RUN_DIR [--phases A,B,C] [--speed-bound 3.8] [--sep 2.0]
Exit 0 if all checks pass, 1 otherwise.
"""
import argparse
import csv
import json
import math
import os
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir")
    ap.add_argument("--phases", default="A,B,C", help="phases that must have converged")
    ap.add_argument("--speed-bound", type=float, default=3.8)
    ap.add_argument("--sep", type=float, default=2.0)
    a = ap.parse_args()
    with open(os.path.join(a.run_dir, "summary.json")) as f:
        s = json.load(f)
    failures = []

    def check(ok, what):
        print(("ok   " if ok else "FAIL ") + what)
        if not ok:
            failures.append(what)

    phases = {p["name"]: p for p in s["phases"]}
    want = {"A": (2, [0, 0, 1]), "B": (1, [0, 0, 1]), "C": (1, [1, 0, 0])}
    params = {p["name"]: p for p in s["parameters"]["phases"]}
    for name in [p for p in a.phases.split(",") if p]:
        p = phases[name]
        rings, k = want[name]
        check(params[name]["k"] == k, f"phase {name}: k = {params[name]['k']}")
        radii = [round(r["radius"], 2) for r in p["rings"]]
        counts = [r["count"] for r in p["rings"]]
        check(len(p["rings"]) == rings and sum(counts) == s["agents"],
              f"phase {name}: {len(p['rings'])} ring(s) (want {rings}), radii {radii}, "
              f"counts {counts}")
        check(p["max_abs_sigma"] is not None and p["max_abs_sigma"] <= 0.25,
              f"phase {name}: in the plane normal to k, max |sigma| = {p['max_abs_sigma']}")
        check(bool(p["converged"]), f"phase {name}: converged (t = {p['t_converge']})")

    # Desired speed deviation from the 6-DOF telemetry: the references of Eqs. (19)-(21) are
    # the desired velocity's magnitude and direction.
    u_x = s["parameters"]["phases"][0]["u_x"]
    worst = 0.0
    with open(os.path.join(a.run_dir, "telemetry.csv"), newline="") as f:
        rd = csv.reader(f)
        h = next(rd)
        c_s, c_p, c_y = h.index("speed_ref [m/s]"), h.index("dtheta_ref [deg]"), h.index(
            "psi_ref [deg]")
        c_t = h.index("t")
        for row in rd:
            if float(row[c_t]) <= 0.0:
                continue  # before the first step the references are the initial trim
            sp, th, ps = float(row[c_s]), math.radians(float(row[c_p])), math.radians(
                float(row[c_y]))
            v = (sp * math.cos(th) * math.cos(ps) - u_x, sp * math.cos(th) * math.sin(ps),
                 sp * math.sin(th))
            worst = max(worst, math.sqrt(sum(c * c for c in v)))
    check(worst <= a.speed_bound + 0.05,
          f"desired speed deviation max |xdot_d - u_c| = {worst:.3f} m/s (bound {a.speed_bound})")
    g = s["global"]
    print(f"     flown max |v - u_c| = {g.get('max_speed_dev')} m/s")
    check(g["min_separation"] >= a.sep, f"min separation {g['min_separation']:.3f} m >= {a.sep}")

    v = s.get("vehicle", {})
    limits = {"elevator": 25.0, "aileron": 25.0, "rudder": 30.0}
    trim_elevator = None
    for e in ("elevator", "aileron", "rudder", "thrust", "any"):
        key = f"sat_frac_{e} [-]"
        if key in v:
            print(f"     saturation fraction {e}: mean {v[key]['mean']:.4f}, "
                  f"max {v[key]['max']:.4f}")
    for e, lim in limits.items():
        key = f"max_abs_{e}_dev [deg]"
        if key in v:
            print(f"     max |{e} - trim| = {v[key]['max']:.3f} deg")
    # Absolute deflections from the telemetry stay within the limits.
    with open(os.path.join(a.run_dir, "telemetry.csv"), newline="") as f:
        rd = csv.reader(f)
        h = next(rd)
        cols = {e: h.index(f"{e} [deg]") for e in limits}
        c_thr = h.index("thrust [N]")
        peak = {e: 0.0 for e in limits}
        peak_thr = 0.0
        for row in rd:
            for e, c in cols.items():
                peak[e] = max(peak[e], abs(float(row[c])))
            peak_thr = max(peak_thr, abs(float(row[c_thr])))
    for e, lim in limits.items():
        check(peak[e] <= lim + 1e-6, f"{e}: max |deflection| {peak[e]:.3f} deg <= {lim}")
    check(peak_thr <= 1.5 + 1e-9, f"thrust: max |T - T_trim| {peak_thr:.3f} N <= 1.5")
    for k in ("u_err_rms [m/s]", "theta_err_rms [deg]", "psi_err_rms [deg]"):
        if k in v:
            print(f"     {k}: mean {v[k]['mean']:.4f}, max {v[k]['max']:.4f}")
    if failures:
        print(f"{len(failures)} check(s) failed", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
