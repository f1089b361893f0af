#!/bin/sh
# Regenerates the communication study of docs/study.md (issue 7) from one command:
#   scripts/study.sh [OUT_DIR]        (default: results/study; JOBS=N to limit parallel runs)
# runs sweeps/paper_comm_study.yaml with the in-process engine (resumable: rerun to continue),
# then draws docs/study/*.png and writes the tables behind them to docs/study/tables.txt.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/results/study}
swarm=${SWARM:-$root/build/bin/swarm}
"$swarm" sweep "$root/sweeps/paper_comm_study.yaml" --out "$out" --engine sim ${JOBS:+--jobs "$JOBS"}
mkdir -p "$root/docs/study"
/usr/bin/python3 "$root/scripts/plot_study.py" "$out" --out "$root/docs/study" \
    > "$root/docs/study/tables.txt"
echo "results: $out/results.csv; figures and tables: $root/docs/study/"
