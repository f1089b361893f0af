#!/usr/bin/env bash
# The real swarm across 3 namespace hosts (scripts/netns-launch.sh): the 9-agent point-mass
# Table 2 scenario, shortened to phase A, mixed vendors (even ids Cyclone, odd Fast DDS),
# supervisor and recorder on host 1. The recording must hold every agent and show the swarm
# converged to the same pattern as `swarm sim`. With "partition", host 3's link is cut from 8 s
# to 12 s of the run: its agents keep flying on what they sense and the swarm reconverges.
# Usage: netns_swarm.sh SOURCE_DIR SWARM_BIN DOMAIN converge|partition
set -euo pipefail
src="$1" swarm="$2" domain="$3" mode="$4"
. "$(dirname "$0")/common.sh"
need_netns
for c in agent supervisor record export sim; do
  "$swarm" --help 2>/dev/null | grep -qE "^\s+$c\b" \
    || { echo "SKIP: 'swarm $c' is not built yet"; exit 77; }
done
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
scenario="$src/scenarios/paper_table2_pointmass.yaml"
duration=22 cut=() check=()
if [ "$mode" = partition ]; then
  duration=30; cut=(--cut 3@8:12); check=(--cut-length 4 --cut-ids 2 5 8)
fi
out="$work/run"
# Phase A converges in ~90 s at the paper's amplitudes; scaling C_h, C_e and C_r by 5 makes the
# same field 5x faster (same equilibria), as the DDS integration tests do.
fast=(--set phases[0].c_h=5 --set phases[0].c_e=25 --set phases[0].c_r=50
      --set constraints.max_speed_dev=19 --set metrics.speed_tol=0.25)
set_args=()
for role in agent supervisor; do
  set_args+=("--$role-arg" --duration "--$role-arg" "$duration")
  for f in "${fast[@]}"; do set_args+=("--$role-arg" "$f"); done
done
"$src/scripts/netns-launch.sh" --hosts 3 --dds mixed --domain "$domain" --out "$out" \
  --swarm "$swarm" --scenario "$scenario" --agents 9 --timeout 150 --grace 15 "${cut[@]}" \
  "${set_args[@]}" \
  || { tail -n 5 "$out"/logs/*; fail "the netns swarm run failed"; }
nothing_left "$out"
[ -s "$out/record.swrec" ] || fail "no recording"
"$swarm" export "$out/record.swrec" --csv "$out/csv" --topics swarm_state >/dev/null \
  || fail "swarm export failed"
"$swarm" sim "$scenario" --set "time.duration=$duration" "${fast[@]}" --out "$work/sim" >/dev/null 2>&1 \
  || fail "the in-process reference run failed"
python3 "$(dirname "$0")/swarm_check.py" "$out/csv/swarm_state.csv" --agents 9 \
  --reference "$work/sim/trajectory.csv" "${check[@]}"
