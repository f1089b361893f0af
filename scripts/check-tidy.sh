#!/usr/bin/env bash
# Runs clang-tidy (the checks of .clang-tidy) over the project's own C++ sources (every .cpp of
# the component folders; tests, benchmarks and generated DDS code are left out) with the build's
# compile_commands.json. Fails, listing the findings, if any check fires. Two clang-tidy
# processes at a time by default (SWARM_TIDY_JOBS), which is what CI's 2 cores afford.
# Usage: scripts/check-tidy.sh [BUILD_DIR] [CLANG_TIDY]   (the test lint.clang_tidy, part of the
# default test command; it needs a built tree: the sources include generated IDL headers).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
tidy="${2:-clang-tidy}"
jobs="${SWARM_TIDY_JOBS:-2}"
[ -f "$build/compile_commands.json" ] || {
  echo "check-tidy: $build/compile_commands.json missing (configure with the default preset:" \
    "cmake --preset default, then build)" >&2
  exit 2
}
mapfile -t files < <(git ls-files 'agent/*.cpp' 'app/*.cpp' 'common/*.cpp' 'guidance/*.cpp' \
  'launch/*.cpp' 'mw/*.cpp' 'plant/*.cpp' 'qos/*.cpp' 'recorder/*.cpp' 'security/*.cpp' \
  'sim/*.cpp' 'supervisor/*.cpp' 'sweep/*.cpp' 'viewer/*.cpp')
# A source that is not in the compile database would be checked without its flags: refuse.
for f in "${files[@]}"; do
  grep -q "\"file\": \"[^\"]*/$f\"" "$build/compile_commands.json" || {
    echo "check-tidy: $f is not in $build/compile_commands.json (reconfigure the build)" >&2
    exit 2
  }
done
log=$(mktemp)
trap 'rm -f "$log"' EXIT
start=$(date +%s)
# -quiet: only findings. xargs runs `jobs` clang-tidy processes at a time; any finding fails.
rc=0
printf '%s\n' "${files[@]}" |
  xargs -P "$jobs" -n 2 "$tidy" -p "$build" --quiet >"$log" 2>&1 || rc=$?
took=$(($(date +%s) - start))
if [ "$rc" -ne 0 ]; then
  grep -E 'error:|warning:' "$log" | sort -u | head -100
  echo "check-tidy: clang-tidy found the above in ${#files[@]} files (rc $rc, ${took} s)"
  exit 1
fi
echo "clang-tidy clean: ${#files[@]} files in ${took} s (${jobs} at a time)"
