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
#   - the loss theory: sweeps/loss_scan.yaml (340 runs, ~2.2 min) + scripts/loss_theory.py (~20 s)
#     -> docs/study/loss_theory.md, loss_theory.json, loss_theory.png
# THRESHOLDS=1 also runs scripts/thresholds.sh (seeds 1-10, ~2 min of runs + ~5 min of theory;
#   THEORY=0 keeps the committed theory JSON) -> docs/study/thresholds.md, thresholds.png.
# REALTIME="cyclonedds:1 cyclonedds:2 fastdds:1 ..." also runs the realtime part (root: network
#   namespaces; each VENDOR:REPEAT is scripts/realtime-study.sh VENDOR REPEAT, 7 runs of 100 s,
#   about 4 min of wall time, timing-sensitive: run it on an otherwise idle machine), then
#   docs/study/realtime.md from every results/realtime_* directory present.
# REALTIME_SWEEPS="realtime_qos_loss:cyclonedds:1 realtime_seeds:fastdds:1 ..." (root, each about
#   5.5 min alone on the machine): the issue-19 third-session sweeps (QoS x real loss 0.1/0.3/0.5;
#   realtime vs model on seeds 2-3) -> docs/study/<sweep>_<vendor>.md and discovery tables
#   docs/study/discovery_<vendor>.md. PERHOST=1 (root, ~4 min): scripts/perhost-loss.sh at
#   p = 0.3 and 0 -> docs/study/perhost_loss.md.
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
for s in vehicles_6dof vehicles_nonlinear bursty_loss latency_jitter realtime_model_sim loss_scan; do
    sweep "$s" "$base/$s"
done
$t2 vehicles "$base/vehicles_6dof" --extra "nl=$base/vehicles_nonlinear" \
    --figure "$docs/vehicles.png" > "$docs/vehicles.md"
$t2 bursty "$base/bursty_loss" > "$docs/bursty_loss.md"
$t2 jitter "$base/latency_jitter" > "$docs/latency_jitter.md"
$py "$root/scripts/loss_theory.py" "$root/scenarios/paper_table2_pointmass.yaml" \
    --theory "$docs/ring_delay_theory.json" --measured "$base/loss_scan" \
    --json "$docs/loss_theory.json" --figure "$docs/loss_theory.png" > "$docs/loss_theory.md"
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
for x in ${REALTIME_SWEEPS:-}; do
    sw=${x%%:*} rest=${x#*:}
    SWARM="$swarm" "$root/scripts/realtime-study.sh" "${rest%%:*}" "${rest##*:}" "$base" "$sw"
done
for sw in realtime_qos_loss realtime_seeds; do
    for v in cyclonedds fastdds; do
        set -- "$base"/${sw}_${v}_r*/results.csv
        [ -f "$1" ] || continue
        dirs=""
        for f in "$@"; do dirs="$dirs $(dirname "$f")"; done
        # shellcheck disable=SC2086
        $t2 realtime $dirs --phases A,B > "$docs/${sw}_$v.md"
    done
done
for v in cyclonedds fastdds; do
    dirs=""
    for f in "$base"/realtime_${v}_r*/results.csv "$base"/realtime_*_${v}_r*/results.csv; do
        [ -f "$f" ] && dirs="$dirs $(dirname "$f")"
    done
    # shellcheck disable=SC2086
    [ -z "$dirs" ] || $py "$root/scripts/discovery_table.py" $dirs > "$docs/discovery_$v.md"
done
if [ "${PERHOST:-0}" = 1 ]; then
    for p in 0.3 0; do
        SWARM="$swarm" "$root/scripts/perhost-loss.sh" "$base/perhost_p$p" "$p" > "$base/perhost_p$p.md"
    done
    cat "$base/perhost_p0.3.md" "$base/perhost_p0.md" > "$docs/perhost_loss.md"
fi
echo "results: $base; figures and tables: $docs/"
