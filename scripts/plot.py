#!/usr/bin/python3
"""Draws the equivalents of the paper's Figs. 12-15 from a run directory or a recording.

Usage: scripts/plot.py RUN_DIR [--out DIR]
       scripts/plot.py RECORDING.swrec [--out DIR] [--swarm BIN]

Reads RUN_DIR/trajectory.csv and RUN_DIR/summary.json (written by `swarm sim`, `swarm launch`
or `swarm analyze`); given a recording file it first runs `swarm analyze FILE` into a temporary
directory (BIN default: build/bin/swarm of this checkout, else `swarm` on PATH; default output
directory FILE without its extension + "_plots"). Agents missing from some frames (late
joiners, killed agents in a distributed run) are drawn with gaps. Writes PNGs (Agg backend):
  fig12_trajectories.png  3-D trajectories in the moving formation frame x_n = x - o(t), per phase
  fig13_patterns.png      the pattern at each phase end projected on its ring plane, with the
                          expected (force-balanced) radii as dashed circles and the stable
                          single-agent equilibria as dotted circles
  fig14_speed.png         |v - u_c| of every agent over time, with the speed constraint
  fig15_separation.png    minimum pairwise separation over time, with the separation constraint
Run with Debian's python3 (numpy + matplotlib): /usr/bin/python3 scripts/plot.py RUN_DIR
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    data = np.loadtxt(os.path.join(run_dir, "trajectory.csv"), delimiter=",", skiprows=1, ndmin=2)
    times, f = np.unique(data[:, 0], return_inverse=True)
    ids, a = np.unique(data[:, 1].astype(int), return_inverse=True)
    # [frame, agent, column]; NaN where an agent is not in a frame.
    grid = np.full((len(times), len(ids), 6), np.nan)
    grid[f, a] = data[:, 2:8]
    return summary, times, grid[:, :, 0:3], grid[:, :, 3:6]


def analyze_recording(path, swarm):
    """`swarm analyze` of a recording into a temporary directory (the caller removes it)."""
    if not swarm:
        here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "bin",
                            "swarm")
        swarm = here if os.access(here, os.X_OK) else shutil.which("swarm")
    if not swarm:
        sys.exit("%s is a recording: need the swarm binary (--swarm BIN)" % path)
    tmp = tempfile.mkdtemp(prefix="plot-analyze-")
    r = subprocess.run([swarm, "analyze", path, "--out", tmp], stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        shutil.rmtree(tmp, ignore_errors=True)
        sys.exit("swarm analyze %s failed (exit %d): %s" % (path, r.returncode, r.stderr.strip()))
    return tmp


def phase_table(summary):
    phases = summary["parameters"]["phases"]
    starts = np.array([p["t_start"] for p in phases])
    u_x = np.array([p["u_x"] for p in phases])
    return phases, starts, u_x


def origin_x(times, starts, u_x):
    """Formation origin o(t) = integral of u_x over the phase schedule (world x) [m]."""
    x = np.zeros_like(times)
    for i, t0 in enumerate(starts):
        t1 = starts[i + 1] if i + 1 < len(starts) else np.inf
        x += u_x[i] * np.clip(np.minimum(times, t1) - t0, 0.0, None)
    return x


def plane_basis(normal):
    """Two unit vectors spanning the plane normal to `normal`, and their axis labels."""
    n = np.asarray(normal, float)
    n = n / np.linalg.norm(n)
    axes = np.eye(3)
    names = "xyz"
    if max(abs(n)) > 0.999:  # an axis plane: keep the world axes, in right-handed order
        a = int(np.argmax(abs(n)))
        i, j = [(1, 2), (2, 0), (0, 1)][a]
        return axes[i], axes[j], "%s_n [m]" % names[i], "%s_n [m]" % names[j]
    e1 = np.cross(n, axes[int(np.argmin(abs(n)))])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    return e1, e2, "in-plane e1 [m]", "in-plane e2 [m]"


def switch_lines(ax, starts):
    for t0 in starts[1:]:
        ax.axvline(t0, color="0.6", lw=0.8, ls=":")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir", help="run directory, or a recording file (.swrec)")
    ap.add_argument("--out", default=None,
                    help="output directory (default: RUN_DIR/plots, RECORDING without .swrec "
                         "+ _plots)")
    ap.add_argument("--swarm", default=None, help="swarm binary for a recording")
    a = ap.parse_args()
    if os.path.isfile(a.run_dir):
        out = a.out or os.path.splitext(a.run_dir)[0] + "_plots"
        tmp = analyze_recording(a.run_dir, a.swarm)
        try:
            summary, times, pos, vel = load(tmp)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    else:
        out = a.out or os.path.join(a.run_dir, "plots")
        summary, times, pos, vel = load(a.run_dir)
    os.makedirs(out, exist_ok=True)
    phases, starts, u_x = phase_table(summary)
    ox = origin_x(times, starts, u_x)
    xn = pos.copy()
    xn[:, :, 0] -= ox[:, None]
    n_agents = pos.shape[1]
    colors = plt.cm.tab10(np.arange(n_agents) % 10)
    title = "%s, seed %s (%s)" % (summary["scenario"], summary["seed"], summary["engine"])
    windows = summary["phases"]
    written = []

    # Fig. 12: trajectories in the moving frame, one 3-D panel per phase.
    fig = plt.figure(figsize=(5 * len(windows), 5))
    for p_i, w in enumerate(windows):
        ax = fig.add_subplot(1, len(windows), p_i + 1, projection="3d")
        sel = (times >= w["t_start"]) & (times <= w["t_end"])
        for i in range(n_agents):
            ax.plot(xn[sel, i, 0], xn[sel, i, 1], xn[sel, i, 2], color=colors[i], lw=0.8)
            ax.scatter(*xn[sel, i][-1], color=colors[i], s=12)
        ax.set_title("phase %s, %g-%g s" % (w["name"], w["t_start"], w["t_end"]))
        ax.set_xlabel("x_n [m]")
        ax.set_ylabel("y [m]")
        ax.set_zlabel("z [m]")
        lim = max(1.0, np.nanmax(np.abs(xn[sel])))
        ax.set_xlim(-lim, lim)
        ax.set_ylim(-lim, lim)
        ax.set_zlim(-lim, lim)
    fig.suptitle(title + ": trajectories in the formation frame (Fig. 12)")
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    written.append(os.path.join(out, "fig12_trajectories.png"))
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)

    # Fig. 13: pattern at each phase end on its ring plane.
    fig, axs = plt.subplots(1, len(windows), figsize=(4.6 * len(windows), 4.8), squeeze=False)
    for p_i, w in enumerate(windows):
        ax = axs[0, p_i]
        k = np.asarray(phases[p_i]["k"], float)
        normal = k if np.linalg.norm(k) > 0 else (
            w["rings"][0]["normal"] if w["rings"] else [0, 0, 1])
        e1, e2, l1, l2 = plane_basis(normal)
        f = np.searchsorted(times, w["t_end"] - 1e-9, side="right") - 1
        pts = xn[f]
        ax.scatter(pts @ e1, pts @ e2, c=colors, s=30, zorder=3)
        th = np.linspace(0, 2 * np.pi, 200)
        for r in w.get("expected_radii", []):
            ax.plot(r * np.cos(th), r * np.sin(th), "k--", lw=0.9)
        for r in w.get("stable_radii", []):
            ax.plot(r * np.cos(th), r * np.sin(th), color="tab:red", ls=":", lw=0.9)
        rings = ", ".join("%d at %.2f m" % (r["count"], r["radius"]) for r in w["rings"])
        ax.set_title("%s at t = %.0f s: %s" % (w["name"], times[f], rings), fontsize=9)
        ax.set_xlabel(l1)
        ax.set_ylabel(l2)
        ax.set_aspect("equal")
        lim = 1.15 * max([np.nanmax(np.linalg.norm(pts, axis=1), initial=1.0)] +
                         list(w.get("expected_radii", [])))
        ax.set_xlim(-lim, lim)
        ax.set_ylim(-lim, lim)
        ax.grid(alpha=0.3)
    axs[0, 0].plot([], [], "k--", label="expected radii (force balance)")
    axs[0, 0].plot([], [], color="tab:red", ls=":", label="stable single-agent radii")
    axs[0, 0].legend(loc="lower left", fontsize=7)
    fig.suptitle(title + ": patterns at phase end (Fig. 13)")
    fig.tight_layout()
    written.append(os.path.join(out, "fig13_patterns.png"))
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)

    # Fig. 14: |v - u_c| over time.
    phase_idx = np.searchsorted(starts, times, side="right") - 1
    uc = np.zeros((len(times), 3))
    uc[:, 0] = u_x[np.clip(phase_idx, 0, len(u_x) - 1)]
    dev = np.linalg.norm(vel - uc[:, None, :], axis=2)
    fig, ax = plt.subplots(figsize=(9, 4))
    for i in range(n_agents):
        ax.plot(times, dev[:, i], color=colors[i], lw=0.8)
    lim = summary["constraints"].get("max_speed_dev")
    if lim is not None:
        ax.axhline(lim, color="r", ls="--", lw=1, label="constraint %.3g m/s" % lim)
        ax.legend()
    switch_lines(ax, starts)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|v - u_c| [m/s]")
    ax.set_title(title + ": speed in the formation frame (Fig. 14)")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    written.append(os.path.join(out, "fig14_speed.png"))
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)

    # Fig. 15: minimum pairwise separation over time (subsampled for large swarms).
    stride = max(1, int(len(times) * n_agents * n_agents / 2e7))
    ts = times[::stride]
    min_sep = np.empty(len(ts))
    iu = np.triu_indices(n_agents, 1)
    for f, fi in enumerate(range(0, len(times), stride)):
        d = np.linalg.norm(pos[fi][:, None, :] - pos[fi][None, :, :], axis=2)
        d = d[iu][np.isfinite(d[iu])]  # agents present in the frame
        min_sep[f] = d.min() if len(d) else np.nan
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(ts, min_sep, color="tab:blue", lw=1.2, label="min_ij |x_i - x_j|")
    sep = summary["constraints"].get("min_separation")
    if sep:
        ax.axhline(sep, color="r", ls="--", lw=1, label="constraint %.3g m" % sep)
    switch_lines(ax, starts)
    ax.set_ylim(bottom=0)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("minimum separation [m]")
    ax.set_title(title + ": minimum separation (Fig. 15)")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    written.append(os.path.join(out, "fig15_separation.png"))
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)

    for w in written:
        print(w)


if __name__ == "__main__":
    main()
