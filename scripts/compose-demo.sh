#!/usr/bin/env bash
# The swarm in containers from start to end: build the image, run docker/compose.yaml until the
# supervisor ends the scenario, analyze the recording (in a container: no host build needed),
# print where the recording and the analysis are.
# Usage: scripts/compose-demo.sh [--prebuilt] [--dds cyclonedds|fastdds|mixed] [--agents N]
#                               [--duration S] [--out DIR]
#   --prebuilt   image from this checkout's build/bin (docker/Dockerfile.prebuilt, about a
#                minute; run scripts/build.sh first) instead of the full multi-stage
#                docker/Dockerfile (about 13 min on 2 cores)
#   --dds        vendor of every agent, or mixed (compose.mixed.yaml; --agents is then split)
#   --agents N   number of agents (default 9); --duration S: scenario length (default 100:
#                phase A of Table 2, the double ring)
#   --out DIR    host directory of the recording and analysis (default out/compose-demo)
# Talks to the engine DOCKER_HOST names; compose v2 (`docker compose`) when the plugin is
# there, else compose v1 (`docker-compose`). Without a registry, docker/make-base-image.sh
# makes the debian:12 base image first (docs/deploy.md).
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
die() { echo "compose-demo: $*" >&2; exit 2; }
prebuilt=0 dds=cyclonedds agents=9 duration=100 out="$root/out/compose-demo"
while [ $# -gt 0 ]; do
  case "$1" in
    --prebuilt) prebuilt=1; shift ;;
    --dds) dds="${2:?}"; shift 2 ;;
    --agents) agents="${2:?}"; shift 2 ;;
    --duration) duration="${2:?}"; shift 2 ;;
    --out) out="${2:?}"; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ "$agents" =~ ^[0-9]+$ ]] && [ "$agents" -ge 1 ] || die "--agents must be a positive integer"
case "$dds" in cyclonedds|fastdds|mixed) ;; *) die "--dds must be cyclonedds, fastdds or mixed" ;; esac
if docker compose version >/dev/null 2>&1; then compose=(docker compose)
elif command -v docker-compose >/dev/null; then compose=(docker-compose)
else die "neither 'docker compose' (v2) nor 'docker-compose' (v1) is installed"; fi
docker version >/dev/null 2>&1 || die "no Docker engine answers (DOCKER_HOST=${DOCKER_HOST:-default})"
docker image inspect debian:12 >/dev/null 2>&1 || docker pull debian:12 >/dev/null 2>&1 \
  || die "no debian:12 image and no registry: run docker/make-base-image.sh (as root) first"

image=swarmfield:demo
t0=$SECONDS
if [ "$prebuilt" = 1 ]; then
  [ -x build/bin/swarm ] || die "no build/bin/swarm: run scripts/build.sh first, or drop --prebuilt"
  ctx="$(mktemp -d)"; trap 'rm -rf "$ctx"' EXIT
  docker/stage.sh build/bin "$ctx"
  docker build -q --network host -f docker/Dockerfile.prebuilt -t "$image" "$ctx" >/dev/null
else
  docker build -q --network host -f docker/Dockerfile -t "$image" . >/dev/null
fi
echo "compose-demo: image $image built in $((SECONDS - t0)) s"

mkdir -p "$out"; out="$(realpath "$out")"
export SWARM_IMAGE="$image" SWARM_OUT="$out" SWARM_SET="time.duration=$duration agents.count=$agents"
export SWARM_SUPERVISOR_ARGS="--wait-agents $agents"
files=(-f docker/compose.yaml)
if [ "$dds" = mixed ]; then
  files+=(-f docker/compose.mixed.yaml)
  export SWARM_CYCLONE_AGENTS=$(( (agents + 1) / 2 )) SWARM_FASTDDS_AGENTS=$(( agents / 2 ))
else
  export SWARM_DDS="$dds" SWARM_AGENTS="$agents"
fi
project="swarmfield-demo"
dc() { "${compose[@]}" -p "$project" "${files[@]}" "$@"; }
trap 'dc down >/dev/null 2>&1 || true; [ -z "${ctx:-}" ] || rm -rf "$ctx"' EXIT
echo "compose-demo: $agents agents ($dds), ${duration} s of simulated flight; ${compose[*]} up ..."
# Detached, then wait for the supervisor: with `up --exit-code-from supervisor` the first
# container to end (an agent, at the same stop) would stop the others, the supervisor too.
dc up -d --no-build >"$out/compose.log" 2>&1 \
  || { tail -n 20 "$out/compose.log"; die "compose up failed (log: $out/compose.log)"; }
rc="$(docker wait "$(dc ps -q supervisor)")"
# The recorder closes its file 0.5 s after the run's stop.
docker wait "$(dc ps -q recorder)" >/dev/null
dc logs --no-color >>"$out/compose.log" 2>&1 || true
dc down >/dev/null 2>&1 || true
[ "$rc" -eq 0 ] || die "the supervisor exited with $rc (log: $out/compose.log)"
rec="$(readlink -f "$out/latest.swrec")"
[ -s "$rec" ] || die "no recording in $out"
name="$(basename "$rec" .swrec)"
docker run --rm --network none -v "$out:/out" "$image" \
  swarm analyze "/out/$name.swrec" --out "/out/$name-analysis" >/dev/null
echo "compose-demo: recording  $rec"
echo "compose-demo: analysis   $out/$name-analysis (summary.json, trajectory.csv, link_stats.csv)"
echo "compose-demo: log        $out/compose.log"
echo "compose-demo: plots      /usr/bin/python3 scripts/plot.py $rec --out $out/$name-plots"
