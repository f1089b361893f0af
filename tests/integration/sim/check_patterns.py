#!/usr/bin/env python3
"""Checks the patterns of a `swarm sim` run against what the paper describes.

Usage: check_patterns.py SUMMARY_JSON --phase NAME:RINGS:AXIS [...] --max-speed-dev V
                         --min-separation-after S

For every --phase, at the phase end:
  * exactly RINGS rings (radius clusters) holding all agents;
  * every ring radius within radius_tol of the expected (force-balanced) radii of the metrics and
    within 1 m of a stable single-agent radial equilibrium of the analysis (the repulsion shift of
    errata item 7 is below 1 m for the paper's parameters);
  * a double ring straddles r: one ring inside, one outside;
  * every ring of >= 3 agents lies in the plane normal to AXIS (x, y or z): |normal . axis| > 0.99,
    and every agent has |sigma| <= sigma_tol;
  * the phase converged (pattern + velocity criteria of docs/metrics.md).
Globally: max |xdot - u_c| <= V and the minimum separation after the first second >= S.
Only the standard library is used (runs with any python3).
"""
import argparse
import json
import sys

AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("summary")
    ap.add_argument("--phase", action="append", default=[], help="NAME:RINGS:AXIS")
    ap.add_argument("--max-speed-dev", type=float, required=True)
    ap.add_argument("--min-separation-after", type=float, required=True)
    a = ap.parse_args()

    with open(a.summary) as f:
        s = json.load(f)
    tol = s["parameters"]["metrics"]
    phases = {p["name"]: p for p in s["phases"]}
    errors = []

    def err(msg):
        errors.append(msg)

    for spec in a.phase:
        name, n_rings, axis = spec.split(":")
        n_rings = int(n_rings)
        p = phases.get(name)
        if p is None:
            err(f"phase {name}: missing from the summary")
            continue
        rings = p["rings"]
        desc = ", ".join(f"{r['count']} agents at {r['radius']:.3f} m" for r in rings)
        if len(rings) != n_rings:
            err(f"phase {name}: {len(rings)} rings ({desc}), expected {n_rings}")
        if sum(r["count"] for r in rings) != s["agents"]:
            err(f"phase {name}: rings hold {sum(r['count'] for r in rings)} of {s['agents']}")
        params = s["parameters"]["phases"][[q["name"] for q in s["parameters"]["phases"]].index(name)]
        for r in rings:
            near_expected = min((abs(r["radius"] - e) for e in p["expected_radii"]), default=1e9)
            if near_expected > tol["radius_tol"]:
                err(f"phase {name}: ring at {r['radius']:.3f} m is {near_expected:.3f} m from the "
                    f"expected radii {p['expected_radii']}")
            near_stable = min((abs(r["radius"] - e) for e in p["stable_radii"]), default=1e9)
            if near_stable > 1.0:
                err(f"phase {name}: ring at {r['radius']:.3f} m is {near_stable:.3f} m from the "
                    f"stable radial equilibria {p['stable_radii']}")
            if r["count"] >= 3:
                dot = abs(sum(x * y for x, y in zip(r["normal"], AXES[axis])))
                if dot < 0.99:
                    err(f"phase {name}: ring at {r['radius']:.3f} m has normal {r['normal']}, "
                        f"expected +-{axis}")
        if n_rings == 2 and len(rings) == 2:
            if not (rings[0]["radius"] < params["r"] < rings[1]["radius"]):
                err(f"phase {name}: the double ring ({desc}) does not straddle r = {params['r']}")
        if p["max_abs_sigma"] is None or p["max_abs_sigma"] > tol["sigma_tol"]:
            err(f"phase {name}: max |sigma| = {p['max_abs_sigma']} m > {tol['sigma_tol']} m "
                f"(agents not in the ring plane)")
        if not p["converged"]:
            err(f"phase {name}: not converged by its end")
        print(f"phase {name}: {desc}; max|sigma| {p['max_abs_sigma']:.3g} m; "
              f"t_converge {p['t_converge']}")

    g = s["global"]
    if g["max_speed_dev"] > a.max_speed_dev:
        err(f"max |xdot - u_c| = {g['max_speed_dev']:.3f} m/s > {a.max_speed_dev} m/s")
    if g["min_separation_after_1s"] < a.min_separation_after:
        err(f"min separation after 1 s = {g['min_separation_after_1s']:.3f} m < "
            f"{a.min_separation_after} m")
    print(f"global: max |xdot - u_c| {g['max_speed_dev']:.3f} m/s, min separation "
          f"{g['min_separation']:.3f} m ({g['min_separation_after_1s']:.3f} m after 1 s)")
    for e in errors:
        print("FAIL:", e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
