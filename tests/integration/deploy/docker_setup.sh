#!/usr/bin/env bash
# Engine and images of the container tests (docker_engine.sh says how the engine is run).
# Usage: docker_setup.sh SOURCE_DIR BUILD_DIR BIN_DIR start|stop|full
#   start  (deploy_docker_engine, fixture setup): the tests' dockerd, debian:12 made locally,
#          and the fixture image swarmfield-test from BIN_DIR (the binaries this build made):
#          docker/Dockerfile.prebuilt on a context docker/stage.sh fills, so it has the full
#          image's entrypoint, files and runtime packages
#   stop   (deploy_docker_stop, fixture cleanup): stop that dockerd
#   full   (deploy_docker_image_full, label slow): the full multi-stage docker/Dockerfile from
#          the checkout (the legacy builder, as compose v1 uses it), then one short swarm run on
#          it: prints the context size, build time and image size
set -euo pipefail
src="$1" build="$2" bin="$3" mode="$4"
here="$(cd "$(dirname "$0")" && pwd)"
SF_SRC="$src"
. "$here/common.sh"
. "$here/docker_engine.sh"
engine_vars "$build"
case "$mode" in
  start)
    t0=$SECONDS
    engine_start
    [ -x "$bin/swarm" ] || fail "no $bin/swarm: build first"
    ctx="$(mktemp -d)"; trap 'rm -rf "$ctx"' EXIT
    "$src/docker/stage.sh" "$bin" "$ctx"
    t1=$SECONDS
    dk build -q --network host -f "$src/docker/Dockerfile.prebuilt" -t "$SF_IMAGE" "$ctx" >/dev/null \
      || fail "the fixture image does not build"
    echo "fixture image $SF_IMAGE: built in $((SECONDS - t1)) s," \
         "$(dk image inspect -f '{{.Size}}' "$SF_IMAGE" | awk '{ printf "%.0f MB", $1 / 1e6 }');" \
         "engine ready in $((SECONDS - t0)) s"
    # The image runs: the entrypoint resolves nothing for a plain shell, swarm starts.
    dk run --rm --network none "$SF_IMAGE" swarm --help >/dev/null \
      || fail "swarm does not run in the fixture image"
    ;;
  stop)
    engine_stop
    echo "the tests' dockerd is stopped" ;;
  full)
    engine_attach_or_start() { engine_up || engine_start; }
    engine_attach_or_start
    t0=$SECONDS
    dk build --network host -f "$src/docker/Dockerfile" -t swarmfield-full:latest "$src" \
      >"$build/docker-test/full-build.log" 2>&1 \
      || { tail -n 30 "$build/docker-test/full-build.log"; fail "the full image does not build"; }
    secs=$((SECONDS - t0))
    grep -m1 'Sending build context' "$build/docker-test/full-build.log" || true
    echo "full image swarmfield-full: built in $secs s," \
         "$(dk image inspect -f '{{.Size}}' swarmfield-full:latest | awk '{ printf "%.0f MB", $1 / 1e6 }')"
    SF_IMAGE=swarmfield-full:latest "$here/compose_run.sh" "$src" "$build" "$bin/swarm" 119 mixed
    ;;
  *) fail "mode must be start, stop or full" ;;
esac
