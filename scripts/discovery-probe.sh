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
  --count-ports      (root) count the swarm's datagrams by destination port with iptables:
                     even offsets = discovery (SPDP, SEDP and their heartbeats/acks), odd =
                     user data (states, beacons, commands and their heartbeats/acks)
  --netns            (root) run inside a network namespace this script creates (name
                     swarm14probe-PID) whose loopback has multicast on; use with a --config-dir
                     whose Cyclone file sets AllowMulticast (e.g. spdp). Removed at the end.
  --out DIR          [default: build/discovery-probe]
  --swarm PATH       [default: build/bin/swarm]
Output: one line per second "LABEL t=.. announced=A/N udp_in/s=.. udp_out/s=.. drops/s=..",
then "LABEL RESULT complete_after=T|incomplete ..." and the per-thread CPU table.
EOF
}

dds=cyclonedds; n=100; interest=on; scenario=scenarios/large_sphere.yaml; seconds=40
domain=180; config_dir=""; label=""; count_ports=0; use_netns=0; out=build/discovery-probe; swarm=build/bin/swarm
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
    --count-ports) count_ports=1; shift ;;
    --netns) use_netns=1; shift ;;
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
  "${ns[@]}" awk '/^Udp:/ { if (!h) { for (i = 1; i <= NF; i++) k[$i] = i; h = 1 } else
       { print $k["InDatagrams"], $k["OutDatagrams"], $k["RcvbufErrors"] } }' /proc/net/snmp
}

ns=()
netns=""
chain=""
cleanup_net() {
  if [ -n "$chain" ]; then
    "${ns[@]}" iptables -D OUTPUT -j "$chain" 2>/dev/null || true
    "${ns[@]}" iptables -F "$chain" 2>/dev/null || true; "${ns[@]}" iptables -X "$chain" 2>/dev/null || true
  fi
  [ -z "$netns" ] || ip netns del "$netns" 2>/dev/null || true
}
if [ $use_netns = 1 ]; then
  netns="swarm14probe-$$"
  ip netns add "$netns"
  ip netns exec "$netns" ip link set lo up
  ip netns exec "$netns" ip link set lo multicast on
  ip netns exec "$netns" ip route add 224.0.0.0/4 dev lo
  ns=(ip netns exec "$netns")
fi
trap cleanup_net EXIT
if [ $count_ports = 1 ]; then
  chain="SW14P$$"
  base=$((7400 + 250 * domain))
  "${ns[@]}" iptables -N "$chain"
  # UDP destination port parity (u32: the 16 bits at the UDP header's offset 2).
  "${ns[@]}" iptables -A "$chain" -p udp --dport $((base + 10)):$((base + 249)) -m u32 --u32 "0>>22&0x3C@0&0x1=0"
  "${ns[@]}" iptables -A "$chain" -p udp --dport $((base + 10)):$((base + 249)) -m u32 --u32 "0>>22&0x3C@0&0x1=1"
  "${ns[@]}" iptables -A "$chain" -p udp --dport $base:$((base + 9))
  "${ns[@]}" iptables -I OUTPUT -j "$chain"
fi
env_args=()
[ -z "$config_dir" ] || env_args=("SWARM_DDS_CONFIG_DIR=$(cd "$config_dir" && pwd)")
# Duration 5 s: the probe is about the start; the run ends by itself if the start completes.
"${ns[@]}" env "${env_args[@]}" "$swarm" launch "$scenario" --agents "$n" --dds "$dds" --interest "$interest" \
  "${sets[@]}" --duration 5 --domain "$domain" --no-record --no-progress --log-level info \
  --out "$dir/run" >"$dir/launch.log" 2>&1 </dev/null &
lpid=$!
stop_swarm() {  # the launcher forwards SIGTERM to its children (SIGKILL after --grace)
  kill -TERM "$lpid" 2>/dev/null || true
  for _ in $(seq 1 30); do kill -0 "$lpid" 2>/dev/null || break; sleep 0.5; done
  kill -KILL "$lpid" 2>/dev/null || true
  wait "$lpid" 2>/dev/null || true
}
trap 'stop_swarm; cleanup_net' EXIT
read -r in0 out0 drop0 < <(udp)
t0=$(date +%s.%N)
prev_in=$in0; prev_out=$out0; prev_drop=$drop0; prev_t=$t0
result=""
sampled=0
while :; do
  sleep 1
  s=$(awk -v a="$(date +%s.%N)" -v b="$t0" 'BEGIN { printf "%d", a - b }')
  [ "$s" -le "$seconds" ] || break
  read -r in1 out1 drop1 < <(udp)
  now=$(date +%s.%N)
  sup="$dir/run/supervisor.log"
  ann=$(grep -o '[0-9]* of [0-9]* agents announced' "$sup" 2>/dev/null | tail -1 | awk '{print $1}' || true)
  done_line=$(grep -o '[0-9]* agents announced after [0-9.]* s' "$sup" 2>/dev/null | tail -1 || true)
  # Rates over the real interval: on a saturated machine one iteration takes seconds.
  awk -v l="$label" -v t="$now" -v t0="$t0" -v tp="$prev_t" -v a="${ann:-?}" -v n="$n" \
      -v i=$((in1 - prev_in)) -v o=$((out1 - prev_out)) -v d=$((drop1 - prev_drop)) \
      'BEGIN { dt = t - tp; printf "%s t=%.1f announced=%s/%s udp_in/s=%.0f udp_out/s=%.0f drops/s=%.0f\n", l, t - t0, a, n, i / dt, o / dt, d / dt }'
  prev_in=$in1; prev_out=$out1; prev_drop=$drop1; prev_t=$now
  if [ $sampled = 0 ] && [ $s -ge $((seconds / 2)) ] && [ -z "$done_line" ]; then
    sampled=1
    # CPU per thread name over all processes of the swarm (children of the launcher), over 3 s.
    pids=$(pgrep -P "$lpid" | tr '\n' ' ')
    # One process reads every thread's stat (comm is the field in parentheses): cheap on a
    # saturated machine, where one fork per thread took minutes.
    snap() { /usr/bin/python3 -c '
import glob, sys
for f in glob.glob("/proc/[0-9]*/task/*/stat"):
    pid = f.split("/")[2]
    if pid not in sys.argv[1:]: continue
    try: t = open(f).read()
    except OSError: continue
    c = t[t.index("(") + 1:t.rindex(")")].replace(" ", "_")
    v = t[t.rindex(")") + 2:].split()
    print(c, int(v[11]) + int(v[12]))
' $pids; }
    ta=$(date +%s.%N); snap | sort >"$dir/threads.a"; sleep 3; snap | sort >"$dir/threads.b"
    tb=$(date +%s.%N)
    /usr/bin/python3 - "$dir/threads.a" "$dir/threads.b" "$label" "$ta" "$tb" <<'PY' >"$dir/threads.txt"
import collections, os, sys
hz = os.sysconf("SC_CLK_TCK")
def load(f):
    d = collections.Counter()
    for line in open(f):
        c, v = line.split()
        d[c] += int(v)
    return d
a, b = load(sys.argv[1]), load(sys.argv[2])
span = float(sys.argv[5]) - float(sys.argv[4])  # the real window: longer than 3 s under load
rows = sorted(((b[c] - a.get(c, 0)) / hz / span * 100, c) for c in b)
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
if [ -n "$chain" ]; then
  "${ns[@]}" iptables -L "$chain" -v -n -x | awk -v l="$label" 'NR > 2 { k = (NR == 3 ? "discovery" : NR == 4 ? "user_data" : "multicast_ports"); printf "%s datagrams to %s ports: %s\n", l, k, $1 }'
fi
echo "$label RESULT $result; over ${el} s: udp_in $((in1 - in0)) udp_out $((out1 - out0)) drops $((drop1 - drop0)); load $(cut -d' ' -f1 /proc/loadavg)"
