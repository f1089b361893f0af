#!/usr/bin/env bash
# Per-agent cost of a realtime swarm (issue 14): CPU and wake-ups per second of each agent
# process, and per thread of one agent, measured from /proc over a window while the swarm
# steps. A measurement, not a test: it prints numbers and exits 0 once the run is done.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

usage() {
  cat <<'EOF'
Usage: scripts/agent-cost.sh [OPTIONS]

Runs one `swarm launch SCENARIO --agents N --dds VENDOR --no-record` (loopback) and, once
agent 0 has received the run's epoch and the run has stepped for --settle seconds, samples
/proc of every agent process over --window seconds:
  - CPU (utime + stime) per agent in % of one core, mean and max over the agents,
  - wake-ups per second (voluntary context switches, all threads), mean and max,
  - preemptions per second (involuntary context switches),
  - for agent 0 (--probe ID): the same per thread (thread name from /proc/PID/task/TID/comm).
With --idle it runs N `idle_participant` processes instead (a participant with no states at
all, or with --endpoints the agent's state/beacon writer and reader but nothing written): the
per-process floor of a DDS participant.

Options:
  --dds VENDOR       cyclonedds | fastdds [default: cyclonedds]
  --agents N         [default: 30]
  --interest MODE    on | off [default: on]
  --scenario FILE    [default: scenarios/large_sphere.yaml]
  --set FIELD=VALUE  scenario override (repeatable)
  --agent-arg ARG    extra agent argument (repeatable)
  --duration S       run duration [default: 40]
  --settle S         seconds after the epoch before sampling [default: 8]
  --window S         sampling window [default: 10]
  --domain D         DDS domain [default: 180]
  --probe ID         agent whose threads are listed [default: 0]
  --idle             idle participants instead of a swarm (--endpoints: with endpoints)
  --endpoints        (with --idle) create the state and beacon writer + reader
  --config-dir DIR   SWARM_DDS_CONFIG_DIR for the run (vendor XML files to try)
  --out DIR          [default: build/agent-cost]
  --swarm PATH       [default: build/bin/swarm]
EOF
}

dds=cyclonedds; n=30; interest=on; scenario=scenarios/large_sphere.yaml; duration=40; settle=8
window=10; domain=180; probe=0; idle=0; endpoints=0; config_dir=""; out=build/agent-cost
swarm=build/bin/swarm
set_args=(); agent_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --dds) dds="$2"; shift 2 ;;
    --agents) n="$2"; shift 2 ;;
    --interest) interest="$2"; shift 2 ;;
    --scenario) scenario="$2"; shift 2 ;;
    --set) set_args+=(--set "$2"); shift 2 ;;
    --agent-arg) agent_args+=("--agent-arg=$2"); shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --settle) settle="$2"; shift 2 ;;
    --window) window="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --probe) probe="$2"; shift 2 ;;
    --idle) idle=1; shift ;;
    --endpoints) endpoints=1; shift ;;
    --config-dir) config_dir="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --swarm) swarm="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "agent-cost: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
case "$dds" in cyclonedds|fastdds) ;; *) echo "agent-cost: --dds: unknown vendor $dds" >&2; exit 2 ;; esac
[[ "$n" =~ ^[0-9]+$ && "$n" -ge 1 ]] || { echo "agent-cost: --agents $n: a count >= 1" >&2; exit 2; }
[ -n "$config_dir" ] && export SWARM_DDS_CONFIG_DIR="$config_dir"
rm -rf "$out"; mkdir -p "$out"
bindir=$(dirname "$swarm")

pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap cleanup EXIT

if [ "$idle" = 1 ]; then
  [ -x "$bindir/idle_participant" ] || { echo "agent-cost: $bindir/idle_participant not built" >&2; exit 2; }
  ep=(); [ "$endpoints" = 1 ] && ep=(--endpoints)
  for ((i = 0; i < n; i++)); do
    "$bindir/idle_participant" --dds "$dds" --domain "$domain" --seconds $((settle + window + 5)) \
        "${ep[@]}" > "$out/idle_$i.log" 2>&1 &
    pids+=($!)
  done
  sleep "$settle"
  agents=("${pids[@]}")
  probe_pid=${pids[$probe]}
else
  "$swarm" launch "$scenario" --agents "$n" --dds "$dds" --out "$out/run" --domain "$domain" \
      --duration "$duration" --seed 1 --no-progress --no-record --log-level info \
      --interest "$interest" "${set_args[@]}" "${agent_args[@]}" > "$out/launch.log" 2>&1 &
  launch=$!
  pids+=("$launch")
  t0=$(date +%s.%N)
  # Wait for agent probe's epoch (its log says "epoch received").
  while ! grep -q "epoch received" "$out/run/agent_$probe.log" 2>/dev/null; do
    kill -0 "$launch" 2>/dev/null || { echo "agent-cost: launch ended before the epoch" >&2; exit 1; }
    sleep 0.5
  done
  t_epoch=$(date +%s.%N)
  echo "epoch after $(awk -v a="$t0" -v b="$t_epoch" 'BEGIN{printf "%.1f", b-a}') s"
  sleep "$settle"
  agents=()
  for c in $(ps --ppid "$launch" -o pid= ); do
    if tr '\0' ' ' < "/proc/$c/cmdline" 2>/dev/null | grep -q " agent "; then agents+=("$c"); fi
  done
  probe_pid=""
  for c in "${agents[@]}"; do
    if tr '\0' ' ' < "/proc/$c/cmdline" | grep -q -- "--id $probe "; then probe_pid=$c; fi
  done
fi
[ -n "$probe_pid" ] || { echo "agent-cost: probe agent not found" >&2; exit 1; }

snap() {  # FILE: pid tid comm utime+stime(ticks) vcsw ivcsw for every agent thread
  /usr/bin/python3 - "$1" "${agents[@]}" <<'PY'
import os, sys
with open(sys.argv[1], "w") as out:
    for p in sys.argv[2:]:
        try:
            tids = os.listdir(f"/proc/{p}/task")
        except OSError:
            continue
        for t in tids:
            d = f"/proc/{p}/task/{t}"
            try:
                comm = open(d + "/comm").read().strip().replace(" ", "_")
                st = open(d + "/stat").read().rsplit(")", 1)[1].split()
                v = iv = 0
                for line in open(d + "/status"):
                    if line.startswith("voluntary_ctxt_switches"): v = int(line.split()[1])
                    if line.startswith("nonvoluntary_ctxt_switches"): iv = int(line.split()[1])
            except OSError:
                continue
            out.write(f"{p} {t} {comm} {int(st[11]) + int(st[12])} {v} {iv}\n")
PY
}
snap "$out/before.txt"; w0=$(date +%s.%N)
sleep "$window"
snap "$out/after.txt"; w1=$(date +%s.%N)
uptime > "$out/uptime.txt"
/usr/bin/python3 - "$out" "$w0" "$w1" "$probe_pid" "$(getconf CLK_TCK)" "$dds" "$n" "$interest" "$idle" "$endpoints" <<'PY'
import json, os, sys
out, w0, w1, probe, hz, dds, n, interest, idle, endpoints = sys.argv[1:]
w = float(w1) - float(w0); hz = float(hz)
def load(f):
    d = {}
    for line in open(os.path.join(out, f)):
        p, tid, comm, st, v, iv = line.split()
        d[(p, tid)] = (comm, int(st), int(v), int(iv))
    return d
a, b = load("before.txt"), load("after.txt")
per_proc, threads = {}, []
for k, (comm, st, v, iv) in b.items():
    if k not in a: continue
    _, st0, v0, iv0 = a[k]
    cpu, vw, ivw = (st - st0) / hz / w, (v - v0) / w, (iv - iv0) / w
    pp = per_proc.setdefault(k[0], [0.0, 0.0, 0.0, 0])
    pp[0] += cpu; pp[1] += vw; pp[2] += ivw; pp[3] += 1
    if k[0] == probe: threads.append((comm, cpu, vw, ivw))
cpu = [x[0] for x in per_proc.values()]; wk = [x[1] for x in per_proc.values()]
iv = [x[2] for x in per_proc.values()]; th = [x[3] for x in per_proc.values()]
r = {"vendor": dds, "n": int(n), "interest": interest, "idle": idle == "1",
     "endpoints": endpoints == "1", "window_s": w, "processes": len(per_proc),
     "cpu_mean": sum(cpu) / len(cpu), "cpu_max": max(cpu), "cpu_total": sum(cpu),
     "wakeups_mean": sum(wk) / len(wk), "wakeups_max": max(wk),
     "preemptions_mean": sum(iv) / len(iv), "threads_mean": sum(th) / len(th),
     "probe_threads": sorted(threads, key=lambda t: -t[2]),
     "uptime": open(os.path.join(out, "uptime.txt")).read().strip()}
json.dump(r, open(os.path.join(out, "cost.json"), "w"), indent=1)
kind = ("idle participants" + (" with endpoints" if r["endpoints"] else "")) if r["idle"] \
    else f"agents, interest {interest}"
print(f"{dds}, {n} {kind}: {len(per_proc)} processes sampled over {w:.1f} s")
print(f"  CPU per process: mean {100*r['cpu_mean']:.2f} %, max {100*r['cpu_max']:.2f} % "
      f"(all: {100*r['cpu_total']:.0f} % of one core)")
print(f"  wake-ups per process-s: mean {r['wakeups_mean']:.0f}, max {r['wakeups_max']:.0f}; "
      f"preemptions {r['preemptions_mean']:.0f}; threads {r['threads_mean']:.1f}")
print(f"  threads of the probe ({probe}): name, CPU %, wake-ups/s, preemptions/s")
for comm, c, vw, ivw in r["probe_threads"]:
    print(f"    {comm:16s} {100*c:6.2f} {vw:7.1f} {ivw:6.1f}")
print(f"  {r['uptime']}")
PY
