#!/usr/bin/python3
"""Discovery under real loss (issue 19, docs/study.md): time to full mesh and late matches of
realtime sweep runs, per configuration, from the files every run leaves.

    /usr/bin/python3 scripts/discovery_table.py DIR [DIR...]

DIR: `swarm sweep --engine realtime` output directories (repeats are pooled). Per run:
- time to full mesh: the supervisor's "N agents announced after X s" (supervisor.log): it starts
  the run once every agent has announced itself and sees every other one (its announcement's
  `neighbours`), or after --wait-timeout with "starting anyway" (counted as "started anyway":
  then some pairs are matched only during the run, late);
- UDP datagrams dropped by the namespace (transport.json);
- expired peers: sum over the agents' counters.json links of `expired` (a peer's state older
  than network.stale_timeout was dropped from the table: a link that went quiet for 0.5 s).
Markdown on stdout: median [min, max] over the runs of a configuration.
"""
import glob
import json
import os
import re
import sys

import numpy as np


def mmm(v, digits=3):
    v = [x for x in v if x is not None]
    if not v:
        return "-"
    f = lambda x: f"{x:.{digits}g}"  # noqa: E731
    if len(v) == 1:
        return f(v[0])
    return f"{f(float(np.median(v)))} [{f(min(v))}, {f(max(v))}]"


def run_facts(run):
    mesh, anyway = None, False
    try:
        with open(os.path.join(run, "supervisor.log")) as f:
            for line in f:
                m = re.search(r"(\d+) agents announced after ([0-9.]+) s", line)
                if m:
                    mesh = float(m.group(2))
                if "starting anyway" in line:
                    anyway = True
    except OSError:
        return None
    drop = None
    tj = os.path.join(run, "transport.json")
    if os.path.exists(tj):
        with open(tj) as f:
            t = json.load(f)
        if t.get("udp_received"):
            drop = t["udp_dropped"] / t["udp_received"]
    expired = 0
    for c in glob.glob(os.path.join(run, "agent_*.counters.json")):
        with open(c) as f:
            expired += sum(link.get("expired", 0) for link in json.load(f).get("links", []))
    return {"mesh": mesh, "anyway": anyway, "drop": drop, "expired": expired}


def main():
    groups = {}
    for d in sys.argv[1:]:
        for run in sorted(glob.glob(os.path.join(d, "runs", "*"))):
            facts = run_facts(run)
            if facts is None:
                continue
            cfg = re.sub(r"\+?seed=\d+$", "", os.path.basename(run)) or "ideal"
            groups.setdefault(cfg, []).append(facts)
    print("| configuration | runs | UDP drop | time to full mesh [s] | started anyway "
          "(late matches) | expired peers per run |")
    print("|---|---|---|---|---|---|")
    for cfg in sorted(groups):
        g = groups[cfg]
        print(f"| {cfg} | {len(g)} | {mmm([x['drop'] for x in g], 2)} | "
              f"{mmm([x['mesh'] for x in g])} | {sum(x['anyway'] for x in g)}/{len(g)} | "
              f"{mmm([float(x['expired']) for x in g])} |")


if __name__ == "__main__":
    main()
