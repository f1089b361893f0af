#!/usr/bin/env bash
# In-process engine throughput in one run (issue 15): build/bin/swarm_engine_bench, optionally an
# older build of it (--baseline BIN: the numbers "before"; or --baseline-simd avx2|scalar: the
# same binary with the repulsion kernel capped to that form, same bits), and the numpy + scipy cKDTree
# reference (bench/numpy_step.py) on the same swarm. Prints a Markdown table of agent-steps per
# second (wall clock) for N = 10, 100, 1000, 10000 (all-to-all up to 1000).
#
#   scripts/bench-engine.sh [--baseline BIN | --baseline-simd FORM] [--min-time S]
#                           [--numpy-seconds S] [--out DIR]
#
# Run it alone on the machine (/work/tools/exclusive on the development machine).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bench="${SWARM_ENGINE_BENCH:-$here/build/bin/swarm_engine_bench}"
baseline=""
baseline_simd=""
min_time=1
numpy_seconds=3
out="${TMPDIR:-/tmp}/swarm-bench-engine"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --baseline) baseline="$2"; shift 2 ;;
    --baseline-simd) baseline_simd="$2"; baseline="$bench"; shift 2 ;;
    --min-time) min_time="$2"; shift 2 ;;
    --numpy-seconds) numpy_seconds="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench-engine.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
[[ -x "$bench" ]] || { echo "bench-engine.sh: $bench not built (scripts/build.sh)" >&2; exit 2; }
[[ -z "$baseline" || -x "$baseline" ]] || { echo "bench-engine.sh: --baseline $baseline is not an executable" >&2; exit 2; }
mkdir -p "$out"
py=/usr/bin/python3
echo "# engine benchmark, $(date -u +%FT%TZ), $(nproc) cores, load before: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
if [[ -n "$baseline" ]]; then
  if [[ -n "$baseline_simd" ]]; then
    SWARM_REPULSION_SIMD="$baseline_simd" "$baseline" --benchmark_min_time="$min_time" \
      --benchmark_format=json >"$out/baseline.json"
  else
    "$baseline" --benchmark_min_time="$min_time" --benchmark_format=json >"$out/baseline.json"
  fi
fi
"$bench" --benchmark_min_time="$min_time" --benchmark_format=json >"$out/engine.json"
"$py" "$here/bench/numpy_step.py" --seconds "$numpy_seconds" >"$out/numpy.txt"
echo "# load after: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
"$py" - "$out" "$([[ -n "$baseline" ]] && echo 1 || echo 0)" <<'EOF'
import json, sys
out, has_base = sys.argv[1], sys.argv[2] == "1"
def rates(path):
    r = {}
    for b in json.load(open(path))["benchmarks"]:
        name, n = b["name"].split("/")[0], int(b["name"].split("/")[1].split("/")[0])
        r[(name, n)] = b["agent_steps_per_s"]
    return r
new = rates(f"{out}/engine.json")
old = rates(f"{out}/baseline.json") if has_base else {}
py = {}
for line in open(f"{out}/numpy.txt"):
    if line.startswith("{"):
        d = json.loads(line)
        py[d["n"]] = d
def f(x):
    if x is None: return "-"
    return f"{x / 1e6:.2f} M" if x >= 1e6 else f"{x / 1e3:.0f} k"
def ratio(a, b):
    return "-" if a is None or b is None or b == 0 else f"{a / b:.1f}x"
print("| N | before: kd-tree | before: cell list, 1 thread | before: cell list, 2 threads | cell list, 1 thread | cell list, 2 threads | kd-tree | numpy + cKDTree | new (2 threads) / numpy | before: all-to-all | before: all-to-all, 2 threads | all-to-all, 1 thread | all-to-all, 2 threads | numpy, all pairs | new (2 threads) / numpy |")
print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for n in (10, 100, 1000, 10000):
    p = py.get(n, {})
    t, d = p.get("ckdtree_agent_steps_per_s"), p.get("dense_agent_steps_per_s")
    c2 = new.get(("BM_StepCells2Threads", n))
    a2 = new.get(("BM_StepAllToAll2Threads", n))
    print(f"| {n} | {f(old.get(('BM_StepKdTree', n)))} | {f(old.get(('BM_StepCells', n)))} | "
          f"{f(old.get(('BM_StepCells2Threads', n)))} | {f(new.get(('BM_StepCells', n)))} | {f(c2)} | "
          f"{f(new.get(('BM_StepKdTree', n)))} | {f(t)} | {ratio(c2, t)} | {f(old.get(('BM_StepAllToAll', n)))} | "
          f"{f(old.get(('BM_StepAllToAll2Threads', n)))} | {f(new.get(('BM_StepAllToAll', n)))} | {f(a2)} | {f(d)} | {ratio(a2, d)} |")
EOF
