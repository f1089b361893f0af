#!/usr/bin/env bash
# The main job: install what is missing, build, run the default scenario, draw its plots, and print
# where the results and plots are. Usage: scripts/demo.sh [OUT_DIR] (default results/demo)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh default
out="${1:-results/demo}"
mkdir -p "$out"
# Section III of the paper (Table 1, 10 point masses), in-process; analysis first, then the run.
build/bin/swarm check scenarios/paper_table1.yaml > "$out/check.txt"
build/bin/swarm sim scenarios/paper_table1.yaml --seed 1 --out "$out"
/usr/bin/python3 scripts/plot.py "$out" --out "$out/plots" > /dev/null
echo
echo "demo: results in $out/"
echo "  summary.json     per-phase rings, convergence, speeds, separation, energy"
echo "  trajectory.csv   t,id,x,y,z,vx,vy,vz (world frame)"
echo "  check.txt        swarm check: equilibria, bifurcation, bounds (Eqs. 9-34), warnings"
echo "demo: plots in $out/plots/"
for f in "$out"/plots/*.png; do echo "  $f"; done
