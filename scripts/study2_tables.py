#!/usr/bin/python3
"""Tables and figures of the study's second edition (issue 19, docs/study.md) from sweep outputs.

Usage: /usr/bin/python3 scripts/study2_tables.py KIND DIR [DIR...] [--figure PNG] [--phases A,B]

KIND      vehicles | bursty | jitter | realtime | model
DIR       a `swarm sweep` output directory (its results.csv); several DIRs of the same sweep
          (realtime repeats) are pooled: their rows of one configuration are the repeats.

A configuration is a run id without its `+seed=N` part; every table row is one configuration
with, over its rows (seeds and/or repeats): n, per phase the number converged, the median
[min, max] of the convergence time (converged rows only) and of the energy gap to the reference
run, and the whole run's minimum separation; realtime rows also get the UDP drop fraction, the
delivered fraction and the state age p50 / p99 (mean over the agents of their percentiles).
Markdown on stdout.  `--self-test` (test study.tables_check) checks the arithmetic and the
committed sweep files.
"""
import argparse
import csv
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from plot_study import num  # noqa: E402  (one CSV-cell parser for both study scripts)


def full_frames(rows):
    """Realtime rows (option --full-frames, for sweeps run before issue 19's launcher fix):
    replace the phase metrics by those of runs/<id>/full/summary.json (`swarm analyze
    record.swrec --full-frames`, written by scripts/realtime-study.sh) where it exists, and
    recompute the energy gap against the reference run of the same directory. The launcher's
    summary used partial frames then, and under real transport loss the recorder loses states
    too: a phase-end frame could hold only the agents whose last state arrived (seen: 5 of 9 at
    t = 100 s). Since the fix the launcher's own results.csv is right and is used directly."""
    import json
    by_dir = {}
    for r in rows:
        path = os.path.join(r["_dir"], "runs", r["run_id"], "full", "summary.json")
        if r["status"] != "ok" or not os.path.exists(path):
            continue
        with open(path) as f:
            s = json.load(f)
        r["_full"] = True
        for ph in s["phases"]:
            p = ph["name"]
            r[f"{p}_converged"] = "1" if ph["converged"] else "0"
            r[f"{p}_convergence_time"] = (str(ph["t_converge"] - ph["t_start"])
                                          if ph["converged"] else "")
            r[f"{p}_energy_end"] = str(ph["energy_end"])
            r[f"{p}_pattern_error"] = str(ph["max_radius_error"])
        r["min_separation"] = str(min(ph["min_separation"] for ph in s["phases"]))
        by_dir.setdefault(r["_dir"], {})[r["run_id"]] = r
    for d, runs in by_dir.items():
        for r in runs.values():
            ref = runs.get(r["reference_id"] or r["run_id"])
            for key in list(r):
                if key.endswith("_energy_end"):
                    p = key[: -len("_energy_end")]
                    r[f"{p}_energy_gap"] = (str(num(r[key]) - num(ref[key])) if ref else "")


def compare_full(rows, phases):
    """The launcher's phase metrics (results.csv) against `swarm analyze --full-frames` of the
    same record (runs/<id>/full/summary.json): (runs compared, max |energy_end difference| [m²/s],
    runs whose converged flags differ, [(run, phase, launcher, full)] of those)."""
    import json
    n, worst, differ = 0, 0.0, []
    for r in rows:
        path = os.path.join(r["_dir"], "runs", r["run_id"], "full", "summary.json")
        if r["status"] != "ok" or not os.path.exists(path):
            continue
        with open(path) as f:
            s = json.load(f)
        n += 1
        for ph in s["phases"]:
            p = ph["name"]
            if p not in phases or f"{p}_energy_end" not in r:
                continue
            worst = max(worst, abs(num(r[f"{p}_energy_end"]) - ph["energy_end"]))
            if (r[f"{p}_converged"] == "1") != bool(ph["converged"]):
                differ.append((r["run_id"], p, r[f"{p}_converged"], ph["converged"]))
    return n, worst, differ


def load(dirs):
    rows = []
    for rep, d in enumerate(dirs):
        path = os.path.join(d, "results.csv")
        if not os.path.exists(path):
            sys.exit(f"study2_tables.py: {path}: no such file (run the sweep first)")
        with open(path, newline="") as f:
            for r in csv.DictReader(f):
                r["_repeat"] = rep
                r["_dir"] = d
                r["_config"] = re.sub(r"\+?seed=\d+$", "", r["run_id"]) or "ideal"
                rows.append(r)
    return rows


def fmt(v, digits=3):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    if v == 0:
        return "0"
    a = abs(v)
    if a >= 100:
        return f"{v:.0f}"
    if a < 1e-3:
        return f"{v:.1e}"
    return f"{v:.{digits}g}"


def mmm(values, digits=3):
    v = np.array([x for x in values if not math.isnan(x)])
    if len(v) == 0:
        return "-"
    if len(v) == 1:
        return fmt(float(v[0]), digits)
    return f"{fmt(float(np.median(v)), digits)} [{fmt(float(v.min()), digits)}, {fmt(float(v.max()), digits)}]"


def age_split(run_dir, dt=0.02):
    """Pooled state-age histogram of a realtime run's agents (counters.json timing.state_age_s):
    fractions of uses with age < -dt/2 (the peer had already done this step: newer than the
    in-process engine uses), |age| < dt/2 (the state the in-process engine uses) and >= dt/2
    (one period or more older)."""
    import glob
    import json
    ahead = same = older = 0
    late = steps = 0
    for path in glob.glob(os.path.join(run_dir, "agent_*.counters.json")):
        with open(path) as f:
            j = json.load(f)
        late += j.get("late_steps", 0)
        steps += j.get("steps", 0)
        h = j.get("timing", {}).get("state_age_s")
        if not h:
            continue
        ahead += h.get("under", 0)
        older += h.get("over", 0)
        for i, c in h["bins"]:
            age = h["lo"] + (i + 0.5) * h["width"]
            if age < -dt / 2:
                ahead += c
            elif age < dt / 2:
                same += c
            else:
                older += c
    n = ahead + same + older
    frac = (ahead / n, same / n, older / n) if n else (math.nan,) * 3
    return frac + ((late / steps) if steps else math.nan,)


def groups(rows):
    out = {}
    for r in rows:
        out.setdefault(r["_config"], []).append(r)
    return out


def relabel(kind, rows):
    """Readable configuration names: bursty -> mean loss m and burst length L [samples];
    jitter -> distribution, scale j and the fixed part; others unchanged."""
    for r in rows:
        if kind == "bursty":
            if r.get("gilbert_elliott") == "true":
                pgb, pbg = num(r["ge_p_good_to_bad"]), num(r["ge_p_bad_to_good"])
                m = pgb / (pgb + pbg)
                r["_config"] = f"Gilbert-Elliott, mean loss {m:.2g}, mean burst {1 / pbg:.3g} samples"
            elif num(r.get("loss") or "0") > 0:
                r["_config"] = f"Bernoulli, loss {num(r['loss']):.2g}"
            else:
                r["_config"] = "ideal (reference)"
        elif kind == "jitter":
            lat = num(r.get("latency") or "0")
            j = num(r.get("jitter") or "0")
            dist = r.get("jitter_distribution") or "uniform"
            dr = " + dead reckoning" if r.get("dead_reckoning") == "true" else ""
            if j == 0:
                r["_config"] = (f"fixed {lat:g} s{dr}" if lat > 0 else "ideal (reference)")
            else:
                r["_config"] = f"{lat:g} s + {dist} jitter, scale {j:g} s{dr}"


def table(rows, phases, realtime=False, label="configuration"):
    head = [label, "n ok"]
    for p in phases:
        head += [f"{p} conv.", f"{p} conv. time [s]", f"{p} energy gap [m²/s]"]
    head += ["min separation [m]"]
    if realtime:
        head += ["UDP drop", "delivered", "state age p50 [s]", "state age p99 [s]",
                 "uses: peer ahead / same step / >= 1 period old", "late steps"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for cfg, rs in groups(rows).items():
        ok = [r for r in rs if r["status"] == "ok"]
        cells = [cfg, f"{len(ok)}/{len(rs)}"]
        for p in phases:
            conv = [num(r.get(f"{p}_converged")) for r in ok]
            times = [num(r.get(f"{p}_convergence_time")) for r in ok if num(r.get(f"{p}_converged")) == 1]
            cells += [f"{int(np.nansum(conv))}/{len(ok)}", mmm(times), mmm([num(r.get(f"{p}_energy_gap")) for r in ok])]
        cells.append(mmm([num(r.get("min_separation")) for r in ok]))
        if realtime:
            cells += [mmm([num(r.get(c)) for r in ok], 3) for c in
                      ("udp_drop_fraction", "delivered_fraction", "state_age_p50", "state_age_p99")]
            splits = [age_split(os.path.join(r["_dir"], "runs", r["run_id"])) for r in ok]
            cells.append(" / ".join(mmm([sp[k] for sp in splits], 2) for k in range(3)))
            cells.append(mmm([sp[3] for sp in splits], 2))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def med(rows, col):
    v = [num(r[col]) for r in rows if r["status"] == "ok" and not math.isnan(num(r[col]))]
    return (float(np.median(v)), float(min(v)), float(max(v))) if v else (math.nan,) * 3


def fig_vehicles(rows, path):
    fig, axs = plt.subplots(1, 3, figsize=(14, 4))
    for vi, veh in enumerate(("pointmass", "linear6dof", "nonlinear6dof")):
        vr = [r for r in rows if r.get("vehicle", "linear6dof") == veh or
              (veh == "nonlinear6dof" and r["_config"].startswith("nl:"))]
        if veh != "nonlinear6dof":
            vr = [r for r in vr if not r["_config"].startswith("nl:")]
        for lat, ls in ((0.0, "-"), (0.1, "--"), (0.2, ":")):
            sel = [r for r in vr if num(r.get("latency", "0") or "0") == lat and
                   num(r.get("dead_reckoning", "0") or "0") == 0]
            losses = sorted({num(r.get("loss", "0") or "0") for r in sel})
            if not losses:
                continue
            for ai, (colname, ylab) in enumerate((("B_energy_gap", "phase B energy gap [m²/s]"),
                                                 ("min_separation", "min separation [m]"),
                                                 ("B_converged", "phase B: fraction of seeds converged"))):
                m = [med([r for r in sel if num(r.get("loss", "0") or "0") == x], colname) for x in losses]
                if colname == "B_converged":  # a fraction, not a median
                    m = [(float(np.mean([num(r[colname]) for r in sel if r["status"] == "ok" and
                                         num(r.get("loss", "0") or "0") == x])),) * 3 for x in losses]
                axs[ai].errorbar(np.array(losses) + 0.008 * (vi - 1), [a for a, _, _ in m],
                                 yerr=[[a - lo for a, lo, _ in m], [hi - a for a, _, hi in m]],
                                 fmt="o" + ls, color=f"C{vi}", ms=3, capsize=2,
                                 label=f"{veh}, latency {lat:g} s")
                axs[ai].set_ylabel(ylab)
    for ax in axs:
        ax.set_xlabel("loss (Bernoulli, per sample)")
        ax.grid(alpha=0.3)
    axs[0].set_yscale("symlog", linthresh=1e-3)
    axs[1].axhline(2.0, color="k", lw=0.8)
    axs[0].legend(fontsize=6)
    fig.suptitle("Table 2 schedule: point mass vs linear / nonlinear 6-DOF (median, min-max over seeds)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def self_test(root):
    """Checks of this script's arithmetic and of the committed sweep files it reads (test
    study.tables_check): the bursty-loss sweep's Gilbert-Elliott rows have the stationary mean
    loss and burst length they claim; the jitter sweep's rows have the mean latency they claim;
    the age classification and the full-frame energy gap on synthetic data."""
    import json
    import tempfile

    import yaml  # python3-yaml (scripts/setup.sh)

    failures = []

    def expect(cond, what):
        if not cond:
            failures.append(what)

    with open(os.path.join(root, "sweeps", "bursty_loss.yaml")) as f:
        sw = yaml.safe_load(f)
    seen = set()
    for g in sw["grids"]:
        vals = {a["field"].split(".")[-1]: a["values"][0] for a in g["axes"]}
        if not vals.get("gilbert_elliott"):
            continue
        pgb, pbg = vals["ge_p_good_to_bad"], vals["ge_p_bad_to_good"]
        m, length = pgb / (pgb + pbg), 1 / pbg
        expect(vals.get("ge_loss_bad") == 1, f"{g['name']}: ge_loss_bad must be 1")
        expect(min(abs(m - x) for x in (0.3, 0.5)) < 1e-9, f"{g['name']}: mean loss {m}")
        expect(min(abs(length - x) for x in (2, 5, 25)) < 1e-9, f"{g['name']}: burst {length}")
        seen.add((round(m, 6), round(length, 6)))
    expect(len(seen) == 6, f"bursty_loss.yaml: expected 6 (mean, burst) pairs, got {sorted(seen)}")

    with open(os.path.join(root, "sweeps", "latency_jitter.yaml")) as f:
        sw = yaml.safe_load(f)
    for g in sw["grids"]:
        vals = {a["field"].split(".")[-1]: a["values"][0] for a in g["axes"]}
        lat, j = vals.get("latency", 0), vals.get("jitter", 0)
        dist = vals.get("jitter_distribution", "uniform")
        mean = lat + (j / 2 if dist == "uniform" else j if dist == "exponential" else 0) * (j > 0)
        want = 0.3 if vals.get("dead_reckoning") else 0.06
        expect(abs(mean - want) < 1e-9, f"latency_jitter.yaml {g['name']}: mean {mean} != {want}")

    with tempfile.TemporaryDirectory() as tmp:
        run = os.path.join(tmp, "runs", "r")
        os.makedirs(run)
        h = {"lo": -0.1, "width": 1e-4, "under": 0, "over": 1,
             "bins": [[799, 2], [1000, 5], [1200, 2]]}  # ages -0.02, 0, 0.02 s; 1 beyond range
        with open(os.path.join(run, "agent_0.counters.json"), "w") as f:
            json.dump({"steps": 100, "late_steps": 3, "timing": {"state_age_s": h}}, f)
        ahead, same, older, late = age_split(run)
        expect(abs(ahead - 0.2) < 1e-12 and abs(same - 0.5) < 1e-12 and abs(older - 0.3) < 1e-12
               and abs(late - 0.03) < 1e-12, f"age_split: {ahead, same, older, late}")
        rows = []
        for rid, e_b in (("ref", 22.5), ("x", 23.0)):
            d = os.path.join(tmp, "runs", rid, "full")
            os.makedirs(d)
            with open(os.path.join(d, "summary.json"), "w") as f:
                json.dump({"phases": [{"name": "B", "converged": True, "t_converge": 60.0,
                                       "t_start": 40.0, "energy_end": e_b, "max_radius_error": 0.1,
                                       "min_separation": 3.0}]}, f)
            rows.append({"_dir": tmp, "run_id": rid, "status": "ok", "reference_id": "ref",
                         "B_energy_end": "-1", "B_energy_gap": "-99"})
        full_frames(rows)
        expect(abs(num(rows[1]["B_energy_gap"]) - 0.5) < 1e-12 and num(rows[0]["B_energy_gap"]) == 0
               and abs(num(rows[1]["B_convergence_time"]) - 20) < 1e-12,
               f"full_frames: {rows[1]}")
    for f in failures:
        print("FAIL:", f)
    print("study2_tables self test:", "FAILED" if failures else "ok")
    return 1 if failures else 0


def main():
    if len(sys.argv) == 2 and sys.argv[1] == "--self-test":
        sys.exit(self_test(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")))
    ap = argparse.ArgumentParser()
    ap.add_argument("kind", choices=["vehicles", "bursty", "jitter", "realtime", "model"])
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--figure")
    ap.add_argument("--phases", default="A,B,C")
    ap.add_argument("--extra", action="append", default=[],
                    help="PREFIX=DIR: rows of another sweep, their configurations prefixed")
    ap.add_argument("--seed", help="only the rows of this seed (e.g. the seed flown in realtime)")
    ap.add_argument("--full-frames", action="store_true",
                    help="realtime: take the phase metrics from runs/<id>/full/ (sweeps run "
                         "before the launcher's fix, issue 19)")
    a = ap.parse_args()
    phases = a.phases.split(",")
    rows = load(a.dirs)
    for e in a.extra:
        prefix, d = e.split("=", 1)
        for r in load([d]):
            r["_config"] = prefix + ":" + r["_config"]
            rows.append(r)
    if a.kind == "realtime" and a.full_frames:
        full_frames(rows)
    elif a.kind == "realtime":
        n, worst, differ = compare_full(rows, phases)
        if n:
            print(f"<!-- launcher (results.csv) vs swarm analyze --full-frames of the same "
                  f"records: {n} runs, max |energy_end difference| {worst:.3g} m²/s, converged "
                  f"flags differ in {len(differ)}: {differ} -->")
    if a.seed:
        rows = [r for r in rows if r["seed"] == a.seed]
    relabel(a.kind, rows)
    print(table(rows, phases, realtime=a.kind == "realtime"))
    if a.figure and a.kind == "vehicles":
        fig_vehicles(rows, a.figure)


if __name__ == "__main__":
    main()
