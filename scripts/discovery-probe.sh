#!/usr/bin/env bash
# Discovery probe (issue 14): starts one swarm (`swarm launch ... --no-record`, loopback) and,
# until every agent announced itself with the full mesh or --seconds pass, prints once a
# second: agents announced (the supervisor's progress), UDP datagrams received / sent per
# second and UDP receive-buffer drops per second on the whole machine (/proc/net/snmp), and
# at the middle of the wait the CPU per thread name over all swarm processes (top 6). Then
# the swarm is stopped (by the launcher's PID). A measurement tool, not a test: run it under
# /work/tools/exclusive (nothing else on the machine), one swarm at a time per domain.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

usage() {
  cat <<'EOF'
Usage: scripts/discovery-probe.sh [OPTIONS]

  --dds VENDOR       cyclonedds | fastdds [default: cyclonedds]
  --agents N         [default: 100]
  --interest MODE    on | off [default: on]
  --scenario FILE    [default: scenarios/large_sphere.yaml]
  --set FIELD=VALUE  scenario override (repeatable)
  --seconds S        give up after S seconds [default: 40]
  --domain D         DDS domain [default: 180]
  --config-dir DIR   SWARM_DDS_CONFIG_DIR for every process (vendor XML files to try)
  --label TEXT       label of the output lines [default: VENDOR-N]
  --out DIR          [default: build/discovery-probe]
  --swarm PATH       [default: build/bin/swarm]
Output: one line per second "LABEL t=.. announced=A/N udp_in/s=.. udp_out/s=.. drops/s=..",
then "LABEL RESULT complete_after=T|incomplete ..." and the per-thread CPU table.
EOF
}

dds=cyclonedds; n=100; interest=on; scenario=scenarios/large_sphere.yaml; seconds=40
domain=180; config_dir=""; label=""; out=build/discovery-probe; swarm=build/bin/swarm
sets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --dds) dds="$2"; shift 2 ;;
    --agents) n="$2"; shift 2 ;;
    --interest) interest="$2"; shift 2 ;;
    --scenario) scenario="$2"; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --config-dir) config_dir="$2"; shift 2 ;;
    --label) label="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --swarm) swarm="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "discovery-probe: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$n" =~ ^[0-9]+$ && "$n" -ge 2 ]] || { echo "discovery-probe: --agents $n: need >= 2" >&2; exit 2; }
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "discovery-probe: --seconds $seconds: integer" >&2; exit 2; }
[ -x "$swarm" ] || { echo "discovery-probe: $swarm not found (build first)" >&2; exit 2; }
[ -z "$config_dir" ] || [ -d "$config_dir" ] || { echo "discovery-probe: --config-dir $config_dir: no such directory" >&2; exit 2; }
[ -n "$label" ] || label="$dds-$n"
dir="$out/$label"
rm -rf "$dir"; mkdir -p "$dir"

udp() {  # -> "InDatagrams OutDatagrams RcvbufErrors" (UDP, from /proc/net/snmp)
  awk '/^Udp:/ { if (!h) { for (i = 1; i <= NF; i++) k[$i] = i; h = 1 } else
       { print $k["InDatagrams"], $k["OutDatagrams"], $k["RcvbufErrors"] } }' /proc/net/snmp
}

env_args=()
[ -z "$config_dir" ] || env_args=("SWARM_DDS_CONFIG_DIR=$(cd "$config_dir" && pwd)")
# Duration 5 s: the probe is about the start; the run ends by itself if the start completes.
env "${env_args[@]}" "$swarm" launch "$scenario" --agents "$n" --dds "$dds" --interest "$interest" \
  "${sets[@]}" --duration 5 --domain "$domain" --no-record --no-progress --log-level info \
  --out "$dir/run" >"$dir/launch.log" 2>&1 </dev/null &
lpid=$!
read -r in0 out0 drop0 < <(udp)
t0=$(date +%s.%N)
prev_in=$in0; prev_out=$out0; prev_drop=$drop0
result=""
sampled=0
for ((s = 1; s <= seconds; s++)); do
  sleep 1
  read -r in1 out1 drop1 < <(udp)
  sup="$dir/run/supervisor.log"
  ann=$(grep -o '[0-9]* of [0-9]* agents announced' "$sup" 2>/dev/null | tail -1 | awk '{print $1}' || true)
  done_line=$(grep -o '[0-9]* agents announced after [0-9.]* s' "$sup" 2>/dev/null | tail -1 || true)
  echo "$label t=$s announced=${ann:-?}/$n udp_in/s=$((in1 - prev_in)) udp_out/s=$((out1 - prev_out)) drops/s=$((drop1 - prev_drop))"
  prev_in=$in1; prev_out=$out1; prev_drop=$drop1
  if [ $sampled = 0 ] && [ $s -ge $((seconds / 2)) ] && [ -z "$done_line" ]; then
    sampled=1
    # CPU per thread name over all processes of the swarm (children of the launcher), over 3 s.
    pids=$(pgrep -P "$lpid" | tr '\n' ' ')
    snap() { for p in $pids; do for t in /proc/$p/task/*; do
      [ -r "$t/stat" ] || continue
      c=$(tr -d '\n' < "$t/comm" 2>/dev/null | tr ' ' '_')
      awk -v c="$c" '{ sub(/^.*\) /, ""); print c, $12 + $13 }' "$t/stat" 2>/dev/null
    done; done; }
    snap | sort >"$dir/threads.a"; sleep 3; snap | sort >"$dir/threads.b"
    s=$((s + 3))
    /usr/bin/python3 - "$dir/threads.a" "$dir/threads.b" "$label" <<'PY' >"$dir/threads.txt"
import collections, os, sys
hz = os.sysconf("SC_CLK_TCK")
def load(f):
    d = collections.Counter()
    for line in open(f):
        c, v = line.split()
        d[c] += int(v)
    return d
a, b = load(sys.argv[1]), load(sys.argv[2])
rows = sorted(((b[c] - a.get(c, 0)) / hz / 3 * 100, c) for c in b)
for pct, c in rows[::-1][:6]:
    print(f"{sys.argv[3]} threads {c}: {pct:.1f} % of a core (all processes)")
PY
    cat "$dir/threads.txt"
  fi
  if [ -n "$done_line" ]; then result="complete: $done_line"; break; fi
done
read -r in1 out1 drop1 < <(udp)
el=$(/usr/bin/python3 -c "import time; print(f'{time.time() - $t0:.1f}')")
[ -n "$result" ] || result="incomplete after ${seconds} s: ${ann:-?} of $n announced"
echo "$label RESULT $result; over ${el} s: udp_in $((in1 - in0)) udp_out $((out1 - out0)) drops $((drop1 - drop0)); load $(cut -d' ' -f1 /proc/loadavg)"
# Stop the swarm: the launcher forwards SIGTERM to its children (and SIGKILLs them after --grace).
kill -TERM "$lpid" 2>/dev/null || true
for _ in $(seq 1 30); do kill -0 "$lpid" 2>/dev/null || break; sleep 0.5; done
kill -KILL "$lpid" 2>/dev/null || true
wait "$lpid" 2>/dev/null || true
