#!/usr/bin/env bash
# The main job: install what is missing, build, run the default scenario, print where results are.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh default
out="${1:-results/demo}"
mkdir -p "$out"
# The paper's Table 2 schedule flown by 9 point-mass agents, each its own process and DDS
# participant on the default vendor (Cyclone DDS), loopback only; 300 s in real time.
build/bin/swarm launch scenarios/paper_table2_pointmass.yaml --dds cyclonedds --seed 1 \
    --domain "${SWARM_DEMO_DOMAIN:-0}" --out "$out"
echo "demo: results in $out (summary.json, trajectory.csv, states.csv, per-process logs)"
