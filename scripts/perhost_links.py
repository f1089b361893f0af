#!/usr/bin/python3
"""Delivered fraction per class of directed link of a scripts/perhost-loss.sh run (issue 19).

    /usr/bin/python3 scripts/perhost_links.py OUT

From OUT/analysis/link_stats.csv (the latest LinkStats of every directed link receiver <- sender:
`offered` = samples that arrived from the middleware) and OUT/analysis/summary.json (the run's
control steps): per class (both agents on one host / one of them on the lossy host 2 / hosts 1
and 3) the fraction of the sender's states that arrived, median [min, max] over the links; and
phase B of the run (converged, energy, min separation). Agent i is on host 1 + i mod 3.
"""
import csv
import json
import os
import sys

import numpy as np


def main():
    out = sys.argv[1]
    with open(os.path.join(out, "analysis", "summary.json")) as f:
        s = json.load(f)
    with open(os.path.join(out, "analysis", "link_stats.csv")) as f:
        rows = list(csv.DictReader(f))
    host = lambda i: 1 + i % 3  # noqa: E731
    cls = {}
    for r in rows:
        a, b = int(r["receiver"]), int(r["sender"])
        t = float(r["t"])
        steps = t / 0.02  # states the sender published up to the report (50 Hz)
        frac = float(r["offered"]) / steps if steps > 0 else float("nan")
        if host(a) == host(b):
            k = f"same host (h{host(a)})"
        elif 2 in (host(a), host(b)):
            k = "to host 2" if host(a) == 2 else "from host 2"
        else:
            k = "hosts 1 <-> 3"
        cls.setdefault(k, []).append(frac)
    print(f"| link class | links | delivered fraction median [min, max] |")
    print("|---|---|---|")
    for k in sorted(cls):
        v = np.array(cls[k])
        print(f"| {k} | {len(v)} | {np.median(v):.3f} [{v.min():.3f}, {v.max():.3f}] |")
    for ph in s["phases"]:
        print(f"phase {ph['name']}: converged {ph['converged']} t_converge {ph['t_converge']} "
              f"energy_end {ph['energy_end']:.4f} min_separation {ph['min_separation']:.3f} "
              f"pattern error {ph['max_radius_error']:.3f}")
    loss = os.path.join(out, "loss.txt")
    if os.path.exists(loss):
        print(open(loss).read().strip())


if __name__ == "__main__":
    main()
