#!/usr/bin/env bash
# Runs clang-tidy (the checks of .clang-tidy) over every project C++ source in the build's
# compile_commands.json: generated DDS code and tests are left out. Fails, listing the
# findings, if any check fires. Usage: scripts/check-tidy.sh [BUILD_DIR] [CLANG_TIDY]
# (the test lint.clang_tidy of the default test command).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
tidy="${2:-clang-tidy}"
jobs="${SWARM_TIDY_JOBS:-$(nproc)}"
[ -f "$build/compile_commands.json" ] || {
  echo "check-tidy: $build/compile_commands.json missing (configure with the default preset)" >&2
  exit 2
}
mapfile -t files < <(git ls-files 'agent/*.cpp' 'app/*.cpp' 'common/*.cpp' 'guidance/*.cpp' \
  'launch/*.cpp' 'mw/*.cpp' 'plant/*.cpp' 'qos/*.cpp' 'recorder/*.cpp' 'sim/*.cpp' \
  'supervisor/*.cpp' 'sweep/*.cpp')
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# -quiet: only findings. xargs runs `jobs` clang-tidy processes at a time; any finding fails.
rc=0
printf '%s\n' "${files[@]}" |
  xargs -P "$jobs" -n 4 "$tidy" -p "$build" --quiet >"$log" 2>&1 || rc=$?
if [ "$rc" -ne 0 ]; then
  grep -E 'error:|warning:' "$log" | sort -u | head -100
  echo "check-tidy: clang-tidy found the above in ${#files[@]} files (rc $rc)"
  exit 1
fi
echo "clang-tidy clean: ${#files[@]} files"
