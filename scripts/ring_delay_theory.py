#!/usr/bin/python3
"""Linear theory of the single ring with delayed neighbour positions (issue 19; docs/study.md).

    /usr/bin/python3 scripts/ring_delay_theory.py SCENARIO [--phase B] [--out DIR] [--json FILE]
    /usr/bin/python3 scripts/ring_delay_theory.py SCENARIO --check JACOBIAN_PROBE

The point mass of the study is first order: xdot_i = F(x_i, {y_j}) + u_c with Eq. 18's field
F = -grad U^S(x_n,i) + sum_j R(x_n,i - y_j), where y_j is neighbour j's position as agent i uses
it. With every neighbour state delayed by tau and the formation moving at u_c = (u_x, 0, 0), in
the moving frame (x_n = x - o(t)):
    no dead reckoning:  y_j = x_n,j(t - tau) - s,   s = u_x tau e_x   (o moved on meanwhile)
    dead reckoning:     y_j = x_n,j(t - tau) + tau xdot_n,j(t - tau)  (extrapolated by v tau)
Steady states are the constant solutions: F(x_i, {x_j - s}) = 0 (no dead reckoning: a ring
deformed by the apparent shift s of every neighbour backwards) or the undelayed ring (dead
reckoning: the shift cancels exactly). Linearised about a steady state x*:
    d/dt dx = A0 dx(t) + A1 dx(t - tau) [+ tau A1 d/dt dx(t - tau) with dead reckoning]
with A0 = dF/dx_own and A1 = dF/dy (3N x 3N). Characteristic equation:
    det(s I - A0 - A1 e^{-s tau} (1 + s tau [dead reckoning])) = 0.
On the undeformed ring (tau = 0, or dead reckoning) the blocks are circulant in ring-aligned axes,
so the 3N-dimensional equation splits into N 3 x 3 equations, one per Fourier mode m:
    det(s I - P0 - sum_l Q_l w^{m l} e^{-s tau} (...)) = 0,  w = exp(2 pi i / N).
The script solves the full 3N problem (so also the deformed ring) and, as a check, the per-mode
equations on the undeformed ring. Rightmost roots come from a Chebyshev pseudospectral
discretisation of the delay equation's generator (Breda, Maset, Vermiglio 2005); the critical
delay is where the rightmost root (the ring-rotation zero mode of the symmetric ring excluded)
crosses into Re s > 0. Besides that dynamic threshold the steady state itself can fail the
study's success test (phase converged: every radius within 0.5 m of the expected ring radius;
minimum separation >= constraints.min_separation): the static thresholds.

--check runs the self-tests and compares A0 + A1 at the undelayed ring with the finite-
difference Jacobian of the model's own C++ velocity field (tests/unit/guidance/
ring_jacobian_probe.cpp, guidance::velocity_field); exits 0 on success.
"""
import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np
import yaml
from scipy.integrate import solve_ivp
from scipy.optimize import least_squares

EPS = 1e-9  # guidance::kUnitVectorEps


# --- scenario -------------------------------------------------------------------------------
def load(scenario, phase_name):
    with open(scenario) as f:
        s = yaml.safe_load(f)
    p = {}
    phases = s["phases"]
    for i, ph in enumerate(phases):  # later phases inherit every field they do not set
        p.update({k: v for k, v in ph.items()})
        if ph["name"] == phase_name:
            t_end = phases[i + 1]["t_start"] if i + 1 < len(phases) else s["time"]["duration"]
            phase_length = float(t_end) - float(ph.get("t_start", 0.0))
            break
    else:
        sys.exit(f"{scenario}: no phase {phase_name}")
    net = s.get("network", {}) or {}
    return {
        "n": int(s["agents"]["count"]),
        "mu": float(p.get("mu", 0.0)), "r": float(p.get("r", 8.0)),
        "c_r": float(p.get("c_r", 10.0)), "l_r": float(p.get("l_r", 1.8)),
        "c_h": float(p.get("c_h", 1.0)), "c_e": float(p.get("c_e", 5.0)),
        "l_e": float(p.get("l_e", 9.0)), "k": np.array(p.get("k", [0, 0, 1]), float),
        "u_x": float(p.get("u_x", 0.0)),
        "dt": float(s.get("time", {}).get("dt", 0.02)),
        "stale_timeout": float(net.get("stale_timeout", 0.5)),
        "min_separation": float((s.get("constraints", {}) or {}).get("min_separation", 0.0)),
        "radius_tol": 0.5,  # guidance::MetricsOptions::radius_tol
        "phase_length": phase_length,
    }


# --- the model's field (guidance/src/potential.cpp, in numpy) --------------------------------
def steer_grad(x, p):
    rho = np.linalg.norm(x, axis=1)
    d = rho - p["r"]
    sigma = x @ p["k"]
    radial = p["c_h"] * d / np.sqrt(d * d + 1) - 2 * p["mu"] * p["c_e"] / p["l_e"] * d * np.exp(
        -d * d / p["l_e"])
    return radial[:, None] * x / np.maximum(rho, EPS)[:, None] + (
        p["c_h"] * sigma / np.sqrt(sigma * sigma + 1))[:, None] * p["k"][None, :]


def repulsion(x, y, p):
    """Repulsive velocity on every agent i at x[i] from the neighbours j != i seen at y[j]."""
    diff = x[:, None, :] - y[None, :, :]
    dist = np.linalg.norm(diff, axis=2)
    np.fill_diagonal(dist, np.inf)
    w = p["c_r"] / p["l_r"] * np.exp(-dist / p["l_r"]) / dist
    return np.einsum("ij,ijk->ik", w, diff)


def field(x, y, p):
    """F(x_i, {y_j}) in the moving frame (u_c removed) [m/s]; x, y: (N, 3)."""
    return -steer_grad(x, p) + repulsion(x, y, p)


def jacobians(x, y, p, h=1e-6):
    """A0 = dF/dx (own positions), A1 = dF/dy (neighbour positions), central differences."""
    n3 = x.size
    a0 = np.zeros((n3, n3))
    a1 = np.zeros((n3, n3))
    for c in range(n3):
        e = np.zeros(n3)
        e[c] = h
        e = e.reshape(x.shape)
        a0[:, c] = ((field(x + e, y, p) - field(x - e, y, p)) / (2 * h)).ravel()
        a1[:, c] = ((field(x, y + e, p) - field(x, y - e, p)) / (2 * h)).ravel()
    return a0, a1


# --- steady states ----------------------------------------------------------------------------
def ring_axes(p):
    k = p["k"] / np.linalg.norm(p["k"])
    e1 = np.cross(k, [1.0, 0, 0]) if abs(k[0]) < 0.9 else np.cross(k, [0, 1.0, 0])
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(k, e1), k


def uniform_ring(p, radius, phase=0.0):
    e1, e2, _ = ring_axes(p)
    a = phase + 2 * np.pi * np.arange(p["n"]) / p["n"]
    return radius * (np.cos(a)[:, None] * e1 + np.sin(a)[:, None] * e2)


def balanced_ring(p):
    """Uniform ring whose radius balances steering and repulsion (errata item 7)."""
    def radial_residual(rad):
        x = uniform_ring(p, rad[0])
        f = field(x, x, p)
        return [np.dot(f[0], x[0]) / rad[0]]
    sol = least_squares(radial_residual, [p["r"]], xtol=1e-15, ftol=1e-15, gtol=1e-15)
    return uniform_ring(p, sol.x[0]), sol.x[0]


def steady_state(p, shift, x0, relax=True):
    """Constant solution with every neighbour seen shifted by -shift: relax along the
    undelayed flow with that shift (reaches its stable steady state), then polish."""
    s = np.asarray(shift)

    def rhs(_t, v):
        x = v.reshape(-1, 3)
        return field(x, x - s, p).ravel()
    v = x0.ravel()
    if relax:
        v = solve_ivp(rhs, (0, 400), v, rtol=1e-9, atol=1e-11, method="LSODA").y[:, -1]
    ls = least_squares(lambda v: rhs(0, v), v, xtol=1e-14, ftol=1e-14, gtol=1e-14)
    x = ls.x.reshape(-1, 3)
    return x, float(np.max(np.abs(rhs(0, ls.x))))


# --- delay equation spectrum --------------------------------------------------------------
def cheb(m):
    """Chebyshev points cos(j pi / m) and differentiation matrix (Trefethen, Spectral Methods)."""
    xs = np.cos(np.pi * np.arange(m + 1) / m)
    c = np.hstack([2, np.ones(m - 1), 2]) * (-1) ** np.arange(m + 1)
    dx = xs[:, None] - xs[None, :]
    d = np.outer(c, 1 / c) / (dx + np.eye(m + 1))
    return xs, d - np.diag(d.sum(axis=1))


def dde_spectrum(a0, a1, tau, neutral=False, m=24, vectors=False):
    """Eigenvalues of the pseudospectral generator of dx/dt = A0 x + A1 x(t-tau)
    [+ tau A1 x'(t-tau)]; tau = 0: those of A0 + A1 (the characteristic equation at tau = 0).
    vectors: also the eigenvectors' values at theta = 0 (columns, 3N rows)."""
    if tau == 0:
        if vectors:
            return np.linalg.eig(a0 + a1)
        return np.linalg.eigvals(a0 + a1)
    n = a0.shape[0]
    _, d = cheb(m)
    d = d * (2 / tau)  # theta = tau (x - 1) / 2 in [-tau, 0]; node 0 is theta = 0, node m is -tau
    dtype = complex if np.iscomplexobj(a0) or np.iscomplexobj(a1) else float
    big = np.kron(d, np.eye(n)).astype(dtype)
    big[:n, :] = 0
    big[:n, :n] = a0
    big[:n, m * n:] += a1
    if neutral:
        big[:n, :] += tau * np.kron(d[m:m + 1, :], a1)  # tau A1 x'(-tau), x' from the nodes
    if vectors:
        w, v = np.linalg.eig(big)
        return w, v[:n, :]
    return np.linalg.eigvals(big)


def rotation_mode(x, p):
    v = np.cross(p["k"] / np.linalg.norm(p["k"]), x).ravel()
    return v / np.linalg.norm(v)


GROWTH_TOL = 1e-7  # max Re s above this counts as unstable [1/s]


def rightmost(eigs, drop_zero=True):
    """The root with the largest real part. drop_zero: without the root nearest 0 if |s| < 1e-5:
    the rotation of the ring about k, neutral on the symmetric ring (the pattern does not care
    about its orientation) and within ~1e-6 of 0 on the deformed one (its orientation enters
    only through the N-th harmonic of the ring)."""
    e = np.asarray(eigs)
    if drop_zero:
        k = int(np.argmin(np.abs(e)))
        if abs(e[k]) < 1e-5:
            e = np.delete(e, k)
    return e[int(np.argmax(e.real))]


def per_mode_spectrum(p, ring, tau, neutral=False):
    """The circulant split on the undeformed ring: the 3 x 3 equation of each mode m, in ring
    axes of agent 0 (radial, tangential, normal), solved with the same pseudospectral method."""
    n = p["n"]
    a0, a1 = jacobians(ring, ring, p)
    e1, e2, k = ring_axes(p)
    out = []
    rots = []
    for i in range(n):  # rotation of agent i's ring axes onto agent 0's
        a = 2 * np.pi * i / n
        rad = np.cos(a) * e1 + np.sin(a) * e2
        tan = np.cross(k, rad)
        rots.append(np.vstack([rad, tan, k]))  # rows: agent i's axes in world coordinates
    p0 = rots[0] @ a0[0:3, 0:3] @ rots[0].T
    q = [rots[0] @ a1[0:3, 3 * l:3 * l + 3] @ rots[l].T for l in range(n)]
    for mode in range(n):
        w = np.exp(2j * np.pi * mode / n)
        qm = sum(q[l] * w ** l for l in range(n))
        # A complex 3 x 3 delay equation: the generator works for complex matrices too.
        out.append(dde_spectrum(p0, qm, tau, neutral))
    return out


def growth_without_rotation(a0, a1, tau, x, p, neutral=False):
    """(max Re s over the modes that are not the ring's rotation, Re s of the rotation-like
    mode): the rotation-like mode is the eigenvector (at theta = 0) best aligned with the
    rotation generator k x x_i of the steady state x (|cos| > 0.9), else none."""
    w, v = dde_spectrum(a0, a1, tau, neutral, vectors=True)
    rot = rotation_mode(x, p)
    cos = np.abs(rot @ v) / np.maximum(np.linalg.norm(v, axis=0), 1e-300)
    near = np.abs(w) < 0.05  # the rotation mode is slow (|s| << the ring's other rates)
    k = int(np.argmax(np.where(near, cos, -1)))
    rot_rate = None
    if near[k] and cos[k] > 0.9:
        rot_rate = float(w[k].real)
        w = np.delete(w, k)
    return float(np.max(w.real)), rot_rate


def critical_delay(spec_of_tau, lo, hi, step):
    """First tau in (lo, hi] where max Re of spec_of_tau(tau) > 0, refined by bisection."""
    prev = lo
    t = lo + step
    while t <= hi + 1e-12:
        if spec_of_tau(t) > GROWTH_TOL:
            a, b = prev, t
            for _ in range(14):
                c = 0.5 * (a + b)
                if spec_of_tau(c) > GROWTH_TOL:
                    b = c
                else:
                    a = c
            return 0.5 * (a + b)
        prev = t
        t += step
    return None


def stuck_branch(p, radius, taus, outer=12.0, horizon=None):
    """Beyond the linear theory: the runs that fail first keep one agent outside the ring (the
    outer ring of phase A never fully joins). Does such an N-1 ring + 1 outside state persist
    under the shifted (not delayed) flow? Relax from N-1 agents on the ring and one at `outer`
    m, in front of / beside / behind the ring (angles 0, 90, 180, 270 deg from +x), for
    `horizon` s (default: the phase's length, the time a run has to converge); it persists if an
    agent is still more than radius_tol off the ring radius then."""
    horizon = horizon or p["phase_length"]
    rows = []
    e1, e2, _ = ring_axes(p)
    n = p["n"]
    for t in taus:
        shift = np.array([p["u_x"] * t, 0, 0])

        def rhs(_t, v):
            x = v.reshape(-1, 3)
            return field(x, x - shift, p).ravel()
        worst = 0.0
        for ang in (0.0, 90.0, 180.0, 270.0):
            a = np.radians(ang)
            ring = uniform_ring(dict(p, n=n - 1), radius, a + np.pi / (n - 1))
            x0 = np.vstack([ring, outer * (np.cos(a) * e1 + np.sin(a) * e2)])
            x = solve_ivp(rhs, (0, horizon), x0.ravel(), rtol=1e-8, atol=1e-10,
                          method="LSODA").y[:, -1].reshape(-1, 3)
            worst = max(worst, float(np.max(np.abs(np.linalg.norm(x, axis=1) - radius))))
        rows.append({"tau": float(t), "max_radius_error": worst,
                     "persists": bool(worst > p["radius_tol"])})
    return rows


# --- analysis -------------------------------------------------------------------------------
def analyse(p, tau_max=1.0, step=0.02, tau_max_linear=3.0):
    ring, radius = balanced_ring(p)
    res = {"params": {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in p.items()},
           "ring_radius": radius}
    a0, a1 = jacobians(ring, ring, p)
    und = np.linalg.eigvals(a0 + a1)
    res["undelayed_eigenvalues"] = sorted([complex(z).real for z in und])

    # Dead reckoning: undeformed ring, neutral equation; the rotation zero mode stays at 0.
    def dr_growth(t):
        return rightmost(dde_spectrum(a0, a1, t, neutral=True), drop_zero=True).real
    # Without: the steady state deforms with the shift s = u_x tau (continuation in tau).
    taus = np.round(np.arange(0, tau_max + 1e-9, step), 10)
    rows = []
    rows_x = {}
    x = ring.copy()
    for t in taus:
        shift = np.array([p["u_x"] * t, 0, 0])
        x, resid = steady_state(p, shift, x)
        if resid > 1e-6:  # no steady state reached (agents collide or drift): stop here
            res["no_steady_state_from"] = float(t)
            break
        rho = np.linalg.norm(x, axis=1)
        dists = np.linalg.norm(x[:, None] - x[None], axis=2)
        np.fill_diagonal(dists, np.inf)
        b0, b1 = jacobians(x, x - shift, p)
        g, grot = growth_without_rotation(b0, b1, t, x, p)
        gdr = dr_growth(t) if t > 0 else rightmost(und).real
        rows.append({"tau": float(t), "residual": resid,
                     "radius_error": float(np.max(np.abs(rho - radius))),
                     "centre_x": float(np.mean(x[:, 0])),
                     "min_separation": float(np.min(dists)),
                     "growth": float(g), "rotation_rate": grot, "growth_dr": float(gdr)})
        rows_x[float(t)] = x.copy()  # continuation: the next tau starts from this state
    res["scan"] = rows

    def first(pred):
        for r in rows:
            if pred(r):
                return r["tau"]
        return None
    res["tau_static_radius"] = first(lambda r: r["radius_error"] > p["radius_tol"])
    res["tau_static_separation"] = first(lambda r: r["min_separation"] < p["min_separation"])

    # Dynamic critical delays, refined between scan points (steady state continued from the
    # nearest scanned one).
    def growth_nodr(t):
        start = rows_x[min(rows_x, key=lambda u: abs(u - t))]
        xs, _ = steady_state(p, np.array([p["u_x"] * t, 0, 0]), start, relax=False)
        b0, b1 = jacobians(xs, xs - np.array([p["u_x"] * t, 0, 0]), p)
        return growth_without_rotation(b0, b1, t, xs, p)[0]
    res["tau_dynamic"] = critical_delay(growth_nodr, 0.0, rows[-1]["tau"], step)
    res["tau_dynamic_dr"] = critical_delay(dr_growth, 0.0, tau_max_linear, 0.05)
    # The same without the shift (u_x = 0: pure delay of the neighbour positions).
    res["tau_dynamic_pure_delay"] = critical_delay(
        lambda t: rightmost(dde_spectrum(a0, a1, t)).real, 0.0, tau_max_linear, 0.05)
    # Per-mode check on the undeformed ring (pure delay and dead reckoning) at a few delays.
    checks = []
    for t in (0.05, 0.2, 0.5):
        full = rightmost(dde_spectrum(a0, a1, t), drop_zero=True)
        modes = np.concatenate(per_mode_spectrum(p, ring, t))
        checks.append({"tau": t, "full": [full.real, full.imag],
                       "per_mode": [rightmost(modes, drop_zero=True).real,
                                    rightmost(modes, drop_zero=True).imag]})
    res["per_mode_check"] = checks
    res["stuck"] = stuck_branch(p, radius, np.round(np.arange(0, 0.2 + 1e-9, 0.01), 10))
    res["tau_stuck"] = next((r["tau"] for r in res["stuck"] if r["persists"]), None)
    st = p["stale_timeout"]
    cands = [v for v in (res["tau_static_radius"], res["tau_static_separation"],
                         res["tau_dynamic"], res["tau_stuck"]) if v is not None]
    res["predicted_no_dr"] = min(cands) if cands else None
    res["predicted_dr"] = min(v for v in (res["tau_dynamic_dr"], st) if v is not None)
    return res


def figure(res, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = res["scan"]
    t = [r["tau"] for r in rows]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].plot(t, [r["radius_error"] for r in rows], label="max |rho_i - R| of the steady state")
    ax[0].plot(t, [r["min_separation"] for r in rows], label="min separation of the steady state")
    ax[0].axhline(res["params"]["radius_tol"], color="C0", ls=":", label="radius tolerance 0.5 m")
    ax[0].axhline(res["params"]["min_separation"], color="C1", ls=":", label="required 2 m")
    ax[0].set_xlabel("latency tau [s]")
    ax[0].set_ylabel("[m]")
    ax[0].set_title("steady state without dead reckoning")
    ax[0].legend(fontsize=8)
    ax[1].plot(t, [r["growth"] for r in rows], label="no dead reckoning (deformed ring)")
    ax[1].plot(t, [r["growth_dr"] for r in rows], label="dead reckoning (neutral DDE)")
    ax[1].axhline(0, color="k", lw=0.5)
    ax[1].set_xlabel("latency tau [s]")
    ax[1].set_ylabel("max Re s [1/s]")
    ax[1].set_title("rightmost root of the characteristic equation")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


# --- checks ---------------------------------------------------------------------------------
def check(p, probe):
    ok = True

    def expect(cond, what):
        nonlocal ok
        print(("ok   " if cond else "FAIL ") + what)
        ok &= bool(cond)
    # 1. The pseudospectral method on dx/dt = -a x(t - tau): critical a tau = pi / 2, and the
    # neutral dx/dt = -a x(t) ... known: x' = -a x(t-tau) loses stability at tau = pi / (2 a).
    a = 2.0
    tc = critical_delay(
        lambda t: rightmost(dde_spectrum(np.zeros((1, 1)), -a * np.eye(1), t), False).real,
        0.0, 2.0, 0.05)
    expect(abs(tc - np.pi / (2 * a)) < 1e-4, f"scalar delay equation: tau_c {tc:.6f} = pi/(2a) "
           f"{np.pi / (2 * a):.6f}")
    # 2. tau -> 0: the delayed spectrum tends to the undelayed eigenvalues (rightmost ones).
    ring, radius = balanced_ring(p)
    a0, a1 = jacobians(ring, ring, p)
    und = np.sort(np.linalg.eigvals(a0 + a1).real)[::-1]
    small = dde_spectrum(a0, a1, 1e-4)
    small = np.sort(small.real)[::-1][:len(und)]
    expect(np.max(np.abs(small[:5] - und[:5])) < 1e-3,
           f"tau = 1e-4: rightmost roots {small[:3]} = eig(A0 + A1) {und[:3]}")
    # 3. The model's own field (C++ guidance::velocity_field): Jacobian by finite differences
    # at the same ring equals A0 + A1 here, and so do the eigenvalues.
    inp = {"params": {k: (v.tolist() if isinstance(v, np.ndarray) else v)
                      for k, v in p.items() if k in ("mu", "r", "c_r", "l_r", "c_h", "c_e",
                                                     "l_e", "k", "u_x")},
           "positions": ring.tolist()}
    r = subprocess.run([probe], input=json.dumps(inp), capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        expect(False, f"probe failed: {r.stderr}")
        return ok
    j = np.array(json.loads(r.stdout)["jacobian"])
    diff = np.max(np.abs(j - (a0 + a1)))
    expect(diff < 1e-5, f"C++ Jacobian of guidance::velocity_field = A0 + A1 (max diff {diff:.2e})")
    ec = np.sort(np.linalg.eigvals(j).real)
    et = np.sort(np.linalg.eigvals(a0 + a1).real)
    expect(np.max(np.abs(ec - et)) < 1e-5,
           f"undelayed eigenvalues agree (max diff {np.max(np.abs(ec - et)):.2e}); "
           f"rightmost nonzero {rightmost(np.linalg.eigvals(j), True).real:.5f} 1/s")
    # 4. The ring is an equilibrium of the C++ field too (|F| small) and the rotation is a zero
    # mode of the Jacobian.
    f = np.array(json.loads(r.stdout)["field"])
    expect(np.max(np.abs(f)) < 1e-8, f"ring radius {radius:.6f} m is an equilibrium of the C++ "
           f"field (max |F| {np.max(np.abs(f)):.1e} m/s)")
    v = rotation_mode(ring, p)
    expect(np.linalg.norm(j @ v) < 1e-6, "ring rotation is a zero mode of the Jacobian")
    # 5. Per-mode (circulant) split equals the full problem.
    for t in (0.1, 0.4):
        full = rightmost(dde_spectrum(a0, a1, t), drop_zero=True)
        modes = rightmost(np.concatenate(per_mode_spectrum(p, ring, t)), drop_zero=True)
        expect(abs(full - modes) < 1e-6, f"tau = {t}: per-mode rightmost {modes:.6f} = full "
               f"{full:.6f}")
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("scenario")
    ap.add_argument("--phase", default="B")
    ap.add_argument("--tau-max", type=float, default=1.0)
    ap.add_argument("--step", type=float, default=0.02)
    ap.add_argument("--json", help="write the results here")
    ap.add_argument("--figure", help="write the figure (PNG) here")
    ap.add_argument("--check", metavar="PROBE", help="run the checks with this Jacobian probe")
    a = ap.parse_args()
    p = load(a.scenario, a.phase)
    if a.check:
        sys.exit(0 if check(p, a.check) else 1)
    res = analyse(p, a.tau_max, a.step)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=1)
    if a.figure:
        figure(res, a.figure)
    for key in ("ring_radius", "tau_stuck", "tau_static_radius", "tau_static_separation", "tau_dynamic",
                "tau_dynamic_pure_delay", "tau_dynamic_dr", "predicted_no_dr", "predicted_dr"):
        print(f"{key}: {res[key]}")
    print("rightmost undelayed eigenvalues (1/s):", [round(v, 5) for v in
                                                    res["undelayed_eigenvalues"][-4:]])


if __name__ == "__main__":
    main()
