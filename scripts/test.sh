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
# Then, for the full command only (no ctest arguments), the pure libraries' unit tests once
# more under ASan + UBSan (label `pure`: guidance, plant, link model, common, recorder, and the
# codec / airframe / recording fuzz corpora; preset debug-asan, build-asan/, only those binaries:
# the DDS-linked unit tests would double the cost; docs/robustness.md). A sanitizer report
# fails the command. SWARM_TEST_ASAN=0 leaves it out.
asan() {
  [ $# -eq 0 ] && [ "${SWARM_TEST_ASAN:-1}" != 0 ] || return 0
  echo "test.sh: the pure libraries' unit tests under ASan + UBSan (build-asan/)"
  cmake --preset debug-asan >/dev/null
  cmake --build build-asan -j "${SWARM_JOBS:-$(nproc)}" --target swarm_pure_unit_tests
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1 \
    ctest --test-dir build-asan -L pure -j "${SWARM_TEST_JOBS:-2}" --output-on-failure
}
set +e
ctest --preset default -j "${SWARM_TEST_JOBS:-2}" "$@"
rc=$?
set -e
[ "$rc" -eq 0 ] && { asan "$@"; exit 0; }
failed=build/Testing/Temporary/LastTestsFailed.log
[ -s "$failed" ] || exit "$rc"  # no list of failed tests: not a test failure (bad arguments)
first=$(cut -d: -f2 "$failed" | sort)
echo "test.sh: $(echo "$first" | wc -l) test(s) failed; running them once more:" $first
ctest --test-dir build --rerun-failed --output-on-failure
{ echo "# $(date -u +%FT%TZ) failed once, passed on the rerun"; echo "$first"; } >> build/Testing/flaky.txt
echo "test.sh: FLAKY (failed, then passed on the rerun; recorded in build/Testing/flaky.txt):" $first
asan "$@"
