#!/usr/bin/python3
"""Figs. 18-23 equivalents of the paper's Section IV from a `swarm sim` run directory.

Usage: scripts/plot_6dof.py RUN_DIR [--out DIR] [--uav ID]

Reads RUN_DIR/trajectory.csv (t,id,x,y,z,vx,vy,vz; world frame x forward, y left, z up),
RUN_DIR/telemetry.csv (t,id,<vehicle telemetry names with units>) and, if present,
RUN_DIR/summary.json (formation speed u_x and phase switch times). Writes fig18_patterns.png,
fig19_trajectories.png, fig20_speed.png, fig21_separation.png, fig22_states.png and
fig23_controlled.png into --out (default RUN_DIR/plots).
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    data = np.array([[float(v) if v not in ("", "nan") else np.nan for v in r] for r in rows[1:]])
    return header, data


def by_agent(header, data):
    t_col, id_col = header.index("t"), header.index("id")
    ids = np.unique(data[:, id_col]).astype(int)
    out = {}
    for i in ids:
        rows = data[data[:, id_col] == i]
        out[i] = rows[np.argsort(rows[:, t_col])]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--out", default=None)
    ap.add_argument("--uav", type=int, default=0, help="agent id for Figs. 22-23 (default 0)")
    args = ap.parse_args()
    out_dir = args.out or os.path.join(args.run_dir, "plots")
    os.makedirs(out_dir, exist_ok=True)

    u_x, switches, phase_names = 11.3, [], []
    summary_path = os.path.join(args.run_dir, "summary.json")
    if os.path.exists(summary_path):
        with open(summary_path) as f:
            summary = json.load(f)
        phases = summary.get("parameters", {}).get("phases", [])
        if phases:
            u_x = phases[0].get("u_x", u_x)
            switches = [p["t_start"] for p in phases]
            phase_names = [p.get("name", str(i)) for i, p in enumerate(phases)]
    t_end_all = None

    th, td = read_csv(os.path.join(args.run_dir, "trajectory.csv"))
    traj = by_agent(th, td)
    col = {n: th.index(n) for n in ("t", "x", "y", "z", "vx", "vy", "vz")}
    t_end_all = max(a[-1, col["t"]] for a in traj.values())
    bounds = switches[1:] + [t_end_all] if switches else [t_end_all]

    # Fig. 18: the pattern at the end of each phase, in the moving formation frame.
    planes = []
    for i, tb in enumerate(bounds):
        name = phase_names[i] if i < len(phase_names) else str(i)
        planes.append((name, tb))
    fig, axes = plt.subplots(1, len(planes), figsize=(5 * len(planes), 4.6))
    axes = np.atleast_1d(axes)
    for ax, (name, tb) in zip(axes, planes):
        pts = []
        for a in traj.values():
            k = np.searchsorted(a[:, col["t"]], tb - 1e-9) - 1
            k = max(0, min(k, len(a) - 1))
            pts.append([a[k, col["x"]] - u_x * a[k, col["t"]], a[k, col["y"]], a[k, col["z"]]])
        pts = np.array(pts)
        yz = name == phase_names[-1] and len(planes) == 3
        hx, hy = (pts[:, 1], pts[:, 2]) if yz else (pts[:, 0], pts[:, 1])
        ax.scatter(hx, hy, c="C0")
        for j, (px, py) in enumerate(zip(hx, hy)):
            ax.annotate(str(j), (px, py), textcoords="offset points", xytext=(3, 3), fontsize=8)
        ax.set_xlabel("y [m]" if yz else "x - u_x t [m]")
        ax.set_ylabel("z [m]" if yz else "y [m]")
        ax.set_title(f"pattern {name} at t = {tb:.0f} s")
        ax.set_aspect("equal")
        ax.grid(True)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig18_patterns.png"), dpi=110)
    plt.close(fig)

    # Fig. 19: trajectories (world frame).
    fig = plt.figure(figsize=(9, 6))
    ax = fig.add_subplot(111, projection="3d")
    for i, a in traj.items():
        ax.plot(a[:, col["x"]], a[:, col["y"]], a[:, col["z"]], lw=0.8, label=f"UAV {i}")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title("flight trajectories (world: x forward, y left, z up)")
    ax.legend(fontsize=7, ncol=3)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig19_trajectories.png"), dpi=110)
    plt.close(fig)

    tel = None
    tel_path = os.path.join(args.run_dir, "telemetry.csv")
    if os.path.exists(tel_path):
        hh, hd = read_csv(tel_path)
        tel = (hh, by_agent(hh, hd))

    # Fig. 20: desired speed deviation |xdot_d - u_c| (from the telemetry's speed reference and
    # flight path when available) and the flown |v - u_c|.
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for i, a in traj.items():
        dv = np.sqrt((a[:, col["vx"]] - u_x) ** 2 + a[:, col["vy"]] ** 2 + a[:, col["vz"]] ** 2)
        axes[1].plot(a[:, col["t"]], dv, lw=0.7)
    if tel is not None and "speed_ref [m/s]" in tel[0]:
        hh, ag = tel
        c_s, c_p, c_y = (hh.index("speed_ref [m/s]"), hh.index("dtheta_ref [deg]"),
                         hh.index("psi_ref [deg]"))
        for i, a in ag.items():
            s, p, y = a[:, c_s], np.radians(a[:, c_p]), np.radians(a[:, c_y])
            vd = np.stack([s * np.cos(p) * np.cos(y), s * np.cos(p) * np.sin(y), s * np.sin(p)])
            vd[0] -= u_x
            axes[0].plot(a[:, hh.index("t")], np.linalg.norm(vd, axis=0), lw=0.7)
        axes[0].set_ylabel("|xdot_d - u_c| [m/s]")
    axes[0].axhline(3.8, color="k", ls="--", lw=0.8)
    axes[1].axhline(3.8, color="k", ls="--", lw=0.8)
    axes[1].set_ylabel("|v - u_c| flown [m/s]")
    axes[1].set_xlabel("t [s]")
    axes[0].set_title("desired and flown speed deviation (bound 3.8 m/s)")
    for ax in axes:
        ax.grid(True)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig20_speed.png"), dpi=110)
    plt.close(fig)

    # Fig. 21: minimum pairwise separation per output frame.
    ids = sorted(traj)
    n = min(len(traj[i]) for i in ids)
    t = traj[ids[0]][:n, col["t"]]
    pos = np.stack([traj[i][:n][:, [col["x"], col["y"], col["z"]]] for i in ids])  # agent,time,3
    dmin = np.full(n, np.inf)
    for a in range(len(ids)):
        for b in range(a + 1, len(ids)):
            dmin = np.minimum(dmin, np.linalg.norm(pos[a] - pos[b], axis=1))
    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(t, dmin)
    ax.axhline(2.0, color="k", ls="--", lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("min |x_ij| [m]")
    ax.set_title(f"minimum separation (overall {np.min(dmin):.2f} m; required 2 m)")
    ax.grid(True)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig21_separation.png"), dpi=110)
    plt.close(fig)

    if tel is None or args.uav not in tel[1]:
        print("no 6-DOF telemetry: Figs. 22-23 skipped", file=sys.stderr)
        return 0
    hh, ag = tel
    a = ag[args.uav]
    tt = a[:, hh.index("t")]

    def series(name):
        return a[:, hh.index(name)]

    # Fig. 22: speed, rates, Euler angles, inputs of one UAV.
    fig, axes = plt.subplots(3, 2, figsize=(12, 9), sharex=True)
    axes[0, 0].plot(tt, series("speed [m/s]"), label="V")
    axes[0, 0].plot(tt, series("speed_ref [m/s]"), "--", label="u_d")
    axes[0, 0].set_ylabel("speed [m/s]")
    for name in ("p [deg/s]", "q [deg/s]", "r [deg/s]"):
        axes[0, 1].plot(tt, series(name), label=name.split()[0])
    axes[0, 1].set_ylabel("rates [deg/s]")
    for name in ("roll [deg]", "pitch [deg]", "yaw [deg]"):
        axes[1, 0].plot(tt, series(name), label=name.split()[0])
    axes[1, 0].set_ylabel("Euler angles [deg]")
    for s in ("elevator", "aileron", "rudder"):
        line, = axes[1, 1].plot(tt, series(f"{s} [deg]"), label=s)
        axes[1, 1].plot(tt, series(f"{s}_cmd [deg]"), ":", color=line.get_color())
    axes[1, 1].set_ylabel("surfaces [deg] (dotted: command)")
    for lim in (25, -25, 30, -30):
        axes[1, 1].axhline(lim, color="k", lw=0.5, ls="--")
    axes[2, 1].plot(tt, series("thrust [N]"), label="thrust offset")
    axes[2, 1].plot(tt, series("thrust_cmd [N]"), ":", label="command")
    axes[2, 1].axhline(1.5, color="k", lw=0.5, ls="--")
    axes[2, 1].axhline(-1.5, color="k", lw=0.5, ls="--")
    axes[2, 1].set_ylabel("thrust about trim [N]")
    axes[2, 0].plot(tt, series("alpha [deg]"), label="alpha")
    axes[2, 0].plot(tt, series("beta [deg]"), label="beta")
    axes[2, 0].set_ylabel("air angles [deg]")
    for ax in axes.flat:
        ax.grid(True)
        ax.legend(fontsize=7)
    axes[2, 0].set_xlabel("t [s]")
    axes[2, 1].set_xlabel("t [s]")
    fig.suptitle(f"UAV {args.uav}: speed, rates, Euler angles, inputs (Fig. 22)")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig22_states.png"), dpi=110)
    plt.close(fig)

    # Fig. 23: controlled outputs against their references.
    fig, axes = plt.subplots(4, 1, figsize=(10, 9), sharex=True)
    pairs = [("u [m/s]", "u_ref [m/s]"), ("dtheta [deg]", "dtheta_ref [deg]"),
             ("v [m/s]", "v_ref [m/s]"), ("psi [deg]", "psi_ref [deg]")]
    for ax, (y, r) in zip(axes, pairs):
        ax.plot(tt, series(y), label=y.split()[0])
        ax.plot(tt, series(r), "--", label="reference")
        ax.set_ylabel(y)
        ax.grid(True)
        ax.legend(fontsize=7)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"UAV {args.uav}: controlled states vs references (Fig. 23)")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig23_controlled.png"), dpi=110)
    plt.close(fig)
    print(f"wrote Figs. 18-23 to {out_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
