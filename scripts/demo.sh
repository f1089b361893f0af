#!/usr/bin/env bash
# The main job: install what is missing, build, run the default scenario, print where results are.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh default
out="${1:-results/demo}"
mkdir -p "$out"
build/bin/swarm sim scenarios/paper_table1.yaml --seed 1 --out "$out"
echo "demo: results in $out"
