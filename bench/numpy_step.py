#!/usr/bin/python3
"""Reference for bench/engine_bench.cpp: the same RK4 point-mass step in numpy + scipy.

A straightforward vectorised Python implementation of what one Engine::step() does (Eq. 18
corrected: steering gradient of Eq. 14 in the moving frame, Morse-like repulsion of Eq. 12 over the
neighbours frozen at the step's start, u_c = (u_x, 0, 0), classical RK4), on the same swarm as the
C++ benchmark: N agents uniform in a cube of side 30 m (N / 1000)^(1/3) (min separation 1 m),
Table 2 parameters, dt = 0.01 s, sensing radius 4 m (neighbours from ONE scipy cKDTree per step,
query_pairs) or all-to-all (dense N x N arrays). Like the C++ benchmark the swarm is reset to its
initial state every 200 steps (untimed). Prints agent-steps per second (wall clock) per case.

    /usr/bin/python3 bench/numpy_step.py [--seconds S] [--sizes 10 100 1000 10000]
"""
import argparse
import json
import time

import numpy as np
from scipy.spatial import cKDTree

MU, R, C_R, L_R, C_H, C_E, L_E, U_X = 1.0, 8.0, 10.0, 1.8, 1.0, 5.0, 9.0, 11.3
K = np.array([0.0, 0.0, 1.0])
DT = 0.01
RESET = 200


def initial(n, rng):
    half = 15.0 * (n / 1000.0) ** (1.0 / 3.0)
    x = rng.uniform(-half, half, size=(n, 3))
    for _ in range(1000):  # resample the points closer than 1 m to another
        pairs = cKDTree(x).query_pairs(1.0, output_type="ndarray")
        if len(pairs) == 0:
            break
        bad = np.unique(pairs[:, 1])
        x[bad] = rng.uniform(-half, half, size=(len(bad), 3))
    return x


def steering_velocity(xn):
    rho = np.linalg.norm(xn, axis=1)
    d = rho - R
    sigma = xn @ K
    radial = C_H * d / np.sqrt(d * d + 1.0) - 2.0 * MU * C_E / L_E * d * np.exp(-d * d / L_E)
    unit = xn / np.maximum(rho, 1e-9)[:, None]
    grad = radial[:, None] * unit + (C_H * sigma / np.sqrt(sigma * sigma + 1.0))[:, None] * K
    return -grad


def repulsion_pairs(x, snap, i, j, n):
    d = x[i] - snap[j]
    dist = np.linalg.norm(d, axis=1)
    w = C_R / L_R * np.exp(-dist / L_R) / dist
    c = w[:, None] * d
    return np.stack([np.bincount(i, c[:, a], minlength=n) for a in range(3)], axis=1)


def repulsion_dense(x, snap):
    d = x[:, None, :] - snap[None, :, :]
    dist = np.linalg.norm(d, axis=2)
    np.fill_diagonal(dist, np.inf)  # self: no contribution
    w = C_R / L_R * np.exp(-dist / L_R) / dist
    return np.einsum("ij,ijk->ik", w, d)


def step(x, k, radius):
    n = len(x)
    origin = np.array([U_X * k * DT, 0.0, 0.0])
    uc = np.array([U_X, 0.0, 0.0])
    if radius is None:
        rep = lambda y: repulsion_dense(y, x)
    else:
        pairs = cKDTree(x).query_pairs(radius, output_type="ndarray")
        i = np.concatenate([pairs[:, 0], pairs[:, 1]])
        j = np.concatenate([pairs[:, 1], pairs[:, 0]])
        rep = lambda y: repulsion_pairs(y, x, i, j, n)

    def field(y, tau):
        return steering_velocity(y - (origin + tau * uc)) + rep(y) + uc

    k1 = field(x, 0.0)
    k2 = field(x + 0.5 * DT * k1, 0.5 * DT)
    k3 = field(x + 0.5 * DT * k2, 0.5 * DT)
    k4 = field(x + DT * k3, DT)
    return x + DT * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0


def measure(n, radius, seconds, rng):
    x0 = initial(n, rng)
    x, k, steps, busy = x0.copy(), 0, 0, 0.0
    while busy < seconds:
        if k >= RESET:
            x, k = x0.copy(), 0
        t0 = time.perf_counter()
        x = step(x, k, radius)
        busy += time.perf_counter() - t0
        k += 1
        steps += 1
    return steps * n / busy


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=2.0, help="timed seconds per case")
    ap.add_argument("--sizes", type=int, nargs="+", default=[10, 100, 1000, 10000])
    ap.add_argument("--dense-max", type=int, default=1000, help="largest N for all pairs")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    rows = []
    for n in a.sizes:
        tree = measure(n, 4.0, a.seconds, rng)
        dense = measure(n, None, a.seconds, rng) if n <= a.dense_max else None
        rows.append({"n": n, "ckdtree_agent_steps_per_s": tree, "dense_agent_steps_per_s": dense})
        print(json.dumps(rows[-1]), flush=True)
    print("| N | numpy + cKDTree | numpy, all pairs |")
    print("|---:|---:|---:|")
    for r in rows:
        d = r["dense_agent_steps_per_s"]
        print(f"| {r['n']} | {r['ckdtree_agent_steps_per_s']:.3g} | {'-' if d is None else f'{d:.3g}'} |")


if __name__ == "__main__":
    main()
