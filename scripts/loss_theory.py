#!/usr/bin/python3
"""Loss as a random extra age of the neighbour states: a theory of the critical loss (issue 19).

    /usr/bin/python3 scripts/loss_theory.py SCENARIO [--phase B] [--draws 4000] [--seed 1]
        [--theory docs/study/ring_delay_theory.json] [--measured SWEEP_DIR] [--json FILE]
        [--figure PNG]
    /usr/bin/python3 scripts/loss_theory.py --self-test

With Bernoulli loss p per sample and link (the link model's network.links.loss), the peer table
keeps the newest state that arrived, so the state agent i uses of neighbour j is k periods old
with probability (1 - p) p^k (k = 0, 1, ...; geometric, independent per link, mean p / (1 - p)),
and dropped when k T exceeds network.stale_timeout. Without dead reckoning a k periods old state
is seen shifted backwards by s = u_x k T (the formation flew on; scripts/ring_delay_theory.py).

Two predictions of the phase's success test (docs/study.md):
- **mean age** (pattern): replace the random age by its mean, tau_eq = T p / (1 - p), in the
  latency theory. The ring fails statically at tau_c (ring_delay_theory.json: the outsider branch
  tau_stuck, the deformed ring tau_static_radius), so p_c = tau_c / (tau_c + T).
- **velocity noise** (the velocity test): the point mass flies its commanded velocity, so agent
  i's velocity deviation in a frame is |F(x_i*, {x_j* - u_x k_ij T e_x})| at the mean-age steady
  state x*, with k_ij drawn independently per link. A phase converges only if its last frame
  holds, which needs every agent within speed_tol (0.1 m/s): P_hold(p) = P(max_i |F_i| <=
  speed_tol), by Monte Carlo over `--draws` draws from `--seed`. p_c(noise) is where P_hold
  falls below 1/2. Limits: the agents' positions respond to the noise too (ignored: only the
  instantaneous velocity term), successive frames are correlated (a held state ages), and only
  the last frame is modelled (not the "every later frame holds" part of t_converge).
`--measured DIR`: a `swarm sweep` of the loss (sweeps/loss_scan.yaml) for the measured fraction
of seeds whose phase converged at each p.
"""
import argparse
import csv
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ring_delay_theory import balanced_ring, load, steady_state, steer_grad  # noqa: E402

SPEED_TOL = 0.1  # guidance::MetricsOptions::speed_tol [m/s]


def ages(rng, p, shape):
    """Ages in periods: P(k) = (1 - p) p^k (numpy's geometric counts trials, >= 1)."""
    if p <= 0:
        return np.zeros(shape, dtype=int)
    return rng.geometric(1.0 - p, size=shape) - 1


def velocity_deviation(x, k, par):
    """|F_i| of every agent in every draw: x (N, 3) the steady state, k (D, N, N) ages of the
    state agent i uses of j; a state older than the stale timeout is dropped. Returns (D, N)."""
    n = x.shape[0]
    shift = par["u_x"] * par["dt"] * k  # (D, N, N), backwards along x
    y = np.broadcast_to(x[None, None, :, :], k.shape + (3,)).copy()
    y[..., 0] -= shift
    diff = x[None, :, None, :] - y  # (D, i, j, 3)
    dist = np.linalg.norm(diff, axis=3)
    idx = np.arange(n)
    dist[:, idx, idx] = np.inf
    w = par["c_r"] / par["l_r"] * np.exp(-dist / par["l_r"]) / dist
    w = np.where(k * par["dt"] > par["stale_timeout"], 0.0, w)
    rep = np.einsum("dij,dijk->dik", w, diff)
    f = -steer_grad(x, par)[None] + rep
    return np.linalg.norm(f, axis=2)


def analyse(par, taus, draws, seed, losses):
    ring, radius = balanced_ring(par)
    rng = np.random.default_rng(seed)
    rows = []
    x = ring.copy()
    n = par["n"]
    for p in losses:
        mean_age = p / (1 - p)
        shift = np.array([par["u_x"] * par["dt"] * mean_age, 0, 0])
        x, resid = steady_state(par, shift, x)
        dev = velocity_deviation(x, ages(rng, p, (draws, n, n)), par)
        worst = dev.max(axis=1)
        rows.append({"loss": float(p), "mean_age_periods": mean_age,
                     "tau_equivalent": mean_age * par["dt"],
                     "steady_residual": resid,
                     "radius_error": float(np.max(np.abs(np.linalg.norm(x, axis=1) - radius))),
                     "p_hold": float(np.mean(worst <= SPEED_TOL)),
                     "median_max_dev": float(np.median(worst)),
                     "mean_dev": float(dev.mean())})
    res = {"ring_radius": radius, "speed_tol": SPEED_TOL, "draws": draws, "seed": seed,
           "dt": par["dt"], "u_x": par["u_x"], "scan": rows}
    res["p_c_noise"] = next((r["loss"] for r in rows if r["p_hold"] < 0.5), None)
    res["p_c_mean_age"] = {k: (t / (t + par["dt"]) if t is not None else None)
                           for k, t in taus.items()}
    return res


def measured(sweep_dir, phase):
    """Fraction of rows with the phase converged and min separation >= 2 m, per loss."""
    out = {}
    with open(os.path.join(sweep_dir, "results.csv")) as f:
        for r in csv.DictReader(f):
            if r["status"] != "ok":
                continue
            p = float(r.get("loss") or 0)
            ok = r[f"{phase}_converged"] == "1" and float(r["min_separation"]) >= 2.0
            out.setdefault(p, []).append(ok)
    return {p: (sum(v) / len(v), len(v)) for p, v in sorted(out.items())}


def figure(res, meas, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.5, 4))
    ls = [r["loss"] for r in res["scan"]]
    ax.plot(ls, [r["p_hold"] for r in res["scan"]], label="theory: P(last frame holds), velocity noise")
    if meas:
        ax.plot(list(meas), [v[0] for v in meas.values()], "o",
                label=f"measured: fraction of {max(v[1] for v in meas.values())} seeds converged")
    for name, pc in res["p_c_mean_age"].items():
        if pc is not None:
            ax.axvline(pc, ls=":", color="gray")
            ax.text(pc, 0.05, f" mean age: {name}", rotation=90, fontsize=7, color="gray")
    ax.set_xlabel("loss p")
    ax.set_ylabel("phase B converges")
    ax.set_ylim(-0.02, 1.02)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def self_test():
    ok = True

    def expect(cond, what):
        nonlocal ok
        print(("ok   " if cond else "FAIL ") + what)
        ok &= bool(cond)
    rng = np.random.default_rng(3)
    for p in (0.0, 0.3, 0.6):
        k = ages(rng, p, 200000)
        expect(abs(k.mean() - p / (1 - p)) < 0.02 * (1 + p / (1 - p)),
               f"ages at p = {p}: mean {k.mean():.4f} = p/(1-p) {p / (1 - p):.4f}")
        expect(abs(np.mean(k == 0) - (1 - p)) < 5e-3, f"ages at p = {p}: P(k = 0) = 1 - p")
    # Without loss on the balanced ring every agent is at rest in the moving frame; an age of one
    # period for every link is a shift u_x T: the deviation equals the field of that shift.
    par = {"n": 6, "mu": 0.0, "r": 8.0, "c_r": 10.0, "l_r": 1.8, "c_h": 1.0, "c_e": 5.0,
           "l_e": 9.0, "k": np.array([0.0, 0.0, 1.0]), "u_x": 11.3, "dt": 0.02,
           "stale_timeout": 0.5}
    ring, _ = balanced_ring(par)
    d0 = velocity_deviation(ring, np.zeros((1, 6, 6), dtype=int), par)
    expect(np.max(d0) < 1e-8, f"no loss: max |F| {np.max(d0):.1e} m/s on the balanced ring")
    from ring_delay_theory import field
    one = velocity_deviation(ring, np.ones((1, 6, 6), dtype=int), par)[0]
    want = np.linalg.norm(field(ring, ring - [par["u_x"] * par["dt"], 0, 0], par), axis=1)
    expect(np.max(np.abs(one - want)) < 1e-12, "age 1 everywhere = the field of the shift u_x T")
    stale = velocity_deviation(ring, np.full((1, 6, 6), 26), par)[0]
    want = np.linalg.norm(steer_grad(ring, par), axis=1)
    expect(np.max(np.abs(stale - want)) < 1e-12, "ages beyond the stale timeout drop the peers")
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scenario", nargs="?")
    ap.add_argument("--phase", default="B")
    ap.add_argument("--draws", type=int, default=4000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--theory", help="ring_delay_theory.json (the latency thresholds)")
    ap.add_argument("--measured", help="a swarm sweep output directory of the loss")
    ap.add_argument("--json")
    ap.add_argument("--figure")
    ap.add_argument("--self-test", action="store_true")
    a = ap.parse_args()
    if a.self_test:
        sys.exit(0 if self_test() else 1)
    if not a.scenario:
        ap.error("SCENARIO is required")
    par = load(a.scenario, a.phase)
    taus = {}
    if a.theory:
        with open(a.theory) as f:
            t = json.load(f)
        taus = {"outsider branch": t.get("tau_stuck"),
                "deformed ring": t.get("tau_static_radius")}
    losses = np.round(np.arange(0.0, 0.9 + 1e-9, 0.02), 10)
    res = analyse(par, taus, a.draws, a.seed, losses)
    meas = measured(a.measured, a.phase) if a.measured else None
    if meas:
        res["measured"] = {str(p): {"fraction": v[0], "runs": v[1]} for p, v in meas.items()}
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=1)
    if a.figure:
        figure(res, meas, a.figure)
    print("| loss p | mean age [periods] | tau_eq [s] | ring radius error [m] | "
          "median max_i abs(v_i - u_c) [m/s] | theory P(hold) |" + (" measured |" if meas else ""))
    print("|---|---|---|---|---|---|" + ("---|" if meas else ""))
    for r in res["scan"]:
        if meas is not None and not any(abs(r["loss"] - p) < 1e-9 for p in meas) and \
                round(r["loss"] * 100) % 10:
            continue
        m = next((v for p, v in (meas or {}).items() if abs(p - r["loss"]) < 1e-9), None)
        print(f"| {r['loss']:.2f} | {r['mean_age_periods']:.3f} | {r['tau_equivalent']:.4f} | "
              f"{r['radius_error']:.3f} | {r['median_max_dev']:.3f} | {r['p_hold']:.3f} |" +
              ((f" {m[0]:.2f} ({m[1]}) |" if m else " - |") if meas is not None else ""))
    print()
    print(f"critical loss, velocity noise (P(hold) < 1/2): {res['p_c_noise']}")
    for k, v in res["p_c_mean_age"].items():
        print(f"critical loss, mean age, {k}: " + ("none" if v is None else f"{v:.3f}"))


if __name__ == "__main__":
    main()
