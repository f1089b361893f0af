#!/usr/bin/env bash
# The main job: install what is missing, build, run the default scenario, print where results are.
#
# Default: the paper's Table 2 schedule (Section IV) flown by 9 point-mass agents, each its own
# process and DDS participant on the default vendor (Cyclone DDS), loopback only; 300 s in real
# time. SWARM_DEMO_ENGINE=sim runs Section III (Table 1, 10 point masses) in-process instead
# (a few seconds). Usage: scripts/demo.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh default
out="${1:-results/demo}"
mkdir -p "$out"
engine="${SWARM_DEMO_ENGINE:-dds}"
if [ "$engine" = "sim" ]; then
  scenario=scenarios/paper_table1.yaml
  build/bin/swarm check "$scenario" > "$out/check.txt"
  build/bin/swarm sim "$scenario" --seed 1 --out "$out"
else
  scenario=scenarios/paper_table2_pointmass.yaml
  build/bin/swarm check "$scenario" > "$out/check.txt"
  build/bin/swarm launch "$scenario" --dds cyclonedds --seed 1 \
      --domain "${SWARM_DEMO_DOMAIN:-0}" --out "$out"
fi
/usr/bin/python3 scripts/plot.py "$out" --out "$out/plots" > /dev/null || echo "demo: plotting failed (see above)"
echo
echo "demo: summary ($out/summary.json):"
/usr/bin/python3 - "$out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"  scenario {s.get('scenario')}  seed {s.get('seed')}  engine {s.get('engine')}")
for p in s.get("phases", []):
    rings = ", ".join(f"{r['radius']:.2f} m x{r['count']}" for r in p.get("rings", []))
    print(f"  phase {p['name']}: rings [{rings}]  max|sigma| {p['max_abs_sigma']:.3f} m  "
          f"converged {p['converged']}  t_converge {p.get('t_converge')}")
g = s.get("global", {})
print(f"  min separation after 1 s {g.get('min_separation_after_1s', float('nan')):.2f} m, "
      f"max |v - u_c| {g.get('max_speed_dev', float('nan')):.2f} m/s")
PY
echo "demo: results in $out/ (summary.json, trajectory.csv, check.txt, logs), plots in $out/plots/"
