#!/usr/bin/env bash
# The test command: install what is missing, build, run unit + integration tests (not `slow`).
# Usage: scripts/test.sh [extra ctest arguments, e.g. -L unit or -R guidance]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh default
# Realtime DDS tests depend on OS scheduling (dds.converge_cyclonedds and dds.late each failed
# once in three full runs, issue notes). So the tests run once; the ones that failed run once
# more, and are named as FLAKY (build/Testing/flaky.txt) when they pass then: a retry is never
# silent. A test that fails twice fails the command.
set +e
ctest --preset default -j "${SWARM_TEST_JOBS:-2}" "$@"
rc=$?
set -e
[ "$rc" -eq 0 ] && exit 0
failed=build/Testing/Temporary/LastTestsFailed.log
[ -s "$failed" ] || exit "$rc"  # no list of failed tests: not a test failure (bad arguments)
first=$(cut -d: -f2 "$failed" | sort)
echo "test.sh: $(echo "$first" | wc -l) test(s) failed; running them once more:" $first
ctest --test-dir build --rerun-failed --output-on-failure
{ echo "# $(date -u +%FT%TZ) failed once, passed on the rerun"; echo "$first"; } >> build/Testing/flaky.txt
echo "test.sh: FLAKY (failed, then passed on the rerun; recorded in build/Testing/flaky.txt):" $first
