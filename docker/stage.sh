#!/usr/bin/env bash
# Lay out what the runtime image holds, from a build's binaries: both images are made from this
# layout, so they carry the same files, entrypoint and runtime packages:
#   docker/Dockerfile           (full build): its build stage runs `docker/stage.sh build/bin /stage`
#   docker/Dockerfile.prebuilt  (the tests' image from the binaries the test command already
#                               built): the context is a directory this script filled
# Usage: docker/stage.sh BIN_DIR DEST_DIR
# DEST_DIR gets: bin/ (swarm, stripped, and fast-discovery-server), share/scenarios,
# share/qos/*.xml, runtime-packages.txt (the packages owning the binaries' shared libraries) and
# the scripts the runtime stage copies (entrypoint.sh, dds-netconfig.sh, runtime-install.sh).
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 BIN_DIR DEST_DIR" >&2; exit 2; }
src="$(cd "$(dirname "$0")/.." && pwd)" bin="$1" dest="$2"
[ -x "$bin/swarm" ] || { echo "stage: no swarm executable in '$bin' (build first)" >&2; exit 2; }
fds="$(command -v fast-discovery-server)" \
  || { echo "stage: fast-discovery-server not found (package fastdds-tools)" >&2; exit 2; }
mkdir -p "$dest/bin" "$dest/share/qos"
# Debug info is for the build tree; the image needs the code (strip keeps the symbols table).
strip --strip-debug -o "$dest/bin/swarm" "$bin/swarm"
cp "$fds" "$dest/bin/"
rm -rf "$dest/share/scenarios"
cp -r "$src/scenarios" "$dest/share/scenarios"
cp "$src"/qos/*.xml "$dest/share/qos/"
cp "$src/docker/entrypoint.sh" "$src/scripts/dds-netconfig.sh" "$src/docker/runtime-install.sh" \
   "$dest/"
"$src/docker/runtime-packages.sh" "$dest/bin/swarm" "$dest/bin/fast-discovery-server" \
  >"$dest/runtime-packages.txt"
