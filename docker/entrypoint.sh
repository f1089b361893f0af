#!/usr/bin/env bash
# Container entrypoint of the swarmfield image: writes this container's DDS network settings,
# derives the agent id, then execs `swarm ROLE ...`. Configured only by environment variables
# (docker/compose.yaml sets them; docs/deploy.md lists them):
#   SWARM_DDS           cyclonedds | fastdds (default cyclonedds)
#   SWARM_DOMAIN        DDS domain id (default 0)
#   SWARM_SCENARIO      scenario file, relative to /opt/swarmfield (default
#                       scenarios/paper_table2_pointmass.yaml)
#   SWARM_IFACE         interface DDS uses (default: the one of the default route, else eth0)
#   SWARM_DISCOVERY     multicast (default) | unicast | server
#   SWARM_PEERS         unicast: host or service names; every IPv4 address each resolves to is a
#                       peer (a scaled compose service resolves to all its replicas; in swarm
#                       mode too, with endpoint_mode dnsrr)
#   SWARM_PEER_COUNT    unicast: wait (up to SWARM_PEER_WAIT s, default 20) until the peers
#                       resolve to at least this many addresses
#   SWARM_DISCOVERY_SERVER  server: HOST:PORT of the Fast DDS Discovery Server
#   SWARM_AGENT_ID      agent id; when unset: SWARM_AGENT_ID_BASE (default 0) + replica index - 1,
#                       the replica index read from the container's DNS name (<project>-agent-3,
#                       v1: <project>_agent_3, swarm mode: <stack>_agent.3.<task id>), asked of
#                       the DNS server, not /etc/hosts
#   SWARM_LOSS, SWARM_LATENCY, SWARM_JITTER   link impairments for agents: Bernoulli loss
#                       probability, fixed latency [s], jitter scale [s] (empty: the scenario's);
#                       passed as --set network.links.{loss,latency,jitter}=VALUE
#   SWARM_SET           further scenario overrides "FIELD=VALUE FIELD=VALUE" (each one --set)
#   SWARM_ARGS          extra arguments for the swarm command
#   SWARM_OUT           recorder output directory (default /out); each run writes a new
#                       run-<UTC time>.swrec there, and latest.swrec links to it
#   SWARM_SECURITY      DDS Security keystore directory inside the container (made by `swarm
#                       keys`; compose mounts SWARM_KEYS at /keys): agent, supervisor and record
#                       get --security DIR and use their own identity (docs/security.md)
#   SWARM_DRY_RUN=1     print the command instead of running it (used by the tests)
# A ROLE other than agent, supervisor, record and discovery-server runs as given, without
# network settings (e.g. `swarm analyze /out/latest.swrec --out /out/analysis`, or bash).
set -euo pipefail

log() { echo "entrypoint: $*" >&2; }
die() { log "$*"; exit 2; }

role="${1:-agent}"; shift || true
case "$role" in
  agent|supervisor|record|discovery-server) ;;
  # Anything else runs as given (swarm analyze ..., bash), without network settings.
  *) exec "$role" "$@" ;;
esac
vendor="${SWARM_DDS:-cyclonedds}"
domain="${SWARM_DOMAIN:-0}"
scenario="${SWARM_SCENARIO:-scenarios/paper_table2_pointmass.yaml}"
discovery="${SWARM_DISCOVERY:-multicast}"
swarm="${SWARM_BIN:-swarm}"
conf_dir="${SWARM_DDS_CONFIG_DIR:-/run/swarm/dds}"

iface="${SWARM_IFACE:-}"
if [ -z "$iface" ]; then
  iface="$(ip -4 route show default 2>/dev/null | awk '{for (i = 1; i < NF; i++) if ($i == "dev") { print $(i+1); exit }}')"
  iface="${iface:-eth0}"
fi
addr="$(ip -4 -o addr show dev "$iface" 2>/dev/null | awk '{ split($4, a, "/"); print a[1]; exit }')"
[ -n "$addr" ] || die "interface '$iface' has no IPv4 address (set SWARM_IFACE)"

# resolve NAME: every IPv4 address NAME has (compose DNS returns all replicas of a service; in
# swarm mode too with endpoint_mode dnsrr, which compose.stack.yaml sets: a virtual IP would be
# no DDS peer). Not tasks.NAME: on a compose network Docker's DNS forwards that unknown name
# outside, and on an internal network every lookup then waited for the resolver's timeouts
# (40 s before the entrypoint got going).
resolve() { getent ahostsv4 "$1" 2>/dev/null | awk '{ print $1 }' | sort -u || true; }

netconf=(--address "$addr" --iface "$iface" --discovery "$discovery" --max-participants 4)
case "$discovery" in
  multicast) ;;
  unicast|server)
    want="${SWARM_PEER_COUNT:-0}" wait_s="${SWARM_PEER_WAIT:-20}" peers=()
    for _ in $(seq 0 $((wait_s * 2))); do
      peers=("$addr")
      for name in ${SWARM_PEERS:-}; do
        while read -r a; do [ -n "$a" ] && peers+=("$a"); done < <(resolve "$name")
      done
      mapfile -t peers < <(printf '%s\n' "${peers[@]}" | sort -u)
      [ "${#peers[@]}" -lt "$want" ] || break
      sleep 0.5
    done
    [ "${#peers[@]}" -ge "$want" ] || log "only ${#peers[@]} of $want peers resolved; going on"
    for p in "${peers[@]}"; do netconf+=(--peer "$p"); done
    if [ "$discovery" = server ]; then
      ds="${SWARM_DISCOVERY_SERVER:?SWARM_DISCOVERY=server needs SWARM_DISCOVERY_SERVER=HOST:PORT}"
      ds_host="${ds%:*}" ds_port="${ds##*:}"
      ds_addr="$(resolve "$ds_host" | head -n1)"
      [ -n "$ds_addr" ] || die "discovery server host '$ds_host' does not resolve"
      netconf+=(--server "$ds_addr:$ds_port")
    fi ;;
  *) die "SWARM_DISCOVERY must be multicast, unicast or server, got '$discovery'" ;;
esac
mkdir -p "$conf_dir"
for v in cyclonedds fastdds; do
  dds-netconfig.sh --vendor "$v" "${netconf[@]}" --out "$conf_dir/${v}_loopback.xml"
done
export CYCLONEDDS_URI="file://$conf_dir/cyclonedds_loopback.xml"

# The replica index of a scaled service is in the container's name, which the network's DNS
# returns for the container's own address: "<project>-agent-3.<network>" (compose v2),
# "<project>_agent_3.<network>" (v1), "<stack>_agent.3.<task id>.<network>" (swarm mode, the
# task slot). Only DNS knows that name: /etc/hosts, which `getent hosts` reads first, maps the
# address to the hostname (the container id).
dns_name() { getent -s dns hosts "$addr" 2>/dev/null | awk '{ print $2; exit }'; }
replica_index() {
  local name="" _
  # The embedded DNS knows the container once it is on the network; ask a few times anyway.
  for _ in 1 2 3 4 5; do name="$(dns_name)"; [ -z "$name" ] || break; sleep 0.2; done
  if [[ "$name" =~ ^[^.]+\.([0-9]+)\.[a-z0-9]{25}(\.|$) ]]; then
    echo "${BASH_REMATCH[1]}"; return 0
  fi
  name="${name%%.*}"
  [[ "$name" =~ [-_]([0-9]+)$ ]] || return 1
  echo "${BASH_REMATCH[1]}"
}

extra=()
for kv in ${SWARM_SET:-}; do extra+=(--set "$kv"); done
# SWARM_ARGS is split on whitespace on purpose: it is a list of command-line arguments.
# shellcheck disable=SC2206
[ -z "${SWARM_ARGS:-}" ] || extra+=(${SWARM_ARGS})
if [ -n "${SWARM_SECURITY:-}" ] && [ "$role" != discovery-server ]; then
  extra+=(--security "$SWARM_SECURITY")
fi
case "$role" in
  agent)
    id="${SWARM_AGENT_ID:-}"
    if [ -z "$id" ]; then
      idx="$(replica_index)" || die "cannot derive the agent id from this container's DNS name \
($addr -> '$(dns_name)'); set SWARM_AGENT_ID"
      id=$(( ${SWARM_AGENT_ID_BASE:-0} + idx - 1 ))
    fi
    [[ "$id" =~ ^[0-9]+$ ]] || die "SWARM_AGENT_ID must be a non-negative integer, got '$id'"
    [ -z "${SWARM_LOSS:-}" ] || extra+=(--set "network.links.loss=$SWARM_LOSS")
    [ -z "${SWARM_LATENCY:-}" ] || extra+=(--set "network.links.latency=$SWARM_LATENCY")
    [ -z "${SWARM_JITTER:-}" ] || extra+=(--set "network.links.jitter=$SWARM_JITTER")
    cmd=("$swarm" agent --id "$id" --scenario "$scenario" --dds "$vendor" --domain "$domain") ;;
  supervisor)
    cmd=("$swarm" supervisor --scenario "$scenario" --dds "$vendor" --domain "$domain") ;;
  record)
    # `swarm record --out` wants a new file: one per run inside the (mounted) directory, and
    # latest.swrec pointing at it.
    out_dir="${SWARM_OUT:-/out}"
    mkdir -p "$out_dir"
    base="run-$(date -u +%Y%m%dT%H%M%SZ)" n=0
    rec="$out_dir/$base.swrec"
    while [ -e "$rec" ]; do n=$((n + 1)); rec="$out_dir/$base-$n.swrec"; done
    [ "${SWARM_DRY_RUN:-0}" = 1 ] || ln -sfn "$(basename "$rec")" "$out_dir/latest.swrec"
    cmd=("$swarm" record --scenario "$scenario" --dds "$vendor" --domain "$domain"
         --out "$rec") ;;
  discovery-server)
    # UDP only, on this container's address (no shared-memory or loopback locators).
    dds-netconfig.sh --vendor fastdds --address "$addr" --iface "$iface" --discovery serve \
      --server "$addr:${SWARM_DISCOVERY_PORT:-11811}" --out "$conf_dir/fastdds_server.xml"
    cmd=(fast-discovery-server -x "$conf_dir/fastdds_server.xml"); extra=() ;;
esac
cmd+=("${extra[@]}" "$@")
log "$role on $iface $addr, dds=$vendor domain=$domain discovery=$discovery: ${cmd[*]}"
if [ "${SWARM_DRY_RUN:-0}" = 1 ]; then printf '%s\n' "${cmd[*]}"; exit 0; fi
exec "${cmd[@]}"
