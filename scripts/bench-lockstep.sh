#!/usr/bin/env bash
# Lockstep throughput benchmark (issue 5): simulated seconds per wall second of
# `swarm launch --time lockstep` for several swarm sizes per vendor, next to the in-process
# engines (`swarm sim`: snapshot engine, and the network engine that runs the agents' receive
# path) on the same scenarios. Prints a Markdown table (paste into docs/benchmarks.md).
#
#   scripts/bench-lockstep.sh [--agents "9 30 60"] [--vendors "cyclonedds fastdds"]
#                             [--duration S] [--full-duration-9] [--out DIR] [--domain-base D]
#
# Vendors: cyclonedds, fastdds (UDP loopback) and fastdds-shm-only (`swarm launch --dds fastdds
# --network fastdds-shm-only`: Fast DDS over shared memory only).
#
# Scenario: scenarios/paper_table2_pointmass.yaml on the 50 Hz control grid (time.dt = 0.02 s).
# For 9 agents --full-duration-9 flies the whole 300 s schedule (the issue's target: >= 20x real
# time); other sizes fly --duration seconds (default 20). Runs are not recorded (--no-record)
# so the number is the lockstep protocol's cost, not the recorder's.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
swarm="${SWARM_BIN:-$here/build/bin/swarm}"
agents="9 30 60"
vendors="cyclonedds fastdds"
duration=20
full9=0
out="${TMPDIR:-/tmp}/swarm-bench-lockstep"
domain=200
while [[ $# -gt 0 ]]; do
  case "$1" in
    --agents) agents="$2"; shift 2 ;;
    --vendors) vendors="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --full-duration-9) full9=1; shift ;;
    --out) out="$2"; shift 2 ;;
    --domain-base) domain="$2"; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench-lockstep.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
[[ -x "$swarm" ]] || { echo "bench-lockstep.sh: $swarm not built (scripts/build.sh)" >&2; exit 2; }
scenario="$here/scenarios/paper_table2_pointmass.yaml"
mkdir -p "$out"
py=/usr/bin/python3; [[ -x $py ]] || py=python3
field() { "$py" -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

echo "# lockstep throughput, $(date -u +%FT%TZ), $(nproc) cores, load before: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
rows=()
for n in $agents; do
  dur=$duration
  [[ $n -eq 9 && $full9 -eq 1 ]] && dur=300
  common=(--set time.dt=0.02 --set agents.count="$n" --set agents.init.min_separation=2
          --set "agents.init.box_min=[-16,-16,-6]" --set "agents.init.box_max=[16,16,6]"
          --duration "$dur" --seed 1)
  for engine in snapshot network; do
    d="$out/sim-$engine-$n"
    "$swarm" sim "$scenario" --engine "$engine" --out "$d" "${common[@]}" 2>/dev/null
    wall=$(field "$d/summary.json" 'd["wall_time_s"]')
    rows+=("| $n | sim ($engine) | $dur | $(printf %.3f "$wall") | $("$py" -c "print(round($dur / max($wall, 1e-9)))") |")
    echo "${rows[-1]}" >&2
  done
  for v in $vendors; do
    d="$out/lockstep-$v-$n"
    case "$v" in
      cyclonedds|fastdds) net=(--dds "$v") ;;
      fastdds-shm-only) net=(--dds fastdds --network fastdds-shm-only) ;;
      *) echo "bench-lockstep.sh: --vendors: unknown $v (cyclonedds fastdds fastdds-shm-only)" >&2; exit 2 ;;
    esac
    echo "# $n agents over $v, $dur s ..." >&2
    if "$swarm" launch "$scenario" --time lockstep "${net[@]}" --domain "$domain" --out "$d" \
         --no-record --no-progress "${common[@]}" >"$d.log" 2>&1; then
      wall=$(field "$d/lockstep.json" 'd["wall_time_s"]')
      rtf=$(field "$d/lockstep.json" 'round(d["rtf_achieved"], 1)')
      rows+=("| $n | lockstep $v | $dur | $(printf %.3f "$wall") | $rtf |")
    else
      rows+=("| $n | lockstep $v | $dur | failed (see $d.log) | - |")
    fi
    echo "${rows[-1]}" >&2
    domain=$((domain + 1))
  done
done
echo "# load after: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
echo "| agents | engine | simulated [s] | wall [s] | x real time |"
echo "|---:|---|---:|---:|---:|"
printf '%s\n' "${rows[@]}"
