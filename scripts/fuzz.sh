#!/usr/bin/env bash
# Long libFuzzer runs of every fuzz target (tests/fuzz, docs/robustness.md) under ASan + UBSan.
#
#   scripts/fuzz.sh [--runs N | --time S] [--jobs J] [TARGET...]
#
# Builds the `fuzz` preset (clang-14, build-fuzz/), then runs each target (default: all of
# codec scenario sweep airframe recording) for N executions (default 10000000) or S seconds,
# with its seed corpus tests/fuzz/<target>/ and a growing corpus build-fuzz/corpus/<target>/.
# Prints one line per target: executions, exec/s, corpus size, and whether it found anything.
# A crash, a sanitizer report, a leak or a timeout (10 s per input) stops that target with
# exit != 0; the input is left in build-fuzz/artifacts/<target>/ (add it to tests/fuzz/<target>/
# once fixed: the default build replays every corpus file as a unit test).
set -euo pipefail
cd "$(dirname "$0")/.."
runs=10000000
max_time=0
jobs=1
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --time) max_time="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -eq 0 ] && targets=(codec scenario sweep airframe recording)
command -v clang++-14 >/dev/null || { echo "fuzz.sh: clang++-14 missing (scripts/setup.sh)"; exit 2; }
cmake --preset fuzz >/dev/null
cmake --build build-fuzz -j "${SWARM_JOBS:-$(nproc)}" $(printf -- '--target fuzz_%s ' "${targets[@]}")

declare -A max_len=([codec]=512 [scenario]=8192 [sweep]=4096 [airframe]=8192 [recording]=65536)
status=0
for t in "${targets[@]}"; do
  corpus="build-fuzz/corpus/$t"
  art="build-fuzz/artifacts/$t"
  mkdir -p "$corpus" "$art"
  log="build-fuzz/fuzz_$t.log"
  limit=(-runs="$runs")
  [ "$max_time" != 0 ] && limit=(-max_total_time="$max_time")
  par=()
  [ "$jobs" -gt 1 ] && par=(-jobs="$jobs" -workers="$jobs")
  start=$(date +%s)
  set +e
  "build-fuzz/bin/fuzz_$t" "${limit[@]}" -max_len="${max_len[$t]}" -timeout=10 \
      -rss_limit_mb=2048 -print_final_stats=1 "${par[@]}" \
      -artifact_prefix="$art/" "$corpus" "tests/fuzz/$t" >"$log" 2>&1
  rc=$?
  set -e
  secs=$(( $(date +%s) - start ))
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | awk '{s+=$2} END {print s+0}')
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | awk '{s+=$2} END {print s+0}')
  files=$(find "$corpus" -type f | wc -l)
  found=$(find "$art" -type f | wc -l)
  printf '%-10s exit %d  %12s execs  %8s exec/s  %6s s  corpus %5s files  artifacts %s\n' \
    "$t" "$rc" "$execs" "$rate" "$secs" "$files" "$found"
  [ "$rc" -ne 0 ] && { status=1; tail -n 40 "$log"; }
done
exit $status
