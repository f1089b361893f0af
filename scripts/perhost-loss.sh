#!/bin/sh
# Per-host real loss (issue 19, docs/study.md "Per-host loss"): 9 point masses (Table 2 gains,
# A 0-40 s, B 40-100 s as sweeps/realtime_study.yaml) on 3 hosts of scripts/netns-launch.sh
# (agent i on host 1 + i mod 3; supervisor and recorder on host 1), with UDP loss P on host 2's
# veth only (agents 1, 4, 7; in and out), then `swarm analyze --full-frames --hold 0.5` of the
# record and the delivered fraction per class of directed link (scripts/perhost_links.py).
#   scripts/perhost-loss.sh OUT [P [VENDOR [DOMAIN]]]    (root; realtime: /work/tools/exclusive)
# About 2 min per run. Realtime: not reproducible.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
out=$1
p=${2:-0.3}
vendor=${3:-cyclonedds}
domain=${4:-66}
swarm=${SWARM:-$root/build/bin/swarm}
mkdir -p "$out"
scn="$out/scenario.yaml"
# The realtime study's schedule, as a scenario file (netns-launch.sh passes a file, no --set).
/usr/bin/python3 - "$root/scenarios/paper_table2_pointmass.yaml" "$scn" <<'PY'
import sys, yaml
s = yaml.safe_load(open(sys.argv[1]))
s["time"]["duration"] = 100
s["phases"][1]["t_start"] = 40
s["phases"][2]["t_start"] = 101
yaml.safe_dump(s, open(sys.argv[2], "w"), sort_keys=False)
PY
loss_arg=""
[ "$p" = 0 ] || loss_arg="--loss 2@$p"
# shellcheck disable=SC2086
"$root/scripts/netns-launch.sh" --hosts 3 --out "$out" --swarm "$swarm" --dds "$vendor" \
    --domain "$domain" --scenario "$scn" --agents 9 --timeout 300 $loss_arg
"$swarm" analyze "$out/record.swrec" --full-frames --hold 0.5 --out "$out/analysis" \
    > "$out/analysis.log" 2>&1
/usr/bin/python3 "$root/scripts/perhost_links.py" "$out"
