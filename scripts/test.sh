#!/usr/bin/env bash
# The test command: install what is missing, build, run unit + integration tests (not `slow`).
# Usage: scripts/test.sh [extra ctest arguments, e.g. -L unit or -R guidance]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh default
ctest --preset default -j "${SWARM_TEST_JOBS:-2}" "$@"
