#!/usr/bin/python3
"""Table and figure of the resolved thresholds next to the delay theory (issue 19).

    /usr/bin/python3 scripts/plot_thresholds.py RESULTS_DIR THEORY_JSON --out DOCS_DIR > table.md

RESULTS_DIR holds latency/, latency_dr/ and loss/ of `swarm threshold` (scripts/thresholds.sh);
THEORY_JSON is scripts/ring_delay_theory.py --json. Writes DOCS_DIR/thresholds.png and prints a
Markdown table: per seed, the first failing value, the onset of the final failure and every flip.
"""
import argparse
import csv
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def fmt(v):
    return "none" if v in ("", None) else v


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("results")
    ap.add_argument("theory")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    with open(a.theory) as f:
        th = json.load(f)
    sets = [("latency", "latency [s], no dead reckoning"),
            ("latency_dr", "latency [s], dead reckoning"),
            ("loss", "loss [-], latency 0")]
    data = {k: read(os.path.join(a.results, k, "thresholds.csv")) for k, _ in sets}
    print("| scan | seed | first failure | final onset | flips (value outcome > value outcome) "
          "| runs |")
    print("|---|---|---|---|---|---|")
    for key, label in sets:
        for r in data[key]:
            print(f"| {label} | {r['seed']} | {fmt(r['first_failure'])} | "
                  f"{fmt(r['final_onset'])} | {r['flips'] or '-'} | {r['runs']} |")
    print()
    print("| theory (scripts/ring_delay_theory.py) | value |")
    print("|---|---|")
    rows = [("an agent of phase A's outer ring stays out of the ring for the whole phase "
             "(shifted flow, N-1 ring + 1 at 12 m)", "tau_stuck"),
            ("steady ring deformed beyond the 0.5 m radius tolerance", "tau_static_radius"),
            ("steady ring's min separation below 2 m", "tau_static_separation"),
            ("deformed ring unstable (characteristic equation)", "tau_dynamic"),
            ("pure delay, no shift (u_x = 0): ring unstable", "tau_dynamic_pure_delay"),
            ("dead reckoning (neutral equation): ring unstable", "tau_dynamic_dr"),
            ("predicted critical latency, no dead reckoning", "predicted_no_dr"),
            ("predicted critical latency, dead reckoning (incl. stale timeout)", "predicted_dr")]
    for label, key in rows:
        v = th.get(key)
        print(f"| {label} | {'none up to the scan end' if v is None else f'{v:.4f} s'} |")

    fig, ax = plt.subplots(figsize=(7, 4))
    for k, (key, label, colour) in enumerate((("latency", "no dead reckoning", "C0"),
                                              ("latency_dr", "dead reckoning", "C1"))):
        xs, ys = [], []
        for r in data[key]:
            if r["first_failure"]:
                xs.append(int(r["seed"]) + 0.1 * (k - 0.5))
                ys.append(float(r["first_failure"]))
        ax.plot(xs, ys, "o", color=colour, label=f"measured first failure, {label}")
        for r in data[key]:
            for flip in r["flips"].split():
                lo, hi = flip.split(">")
                v = float(hi.rstrip("okfail"))
                ax.plot(int(r["seed"]) + 0.1 * (k - 0.5), v, "x", color=colour, ms=5)
    for key, label, colour in (("predicted_no_dr", "theory, no dead reckoning", "C0"),
                               ("predicted_dr", "theory, dead reckoning", "C1")):
        if th.get(key) is not None:
            ax.axhline(th[key], color=colour, ls="--", lw=1, label=label)
    ax.set_xlabel("seed (x: every flip of the outcome)")
    ax.set_ylabel("critical latency [s]")
    ax.set_title("phase B reached and separation >= 2 m: where it stops")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "thresholds.png"), dpi=110)


if __name__ == "__main__":
    main()
