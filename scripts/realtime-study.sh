#!/bin/sh
# Realtime part of the study's second edition (issue 19, docs/study.md "Realtime over DDS"):
#   scripts/realtime-study.sh VENDOR REPEAT [OUT_BASE [SWEEP]]  (root: network namespaces)
# (then runs/<id>/full/: `swarm analyze --full-frames` of each record, see the end)
# runs sweeps/SWEEP.yaml (default realtime_study) once with `--engine realtime` for VENDOR
# (cyclonedds|fastdds) into OUT_BASE/SWEEP_VENDOR_rREPEAT (default OUT_BASE results/; for the
# default sweep the directory keeps its old name realtime_VENDOR_rREPEAT). 7 runs of 100 s, 4 at a
# time (each in its own lossy namespace, so DDS domains never meet): about 4-5 min of wall
# time. Timing-sensitive: on a shared machine run it alone (here: /work/tools/exclusive).
# Repeats (REPEAT = 1, 2, 3, ...) give the run-to-run spread; rerunning one resumes it.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
vendor=$1
rep=$2
sweep=${4:-realtime_study}
if [ "$sweep" = realtime_study ]; then name=realtime; else name=$sweep; fi
out=${3:-$root/results}/${name}_${vendor}_r$rep
swarm=${SWARM:-$root/build/bin/swarm}
SWARM_NETNS_PREFIX=${SWARM_NETNS_PREFIX:-sf19-rt} "$swarm" sweep "$root/sweeps/$sweep.yaml" \
    --engine realtime --vendor "$vendor" --out "$out" --jobs "${JOBS:-4}" \
    --domain-base "${DOMAIN_BASE:-209}" --timeout 240 --no-progress
# A check of the launcher's own analysis (since issue 19's fix: full frames with a 0.5 s hold
# when every agent flew the whole run; results.csv holds those numbers): every record analysed
# once more with `swarm analyze --full-frames` (the common span, interpolated): runs/<id>/full/.
for rec in "$out"/runs/*/record.swrec; do
    d=$(dirname "$rec")
    [ -f "$d/full/summary.json" ] || "$swarm" analyze "$rec" --full-frames --out "$d/full" \
        > "$d/full.log" 2>&1 || echo "analyze failed: $d (see $d/full.log)" >&2
done
