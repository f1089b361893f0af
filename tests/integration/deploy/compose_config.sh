#!/usr/bin/env bash
# The compose files validate with `docker-compose config` (no engine needed) and their variables
# reach the services: agent count, vendor per service, id base of the mixed variant, discovery.
# Usage: compose_config.sh SOURCE_DIR
set -euo pipefail
src="$1"; cd "$src/docker"
command -v docker-compose >/dev/null || { echo "SKIP: docker-compose not installed"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
# Keep the caller's environment (and a docker/.env) out of the checks.
unset "${!SWARM_@}" 2>/dev/null || true
empty="$(mktemp)"; trap 'rm -f "$empty"' EXIT
cfg() { docker-compose --env-file "$empty" "$@" config; }

# Defaults: 9 Cyclone agents over multicast, recorder output under out/.
out="$(cfg -f compose.yaml)" || fail "compose.yaml does not validate"
for s in agent supervisor recorder; do
  grep -qE "^  $s:" <<<"$out" || fail "compose.yaml has no service $s"
done
grep -qE '^      replicas: 9$' <<<"$out" || fail "default agent count is not 9"
grep -qE 'SWARM_DDS: cyclonedds' <<<"$out" || fail "default vendor is not cyclonedds"

# Variables reach the services.
out="$(SWARM_AGENTS=13 SWARM_DDS=fastdds SWARM_DOMAIN=87 SWARM_DISCOVERY=unicast SWARM_LOSS=0.2 \
       cfg -f compose.yaml)" || fail "compose.yaml with variables does not validate"
grep -qE '^      replicas: 13$' <<<"$out" || fail "SWARM_AGENTS=13 not applied"
[ "$(grep -cE 'SWARM_DDS: fastdds' <<<"$out")" -eq 3 ] || fail "SWARM_DDS not on all 3 services"
[ "$(grep -cE "SWARM_DOMAIN: '87'" <<<"$out")" -eq 3 ] || fail "SWARM_DOMAIN not on all 3 services"
grep -qE "SWARM_LOSS: '0.2'" <<<"$out" || fail "SWARM_LOSS not passed to the agents"

# Mixed, with the example env file: two agent services, the second's ids start after the first's.
out="$(docker-compose --env-file env.example -f compose.yaml -f compose.mixed.yaml config)" \
  || fail "compose.mixed.yaml with env.example does not validate"
grep -qE '^  agent-fastdds:' <<<"$out" || fail "mixed variant has no agent-fastdds service"
awk '/^  agent:/,/^  agent-fastdds:/' <<<"$out" | grep -qE 'replicas: 5$' || fail "cyclone replicas"
fast="$(awk '/^  agent-fastdds:/,/^  recorder:/' <<<"$out")"
grep -qE 'replicas: 4$' <<<"$fast" || fail "fastdds replicas not 4"
grep -qE "SWARM_AGENT_ID_BASE: '5'" <<<"$fast" || fail "fastdds id base is not the cyclone count"
grep -qE 'SWARM_DDS: fastdds' <<<"$fast" || fail "agent-fastdds is not on fastdds"
grep -qE "SWARM_PEER_COUNT: '11'" <<<"$out" || fail "env.example values not applied"

# Discovery server: a server service, every other service a client of it.
out="$(cfg -f compose.yaml -f compose.discovery.yaml)" || fail "compose.discovery.yaml does not validate"
grep -qE '^  discovery:' <<<"$out" || fail "no discovery service"
[ "$(grep -cE 'SWARM_DISCOVERY_SERVER: discovery:11811' <<<"$out")" -eq 3 ] \
  || fail "not every service is a discovery-server client"

echo "compose files validate"
