#!/usr/bin/env bash
# DDS discovery and data across network namespaces (scripts/netns-launch.sh), with Cyclone's
# ddsperf as the stand-in participant: multicast on the links, then unicast peers with multicast
# switched off on every link (two participants on one host need distinct participant indices),
# then an interrupted run. Each must leave nothing behind.
# Usage: netns_discovery.sh SOURCE_DIR DOMAIN
set -euo pipefail
src="$1" domain="$2"
. "$(dirname "$0")/common.sh"
need_netns
command -v ddsperf >/dev/null || { echo "SKIP: ddsperf (cyclonedds-tools) not installed"; exit 77; }
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
launch="$src/scripts/netns-launch.sh"

# pongs_seen LOG HOST...: the ping log has round trips with a participant on each host.
pongs_seen() {
  local log="$1" h; shift
  for h in "$@"; do
    grep -qE -- "-$h:[0-9]+ size 12 mean" "$log" || fail "no round trip with $h in $log"
  done
}

for mode in multicast unicast; do
  out="$work/$mode"
  pong="ddsperf -D 5 -i $domain pong"
  "$launch" --hosts 3 --discovery "$mode" --out "$out" --timeout 30 \
    --run "1:ddsperf -D 3 -i $domain -Qminmatch:3 -Qinitwait:4 ping 20Hz" \
    --run "2:$pong" --run "3:$pong" --run "3:$pong" \
    || { tail -n 5 "$out"/logs/*; fail "$mode run failed"; }
  pongs_seen "$out/logs/h1-run0.log" h2 h3
  [ "$(grep -oE -- "-h3:[0-9]+ size" "$out/logs/h1-run0.log" | sort -u | wc -l)" -eq 2 ] \
    || fail "$mode: not both participants on h3 answered"
  nothing_left "$out"
  echo "$mode: ping on h1 reached h2 and both participants on h3"
done

# Interrupted run: SIGTERM while everything is up; exit 143 and nothing left.
out="$work/interrupt"
"$launch" --hosts 2 --out "$out" --timeout 60 --run "1:sleep 50" --run "2:sleep 50" &
lp=$!
for _ in $(seq 1 50); do grep -q 'pid=' "$out/hosts.txt" 2>/dev/null && [ "$(grep -c 'run' "$out/hosts.txt")" -eq 2 ] && break; sleep 0.1; done
sleep 0.5
kill -TERM "$lp"
rc=0; wait "$lp" || rc=$?
[ "$rc" -eq 143 ] || fail "interrupted launcher exited $rc, expected 143"
nothing_left "$out"
echo "interrupted run cleaned up"
