#!/bin/sh
# The thresholds of the study, resolved to one control period (issue 19; docs/study.md):
#   scripts/thresholds.sh [OUT_DIR]      (default results/thresholds; JOBS=N runs at a time;
#                                         SEEDS=1,2,... (default 1-10); THEORY=0 keeps the
#                                         committed docs/study/ring_delay_theory.json, ~5 min saved)
# For the point-mass Table 2 schedule, seeds 1-10: the critical latency (outcome = phase B
# converged and min separation >= 2 m) without and with dead reckoning, and the critical loss,
# with `swarm threshold` (in-process `swarm sim` runs: deterministic); then the delay theory
# (scripts/ring_delay_theory.py) and the comparison table + figure in docs/study/.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/results/thresholds}
swarm=${SWARM:-$root/build/bin/swarm}
scn=$root/scenarios/paper_table2_pointmass.yaml
jobs=${JOBS:+--jobs $JOBS}
seeds=${SEEDS:-1,2,3,4,5,6,7,8,9,10}
"$swarm" threshold "$scn" --field network.links.latency --from 0 --to 1 --step 0.02 \
    --coarse 0.1 --seeds "$seeds" --out "$out/latency" $jobs
"$swarm" threshold "$scn" --field network.links.latency --from 0 --to 1 --step 0.02 \
    --coarse 0.1 --seeds "$seeds" --set network.dead_reckoning=true --out "$out/latency_dr" $jobs
"$swarm" threshold "$scn" --field network.links.loss --from 0 --to 0.98 --step 0.02 \
    --coarse 0.14 --seeds "$seeds" --out "$out/loss" $jobs
mkdir -p "$root/docs/study"
if [ "${THEORY:-1}" != 0 ] || [ ! -f "$root/docs/study/ring_delay_theory.json" ]; then
    /usr/bin/python3 "$root/scripts/ring_delay_theory.py" "$scn" --tau-max 0.5 \
        --json "$root/docs/study/ring_delay_theory.json" --figure "$root/docs/study/ring_delay_theory.png"
fi
/usr/bin/python3 "$root/scripts/plot_thresholds.py" "$out" "$root/docs/study/ring_delay_theory.json" \
    --out "$root/docs/study" > "$root/docs/study/thresholds.md"
echo "thresholds: $out/*/thresholds.csv; table: $root/docs/study/thresholds.md"
