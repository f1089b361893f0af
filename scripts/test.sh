#!/usr/bin/env bash
# The test command: install what is missing, build, run unit + integration tests (not `slow`).
# Usage: scripts/test.sh [extra ctest arguments, e.g. -L unit or -R guidance]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh default
# Realtime DDS tests depend on OS scheduling; a test that fails is retried once (see the issue
# notes: dds.converge_cyclonedds and dds.late each failed once in three full runs).
ctest --preset default -j "${SWARM_TEST_JOBS:-2}" --repeat until-pass:2 "$@"
