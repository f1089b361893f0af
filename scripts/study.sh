#!/bin/sh
# Regenerates the communication study of docs/study.md (issues 7 and 19) from one command:
#   scripts/study.sh [OUT_DIR]        (default: results/study; JOBS=N to limit parallel runs)
# In-process parts (deterministic, resumable: rerun to continue; about 3 min with 2 jobs here):
#   - the first study: sweeps/paper_comm_study.yaml -> docs/study/*.png, docs/study/tables.txt
#   - 6-DOF vs point mass: sweeps/vehicles_6dof.yaml, sweeps/vehicles_nonlinear.yaml
#     -> docs/study/vehicles.md, vehicles.png
#   - bursty vs Bernoulli loss: sweeps/bursty_loss.yaml -> docs/study/bursty_loss.md
#   - latency jitter: sweeps/latency_jitter.yaml -> docs/study/latency_jitter.md
#   - the model side of realtime vs model: sweeps/realtime_model_sim.yaml
# THRESHOLDS=1 also runs scripts/thresholds.sh (seeds 1-10, ~2 min of runs + ~5 min of theory;
#   THEORY=0 keeps the committed theory JSON) -> docs/study/thresholds.md, thresholds.png.
# REALTIME="cyclonedds:1 cyclonedds:2 fastdds:1 ..." also runs the realtime part (root: network
#   namespaces; each VENDOR:REPEAT is scripts/realtime-study.sh VENDOR REPEAT, 7 runs of 100 s,
#   about 4 min of wall time, timing-sensitive: run it on an otherwise idle machine), then
#   docs/study/realtime.md from every results/realtime_* directory present.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/results/study}
base=$(dirname "$out")
swarm=${SWARM:-$root/build/bin/swarm}
py=/usr/bin/python3
t2="$py $root/scripts/study2_tables.py"
docs=$root/docs/study
mkdir -p "$docs"
sweep() {  # NAME OUT
    "$swarm" sweep "$root/sweeps/$1.yaml" --out "$2" --engine sim ${JOBS:+--jobs "$JOBS"} --no-progress
}
sweep paper_comm_study "$out"
$py "$root/scripts/plot_study.py" "$out" --out "$docs" > "$docs/tables.txt"
for s in vehicles_6dof vehicles_nonlinear bursty_loss latency_jitter realtime_model_sim; do
    sweep "$s" "$base/$s"
done
$t2 vehicles "$base/vehicles_6dof" --extra "nl=$base/vehicles_nonlinear" \
    --figure "$docs/vehicles.png" > "$docs/vehicles.md"
$t2 bursty "$base/bursty_loss" > "$docs/bursty_loss.md"
$t2 jitter "$base/latency_jitter" > "$docs/latency_jitter.md"
if [ "${THRESHOLDS:-0}" = 1 ]; then
    "$root/scripts/thresholds.sh" "$base/thresholds"
fi
for vr in ${REALTIME:-}; do
    SWARM="$swarm" "$root/scripts/realtime-study.sh" "${vr%%:*}" "${vr##*:}" "$base"
done
for v in cyclonedds fastdds; do
    set -- "$base"/realtime_${v}_r*/results.csv
    [ -f "$1" ] || continue
    dirs=""
    for f in "$@"; do dirs="$dirs $(dirname "$f")"; done
    # shellcheck disable=SC2086
    $t2 realtime $dirs --phases A,B --extra "sim=$base/realtime_model_sim" --seed 1 \
        > "$docs/realtime_$v.md"
done
echo "results: $base; figures and tables: $docs/"
