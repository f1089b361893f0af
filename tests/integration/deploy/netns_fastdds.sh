#!/usr/bin/env bash
# Fast DDS discovery and data across network namespaces with the profiles XML that
# scripts/dds-netconfig.sh writes: multicast on the links, unicast initial peers with multicast
# switched off (two participants on one host: ids below maxInitialPeersRange), and the Discovery
# Server (server on host 1, clients everywhere, multicast off). Nothing may be left behind.
# Usage: netns_fastdds.sh SOURCE_DIR PROBE DOMAIN
set -euo pipefail
src="$1" probe="$2" domain="$3"
. "$(dirname "$0")/common.sh"
need_netns
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
launch="$src/scripts/netns-launch.sh"
for mode in multicast unicast server; do
  out="$work/$mode"
  p() { echo "$1:$probe --xml \$SWARM_DDS_CONFIG_DIR/fastdds_loopback.xml --domain $domain --name $2 --expect 3 --duration 3"; }
  "$launch" --hosts 3 --discovery "$mode" --out "$out" --timeout 40 \
    --run "$(p 1 a)" --run "$(p 2 b)" --run "$(p 3 c)" --run "$(p 3 d)" \
    || { tail -n 8 "$out"/logs/*; fail "$mode: not every probe heard the 3 others"; }
  for f in "$out"/logs/h*-run*.log; do grep -q 'heard 3 of 3' "$f" || fail "$mode: $f"; done
  nothing_left "$out"
  echo "$mode: 4 Fast DDS participants on 3 hosts heard each other"
done
