#!/usr/bin/env bash
# The compose files on a real Docker engine (the tests' own dockerd, docker_engine.sh) with the
# fixture image (deploy_docker_engine): the swarm runs in containers, one container per agent,
# and the recording the recorder container leaves in the mounted directory is checked on the
# host with the same tools as the netns tests (swarm export, swarm_check.py, swarm analyze).
# Phase A of Table 2 is shortened as in netns_swarm.sh (gains x5, 22 s).
# Usage: compose_run.sh SOURCE_DIR BUILD_DIR SWARM_BIN DOMAIN CASE
#   cyclone12  compose.yaml, Cyclone DDS, `up --scale agent=12`: ids 0-11, each once; converges
#   fastdds    compose.yaml with SWARM_DDS=fastdds, 9 agents: converges
#   mixed      + compose.mixed.yaml: 5 Cyclone + 4 Fast DDS agents (ids 0-4, 5-8): converges
#   discovery  + compose.discovery.yaml: Fast DDS, unicast via the Discovery Server: converges
#   stack      `docker stack deploy` on a one-node swarm (docker swarm init on loopback) of
#              compose.yaml + compose.stack.yaml: overlay network, unicast discovery, 6 Cyclone
#              agents (slots 1-6 -> ids 0-5): converges
#   kill       6 Cyclone agents with SWARM_LOSS=0.3 SWARM_LATENCY=0.1: the link counters show
#              30 % dropped and every delivered sample delayed; `docker kill` of agent 3's
#              container is noticed by the others (5 -> 4 neighbours); `down` in mid-run leaves
#              a recording that was closed cleanly and holds everything up to the stop
set -euo pipefail
src="$1" build="$2" swarm="$3" domain="$4" case="$5"
here="$(cd "$(dirname "$0")" && pwd)"
SF_SRC="$src"
. "$here/common.sh"
. "$here/docker_engine.sh"
engine_vars "$build"
engine_attach
command -v docker-compose >/dev/null || { echo "SKIP: docker-compose not installed"; exit 77; }

work="$(mktemp -d)"
project="sfct-$case-$$"
empty="$work/empty.env"; : >"$empty"
cd "$src/docker"
unset "${!SWARM_@}"
files=(-f compose.yaml)
dc() { docker-compose --env-file "$empty" -p "$project" "${files[@]}" "$@"; }
label="com.docker.compose.project=$project"
all_logs() {
  local c
  for c in $(dk ps -aq --filter "label=$label"); do
    echo "--- $(dk inspect -f '{{.Name}}' "$c")"; dk logs "$c" 2>&1 | tail -n 15
  done
}
finish() {
  local rc=$?
  [ -s "$work/compose.log" ] || all_logs >"$work/compose.log" 2>&1 || true
  [ "$rc" -eq 0 ] || { echo "--- container logs (last lines)"; tail -n 60 "$work/compose.log"; }
  if [ "$case" = stack ]; then
    dk stack rm "$project" >/dev/null 2>&1 || true
    for _ in $(seq 1 30); do [ -z "$(dk ps -aq --filter "label=$label")" ] && break; sleep 1; done
    dk swarm leave --force >/dev/null 2>&1 || true
    dk network rm docker_gwbridge >/dev/null 2>&1 || true   # made by swarm init, left by leave
  else
    dc down -v --remove-orphans >/dev/null 2>&1 || true
  fi
  # The recorder ran as root in its container; the files are ours as well (the tests run as root).
  rm -rf "$work"
  exit "$rc"
}
trap finish EXIT

duration=22
fast=(phases[0].c_h=5 phases[0].c_e=25 phases[0].c_r=50 constraints.max_speed_dev=19
      metrics.speed_tol=0.25)
agents=9
export SWARM_IMAGE="$SF_IMAGE" SWARM_DOMAIN="$domain" SWARM_OUT="$work/out"
up_args=()
case "$case" in
  cyclone12) agents=12; export SWARM_DDS=cyclonedds; up_args=(--scale agent=12) ;;
  fastdds) export SWARM_DDS=fastdds ;;
  mixed) files+=(-f compose.mixed.yaml); export SWARM_DDS=cyclonedds SWARM_CYCLONE_AGENTS=5 \
           SWARM_FASTDDS_AGENTS=4 ;;
  discovery) files+=(-f compose.discovery.yaml); export SWARM_DDS=fastdds ;;
  stack) agents=6; files+=(-f compose.stack.yaml); label="com.docker.stack.namespace=$project"
         export SWARM_DDS=cyclonedds SWARM_AGENTS=6 SWARM_PEER_COUNT=8 ;;
  kill) agents=6 duration=30; export SWARM_DDS=cyclonedds SWARM_AGENTS=6 SWARM_LOSS=0.3 \
          SWARM_LATENCY=0.1 ;;
  *) fail "unknown case '$case'" ;;
esac
set_list=("time.duration=$duration" "agents.count=$agents" "${fast[@]}")
export SWARM_SET="${set_list[*]}"
# The supervisor starts the clock once every agent has announced itself.
export SWARM_SUPERVISOR_ARGS="--wait-agents $agents"
mkdir -p "$SWARM_OUT"

t0=$SECONDS
# service_container SERVICE: the id of the (first) container of SERVICE in this run.
service_container() {
  local key=com.docker.compose.service name="$1" c=""
  if [ "$case" = stack ]; then key=com.docker.swarm.service.name name="${project}_$1"; fi
  for _ in $(seq 1 60); do
    c="$(dk ps -aq --filter "label=$label" --filter "label=$key=$name" | head -n1)"
    [ -z "$c" ] || break; sleep 0.5
  done
  echo "$c"
}
if [ "$case" = stack ]; then
  # One node, on loopback only (the control plane listens on 127.0.0.1, not on every interface).
  dk swarm init --advertise-addr 127.0.0.1 --listen-addr 127.0.0.1:2377 >"$work/swarm.log" 2>&1 \
    || { cat "$work/swarm.log"; fail "docker swarm init failed"; }
  # docker stack deploy reads no .env, build or extends: the flattened file.
  ./stack-config.sh --env-file "$empty" "${files[@]}" >"$work/stack.yaml" \
    || fail "cannot flatten the compose files"
  dk stack deploy -c "$work/stack.yaml" "$project" >"$work/up.log" 2>&1 \
    || { cat "$work/up.log"; fail "docker stack deploy failed"; }
else
  dc up -d --no-build "${up_args[@]}" >"$work/up.log" 2>&1 || { cat "$work/up.log"; fail "compose up failed"; }
fi
sup="$(service_container supervisor)"
[ -n "$sup" ] || fail "no supervisor container"
rec="$(service_container recorder)"

# Every agent container derived a distinct id (from its DNS name), and they are 0..agents-1.
agent_ids() {
  local c
  for c in $(dk ps -aq --filter "label=$label"); do
    dk logs "$c" 2>&1 | sed -n 's/^entrypoint: agent on .* --id \([0-9]*\) .*/\1/p' | head -n1
  done
}
for _ in $(seq 1 40); do [ "$(agent_ids | grep -c .)" -ge "$agents" ] && break; sleep 0.5; done
ids="$(agent_ids | sort -n | tr '\n' ' ')"
[ "$ids" = "$(seq 0 $((agents - 1)) | tr '\n' ' ')" ] || fail "agent ids are '$ids', want 0..$((agents - 1))"
echo "agent containers took ids $ids"

if [ "$case" = kill ]; then
  # Agent 3 is replica 4 of the scaled service (name <project>_agent_4 in compose v1).
  victim="$(dk ps -q --filter "label=$label" \
              --filter "label=com.docker.compose.service=agent" \
              --filter "label=com.docker.compose.container-number=4")"
  [ -n "$victim" ] || fail "no container for agent 3"
  # Wait until the run has started (the supervisor logs the epoch), fly 8 s, kill agent 3; 8 s
  # later take the whole swarm down while it still flies (the scenario would run 30 s).
  for _ in $(seq 1 120); do dk logs "$sup" 2>&1 | grep -q 'epoch in' && break; sleep 0.5; done
  sleep 8
  dk kill "$victim" >/dev/null
  echo "killed agent 3's container at $((SECONDS - t0)) s"
  sleep 8
  all_logs >"$work/compose.log" 2>&1 || true
  dc down >/dev/null 2>&1 || fail "compose down failed"
  echo "compose down at $((SECONDS - t0)) s"
else
  rc="$(timeout 150 "$DOCKER" wait "$sup")" || fail "the supervisor did not end within 150 s"
  [ "$rc" -eq 0 ] || fail "the supervisor exited with $rc"
  # The recorder ends by itself 0.5 s after the run's stop; agents end on the stop too.
  timeout 30 "$DOCKER" wait "$rec" >/dev/null || fail "the recorder did not end after the run"
  for c in $(dk ps -aq --filter "label=$label" --filter "label=com.docker.compose.service=agent") \
           $(dk ps -aq --filter "label=$label" \
               --filter "label=com.docker.swarm.service.name=${project}_agent"); do
    arc="$(timeout 20 "$DOCKER" wait "$c")" || fail "agent container $c did not end"
    [ "$arc" -eq 0 ] || fail "agent container $c exited with $arc"
  done
  rrc="$(dk inspect -f '{{.State.ExitCode}}' "$rec")"
  [ "$rrc" -eq 0 ] || fail "the recorder exited with $rrc"
  echo "run ended after $((SECONDS - t0)) s (compose up to the last exit)"
fi

recording="$SWARM_OUT/latest.swrec"
[ -s "$recording" ] || fail "no recording in the mounted directory: $(ls -la "$SWARM_OUT")"
"$swarm" info "$recording" --json >"$work/info.json" || fail "swarm info cannot read the recording"
python3 - "$work/info.json" <<'EOF' || fail "the recording was not closed cleanly"
import json, sys
info = json.load(open(sys.argv[1]))
def find(o):
    if isinstance(o, dict):
        for k, v in o.items():
            if k in ("closed", "swarm.closed"):
                return v
            r = find(v)
            if r is not None:
                return r
    return None
closed = find(info)
print(f"recording closed cleanly: {closed}")
sys.exit(0 if closed in (True, 1, "1", "true") else 1)
EOF
"$swarm" export "$recording" --csv "$work/csv" --topics swarm_state >/dev/null \
  || fail "swarm export failed"
"$swarm" analyze "$recording" --out "$work/analysis" >/dev/null 2>&1 || fail "swarm analyze failed"

if [ "$case" = kill ]; then
  python3 - "$work/csv/swarm_state.csv" "$work/analysis/summary.json" <<'EOF'
import csv, json, sys
rows = [r for r in csv.DictReader(open(sys.argv[1]))]
def fail(m):
    print("FAIL: " + m); sys.exit(1)
by = {}
for r in rows:
    by.setdefault(int(r["id"]), []).append((float(r["t_s"]), int(r["neighbours"])))
if sorted(by) != list(range(6)):
    fail(f"recorded agents {sorted(by)}, want 0..5")
t_kill = max(t for t, _ in by[3])
t_end = min(max(t for t, _ in s) for i, s in by.items() if i != 3)
print(f"agent 3 last recorded at t = {t_kill:.2f} s; the others until >= {t_end:.2f} s")
if not (6.0 <= t_kill <= t_end - 3.0):
    fail("agent 3 did not stop publishing in mid-run")
stale = 0.5
for i, s in by.items():
    if i == 3:
        continue
    before = [n for t, n in s if 1.0 <= t <= t_kill - 0.2]
    after = [n for t, n in s if t >= t_kill + stale + 0.5]
    if not before or not after:
        fail(f"agent {i}: no states before or after the kill")
    if max(set(before), key=before.count) != 5 or min(before) < 4:
        fail(f"agent {i}: before the kill not 5 neighbours ({set(before)})")
    if any(n != 4 for n in after):
        fail(f"agent {i}: {stale} s after the kill not 4 neighbours ({set(after)})")
print("every other agent went from 5 to 4 neighbours after the kill")
links = json.load(open(sys.argv[2]))["links"]
offered, dropped, delayed = links["offered"], links["dropped"], links["delayed"]
ratio = dropped / offered
share = delayed / max(1, offered - dropped)
print(f"links: offered {offered}, dropped {dropped} ({ratio:.3f}), delayed {delayed} "
      f"({share:.3f} of the delivered)")
if not 0.27 <= ratio <= 0.33:
    fail(f"SWARM_LOSS=0.3 gave a drop ratio of {ratio:.3f}")
if share < 0.9:
    fail(f"SWARM_LATENCY=0.1 delayed only {share:.3f} of the delivered samples")
EOF
  echo "compose kill/down/impairment checks passed ($((SECONDS - t0)) s)"
  exit 0
fi

"$swarm" sim "$src/scenarios/paper_table2_pointmass.yaml" \
  $(printf -- '--set %s ' "${set_list[@]}") --out "$work/sim" >/dev/null 2>&1 \
  || fail "the in-process reference run failed"
python3 "$here/swarm_check.py" "$work/csv/swarm_state.csv" --agents "$agents" \
  --reference "$work/sim/trajectory.csv"
python3 - "$work/analysis/summary.json" <<'EOF'
import json, sys
links = json.load(open(sys.argv[1]))["links"]
print(f"links: offered {links['offered']}, dropped {links['dropped']}, delayed {links['delayed']}")
if links["dropped"] != 0:
    print("FAIL: samples dropped without SWARM_LOSS"); sys.exit(1)
EOF
echo "compose $case passed ($((SECONDS - t0)) s)"
