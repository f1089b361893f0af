#!/usr/bin/python3
"""Plots a `swarm sweep` study from DIR/results.csv (issue 7).

Usage: /usr/bin/python3 scripts/plot_study.py DIR [--out FIGDIR] [--phases A,B,C]

Axis columns it knows (absent ones are skipped): loss, latency, radius, dead_reckoning.
Every curve is the median over seeds with a min-max band. A figure holds the other axes at
their base values (loss 0, latency 0, radius inf, dead reckoning off). Figures:
  study_convergence_vs_loss.png   convergence time after the phase start (converged seeds) and
                                  fraction of seeds converged vs loss, one line per latency
  study_energy_gap_vs_loss.png    energy gap at phase end to the ideal run vs loss, per latency
  study_separation_vs_latency.png minimum separation over the run vs latency, one line per loss
  study_radius.png                metrics vs sensing radius
  study_dead_reckoning.png        energy gap, converged fraction, min separation vs latency,
                                  dead reckoning off / on
Also prints the tables behind the figures (medians) on stdout.
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

BASE = {"loss": 0.0, "latency": 0.0, "radius": math.inf, "dead_reckoning": 0.0}


def num(text):
    if text in ("", None):
        return math.nan
    if text in ("true", "True"):
        return 1.0
    if text in ("false", "False"):
        return 0.0
    return float(text)


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [r for r in rows if r["status"] == "ok"]


def subset(rows, free, axes):
    """Rows whose axes other than `free` are at their base values."""
    out = []
    for r in rows:
        if all(num(r[a]) == BASE[a] for a in axes if a not in free):
            out.append(r)
    return out


def stats(rows, x_col, y_fn):
    """x values and median/min/max of y over the rows (seeds) with that x."""
    groups = {}
    for r in rows:
        groups.setdefault(num(r[x_col]), []).append(y_fn(r))
    xs = sorted(groups)
    med, lo, hi = [], [], []
    for x in xs:
        v = np.array([y for y in groups[x] if not math.isnan(y)])
        if len(v) == 0:
            med.append(math.nan), lo.append(math.nan), hi.append(math.nan)
        else:
            med.append(np.median(v)), lo.append(v.min()), hi.append(v.max())
    return np.array(xs), np.array(med), np.array(lo), np.array(hi)


def band(ax, xs, med, lo, hi, label, xmap=None):
    x = xmap(xs) if xmap else xs
    (line,) = ax.plot(x, med, "o-", label=label, ms=3)
    ax.fill_between(x, lo, hi, color=line.get_color(), alpha=0.2, lw=0)


def col(name):
    return lambda r: num(r.get(name, ""))


def table(title, rows, x_col, group_col, y_col):
    print(f"\n## {title}: median {y_col} [min, max] over seeds")
    groups = sorted({num(r[group_col]) for r in rows}) if group_col else [None]
    for g in groups:
        sel = [r for r in rows if g is None or num(r[group_col]) == g]
        xs, med, lo, hi = stats(sel, x_col, col(y_col))
        cells = ", ".join(f"{x:g}: {m:.4g} [{a:.4g}, {b:.4g}]" for x, m, a, b in
                          zip(xs, med, lo, hi))
        print(f"  {group_col}={g:g}: {cells}" if group_col else f"  {cells}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--out", default=None)
    ap.add_argument("--phases", default=None)
    a = ap.parse_args()
    out = a.out or a.dir
    os.makedirs(out, exist_ok=True)
    rows = load(os.path.join(a.dir, "results.csv"))
    if not rows:
        sys.exit("no finished run in results.csv")
    header = list(rows[0].keys())
    axes = [c for c in BASE if c in header]
    phases = a.phases.split(",") if a.phases else [
        c[: -len("_converged")] for c in header if c.endswith("_converged")]
    written = []

    if "loss" in axes:
        sel = subset(rows, {"loss", "latency"}, axes)
        lats = sorted({num(r["latency"]) for r in sel}) if "latency" in axes else [0.0]
        fig, axs = plt.subplots(2, len(phases), figsize=(4 * len(phases), 6.5), squeeze=False)
        for k, p in enumerate(phases):
            for lat in lats:
                s = [r for r in sel if "latency" not in axes or num(r["latency"]) == lat]
                band(axs[0][k], *stats(s, "loss", col(p + "_convergence_time")),
                     f"latency {lat:g} s")
                xs, med, lo, hi = stats(s, "loss", col(p + "_converged"))
                axs[1][k].plot(xs, [np.mean([num(r[p + "_converged"]) for r in s
                                             if num(r["loss"]) == x]) for x in xs], "o-", ms=3,
                               label=f"latency {lat:g} s")
            axs[0][k].set_title(f"phase {p}")
            axs[0][k].set_ylabel("convergence time after phase start [s]")
            axs[1][k].set_ylabel("fraction of seeds converged")
            axs[1][k].set_xlabel("loss probability")
            axs[1][k].set_ylim(-0.05, 1.05)
            axs[0][k].grid(alpha=0.3), axs[1][k].grid(alpha=0.3)
        axs[0][0].legend(fontsize=7)
        fig.tight_layout()
        written.append(save(fig, out, "study_convergence_vs_loss.png"))

        fig, axs = plt.subplots(1, len(phases), figsize=(4 * len(phases), 3.5), squeeze=False)
        for k, p in enumerate(phases):
            for lat in lats:
                s = [r for r in sel if "latency" not in axes or num(r["latency"]) == lat]
                band(axs[0][k], *stats(s, "loss", col(p + "_energy_gap")), f"latency {lat:g} s")
            axs[0][k].set_title(f"phase {p}")
            axs[0][k].set_xlabel("loss probability")
            axs[0][k].set_ylabel("energy gap to ideal run [m^2/s]")
            axs[0][k].set_yscale("symlog", linthresh=1e-3)
            axs[0][k].grid(alpha=0.3)
        axs[0][0].legend(fontsize=7)
        fig.tight_layout()
        written.append(save(fig, out, "study_energy_gap_vs_loss.png"))
        for p in phases:
            table(f"phase {p} convergence time vs loss", sel, "loss",
                  "latency" if "latency" in axes else None, p + "_convergence_time")
            table(f"phase {p} converged vs loss", sel, "loss",
                  "latency" if "latency" in axes else None, p + "_converged")
            table(f"phase {p} energy gap vs loss", sel, "loss",
                  "latency" if "latency" in axes else None, p + "_energy_gap")

    if "latency" in axes:
        sel = subset(rows, {"loss", "latency"}, axes)
        losses = sorted({num(r["loss"]) for r in sel}) if "loss" in axes else [0.0]
        fig, ax = plt.subplots(figsize=(5.5, 4))
        for lo_ in losses:
            s = [r for r in sel if "loss" not in axes or num(r["loss"]) == lo_]
            band(ax, *stats(s, "latency", col("min_separation")), f"loss {lo_:g}")
        ax.set_xlabel("latency [s]")
        ax.set_ylabel("min separation over the run [m]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        written.append(save(fig, out, "study_separation_vs_latency.png"))
        table("min separation vs latency", sel, "latency", "loss" if "loss" in axes else None,
              "min_separation")

    if "radius" in axes:
        sel = subset(rows, {"radius"}, axes)
        finite = sorted(x for x in {num(r["radius"]) for r in sel} if math.isfinite(x))
        inf_at = (finite[-1] * 1.3) if finite else 1.0

        def xmap(xs):
            return np.where(np.isinf(xs), inf_at, xs)

        metrics = [("convergence_time", "convergence time after phase start [s]"),
                   ("energy_gap", "energy gap to ideal run [m^2/s]"),
                   ("pattern_error", "pattern error at phase end [m]"),
                   ("mean_neighbours", "mean neighbours at phase end"),
                   ("lambda2", "lambda_2 at phase end")]
        fig, grid = plt.subplots(2, 4, figsize=(15, 7))
        axs = grid.flatten()
        for k, (m, label) in enumerate(metrics):
            for p in phases:
                band(axs[k], *stats(sel, "radius", col(f"{p}_{m}")), f"phase {p}", xmap)
            axs[k].set_ylabel(label)
        xs = sorted({num(r["radius"]) for r in sel})
        for p in phases:
            axs[5].plot(xmap(np.array(xs)), [np.mean([num(r[p + "_converged"]) for r in sel
                                                      if num(r["radius"]) == x]) for x in xs],
                        "o-", ms=3, label=f"phase {p}")
        axs[5].set_ylabel("fraction of seeds converged")
        axs[5].set_ylim(-0.05, 1.05)
        band(axs[6], *stats(sel, "radius", col("min_separation")), "whole run", xmap)
        axs[6].set_ylabel("min separation over the run [m]")
        axs[7].axis("off")
        for ax in axs[:7]:
            ax.set_xlabel("sensing radius [m] (rightmost: inf)")
            ax.grid(alpha=0.3)
        axs[1].set_yscale("symlog", linthresh=1e-3)
        axs[0].legend(fontsize=7)
        fig.tight_layout()
        written.append(save(fig, out, "study_radius.png"))
        for p in phases:
            for m, _ in metrics + [("converged", "")]:
                table(f"phase {p} {m} vs radius", sel, "radius", None, f"{p}_{m}")
        table("min separation vs radius", sel, "radius", None, "min_separation")

    if "dead_reckoning" in axes and "latency" in axes:
        sel = subset(rows, {"latency", "dead_reckoning"}, axes)
        fig, axs = plt.subplots(1, 3, figsize=(12, 3.6))
        for dr in (0.0, 1.0):
            s = [r for r in sel if num(r["dead_reckoning"]) == dr]
            name = "dead reckoning " + ("on" if dr else "off")
            for p in phases:
                band(axs[0], *stats(s, "latency", col(p + "_energy_gap")), f"{name}, {p}")
                xs = sorted({num(r["latency"]) for r in s})
                axs[1].plot(xs, [np.mean([num(r[p + "_converged"]) for r in s
                                          if num(r["latency"]) == x]) for x in xs],
                            "o-" if dr else "o--", ms=3, label=f"{name}, {p}")
            band(axs[2], *stats(s, "latency", col("min_separation")), name)
        axs[0].set_ylabel("energy gap to ideal run [m^2/s]")
        axs[0].set_yscale("symlog", linthresh=1e-3)
        axs[1].set_ylabel("fraction of seeds converged")
        axs[2].set_ylabel("min separation over the run [m]")
        for ax in axs:
            ax.set_xlabel("latency [s]")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=6)
        fig.tight_layout()
        written.append(save(fig, out, "study_dead_reckoning.png"))
        for dr in (0.0, 1.0):
            s = [r for r in sel if num(r["dead_reckoning"]) == dr]
            for p in phases:
                table(f"dead reckoning {dr:g}, phase {p} energy gap vs latency", s, "latency",
                      None, p + "_energy_gap")
                table(f"dead reckoning {dr:g}, phase {p} converged vs latency", s, "latency",
                      None, p + "_converged")
            table(f"dead reckoning {dr:g}, min separation vs latency", s, "latency", None,
                  "min_separation")

    for w in written:
        print("wrote", w, file=sys.stderr)


def save(fig, out, name):
    path = os.path.join(out, name)
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


if __name__ == "__main__":
    main()
