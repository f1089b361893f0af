#!/usr/bin/env bash
# MCAP export throughput on a recording of 1e6 messages (docs/benchmarks.md), and the official
# @mcap/core reader's check of that file (tools/node/mcap-check.mjs: records, CRCs, counts,
# schemas, seek). Prints the bench's JSON lines (with and without the 3D scene) and the check's.
#   scripts/bench-mcap.sh [--messages N] [--build DIR] [--work DIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
n=1000000
build="$here/build"
work=""
while [ $# -gt 0 ]; do
  case "$1" in
    --messages) n="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    -h|--help) sed -n 2,5p "$0"; exit 0 ;;
    *) echo "bench-mcap.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
bench="$build/bin/mcap_bench"
[ -x "$bench" ] || { echo "bench-mcap.sh: $bench not built (scripts/build.sh)" >&2; exit 2; }
[ -d "$here/tools/node/node_modules/@mcap/core" ] ||
  { echo "bench-mcap.sh: tools/node/node_modules missing: run scripts/setup.sh" >&2; exit 2; }
if [ -z "$work" ]; then work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT; fi
mkdir -p "$work"
"$bench" --messages "$n" --no-scene --keep-recording "$work/bench.swrec" --out "$work/bench.mcap"
"$bench" --messages "$n" --out "$work/bench-scene.mcap"
"$build/bin/swarm" info "$work/bench.swrec" --json > "$work/info.json"
node "$here/tools/node/mcap-check.mjs" "$work/bench.mcap" --info "$work/info.json"
rm -f "$work"/bench.swrec* "$work"/bench.mcap "$work"/bench-scene.mcap  # ~1 GB
