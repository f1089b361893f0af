#!/usr/bin/env bash
# Run a command inside a fresh network namespace whose loopback drops UDP datagrams at random:
# real transport loss under DDS (this kernel has no tc netem). Needs root (ip netns, iptables).
#
# Usage: scripts/lossy-netns.sh --loss P [--stats FILE] [--prefix NAME] -- CMD [ARG]...
#
#   --loss P     drop probability of every UDP datagram received in the namespace, 0 <= P < 1
#                (iptables INPUT rule `-m statistic --mode random --probability P -j DROP`)
#   --stats FILE at exit, write JSON {"loss", "namespace", "udp_received", "udp_dropped"}: the
#                UDP datagrams that reached INPUT and those the rule dropped (iptables counters)
#   --prefix N   namespace name prefix (default $SWARM_NETNS_PREFIX, else "sf-loss"); the
#                namespace is N-<pid>-<start time of this script's process>
#
# What "loss P" means: the namespace has only `lo`, so every datagram a process sends to another
# (or to itself) passes OUTPUT once and INPUT once. The rule sits on INPUT only, so each datagram
# is dropped once with probability P, independently of all others (iptables' random match):
# DDS data and discovery alike (SPDP/SEDP, heartbeats, acknacks, retransmissions). The project's
# DDS configs (qos/*_loopback.xml) are unicast UDP on 127.0.0.1 with no multicast and no shared
# memory, so a sample to K readers is K datagrams, each lost independently: per sample and per
# reader, like the link model's Bernoulli loss. Several RTPS submessages can share one datagram
# (a DATA with a HEARTBEAT), which are then lost together. Fast DDS shared memory would bypass
# the rule; those configs do not enable it. A fresh namespace is a network of its own: DDS
# domains inside it never meet those of the host or of other namespaces.
#
# Cleanup: on normal exit, error, SIGINT, SIGTERM (forwarded to CMD first) and SIGHUP the
# namespace is deleted after every process left inside it is killed. A SIGKILLed wrapper cannot
# clean up: CMD dies with it (parent-death signal), and the next start (with the same prefix)
# deletes every namespace of that prefix whose owner process (pid + start time in its name) no
# longer exists, killing whatever might still run inside.
# Exit code: CMD's (128 + signal if it died of one); 2 for bad arguments or setup failure.
set -euo pipefail

die() { echo "lossy-netns: $*" >&2; exit 2; }

loss="" stats="" prefix="${SWARM_NETNS_PREFIX:-sf-loss}"
while [ $# -gt 0 ]; do
  case "$1" in
    --loss) loss="${2:?--loss needs a value}"; shift 2 ;;
    --stats) stats="${2:?--stats needs a file}"; shift 2 ;;
    --prefix) prefix="${2:?--prefix needs a name}"; shift 2 ;;
    -h|--help) sed -n '2,30p' "$0"; exit 0 ;;
    --) shift; break ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[ $# -gt 0 ] || die "no command after --"
[[ "$loss" =~ ^[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$ ]] \
  || die "--loss must be a number in [0, 1), got '$loss'"
awk -v p="$loss" 'BEGIN { exit !(p >= 0 && p < 1) }' || die "--loss must be in [0, 1), got '$loss'"
[[ "$prefix" =~ ^[a-z][a-z0-9-]{0,30}$ ]] || die "--prefix must match [a-z][a-z0-9-]{0,30}, got '$prefix'"
[ "$(id -u)" -eq 0 ] || die "needs root (ip netns, iptables)"
command -v iptables >/dev/null || die "iptables not installed (Debian package iptables)"

# Start time (clock ticks since boot) of a process: with the pid it names the process uniquely.
start_time() { [ -r "/proc/$1/stat" ] && sed 's/^.*) //' "/proc/$1/stat" | awk '{print $20}'; }

kill_inside() {  # TERM, up to 3 s grace, KILL: every process left in namespace $1
  local ns="$1" p i
  for p in $(ip netns pids "$ns" 2>/dev/null); do kill -TERM "$p" 2>/dev/null || true; done
  for i in $(seq 30); do
    [ -n "$(ip netns pids "$ns" 2>/dev/null)" ] || return 0
    sleep 0.1
  done
  for p in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$p" 2>/dev/null || true; done
}

# Stale namespaces of this prefix (their wrapper was SIGKILLed): owner gone -> delete.
for ns in $(ip netns list 2>/dev/null | awk '{print $1}'); do
  [[ "$ns" =~ ^${prefix}-([0-9]+)-([0-9]+)$ ]] || continue
  owner="${BASH_REMATCH[1]}" started="${BASH_REMATCH[2]}"
  if [ "$(start_time "$owner" || true)" != "$started" ]; then
    echo "lossy-netns: removing stale namespace $ns (owner $owner gone)" >&2
    kill_inside "$ns"
    ip netns del "$ns" 2>/dev/null || true
  fi
done

ns="$prefix-$$-$(start_time $$)"
child=""
counters() {  # "received dropped" from the two rules' packet counters
  ip netns exec "$ns" iptables -w -L INPUT -v -x -n 2>/dev/null |
    awk '/swarm-udp-in/ {r = $1} /swarm-udp-drop/ {d = $1} END {print r + 0, d + 0}'
}
cleanup() {
  local rc=$? rd
  trap - EXIT INT TERM HUP
  if [ -n "$child" ] && kill -0 "$child" 2>/dev/null; then
    kill -TERM "$child" 2>/dev/null || true
  fi
  if ip netns list 2>/dev/null | awk '{print $1}' | grep -qx "$ns"; then
    kill_inside "$ns"
    if [ -n "$stats" ]; then
      read -r -a rd <<<"$(counters)"
      printf '{"loss": %s, "namespace": "%s", "udp_received": %s, "udp_dropped": %s}\n' \
        "$loss" "$ns" "${rd[0]:-0}" "${rd[1]:-0}" >"$stats.tmp.$$" && mv -f "$stats.tmp.$$" "$stats"
    fi
    ip netns del "$ns" 2>/dev/null || true
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 2' HUP

ip netns add "$ns" || die "could not create network namespace $ns"
ip -n "$ns" link set lo up
# The first rule only counts (no target): every UDP datagram that reaches INPUT. The second drops.
ip netns exec "$ns" iptables -w -A INPUT -p udp -m comment --comment swarm-udp-in
ip netns exec "$ns" iptables -w -A INPUT -p udp -m statistic --mode random --probability "$loss" \
  -m comment --comment swarm-udp-drop -j DROP || die "iptables statistic rule failed in $ns"

# The command runs in the background so that this shell can forward signals and then clean up.
forward() { [ -n "$child" ] && kill "-$1" "$child" 2>/dev/null || true; }
trap 'forward INT' INT
trap 'forward TERM' TERM
# An asynchronous command of a non-interactive shell starts with SIGINT ignored: undo that, so
# that a forwarded SIGINT reaches it (swarm commands stop cleanly on it and exit 130).
# `ip netns exec` execs without forking, so CMD is this shell's child: setpriv gives it
# PR_SET_PDEATHSIG = SIGKILL, and a SIGKILLed wrapper takes CMD (and the swarm's children, which
# have the same) with it; only the namespace itself is left for the next start to remove.
( trap - INT QUIT; exec ip netns exec "$ns" setpriv --pdeathsig KILL -- "$@" ) &
child=$!
rc=0
while :; do
  wait "$child" && rc=0 || rc=$?
  kill -0 "$child" 2>/dev/null || break  # wait returned because the child ended, not a trap
done
child=""
exit "$rc"
