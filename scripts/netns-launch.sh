#!/usr/bin/env bash
# Run a swarm across K "hosts" on this machine: K network namespaces joined by a bridge (in a
# namespace of its own), each with its own interface, address, hostname and /dev/shm. DDS
# discovery and data then cross real (virtual) links between hosts, and a link can be cut.
# Everything created is removed on exit, also on Ctrl-C, SIGTERM or a failure.
# Needs root (ip netns). Addresses (10.77.0.0/24) exist only inside these namespaces; nothing is
# routed out of them.
#
# Usage:
#   scripts/netns-launch.sh --hosts K --out DIR [options] --scenario FILE --agents N
#   scripts/netns-launch.sh --hosts K --out DIR [options] --run H:CMD [--run H:CMD]...
#
# Swarm mode (--scenario): host 1 runs the supervisor and the recorder (when the swarm binary
# has `record`); agent i (0-based) runs on host 1 + i mod K.
#   --swarm BIN         the swarm executable (default: build/bin/swarm of this checkout)
#   --dds V             cyclonedds | fastdds | mixed (default cyclonedds; mixed: even agent ids
#                       on Cyclone DDS, odd on Fast DDS; supervisor and recorder on Cyclone)
#   --domain D          DDS domain id (default 0)
#   --agent-arg ARG     extra argument for every agent (repeatable)
#   --supervisor-arg ARG, --record-arg ARG   the same for supervisor / recorder
#   --no-record         do not start the recorder
# Stand-in mode (--run H:CMD): runs CMD (bash) on host H; waits for all; fails if any fails.
#   Each process gets SWARM_HOST, SWARM_HOST_INDEX, SWARM_ADDR, SWARM_DDS_CONFIG_DIR (the
#   directory of its host's network XML, read by the swarm's DDS backends) and CYCLONEDDS_URI
#   (for Cyclone tools such as ddsperf).
# Common options:
#   --discovery M       multicast (default) | unicast (no multicast on the links; peers = every
#                       host address) | server (Fast DDS Discovery Server on host 1, port 11811;
#                       Cyclone participants use unicast peers)
#   --max-participants N  DDS participants per host for unicast discovery (default 32)
#   --cut H@T1:T2       set host H's link down T1 s after the start, up again at T2 (repeatable)
#   --loss H@P          drop each UDP datagram entering or leaving host H's eth0 with probability
#                       P (iptables statistic match: in, at H's INPUT; out, at the other hosts'
#                       INPUT by H's source address; unicast between processes of one host does
#                       not cross eth0, multicast looped back on eth0 does); counters in
#                       DIR/loss.txt (repeatable)
#   --timeout S         stop everything after S s (default 600); exit 1 then
#   --grace S           after the supervisor ends, wait S s for agents to exit (default 10)
# Output in DIR: logs/<host>-<name>.log, dds/<host>/<vendor>_loopback.xml, events.log (start,
# link cuts, exits; CLOCK_REALTIME ns), hosts.txt (host address and placement),
# record.swrec (the recording).
set -euo pipefail

die() { echo "netns-launch: $*" >&2; exit 2; }
log() { echo "netns-launch: $*" >&2; }

here="$(cd "$(dirname "$0")" && pwd)"
hosts=3 out="" swarm="$here/../build/bin/swarm" dds="cyclonedds" domain=0 scenario="" agents=0
discovery="multicast" max_participants=32 timeout_s=600 grace_s=10 record=auto
agent_args=() sup_args=() rec_args=() runs=() cuts=() losses=()
while [ $# -gt 0 ]; do
  case "$1" in
    --hosts) hosts="${2:?}"; shift 2 ;;
    --out) out="${2:?}"; shift 2 ;;
    --swarm) swarm="${2:?}"; shift 2 ;;
    --dds) dds="${2:?}"; shift 2 ;;
    --domain) domain="${2:?}"; shift 2 ;;
    --scenario) scenario="${2:?}"; shift 2 ;;
    --agents) agents="${2:?}"; shift 2 ;;
    --agent-arg) agent_args+=("${2?}"); shift 2 ;;
    --supervisor-arg) sup_args+=("${2?}"); shift 2 ;;
    --record-arg) rec_args+=("${2?}"); shift 2 ;;
    --no-record) record=no; shift ;;
    --run) runs+=("${2:?}"); shift 2 ;;
    --discovery) discovery="${2:?}"; shift 2 ;;
    --max-participants) max_participants="${2:?}"; shift 2 ;;
    --cut) cuts+=("${2:?}"); shift 2 ;;
    --loss) losses+=("${2:?}"); shift 2 ;;
    --timeout) timeout_s="${2:?}"; shift 2 ;;
    --grace) grace_s="${2:?}"; shift 2 ;;
    -h|--help) sed -n '2,39p' "$0"; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done

[ "$(id -u)" -eq 0 ] || die "needs root (network namespaces)"
[[ "$hosts" =~ ^[0-9]+$ ]] && [ "$hosts" -ge 1 ] && [ "$hosts" -le 200 ] || die "--hosts must be 1..200"
[ -n "$out" ] || die "--out DIR is required"
[[ "$domain" =~ ^[0-9]+$ ]] && [ "$domain" -le 232 ] || die "--domain must be 0..232, got '$domain'"
[[ "$timeout_s" =~ ^[0-9]+$ ]] || die "--timeout must be whole seconds"
[[ "$grace_s" =~ ^[0-9]+$ ]] || die "--grace must be whole seconds"
case "$dds" in cyclonedds|fastdds|mixed) ;; *) die "--dds must be cyclonedds, fastdds or mixed" ;; esac
case "$discovery" in multicast|unicast|server) ;; *) die "--discovery must be multicast, unicast or server" ;; esac
if [ -n "$scenario" ]; then
  [ ${#runs[@]} -eq 0 ] || die "--scenario and --run are exclusive"
  [ -f "$scenario" ] || die "scenario '$scenario' not found"
  [ -x "$swarm" ] || die "swarm executable '$swarm' not found (build first or pass --swarm)"
  [[ "$agents" =~ ^[0-9]+$ ]] && [ "$agents" -ge 1 ] || die "--agents N (>= 1) is required with --scenario"
  scenario="$(realpath "$scenario")"; swarm="$(realpath "$swarm")"
else
  [ ${#runs[@]} -gt 0 ] || die "give --scenario FILE --agents N, or at least one --run H:CMD"
fi
declare -a cut_host cut_down cut_up cut_state
for c in "${cuts[@]}"; do
  [[ "$c" =~ ^([0-9]+)@([0-9.]+):([0-9.]+)$ ]] || die "--cut must be H@T1:T2, got '$c'"
  h="${BASH_REMATCH[1]}"
  [ "$h" -ge 1 ] && [ "$h" -le "$hosts" ] || die "--cut host $h outside 1..$hosts"
  cut_host+=("$h"); cut_down+=("${BASH_REMATCH[2]}"); cut_up+=("${BASH_REMATCH[3]}"); cut_state+=(0)
done

declare -a loss_host loss_p
for l in "${losses[@]}"; do
  [[ "$l" =~ ^([0-9]+)@(0(\.[0-9]+)?|1(\.0+)?)$ ]] || die "--loss must be H@P with P in [0, 1], got '$l'"
  h="${BASH_REMATCH[1]}"
  [ "$h" -ge 1 ] && [ "$h" -le "$hosts" ] || die "--loss host $h outside 1..$hosts"
  command -v iptables >/dev/null || die "--loss needs iptables (Debian package iptables)"
  loss_host+=("$h"); loss_p+=("${BASH_REMATCH[2]}")
done

mkdir -p "$out/logs" "$out/dds"
out="$(realpath "$out")"
tag="sf-$$"                       # prefix of every namespace this run creates
sw_ns="$tag-sw"
host_ns() { echo "$tag-h$1"; }
host_addr() { echo "10.77.0.$1"; }
declare -a holder_pid            # per host: the process holding its mount + UTS namespace
declare -a pids names            # launched processes
events="$out/events.log"
now_ns() { date +%s%N; }
event() { echo "$(now_ns) $*" >>"$events"; }

cleanup() {
  local rc=$? ns p
  trap - EXIT INT TERM
  for l in "${!loss_host[@]}"; do   # the loss rules' counters, before the namespaces go
    # in: host H's own INPUT rules; out: the sum of the other hosts' rules for H's source address
    for o in $(seq 1 "$hosts"); do
      ip netns exec "$(host_ns "$o")" iptables -w -L INPUT -v -x -n 2>/dev/null |
        awk -v h="h${loss_host[$l]}" -v self="$([ "$o" = "${loss_host[$l]}" ] && echo 1 || echo 0)" '
          { name = ""; for (i = 1; i <= NF; i++) if ($i ~ /^swarm-/) name = $i }
          self == 1 && (name == "swarm-in" || name == "swarm-drop-in") { print name, $1 }
          self == 0 && name == "swarm-out-" h { print "swarm-out", $1 }
          self == 0 && name == "swarm-drop-out-" h { print "swarm-drop-out", $1 }' || true
    done | awk -v h="h${loss_host[$l]}" -v p="${loss_p[$l]}" '
      { n[$1] += $2; if (!($1 in seen)) { seen[$1] = 1; order[++k] = $1 } }
      END { for (i = 1; i <= k; i++) print h, "p=" p, order[i], "datagrams=" n[order[i]] }' \
      >>"$out/loss.txt" || true
  done
  # Every process inside our namespaces is ours: TERM, short grace, then KILL.
  for ns in $(ip netns list 2>/dev/null | awk '{print $1}' | grep "^$tag-" || true); do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -TERM "$p" 2>/dev/null || true; done
  done
  local deadline=$(( $(date +%s) + 3 )) left
  while :; do
    left=0
    for ns in $(ip netns list 2>/dev/null | awk '{print $1}' | grep "^$tag-" || true); do
      [ -z "$(ip netns pids "$ns" 2>/dev/null)" ] || left=1
    done
    [ "$left" -eq 1 ] && [ "$(date +%s)" -lt "$deadline" ] || break
    sleep 0.1
  done
  for ns in $(ip netns list 2>/dev/null | awk '{print $1}' | grep "^$tag-" || true); do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$p" 2>/dev/null || true; done
  done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  # Deleting the namespaces deletes their veths and the bridge; /dev/shm of each host was a
  # tmpfs in that host's mount namespace and is gone with its last process.
  for ns in $(ip netns list 2>/dev/null | awk '{print $1}' | grep "^$tag-" || true); do
    ip netns del "$ns" 2>/dev/null || true
  done
  [ -f "$events" ] && event "cleanup rc=$rc"
  exit "$rc"
}
trap cleanup EXIT
trap 'log "interrupted"; exit 130' INT
trap 'log "terminated"; exit 143' TERM

# --- topology: a bridge in its own namespace, one veth per host --------------------------------
ip netns add "$sw_ns"
ip -n "$sw_ns" link set lo up
ip -n "$sw_ns" link add br0 type bridge
# Flood multicast to every port (no IGMP snooping state to wait for), like a dumb switch.
ip -n "$sw_ns" link set br0 type bridge mcast_snooping 0
ip -n "$sw_ns" link set br0 up
: >"$out/hosts.txt"
for h in $(seq 1 "$hosts"); do
  ns="$(host_ns "$h")"
  ip netns add "$ns"
  ip -n "$ns" link set lo up
  ip -n "$sw_ns" link add "h$h" type veth peer name eth0 netns "$ns"
  ip -n "$sw_ns" link set "h$h" master br0 up
  ip -n "$ns" addr add "$(host_addr "$h")/24" dev eth0
  if [ "$discovery" = multicast ]; then
    ip -n "$ns" link set eth0 up
    ip -n "$ns" route add 224.0.0.0/4 dev eth0
  else
    ip -n "$ns" link set eth0 multicast off up   # prove discovery does not need it
  fi
  echo "h$h $(host_addr "$h") $ns" >>"$out/hosts.txt"
done
for l in "${!loss_host[@]}"; do
  ns="$(host_ns "${loss_host[$l]}")" p="${loss_p[$l]}"
  ipt() { ip netns exec "$ns" iptables -w "$@" || die "iptables failed in $ns"; }
  ipt -A INPUT -i eth0 -p udp -m comment --comment swarm-in
  ipt -A INPUT -i eth0 -p udp -m statistic --mode random --probability "$p" \
    -m comment --comment swarm-drop-in -j DROP
  # Out: dropped where host H's datagrams arrive (every other host's INPUT, by source address),
  # not in H's OUTPUT chain: a DROP there fails the sender's sendmsg() with EPERM, and Cyclone
  # DDS sends again (twice, ddsi_udp_conn_write), so an OUTPUT rule at P lost only about P^3
  # of H's datagrams (measured 24 Dec: links from host 2 delivered 0.83 at P = 0.3, as the
  # lossless links' 0.85). Each receiving host draws on its own, like independent wires.
  for o in $(seq 1 "$hosts"); do
    [ "$o" = "${loss_host[$l]}" ] && continue
    ipo() { ip netns exec "$(host_ns "$o")" iptables -w "$@" || die "iptables failed in h$o"; }
    ipo -A INPUT -i eth0 -s "$(host_addr "${loss_host[$l]}")" -p udp \
      -m comment --comment "swarm-out-h${loss_host[$l]}"
    ipo -A INPUT -i eth0 -s "$(host_addr "${loss_host[$l]}")" -p udp \
      -m statistic --mode random --probability "$p" \
      -m comment --comment "swarm-drop-out-h${loss_host[$l]}" -j DROP
  done
  event "loss h${loss_host[$l]} p=$p"
done

# --- per host: DDS network configs, and a holder of a private mount (/dev/shm) + UTS namespace --
peer_args=()
for h in $(seq 1 "$hosts"); do peer_args+=(--peer "$(host_addr "$h")"); done
server_arg=()
if [ "$discovery" = server ]; then server_arg=(--server "$(host_addr 1):11811"); fi
for h in $(seq 1 "$hosts"); do
  # The mw backends read <vendor>_loopback.xml from SWARM_DDS_CONFIG_DIR: one directory per
  # host holds that host's network settings under those names.
  mkdir -p "$out/dds/h$h"
  for v in cyclonedds fastdds; do
    "$here/dds-netconfig.sh" --vendor "$v" --address "$(host_addr "$h")" --iface eth0 \
      --discovery "$discovery" "${peer_args[@]}" "${server_arg[@]}" \
      --max-participants "$max_participants" --out "$out/dds/h$h/${v}_loopback.xml"
  done
  ip netns exec "$(host_ns "$h")" unshare --mount --uts --propagation private \
    sh -c "mount -t tmpfs -o size=256m,mode=1777 $tag-shm /dev/shm && hostname $tag-h$h \
           && exec sleep 1000000" &
  holder_pid[$h]=$!
  pids+=("$!"); names+=("holder-h$h")
done
sleep 0.2
for h in $(seq 1 "$hosts"); do
  kill -0 "${holder_pid[$h]}" 2>/dev/null || die "could not set up host h$h"
done

# spawn H NAME VENDOR CMD...: run CMD on host H with its DDS environment; log to logs/hH-NAME.log
# Entering a mount namespace resets the root to that namespace's root (setns(2)), which in a
# chroot is the real root, not the chroot's: --root takes the holder's root (this script's, so a
# chroot's too) and --wd, opened before entering, this script's working directory.
spawn() {
  local h="$1" name="$2" vendor="$3"; shift 3
  local logf="$out/logs/h$h-$name.log"
  nsenter --target "${holder_pid[$h]}" --mount --uts --net --root --wd="$PWD" -- \
    env SWARM_HOST="h$h" SWARM_HOST_INDEX="$h" SWARM_ADDR="$(host_addr "$h")" \
        SWARM_DDS="$vendor" \
        SWARM_DDS_CONFIG_DIR="$out/dds/h$h" \
        CYCLONEDDS_URI="file://$out/dds/h$h/cyclonedds_loopback.xml" \
        "$@" >"$logf" 2>&1 </dev/null &
  pids+=("$!"); names+=("h$h-$name")
  echo "h$h $name pid=$! $*" >>"$out/hosts.txt"
}

event "start tag=$tag hosts=$hosts discovery=$discovery dds=$dds domain=$domain"
t0=$(date +%s%N)
main_idx=()                          # indices into pids[] whose exit status decides the result

if [ "$discovery" = server ]; then
  # The server gets the same UDP-only transport whitelisted to its address (by default it would
  # also offer shared memory and loopback locators, which clients on its host cannot use).
  "$here/dds-netconfig.sh" --vendor fastdds --address "$(host_addr 1)" --iface eth0 \
    --discovery serve --server "$(host_addr 1):11811" --out "$out/dds/h1/fastdds_server.xml"
  spawn 1 discovery-server fastdds fast-discovery-server -x "$out/dds/h1/fastdds_server.xml"
fi

if [ -n "$scenario" ]; then
  have_record=no
  if [ "$record" != no ] && "$swarm" --help 2>/dev/null | grep -qE '^\s+record\b'; then have_record=yes; fi
  sup_vendor="$dds"; [ "$dds" = mixed ] && sup_vendor=cyclonedds
  if [ "$have_record" = yes ]; then
    spawn 1 recorder "$sup_vendor" "$swarm" record --dds "$sup_vendor" --domain "$domain" \
      --scenario "$scenario" --out "$out/record.swrec" "${rec_args[@]}"
    rec_idx=$(( ${#pids[@]} - 1 ))
  fi
  for i in $(seq 0 $((agents - 1))); do
    h=$(( 1 + i % hosts ))
    v="$dds"
    if [ "$dds" = mixed ]; then if [ $((i % 2)) -eq 0 ]; then v=cyclonedds; else v=fastdds; fi; fi
    spawn "$h" "agent$i" "$v" "$swarm" agent --id "$i" --scenario "$scenario" --dds "$v" \
      --domain "$domain" "${agent_args[@]}"
    main_idx+=($(( ${#pids[@]} - 1 )))
  done
  # Start the clock only once every agent has announced itself (when the supervisor can).
  wait_args=()
  if "$swarm" supervisor --help 2>/dev/null | grep -q -- '--wait-agents'; then
    wait_args=(--wait-agents "$agents")
  fi
  spawn 1 supervisor "$sup_vendor" "$swarm" supervisor --scenario "$scenario" --dds "$sup_vendor" \
    --domain "$domain" "${wait_args[@]}" "${sup_args[@]}"
  sup_idx=$(( ${#pids[@]} - 1 ))
  main_idx+=("$sup_idx")
else
  k=0
  for r in "${runs[@]}"; do
    [[ "$r" =~ ^([0-9]+):(.+)$ ]] || die "--run must be H:CMD, got '$r'"
    h="${BASH_REMATCH[1]}"
    [ "$h" -ge 1 ] && [ "$h" -le "$hosts" ] || die "--run host $h outside 1..$hosts"
    spawn "$h" "run$k" "" bash -c "${BASH_REMATCH[2]}"
    main_idx+=($(( ${#pids[@]} - 1 )))
    k=$((k + 1))
  done
fi

# --- wait: apply link cuts on schedule, stop on timeout ----------------------------------------
declare -A status
elapsed() { echo $(( ($(date +%s%N) - t0) / 1000000 )); }   # ms
to_ms() { awk -v s="$1" 'BEGIN { printf "%d", s * 1000 }'; }
reap() {                             # record exit codes of finished main processes
  local i
  for i in "${main_idx[@]}"; do
    [ -z "${status[$i]:-}" ] || continue
    if ! kill -0 "${pids[$i]}" 2>/dev/null; then
      local rc=0; wait "${pids[$i]}" || rc=$?
      status[$i]=$rc
      event "exit ${names[$i]} rc=$rc"
    fi
  done
}
all_done() { local i; for i in "${main_idx[@]}"; do [ -n "${status[$i]:-}" ] || return 1; done; }
grace_end=""
rc=0
while :; do
  reap
  all_done && break
  ms=$(elapsed)
  for c in "${!cut_host[@]}"; do
    if [ "${cut_state[$c]}" -eq 0 ] && [ "$ms" -ge "$(to_ms "${cut_down[$c]}")" ]; then
      ip -n "$sw_ns" link set "h${cut_host[$c]}" down; cut_state[$c]=1
      event "link h${cut_host[$c]} down"; log "link h${cut_host[$c]} down"
    elif [ "${cut_state[$c]}" -eq 1 ] && [ "$ms" -ge "$(to_ms "${cut_up[$c]}")" ]; then
      ip -n "$sw_ns" link set "h${cut_host[$c]}" up; cut_state[$c]=2
      event "link h${cut_host[$c]} up"; log "link h${cut_host[$c]} up"
    fi
  done
  if [ -n "${sup_idx:-}" ] && [ -n "${status[$sup_idx]:-}" ] && [ -z "$grace_end" ]; then
    grace_end=$(( ms + grace_s * 1000 ))
  fi
  if [ -n "$grace_end" ] && [ "$ms" -ge "$grace_end" ]; then
    log "agents still running ${grace_s}s after the supervisor ended: stopping them"; rc=1; break
  fi
  if [ "$ms" -ge $(( timeout_s * 1000 )) ]; then log "timeout after ${timeout_s}s"; rc=1; break; fi
  sleep 0.2
done

# The recorder ends by itself after the run's stop; give it the grace period, then SIGINT.
if [ -n "${rec_idx:-}" ]; then
  for _ in $(seq 1 $(( grace_s * 10 ))); do kill -0 "${pids[$rec_idx]}" 2>/dev/null || break; sleep 0.1; done
  # SIGINT first (the recorder closes its file); TERM, then KILL if it does not react (a
  # program that keeps the SIGINT disposition "ignored" of a background job never sees it).
  for sig in INT TERM KILL; do
    kill -0 "${pids[$rec_idx]}" 2>/dev/null || break
    kill -"$sig" "${pids[$rec_idx]}" 2>/dev/null || true
    for _ in $(seq 1 50); do kill -0 "${pids[$rec_idx]}" 2>/dev/null || break; sleep 0.1; done
  done
  rrc=0; wait "${pids[$rec_idx]}" 2>/dev/null || rrc=$?
  event "exit ${names[$rec_idx]} rc=$rrc"
  case "$rrc" in 0|130|143) ;; *) log "recorder exited with $rrc"; rc=1 ;; esac
fi
for i in "${main_idx[@]}"; do
  if [ -n "${status[$i]:-}" ] && [ "${status[$i]}" -ne 0 ]; then
    log "${names[$i]} exited with ${status[$i]} (log: $out/logs/${names[$i]}.log)"; rc=1
  fi
done
event "done rc=$rc"
exit "$rc"
