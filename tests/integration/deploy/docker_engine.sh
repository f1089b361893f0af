# The container tests' Docker engine (sourced; needs common.sh's `fail`). The tests never use a
# Docker daemon of the machine: they start their own `dockerd` (Debian's docker.io) with its own
# data root, exec root and socket, without iptables, NAT or the default bridge (compose makes its
# own bridge networks), and stop it at the end (test deploy_docker_stop).
#   engine_vars BUILD_DIR   set the paths below and DOCKER_HOST (no side effect)
#   engine_start            install docker.io / debootstrap when missing (root only), start the
#                           daemon unless its socket answers, make the debian:12 base image
#   engine_attach           for a test: skip (exit 77) with the setup test's reason when there
#                           is no running engine with the fixture image
#   engine_stop             stop the daemon (TERM, 20 s, KILL) and everything it started
# Persistent state (images, the layer cache, the debootstrap tree) is kept in
# BUILD_DIR/docker-test, so a second run makes no base image and reuses unchanged layers.

engine_vars() {
  SF_ENGINE_STATE="$1/docker-test"
  # Socket and exec root under /run: short paths (a unix socket path has at most 107 bytes).
  SF_ENGINE_RUN="/run/sf-docker-$(printf '%s' "$SF_ENGINE_STATE" | cksum | cut -d' ' -f1)"
  SF_ENGINE_SKIP="$SF_ENGINE_STATE/skip-reason"
  export DOCKER_HOST="unix://$SF_ENGINE_RUN/docker.sock"
  # Debian's client (20.10) against Debian's daemon: no API version negotiation involved.
  DOCKER="$(command -v /usr/bin/docker || command -v docker || echo docker)"
  export DOCKER
  SF_IMAGE="${SF_IMAGE:-swarmfield-test:latest}"
}
dk() { "$DOCKER" "$@"; }
engine_up() { dk version >/dev/null 2>&1; }

# skip_setup REASON: the engine cannot run here; the tests that need it skip with REASON.
skip_setup() {
  mkdir -p "$SF_ENGINE_STATE"; echo "$*" >"$SF_ENGINE_SKIP"
  echo "SKIP: $*"; exit 77
}

engine_start() {
  rm -f "$SF_ENGINE_SKIP"
  [ "$(id -u)" -eq 0 ] || skip_setup "needs root (starts its own dockerd)"
  local missing=()
  command -v dockerd >/dev/null || missing+=(docker.io)
  command -v docker-compose >/dev/null || missing+=(docker-compose)
  command -v debootstrap >/dev/null || missing+=(debootstrap)
  if [ ${#missing[@]} -gt 0 ]; then
    echo "installing ${missing[*]}"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null 2>&1 \
      || { apt-get update -qq >/dev/null 2>&1 \
           && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null; } \
      || skip_setup "could not install ${missing[*]}"
  fi
  mkdir -p "$SF_ENGINE_STATE/data" "$SF_ENGINE_RUN"
  if ! engine_up; then
    # The default bridge is off (--bridge=none) and nothing touches the host's iptables: the
    # tests' networks are compose bridges, and images build with --network host.
    # The daemon gets no descriptor beyond stdin/out/err: one inherited from the caller (a
    # `flock` lock of the machine, say) would stay held until the daemon stops.
    (
      for fd in $(ls /proc/$BASHPID/fd); do [ "$fd" -le 2 ] || eval "exec $fd>&-"; done
      exec dockerd --data-root "$SF_ENGINE_STATE/data" --exec-root "$SF_ENGINE_RUN/exec" \
        --host "$DOCKER_HOST" --pidfile "$SF_ENGINE_RUN/dockerd.pid" \
        --iptables=false --ip-masq=false --bridge=none --storage-driver overlay2 \
        >"$SF_ENGINE_STATE/dockerd.log" 2>&1 </dev/null
    ) &
    local i
    for i in $(seq 1 60); do engine_up && break; sleep 0.5; done
    engine_up || { tail -n 20 "$SF_ENGINE_STATE/dockerd.log"
                   engine_stop; skip_setup "dockerd does not start here (log above)"; }
    echo "dockerd started (pid $(cat "$SF_ENGINE_RUN/dockerd.pid"))"
  fi
  if ! dk image inspect debian:12 >/dev/null 2>&1; then
    local t0=$SECONDS
    "$SF_SRC/docker/make-base-image.sh" --rootfs "$SF_ENGINE_STATE/rootfs" \
      || fail "could not make the debian:12 base image"
    echo "debian:12 made with debootstrap in $((SECONDS - t0)) s"
  fi
}

engine_attach() {
  [ ! -f "$SF_ENGINE_SKIP" ] || { echo "SKIP: $(cat "$SF_ENGINE_SKIP")"; exit 77; }
  [ "$(id -u)" -eq 0 ] || { echo "SKIP: needs root (the tests' own dockerd)"; exit 77; }
  engine_up || { echo "SKIP: the tests' dockerd is not running (deploy_docker_engine)"; exit 77; }
  dk image inspect "$SF_IMAGE" >/dev/null 2>&1 \
    || fail "the engine runs but has no $SF_IMAGE (see deploy_docker_engine)"
}

engine_stop() {
  local pid i dpid
  pid="$(cat "$SF_ENGINE_RUN/dockerd.pid" 2>/dev/null)" || return 0
  dpid="$pid"
  # Containers first (the daemon would stop them too, with the default 10 s each).
  if engine_up; then
    local ids; ids="$(dk ps -q)"
    # shellcheck disable=SC2086
    [ -z "$ids" ] || dk kill $ids >/dev/null 2>&1 || true
  fi
  kill -TERM "$pid" 2>/dev/null || true
  for i in $(seq 1 40); do kill -0 "$pid" 2>/dev/null || break; sleep 0.5; done
  kill -KILL "$pid" 2>/dev/null || true
  # dockerd's own containerd (its pid file is under our exec root) ends with it; a left one is ours.
  pid="$(cat "$SF_ENGINE_RUN/exec/containerd/containerd.pid" 2>/dev/null)" || pid=""
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid" 2>/dev/null || true
    for i in $(seq 1 20); do kill -0 "$pid" 2>/dev/null || break; sleep 0.5; done
  fi
  # Mounts under the exec root (netns files, overlay mounts) go with the daemon; make sure.
  local m
  for m in $(grep -oE " ($SF_ENGINE_RUN|$SF_ENGINE_STATE/data)[^ ]*" /proc/mounts | sort -r || true); do
    umount -l "$m" 2>/dev/null || true
  done
  rm -rf "$SF_ENGINE_RUN"
  ! kill -0 "$dpid" 2>/dev/null || { echo "dockerd $dpid still runs"; return 1; }
}
