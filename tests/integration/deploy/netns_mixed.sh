#!/usr/bin/env bash
# The swarm's own DDS backends (tests' mw_probe) across namespace hosts, both vendor directions,
# with unicast discovery and multicast switched off on every link: Cyclone DDS on host 1 publishes
# commands, run control and 9 agent states; a Fast DDS late joiner on host 2 must receive them
# all; and Fast DDS on host 2 to a Cyclone late joiner on host 3 (second domain).
# Usage: netns_mixed.sh SOURCE_DIR MW_PROBE DOMAIN_A DOMAIN_B
set -euo pipefail
src="$1" probe="$2" da="$3" db="$4"
. "$(dirname "$0")/common.sh"
need_netns
[ -x "$probe" ] || fail "mw_probe '$probe' not built"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
out="$work/mixed"
"$src/scripts/netns-launch.sh" --hosts 3 --discovery unicast --out "$out" --timeout 60 \
  --run "1:$probe pub --dds cyclonedds --domain $da --agents 9 --seconds 15" \
  --run "2:sleep 1; exec $probe sub --dds fastdds --domain $da --agents 9 --seconds 12" \
  --run "2:$probe pub --dds fastdds --domain $db --agents 9 --seconds 15" \
  --run "3:sleep 1; exec $probe sub --dds cyclonedds --domain $db --agents 9 --seconds 12" \
  || { tail -n 5 "$out"/logs/*; fail "a late joiner on another host did not get everything"; }
nothing_left "$out"
echo "cyclonedds h1 -> fastdds h2 and fastdds h2 -> cyclonedds h3: commands, run control, 9 agents"
