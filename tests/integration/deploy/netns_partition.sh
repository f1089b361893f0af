#!/usr/bin/env bash
# A network partition between namespace hosts (scripts/netns-launch.sh --cut): host 2's link goes
# down 3 s into the run and comes back at 6 s. Stand-in: Cyclone ddsperf ping on host 1, pong on
# host 2 at 20 Hz. Round trips must flow before the cut, stop during it, and flow again after it
# without the participants being restarted; nothing may be left behind.
# Usage: netns_partition.sh SOURCE_DIR DOMAIN
set -euo pipefail
src="$1" domain="$2"
. "$(dirname "$0")/common.sh"
need_netns
command -v ddsperf >/dev/null || { echo "SKIP: ddsperf (cyclonedds-tools) not installed"; exit 77; }
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
out="$work/cut"
"$src/scripts/netns-launch.sh" --hosts 2 --out "$out" --timeout 40 --cut 2@3:6 \
  --run "1:ddsperf -1 -D 10 -i $domain -Qminmatch:1 -Qinitwait:3 ping 20Hz" \
  --run "2:ddsperf -D 11 -i $domain pong" \
  || { tail -n 20 "$out"/logs/*; fail "partition run failed"; }
nothing_left "$out"
grep -q 'link h2 down' "$out/events.log" && grep -q 'link h2 up' "$out/events.log" \
  || fail "link events missing: $(cat "$out/events.log")"

# ddsperf prints one line per second per peer: "<t> <peer> size 12 mean ... cnt <n>", relative
# to its own start; map the cut (launcher time) onto it via the first event and the log order.
log="$out/logs/h1-run0.log"
counts="$(awk '/-h2:[0-9]+ size 12 /{ print int($2 + 0.5), $NF }' "$log")"
echo "round trips per second (t cnt):" $counts
before="$(awk '$1 <= 2 && $2 >= 10' <<<"$counts" | wc -l)"
after="$(awk '$1 >= 8 && $2 >= 10' <<<"$counts" | wc -l)"
during="$(awk '$1 >= 4 && $1 <= 5 && $2 > 2' <<<"$counts" | wc -l)"
[ "$before" -ge 1 ] || fail "no steady round trips before the cut"
[ "$during" -eq 0 ] || fail "round trips crossed the cut link"
[ "$after" -ge 1 ] || fail "round trips did not resume after the link came back"
grep -q 'ping timed out' "$log" || fail "pings did not time out during the cut"
# One participant each, never restarted: h1 saw h2 appear exactly once.
[ "$(grep -c 'participant .*-h2:[0-9]*: new' "$log")" -eq 1 ] || fail "h2 was rediscovered"
echo "partition: round trips stopped during the cut and resumed after it"
