#!/usr/bin/env bash
# The test command: install what is missing, build, run unit + integration tests (not `slow`).
# Usage: scripts/test.sh [extra ctest arguments, e.g. -L unit or -R guidance]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh default
# Every test runs once and a failure fails the command: no rerun (issue 16; the flaky tests were
# fixed at their cause, docs/robustness.md "Flaky tests fixed at their cause"). The names of the
# failed tests are printed at the end; build/Testing/Temporary/LastTestsFailed.log keeps them.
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
if [ "$rc" -ne 0 ]; then
  failed=build/Testing/Temporary/LastTestsFailed.log
  [ -s "$failed" ] && echo "test.sh: $(wc -l <"$failed") test(s) failed:" $(cut -d: -f2 "$failed")
  exit "$rc"
fi
asan "$@"
