#!/usr/bin/env bash
# DDS Security cost benchmark (issue 21, docs/security.md): start-up time and CPU per agent of a
# realtime swarm at 50 Hz, secured vs not, per vendor and swarm size. A benchmark, not a test:
# prints one row per run and always exits 0 once the runs are done (2 for bad usage).
#   scripts/bench-security.sh [--agents "9 30 60"] [--vendors "cyclonedds fastdds"]
#                             [--duration S] [--out DIR] [--domain D]
# Start-up: the supervisor's "N agents announced after T s" (it waits, at most 30 s, until every
# agent announced itself and sees every other one: every pair discovered and, secured, every
# pairwise authentication handshake done). CPU: mean over the agents of cpu_run_s / wall_run_s
# (their counters files: CPU time of the process from its first step on, over the wall time).
# Run it alone on the machine (/work/tools/exclusive or an otherwise idle host).
set -euo pipefail
cd "$(dirname "$0")/.."
agents="9 30 60" vendors="cyclonedds fastdds" duration=15 out=build/bench-security domain=160
while [ $# -gt 0 ]; do
  case "$1" in
    --agents) agents="$2"; shift 2 ;;
    --vendors) vendors="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    -h|--help) sed -n 2,12p "$0"; exit 0 ;;
    *) echo "bench-security.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
swarm=build/bin/swarm
[ -x "$swarm" ] || { echo "bench-security.sh: build first ($swarm missing)" >&2; exit 2; }
max=0; for n in $agents; do [ "$n" -gt "$max" ] && max=$n; done
mkdir -p "$out"
keys="$out/keys"
rm -rf "$keys"
"$swarm" keys "$keys" --agents "$max" >/dev/null
printf '%-11s %4s %-8s %10s %12s %12s %8s\n' vendor N security startup_s cpu_per_agent late_steps exit
for vendor in $vendors; do
  for n in $agents; do
    for sec in off on; do
      run="$out/$vendor-n$n-$sec"
      rm -rf "$run"
      args=(launch scenarios/paper_table2_pointmass.yaml --agents "$n" --dds "$vendor"
            --duration "$duration" --domain "$domain" --seed 1 --out "$run" --no-progress
            --no-record)
      [ "$sec" = on ] && args+=(--security "$keys")
      set +e
      # Bounded: a secured 60-agent Cyclone launcher once hung at exit (docs/security.md).
      timeout -k 10 $((duration + 150)) "$swarm" "${args[@]}" >"$out/$vendor-n$n-$sec.log" 2>&1
      rc=$?
      set -e
      /usr/bin/python3 - "$run" "$n" "$vendor" "$sec" "$rc" <<'EOF'
import json, os, re, sys
run, n, vendor, sec, rc = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5]
startup = "-"
try:
    with open(os.path.join(run, "supervisor.log")) as f:
        for line in f:
            m = re.search(r"(\d+) agents announced after ([0-9.]+) s", line)
            if m:
                startup = f"{float(m.group(2)):.2f}" + ("" if int(m.group(1)) == n else
                                                         f" ({m.group(1)}/{n})")
except OSError:
    pass
cpu, late, k = 0.0, 0, 0
for i in range(n):
    try:
        with open(os.path.join(run, f"agent_{i}.counters.json")) as f:
            c = json.load(f)
    except (OSError, ValueError):
        continue
    p = c["timing"]["process"]
    if p.get("wall_run_s", 0) > 0:
        cpu += p["cpu_run_s"] / p["wall_run_s"]
        k += 1
    late += c.get("late_steps", 0)
cpu_s = f"{100 * cpu / k:.1f} %" if k else "-"
print(f"{vendor:<11} {n:>4} {sec:<8} {startup:>10} {cpu_s:>12} {late:>12} {rc:>8}", flush=True)
EOF
    done
  done
done
