#!/usr/bin/env bash
# scripts/netns-launch.sh inside a container (the fixture image, the checkout mounted read-only
# at /project): two namespace hosts start and see the container's files. `--privileged` does
# not start here ("unable to apply caps": this machine's capability bounding set lacks one), so
# the container gets what ip netns and unshare need: CAP_SYS_ADMIN, CAP_NET_ADMIN, no seccomp
# or AppArmor profile.
# Usage: netns_container.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src="$1" build="$2"
here="$(cd "$(dirname "$0")" && pwd)"
SF_SRC="$src"
. "$here/common.sh"
. "$here/docker_engine.sh"
engine_vars "$build"
engine_attach
out="$(dk run --rm --network none --cap-add SYS_ADMIN --cap-add NET_ADMIN \
        --security-opt seccomp=unconfined --security-opt apparmor=unconfined \
        -v "$src:/project:ro" "$SF_IMAGE" bash -c "
  /project/scripts/netns-launch.sh --hosts 2 --out /tmp/o --timeout 30 \
    --run '1:test -x /usr/local/bin/swarm && echo h1 sees the container' \
    --run '2:test -f /opt/swarmfield/qos/cyclonedds_loopback.xml && echo h2 sees the container'
  rc=\$?; cat /tmp/o/logs/*; grep 'cleanup' /tmp/o/events.log; exit \$rc" 2>&1)" \
  || { echo "$out"; fail "netns-launch.sh in a container failed"; }
echo "$out"
grep -q 'h1 sees the container' <<<"$out" && grep -q 'h2 sees the container' <<<"$out" \
  && grep -q 'cleanup rc=0' <<<"$out" || fail "the namespace hosts did not report"
echo "netns-launch.sh works in a container"
