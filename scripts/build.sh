#!/usr/bin/env bash
# Configure and build with the given CMake preset (default: "default" -> build/).
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-default}"
jobs="${SWARM_JOBS:-$(nproc)}"
if [ ! -f "build/CMakeCache.txt" ] || [ "$preset" != "default" ]; then
  cmake --preset "$preset" >/dev/null
fi
cmake --build --preset "$preset" -j "$jobs"
