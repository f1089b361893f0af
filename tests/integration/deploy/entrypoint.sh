#!/usr/bin/env bash
# docker/entrypoint.sh outside a container (dry run, loopback only): the agent id comes from the
# replica index in the container's DNS name, the unicast peers are every address the service
# names resolve to, and the written XML files hold exactly those settings. A fake `getent` on
# PATH plays the compose network's DNS; nothing is sent on any network.
# Usage: entrypoint.sh SOURCE_DIR
set -euo pipefail
src="$1"
fail() { echo "FAIL: $*"; exit 1; }
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
mkdir -p "$work/bin"
cat >"$work/bin/getent" <<'EOT'
#!/bin/sh
# Compose DNS stand-in: own address -> container name (from DNS only: /etc/hosts, which plain
# `getent hosts` reads first, knows only the container id); service names -> replica addresses.
case "$*" in
  "-s dns hosts 127.0.0.1") echo "127.0.0.1       ${NAME:-swarm-agent-4.swarm_swarm}" ;;
  "hosts 127.0.0.1") echo "127.0.0.1       4fce54698fa5" ;;
  "ahostsv4 agent") printf '127.0.0.11 STREAM agent\n127.0.0.12 STREAM\n127.0.0.11 DGRAM\n' ;;
  "ahostsv4 supervisor") echo "127.0.0.13 STREAM supervisor" ;;
  "ahostsv4 discovery") echo "127.0.0.14 STREAM discovery" ;;
  *) exit 2 ;;
esac
EOT
chmod +x "$work/bin/getent"
ln -s "$src/scripts/dds-netconfig.sh" "$work/bin/dds-netconfig.sh"
run() {
  env -i PATH="$work/bin:$PATH" SWARM_DRY_RUN=1 SWARM_IFACE=lo SWARM_DDS_CONFIG_DIR="$work/dds" \
    "$@" "$src/docker/entrypoint.sh" "${ROLE:-agent}" 2>"$work/err"
}

# Scaled agent: replica 4 with id base 5 -> id 8; the scenario and vendor pass through.
cmd="$(run SWARM_AGENT_ID_BASE=5 SWARM_DDS=fastdds SWARM_DOMAIN=91 SWARM_LOSS=0.1 \
       SWARM_SET="time.duration=30 seed=4")" \
  || fail "agent dry run failed: $(cat "$work/err")"
grep -q -- '--id 8 ' <<<"$cmd" || fail "id not derived from the replica index: $cmd"
grep -q -- '--dds fastdds --domain 91' <<<"$cmd" || fail "vendor/domain not passed: $cmd"
grep -q -- '--set network.links.loss=0.1' <<<"$cmd" || fail "SWARM_LOSS not passed: $cmd"
grep -q -- '--set time.duration=30 --set seed=4' <<<"$cmd" || fail "SWARM_SET not passed: $cmd"
grep -q 'name="lo"' "$work/dds/cyclonedds_loopback.xml" || fail "cyclone XML not bound to lo"
grep -q '<AllowMulticast>true' "$work/dds/cyclonedds_loopback.xml" || fail "multicast default"
grep -q '<address>127.0.0.1</address>' "$work/dds/fastdds_loopback.xml" || fail "fast whitelist"

# DDS Security: SWARM_SECURITY gives every role the keystore (its identity follows the role).
cmd="$(run SWARM_SECURITY=/keys)" || fail "secured dry run failed: $(cat "$work/err")"
grep -q -- '--security /keys' <<<"$cmd" || fail "SWARM_SECURITY not passed: $cmd"
cmd="$(run)" || fail "agent dry run failed: $(cat "$work/err")"
if grep -q -- '--security' <<<"$cmd"; then fail "security is on without SWARM_SECURITY: $cmd"; fi

# Compose v1 names replicas <project>_agent_<k>, v2 <project>-agent-<k>; both give the index.
cmd="$(run NAME=docker_agent_12.docker_swarm)" || fail "v1 name dry run failed: $(cat "$work/err")"
grep -q -- '--id 11 ' <<<"$cmd" || fail "v1 name docker_agent_12 did not give id 11: $cmd"
cmd="$(run NAME=my-proj-agent-1.my-proj_swarm)" || fail "v2 name dry run failed: $(cat "$work/err")"
grep -q -- '--id 0 ' <<<"$cmd" || fail "v2 name my-proj-agent-1 did not give id 0: $cmd"

# Swarm mode (docker stack deploy): <stack>_<service>.<slot>.<task id>.<network>; slot 7 -> id 6.
cmd="$(run NAME=sw_agent.7.w3zo4a2626cxquoid05rij3uz.sw_swarm)" || fail "swarm-mode name dry run failed"
grep -q -- '--id 6 ' <<<"$cmd" || fail "swarm-mode slot 7 did not give id 6: $cmd"

# The recorder writes a new file inside the output directory, never the directory itself.
cmd="$(ROLE=record run SWARM_OUT="$work/rec")" || fail "record dry run failed: $(cat "$work/err")"
grep -qE -- "--out $work/rec/run-[0-9]{8}T[0-9]{6}Z\.swrec( |\$)" <<<"$cmd" \
  || fail "recorder not given a new file in SWARM_OUT: $cmd"

# SWARM_ARGS adds to the SWARM_SET overrides (the supervisor once lost them: 300 s, not 22 s).
cmd="$(ROLE=supervisor run SWARM_SET="time.duration=22" SWARM_ARGS="--wait-agents 9")" \
  || fail "supervisor dry run failed: $(cat "$work/err")"
grep -q -- '--set time.duration=22 --wait-agents 9' <<<"$cmd" || fail "SWARM_ARGS replaced SWARM_SET: $cmd"

# An explicit id wins.
cmd="$(run SWARM_AGENT_ID=3)" || fail "explicit id dry run failed"
grep -q -- '--id 3 ' <<<"$cmd" || fail "SWARM_AGENT_ID not used: $cmd"

# Unicast: peers are self + every replica address + the supervisor, each once.
run SWARM_DISCOVERY=unicast SWARM_PEERS="agent supervisor" SWARM_PEER_COUNT=4 >/dev/null \
  || fail "unicast dry run failed: $(cat "$work/err")"
cx="$work/dds/cyclonedds_loopback.xml"
for a in 127.0.0.1 127.0.0.11 127.0.0.12 127.0.0.13; do
  [ "$(grep -c "<Peer address=\"$a\"/>" "$cx")" -eq 1 ] || fail "peer $a not listed once in $cx"
  grep -q "<address>$a</address></udpv4></locator>" "$work/dds/fastdds_loopback.xml" \
    || fail "fast initial peer $a missing"
done
grep -q '<AllowMulticast>false' "$cx" || fail "unicast still allows multicast"
grep -q '<ParticipantIndex>auto' "$cx" || fail "unicast without participant index"

# Discovery server: the client locator is the server's resolved address.
ROLE=supervisor run SWARM_DISCOVERY=server SWARM_DISCOVERY_SERVER=discovery:11811 >/dev/null \
  || fail "server dry run failed: $(cat "$work/err")"
grep -q '<discoveryProtocol>CLIENT' "$work/dds/fastdds_loopback.xml" || fail "not a client"
grep -q '<address>127.0.0.14</address><port>11811</port>' "$work/dds/fastdds_loopback.xml" \
  || fail "server locator not resolved"

# No DNS name with a replica index and no SWARM_AGENT_ID: a clear error, exit 2.
rc=0; run NAME=swarm-agent.swarm_swarm >/dev/null || rc=$?
[ "$rc" -eq 2 ] && grep -q 'set SWARM_AGENT_ID' "$work/err" || fail "underivable id: rc=$rc $(cat "$work/err")"
echo "entrypoint checks passed"
