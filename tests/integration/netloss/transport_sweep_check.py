#!/usr/bin/env python3
"""`swarm sweep --engine realtime` with a transport-loss axis, end to end (issue 19).

Usage: transport_sweep_check.py SWARM SWEEP_YAML OUT_DIR DOMAIN_BASE
Runs the sweep (both vendors x transport loss 0, 0.1, 0.3), then checks results.csv: every run
ok and marked not reproducible; each run's namespace counted UDP datagrams and dropped a fraction
inside the binomial 99.9 % interval around its configured loss; without loss the agents' delivered
fraction (states taken from the middleware over published ones) is >= 0.75 and the states they
use are fresh (p99 age below 1.5 control periods), while at 30 % loss the p99 age is at least one
period (a lost state is replaced by the one before it); the delivered fraction under loss is
printed only (not a reliable function of p, see docs/study.md); no namespace is left. Exits 77 (CTest SKIP) when not root or the namespace wrapper cannot run here.
"""
import csv
import math
import os
import shutil
import subprocess
import sys

PREFIX = "sf19-sw"


def ours():
    out = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
    return [l.split()[0] for l in out.splitlines() if l.startswith(PREFIX + "-")]


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def main():
    swarm, sweep, out, base = sys.argv[1:5]
    if os.geteuid() != 0:
        print("SKIP: needs root (ip netns, iptables)")
        sys.exit(77)
    src = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
    wrapper = os.path.join(src, "scripts", "lossy-netns.sh")
    probe = subprocess.run([wrapper, "--prefix", PREFIX, "--loss", "0.1", "--", "true"],
                           capture_output=True, text=True)
    if probe.returncode != 0:
        print(f"SKIP: lossy-netns.sh cannot run here: {probe.stderr.strip()}")
        sys.exit(77)
    shutil.rmtree(out, ignore_errors=True)
    env = dict(os.environ, SWARM_NETNS_PREFIX=PREFIX)
    r = subprocess.run([swarm, "sweep", sweep, "--out", out, "--engine", "realtime", "--jobs", "2",
                        "--domain-base", base, "--timeout", "90", "--no-progress"], env=env,
                       timeout=400)
    if r.returncode != 0:
        fail(f"swarm sweep exited {r.returncode}")
    if ours():
        fail(f"namespaces left after the sweep: {ours()}")
    with open(os.path.join(out, "results.csv")) as f:
        rows = list(csv.DictReader(f))
    if len(rows) != 6:
        fail(f"{len(rows)} rows, expected 6")
    by, age = {}, {}
    for row in rows:
        loss = float(row["transport_loss"])
        rx, dr = int(row["udp_received"]), int(row["udp_dropped"])
        frac, deliv = float(row["udp_drop_fraction"]), float(row["delivered_fraction"])
        print(f"{row['vendor']:10s} loss {loss}: {rx} datagrams, {dr} dropped ({frac:.4f}); "
              f"delivered fraction {deliv:.4f}; A min separation {row.get('A_min_separation')}")
        if row["status"] != "ok" or row["engine"] != "realtime" or row["reproducible"] != "0":
            fail(f"row {row['run_id']}: status/engine/reproducible {row['status']}, "
                 f"{row['engine']}, {row['reproducible']}")
        if not os.path.exists(os.path.join(out, "runs", row["run_id"], "transport.json")):
            fail(f"{row['run_id']}: no transport.json")
        if rx < 1000:
            fail(f"{row['run_id']}: only {rx} UDP datagrams counted")
        half = 3.29 * math.sqrt(loss * (1 - loss) / rx) + 1.0 / rx  # 99.9 %, normal approx.
        if abs(frac - loss) > half:
            fail(f"{row['run_id']}: drop fraction {frac} outside {loss} +- {half:.4f}")
        by.setdefault(row["vendor"], {})[loss] = deliv
        age.setdefault(row["vendor"], {})[loss] = float(row["state_age_p99"])
    for vendor, d in by.items():
        # Not 1 without loss: the agents' state reader is KEEP_LAST 1 per peer and every agent
        # steps on the same 50 Hz grid, so two states of one peer that arrive between two takes
        # (one just late, the next on time) leave only the newer one to take: it is the one
        # used, but the older one is never offered. Measured without loss on 24 Dec: 0.885,
        # 0.902 (Cyclone), 0.883, 0.901 (Fast DDS); 0.947-0.972 on 22 Dec.
        if d[0.0] < 0.75:
            fail(f"{vendor}: delivered fraction {d[0.0]} without loss (< 0.75)")
        a = age[vendor]
        if not a[0.0] < 0.03:
            fail(f"{vendor}: p99 state age {a[0.0]} s without loss (>= 1.5 periods)")
        if not a[0.3] >= 0.02:
            fail(f"{vendor}: p99 state age {a[0.3]} s at 30 % loss (< one period)")
        # Printed, not asserted beyond the lossless case: in 4 runs per vendor the fraction at
        # 30 % loss was 0.69-0.87 (Cyclone) and 0.82-0.94 (Fast DDS, once within 0.02 of its
        # lossless 0.96): it also counts the initial-state announcements sent before the start,
        # and Fast DDS sends about twice the datagrams of Cyclone DDS (a sample sent twice is
        # lost only if both copies are). docs/study.md.
        for p, v in sorted(d.items()):
            if not 0 < v <= 1.05:
                fail(f"{vendor}: delivered fraction {v} at loss {p} outside (0, 1.05]")
    print("PASS")


if __name__ == "__main__":
    main()
