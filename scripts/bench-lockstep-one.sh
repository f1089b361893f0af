#!/usr/bin/env bash
# One lockstep run of the bench-lockstep.sh scenario (Table 2 point mass, dt = 0.02 s, seed 1,
# the 32 x 32 x 12 m start box) with its cost per step: x real time, UDP datagrams per step
# (Udp InDatagrams/OutDatagrams of /proc/net/snmp before and after: the whole host, discovery
# included) and busy CPU seconds of the whole machine over the run (start-up included), and the
# state hash. For A/B runs of the experiment switches (docs/benchmarks.md, issue 15): the
# environment passes through to every process.
#
#   scripts/bench-lockstep-one.sh VENDOR SIM_SECONDS DOMAIN TAG [AGENTS]
#
# VENDOR: cyclonedds, fastdds, mixed, or fastdds-shm-only (Fast DDS over shared memory only).
# Extra `swarm launch` arguments (e.g. --window 4) from $SWARM_LAUNCH_ARGS.
# SWARM_BENCH_SCENARIO=sphere: scenarios/large_sphere.yaml, interest management on, ring radii
# scaled by sqrt(AGENTS / 100) (the same neighbour density at every N).
#
# Run it alone on the machine (/work/tools/exclusive on the development machine).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
swarm="${SWARM_BIN:-$here/build/bin/swarm}"
[[ $# -ge 4 ]] || { sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
v=$1; dur=$2; dom=$3; tag=$4; n=${5:-9}
net=(--dds "$v")
[[ $v == fastdds-shm-only ]] && net=(--dds fastdds --network fastdds-shm-only)
read -r -a extra <<<"${SWARM_LAUNCH_ARGS:-}"
[[ -x "$swarm" ]] || { echo "bench-lockstep-one.sh: $swarm not built (scripts/build.sh)" >&2; exit 2; }
out="${TMPDIR:-/tmp}/swarm-bench-lockstep-one/$tag-$v"
rm -rf "$out"; mkdir -p "$out"
snmp() { awk '/^Udp:/{n++; if(n==2) print $2, $5}' /proc/net/snmp; }
cpu() { awk '/^cpu /{print $2+$3+$4+$7+$8+$9}' /proc/stat; }
read -r i0 o0 < <(snmp); b0=$(cpu)
if [[ ${SWARM_BENCH_SCENARIO:-} == sphere ]]; then
  # scenarios/large_sphere.yaml (interest management on) at its 100-agent neighbour density:
  # ring radii scaled by sqrt(N / 100), as in the issue-14 measurements.
  read -r r0 r1 < <(/usr/bin/python3 -c "import math; s = math.sqrt($n / 100); print(f'{22 * s:.2f} {26 * s:.2f}')")
  scen=("$here/scenarios/large_sphere.yaml" --set agents.count="$n" --set "phases[0].r=$r0"
        --set "phases[1].r=$r1" --interest on)
else
  scen=("$here/scenarios/paper_table2_pointmass.yaml" --set time.dt=0.02
        --set agents.count="$n" --set agents.init.min_separation=2
        --set "agents.init.box_min=[-16,-16,-6]" --set "agents.init.box_max=[16,16,6]")
fi
if ! "$swarm" launch "${scen[@]}" --time lockstep "${net[@]}" "${extra[@]}" \
     --domain "$dom" --out "$out" --no-record --no-progress \
     --duration "$dur" --seed 1 >"$out.log" 2>&1; then
  echo "$tag $v: failed (see $out.log)"; exit 1
fi
read -r i1 o1 < <(snmp); b1=$(cpu)
/usr/bin/python3 - "$out/lockstep.json" $((i1 - i0)) $((o1 - o0)) $((b1 - b0)) "$tag" "$v" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
steps = d["steps"]
i, o, busy = int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]) / 100
print(f"{sys.argv[5]:>16} {sys.argv[6]:>10} rtf={d['rtf_achieved']:.1f} wall={d['wall_time_s']:.2f}s "
      f"steps={steps} udp_in/step={i / steps:.1f} udp_out/step={o / steps:.1f} "
      f"busy_cpu_s={busy:.1f} hash={d['states']['hash']}/{d['states']['count']}")
PY
