#!/usr/bin/env bash
# DDS scaling benchmark (issue 4): the largest swarm of realtime agent processes that holds
# 50 Hz on this machine, per vendor, and ddsperf's latency on the same machine for comparison.
# A benchmark, not a test: it prints numbers and a PASS/FAIL per swarm size against the
# criteria, and always exits 0 once the runs are done (non-zero only for bad usage).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

usage() {
  cat <<'EOF'
Usage: scripts/bench-dds.sh [OPTIONS]

For each vendor and each swarm size N (increasing), runs one
  swarm launch SCENARIO --agents N --dds VENDOR --duration S (loopback only, recorded)
and reads the agents' counters files (OUT/<vendor>/n<N>/agent_<id>.counters.json). A size
PASSES when every agent
  - delivered >= 99 % of its states (one per step, state time > 0) to a subscriber that keeps
    them all (the run's recorder (`swarm record`), KEEP_LAST 64 per agent, counted from the first
    state it got of that agent; the agents' own readers are KEEP_LAST 1, so a sample replaced
    by the next one before the 50 Hz take is superseded, not lost: that fraction is shown as
    "taken by peers"),
  - had an entry for >= 99 % of (peer, step) pairs in its peer table (table coverage),
  - has p99 state age at use (t_k - state time of each table entry, every step) < 50 ms,
  - computed < 1 % of its steps late (more than one period behind the clock),
  - and every process exited 0.
N stops increasing for a vendor after --max-fail consecutive failed sizes (consecutive, so
that one size failing in a load spike of the shared machine does not end the sweep). Then
ddsperf (Cyclone's tool) measures ping-pong round trips on loopback at 50 Hz and free-running
with a ~140-byte payload.

Options:
  --vendors LIST       vendors, space or comma separated: cyclonedds fastdds fastdds-shm
                       (fastdds-shm: agents use qos/fastdds_shm_loopback.xml)
                       [default: "cyclonedds fastdds"]
  --agents LIST        swarm sizes [default: "5 10 15 20 25 30 40 50 60"]
  --duration S         simulated (= wall) seconds per run [default: 20]
  --scenario FILE      [default: scenarios/paper_table2_pointmass.yaml]
  --out DIR            output directory [default: build/bench-dds]
  --domain-base D      DDS domains D (cyclonedds), D+1 (fastdds), D+2 (fastdds-shm),
                       D+3 (ddsperf), D+4..D+6 (the same vendors with interest management)
                       [default: 100]
  --max-fail K         consecutive failed sizes per vendor before stopping [default: 2]
  --ddsperf-duration S seconds per ddsperf measurement, 0 = skip [default: 15]
  --swarm PATH         the swarm executable [default: build/bin/swarm]
  --agent-arg ARG      extra argument for every agent, e.g. --agent-arg=--stagger-slots=1
                       (repeatable)
  --set FIELD=VALUE    scenario override for every run (repeatable), e.g.
                       --set network.sensing_radius=10
  --interest MODE      off | on | both: interest management (`swarm launch --interest`): each
                       agent receives full-rate states only from agents within
                       sensing_radius + margin; with `both`, every size runs all-to-all and
                       interest-managed back to back (results labelled VENDOR+im; coverage
                       and delivery to peers are then counted over the peers each agent
                       wanted) [default: off]
  --net MODE           loopback: the default network settings (qos/*_loopback.xml: unicast
                       on 127.0.0.1, as every run of the swarm by default) |
                       multicast-netns: every run (and ddsperf) inside a network namespace this
                       script creates and removes, whose loopback has multicast enabled, with
                       discovery and user data over multicast on it (Cyclone: AllowMulticast;
                       Fast DDS: scripts/dds-netconfig.sh --data-multicast 239.255.0.2): a
                       writer sends one datagram per sample instead of one per reader. Needs
                       root (ip netns). Traffic never leaves the namespace. [default: loopback]
  --dds-config-dir DIR vendor network files (cyclonedds_loopback.xml, fastdds_loopback.xml) for
                       every run instead of qos/ (SWARM_DDS_CONFIG_DIR), e.g. a directory from
                       docs/middleware.md "Large swarms"; with --net multicast-netns they replace
                       the generated multicast files [default: none]
  --report-only        do not run anything: re-analyse the runs in OUT, print the tables
  -h, --help           this text

Results: OUT/results.md (tables), OUT/results.json, one directory per run with the launch log,
`uptime` before and after, and the agents' counters. Keep the machine quiet while it runs.
EOF
}

vendors="cyclonedds fastdds"
agents="5 10 15 20 25 30 40 50 60"
duration=20
scenario=scenarios/paper_table2_pointmass.yaml
out=build/bench-dds
domain_base=100
max_fail=2
ddsperf_duration=15
swarm=build/bin/swarm
report_only=0
agent_args=()
set_args=()
interest=off
net=loopback
dds_config_dir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --vendors) vendors="${2//,/ }"; shift 2 ;;
    --agents) agents="${2//,/ }"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --scenario) scenario="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --domain-base) domain_base="$2"; shift 2 ;;
    --max-fail) max_fail="$2"; shift 2 ;;
    --ddsperf-duration) ddsperf_duration="$2"; shift 2 ;;
    --swarm) swarm="$2"; shift 2 ;;
    --report-only) report_only=1; shift ;;
    --net) net="$2"; shift 2 ;;
    --net=*) net="${1#--net=}"; shift ;;
    --dds-config-dir) dds_config_dir="$2"; shift 2 ;;
    --agent-arg) agent_args+=("--agent-arg=$2"); shift 2 ;;
    --set) set_args+=(--set "$2"); shift 2 ;;
    --set=*) set_args+=(--set "${1#--set=}"); shift ;;
    --interest) interest="$2"; shift 2 ;;
    --agent-arg=*) agent_args+=("--agent-arg=${1#--agent-arg=}"); shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "bench-dds: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
for v in $vendors; do
  case "$v" in cyclonedds|fastdds|fastdds-shm) ;;
    *) echo "bench-dds: --vendors: unknown vendor $v (cyclonedds fastdds fastdds-shm)" >&2; exit 2 ;;
  esac
done
case "$interest" in off) modes="off" ;; on) modes="on" ;; both) modes="off on" ;;
  *) echo "bench-dds: --interest: unknown mode '$interest' (off on both)" >&2; exit 2 ;;
esac
case "$net" in loopback|multicast-netns) ;;
  *) echo "bench-dds: --net: unknown mode '$net' (loopback multicast-netns)" >&2; exit 2 ;;
esac
if [ -n "$dds_config_dir" ]; then
  [ -d "$dds_config_dir" ] || { echo "bench-dds: --dds-config-dir $dds_config_dir: no such directory" >&2; exit 2; }
  dds_config_dir=$(cd "$dds_config_dir" && pwd)
  for f in cyclonedds_loopback.xml fastdds_loopback.xml; do
    [ -f "$dds_config_dir/$f" ] || { echo "bench-dds: --dds-config-dir: $dds_config_dir/$f is missing" >&2; exit 2; }
  done
  export SWARM_DDS_CONFIG_DIR="$dds_config_dir"
fi
for n in $agents; do
  [[ "$n" =~ ^[0-9]+$ && "$n" -ge 2 ]] || { echo "bench-dds: --agents: $n is not a size >= 2" >&2; exit 2; }
done
[[ "$duration" =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "bench-dds: --duration $duration: seconds" >&2; exit 2; }
[[ "$domain_base" =~ ^[0-9]+$ ]] || { echo "bench-dds: --domain-base $domain_base: integer" >&2; exit 2; }
mkdir -p "$out"
out=$(cd "$out" && pwd)
export CYCLONEDDS_URI="file://$root/qos/cyclonedds_loopback.xml"  # ddsperf: loopback only

log() { echo "[bench-dds $(date -u +%H:%M:%S)] $*"; }

# --- analysis (python3 + the counters files) ------------------------------------------------
analyse_run() {  # DIR N VENDOR EXIT WALL CPU_TREE BUSY_FRACTION -> DIR/result.json, one line
  /usr/bin/python3 - "$@" <<'PY'
import glob, json, math, os, sys
d, n, vendor, rc, wall, cpu_tree, busy = sys.argv[1:8]
n = int(n); rc = int(rc); wall = float(wall); cpu_tree = float(cpu_tree); busy = float(busy)

def pooled(hists):
    """Pools histograms of identical binning (age_stats.hpp); quantiles as Histogram::quantile."""
    hists = [h for h in hists if h and h.get("count", 0) > 0]
    if not hists:
        return None
    lo, width = hists[0]["lo"], hists[0]["width"]
    bins = {}
    for h in hists:
        for i, c in h["bins"]:
            bins[i] = bins.get(i, 0) + c
    under = sum(h["under"] for h in hists); over = sum(h["over"] for h in hists)
    count = sum(h["count"] for h in hists)
    mn = min(h["min"] for h in hists); mx = max(h["max"] for h in hists)
    def q(p):
        rank = max(1, math.ceil(p * count - 1e-9))
        seen = under
        if rank <= seen: return mn
        for i in sorted(bins):
            seen += bins[i]
            if rank <= seen: return min(max(lo + (i + 1) * width, mn), mx)
        return mx
    return {"count": count, "p50": q(0.5), "p90": q(0.9), "p99": q(0.99), "max": mx,
            "mean": sum(h["mean"] * h["count"] for h in hists) / count}

agents = []
for f in sorted(glob.glob(os.path.join(d, "agent_*.counters.json"))):
    try:
        agents.append(json.load(open(f)))
    except Exception:
        pass
r = {"vendor": vendor, "n": n, "exit": rc, "wall_s": wall, "agents_reporting": len(agents),
     "cpu_tree_s": cpu_tree, "machine_busy": busy}
for which in ("uptime_before", "uptime_after"):
    p = os.path.join(d, which + ".txt")
    r[which] = open(p).read().strip() if os.path.exists(p) else ""
fails = []
if rc != 0: fails.append(f"launch exit {rc}")
if len(agents) != n: fails.append(f"{len(agents)}/{n} counters files")
if agents and all("timing" in a for a in agents):
    deliv, lat99, age99, agew99, late, cpu, rss, cpu_total = [], [], [], [], [], [], [], []
    vcs, ivcs = [], []
    dropped = rejected = 0
    def wanted(a):  # (peer, step) pairs the agent wanted states for
        tr = a.get("traffic", {})
        if tr.get("interest", {}).get("enabled"):
            return max(1, tr["wanted_peer_steps"])
        return (n - 1) * max(1, int(a["steps"]))
    for a in agents:
        t = a["timing"]
        steps = max(1, int(a["steps"]))
        deliv.append(t["samples"] / wanted(a))
        lat99.append(t["publish_to_take_s"]["p99"]); age99.append(t["state_age_s"]["p99"])
        agew99.append(t["state_age_wall_s"]["p99"])
        late.append(a["late_steps"] / steps)
        p = t["process"]
        cpu.append(p["cpu_run_s"] / p["wall_run_s"] if p["wall_run_s"] > 0 else float("nan"))
        cpu_total.append(p["cpu_s"])
        w = max(1e-9, p["wall_s"])
        vcs.append(p["voluntary_ctx_switches"] / w); ivcs.append(p["involuntary_ctx_switches"] / w)
        rss.append(p["max_rss_kb"] / 1024.0)
        dropped += sum(l["dropped"] for l in a["links"])
        rejected += a["rejected_total"]
    # DDS delivery, measured at the run's recorder (`swarm record`, KEEP_LAST 64 per agent, so
    # no sample is replaced before it is read; launch writes its states.csv from the record):
    # states with t > 0 per sender vs the sender's steps.
    # Counted from the first step the logger saw of each sender: the logger is a participant
    # of its own whose discovery of a writer can lag (Fast DDS: up to ~2 s seen), which says
    # nothing about the agents; their discovery of each other shows in the table coverage.
    logged, first = {}, {}
    p = os.path.join(d, "states.csv")
    if os.path.exists(p):
        with open(p) as fh:
            cols = fh.readline().strip().split(",")
            it, iid, ist = cols.index("t"), cols.index("id"), cols.index("step")
            for line in fh:
                f = line.split(",")
                if float(f[it]) > 0:
                    logged[f[iid]] = logged.get(f[iid], 0) + 1
                    first[f[iid]] = min(first.get(f[iid], 1 << 60), int(f[ist]))
    logger_deliv, logger_late = [], []
    for a in agents:
        k = str(a["id"]); f0 = first.get(k, 1)
        logger_deliv.append(logged.get(k, 0) / max(1, int(a["steps"]) - f0 + 1))
        logger_late.append((f0 - 1) / max(1, int(a["steps"])))
    # Table coverage: (peer, step) pairs with an entry in the table (agents that know each
    # other); the age histogram has one value per entry per step.
    coverage = [a["timing"]["state_age_s"]["count"] / wanted(a) for a in agents]
    samples = sum(a["timing"]["samples"] for a in agents)
    expected = sum(wanted(a) for a in agents)
    tr = [a.get("traffic", {}) for a in agents]
    rx = [x.get("states_received_per_s", float("nan")) for x in tr]
    bx = [x.get("beacons_received", 0) / x["t"] if x.get("t") else 0.0 for x in tr]
    r.update({"received_per_agent_s": sum(rx) / len(rx), "received_per_agent_s_max": max(rx),
              "beacons_per_agent_s": sum(bx) / len(bx),
              "interest_set_mean": sum(len(x.get("interest", {}).get("set", [])) for x in tr) / len(tr),
              "interest": bool(tr and tr[0].get("interest", {}).get("enabled"))})
    r.update({
        "delivery_min": min(logger_deliv), "delivery_pooled": sum(logger_deliv) / len(agents),
        "taken_min": min(deliv), "taken_pooled": samples / expected,
        "coverage_min": min(coverage), "logger_first_step_late_max": max(logger_late),
        "latency_p99_max_s": max(lat99), "age_p99_max_s": max(age99),
        "age_wall_p99_max_s": max(agew99),
        "latency": pooled([a["timing"]["publish_to_take_s"] for a in agents]),
        "age": pooled([a["timing"]["state_age_s"] for a in agents]),
        "age_wall": pooled([a["timing"]["state_age_wall_s"] for a in agents]),
        "late_max": max(late), "late_mean": sum(late) / len(late),
        "cpu_agent_mean": sum(cpu) / len(cpu), "cpu_agent_max": max(cpu),
        "rss_agent_mean_mb": sum(rss) / len(rss), "rss_agent_max_mb": max(rss),
        "cpu_agents_total_s": sum(cpu_total),
        "vcsw_per_s": sum(vcs) / len(vcs), "ivcsw_per_s": sum(ivcs) / len(ivcs),
        "swarm_cpu": cpu_tree / wall,
        # CPU of everything else on the machine during the run, in cores (other users' load)
        "others_cpu": busy * os.cpu_count() - cpu_tree / wall,
        "cpu_launcher_supervisor_s": cpu_tree - sum(cpu_total),
        "dropped": dropped, "rejected": rejected})
    if r["delivery_min"] < 0.99: fails.append(f"delivery {100 * r['delivery_min']:.1f} %")
    if r["coverage_min"] < 0.99: fails.append(f"table coverage {100 * r['coverage_min']:.1f} %")
    if r["age_p99_max_s"] >= 0.050: fails.append(f"p99 age {1e3 * r['age_p99_max_s']:.0f} ms")
    if r["late_max"] >= 0.01: fails.append(f"late {100 * r['late_max']:.1f} %")
else:
    fails.append("no timing in the counters")
r["pass"] = not fails
r["why"] = "; ".join(fails)
json.dump(r, open(os.path.join(d, "result.json"), "w"), indent=1)
if "delivery_min" in r:
    print(f"{vendor} N={n}: {'PASS' if r['pass'] else 'FAIL'} delivered min "
          f"{100*r['delivery_min']:.2f} % | coverage min {100*r['coverage_min']:.2f} % | taken by peers min {100*r['taken_min']:.1f} % | p99 take latency {1e3*r['latency']['p99']:.1f} ms | "
          f"p99 age worst {1e3*r['age_p99_max_s']:.0f} ms (wall {1e3*r['age_wall_p99_max_s']:.0f}) "
          f"| late max {100*r['late_max']:.2f} % | CPU/agent {100*r['cpu_agent_mean']:.1f} % | "
          f"RSS/agent {r['rss_agent_mean_mb']:.1f} MB | received/agent/s {r['received_per_agent_s']:.0f} | machine busy {100*busy:.0f} %"
          + (f" | {r['why']}" if fails else ""))
else:
    print(f"{vendor} N={n}: FAIL {r['why']}")
PY
}

report() {
  /usr/bin/python3 - "$out" <<'PY'
import glob, json, os, sys
out = sys.argv[1]
runs = []
for f in glob.glob(os.path.join(out, "*", "n*", "result.json")):
    runs.append(json.load(open(f)))
order = {"cyclonedds": 0, "cyclonedds+im": 1, "fastdds": 2, "fastdds+im": 3, "fastdds-shm": 4,
         "fastdds-shm+im": 5}
runs.sort(key=lambda r: (order.get(r["vendor"], 9), r["n"]))
ms = lambda x: f"{1e3 * x:.1f}"
lines = []
meta = {}
p = os.path.join(out, "meta.json")
if os.path.exists(p): meta = json.load(open(p))
if meta:
    lines.append(f"Run {meta.get('started', '?')} .. {meta.get('ended', '?')} UTC, "
                 f"{meta.get('duration')} s per size, {meta.get('cpus')} CPUs, "
                 f"commit {meta.get('commit', '?')}, network {meta.get('net', 'loopback')}")
    lines.append("")
lines.append("| vendor | N | delivered min / mean | table coverage min | taken by peers min / pooled | p99 publish-to-take pooled (worst agent) | "
             "p99 age at use pooled (worst) | p99 wall age pooled (worst) | late steps max | "
             "CPU per agent mean (max) | RSS per agent | launcher+supervisor CPU | whole run CPU | "
             "wakeups / preemptions per agent-s | states received per agent-s | beacons per agent-s | "
             "interest set mean | machine busy | other processes' CPU | "
             "load before -> after | result |")
lines.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|")
best = {}
for r in runs:
    la = lambda u: u.split("load average:")[-1].split(",")[0].strip() if "load average" in u else "?"
    load = f"{la(r.get('uptime_before', ''))} -> {la(r.get('uptime_after', ''))}"
    res = "PASS" if r["pass"] else "FAIL: " + r["why"]
    if r["pass"]: best[r["vendor"]] = max(best.get(r["vendor"], 0), r["n"])
    if "delivery_min" not in r:
        lines.append(f"| {r['vendor']} | {r['n']} | – | – | – | – | – | – | – | – | – | – | – | – | – | – | – | – | "
                     f"{100 * r['machine_busy']:.0f} % | {load} | {res} |")
        continue
    wall_run = r["wall_s"]
    lines.append(
        f"| {r['vendor']} | {r['n']} | {100*r['delivery_min']:.2f} / {100*r['delivery_pooled']:.2f} % | "
        f"{100*r['coverage_min']:.2f} % | "
        f"{100*r['taken_min']:.1f} / {100*r['taken_pooled']:.1f} % | "
        f"{ms(r['latency']['p99'])} ({ms(r['latency_p99_max_s'])}) ms | "
        f"{ms(r['age']['p99'])} ({ms(r['age_p99_max_s'])}) ms | "
        f"{ms(r['age_wall']['p99'])} ({ms(r['age_wall_p99_max_s'])}) ms | "
        f"{100*r['late_max']:.2f} % | {100*r['cpu_agent_mean']:.1f} ({100*r['cpu_agent_max']:.1f}) % | "
        f"{r['rss_agent_mean_mb']:.1f} MB | "
        f"{100*r['cpu_launcher_supervisor_s']/wall_run:.0f} % | {100*r['swarm_cpu']:.0f} % | "
        f"{r['vcsw_per_s']:.0f} / {r['ivcsw_per_s']:.0f} | "
        f"{r.get('received_per_agent_s', float('nan')):.0f} | {r.get('beacons_per_agent_s', 0):.1f} | "
        f"{r.get('interest_set_mean', float('nan')) if r.get('interest') else '–'} | "
        f"{100*r['machine_busy']:.0f} % | "
        f"{100*r['others_cpu']:.0f} % | "
        f"{load} | {res} |")
lines.append("")
for v in sorted({r["vendor"] for r in runs}, key=lambda v: order.get(v, 9)):
    lines.append(f"- largest N passing, {v}: {best.get(v, 'none')}")
p = os.path.join(out, "ddsperf.json")
if os.path.exists(p):
    dp = json.load(open(p))
    lines.append("")
    lines.append("ddsperf (Cyclone) ping-pong on loopback, KS topic, 140-byte payload, listener; "
                 "one-way = round trip / 2:")
    lines.append("")
    lines.append("| ddsperf mode | pings | round trip p50 | round trip p99 | max | one-way p50 | one-way p99 |")
    lines.append("|---|---:|---:|---:|---:|---:|---:|")
    for m in dp:
        lines.append(f"| {m['mode']} | {m['count']} | {m['p50_us']:.0f} us | {m['p99_us']:.0f} us | "
                     f"{m['max_us']:.0f} us | {m['p50_us']/2:.0f} us | {m['p99_us']/2:.0f} us |")
    lines.append("")
    lines.append("p50/p99 over the whole measurement are estimated from ddsperf's per-second "
                 "lines (count-weighted median of the per-second medians; count-weighted "
                 "median of the per-second 99 % values, which at 50 pings per second is each "
                 "second's maximum).")
text = "\n".join(lines) + "\n"
open(os.path.join(out, "results.md"), "w").write(text)
json.dump(runs, open(os.path.join(out, "results.json"), "w"), indent=1)
print(text)
PY
}

if [ "$report_only" = 1 ]; then  # re-analyse every run directory, then the tables
  for f in "$out"/*/n*/run_info.txt; do
    [ -f "$f" ] || continue
    read -r n v rc wall cpu busy < "$f"
    analyse_run "$(dirname "$f")" "$n" "$v" "$rc" "$wall" "$cpu" "$busy" > /dev/null
  done
  report; exit 0
fi
[ -x "$swarm" ] || { echo "bench-dds: $swarm not found: build first (cmake --build --preset default --target swarm)" >&2; exit 2; }
[ -f "$scenario" ] || { echo "bench-dds: scenario $scenario not found" >&2; exit 2; }

cpu_stat() { awk '/^cpu /{print $2+$3+$4+$5+$6+$7+$8+$9, $5+$6}' /proc/stat; }  # total idle
children_cpu() {  # FILE: user + system CPU of this shell's reaped children (launch + descendants) [s]
  # `times` must run in this shell, not in a $(...) subshell (whose children are not ours).
  times > "$1"
  tail -1 "$1" | awk '{ s = 0; for (i = 1; i <= 2; i++) { split($i, a, /[ms]/); s += a[1] * 60 + a[2] } printf "%.3f", s }' > "$1.s"
}

child=""
netns=""
remove_netns() {
  if [ -n "$netns" ]; then ip netns del "$netns" 2>/dev/null || true; netns=""; fi
}
cleanup() { [ -n "$child" ] && kill -TERM "$child" 2>/dev/null; wait 2>/dev/null; remove_netns; exit 130; }
trap cleanup INT TERM
trap remove_netns EXIT

# How every run (and ddsperf) reaches the network: as is (loopback), or inside a namespace of
# ours with multicast on its loopback and the vendors' multicast configuration.
in_net=()
if [ "$net" = multicast-netns ]; then
  [ "$(id -u)" = 0 ] || { echo "bench-dds: --net multicast-netns needs root (ip netns)" >&2; exit 2; }
  command -v ip > /dev/null || { echo "bench-dds: --net multicast-netns needs ip (iproute2)" >&2; exit 2; }
  netns="swarmbench-$$"
  ip netns add "$netns" || { netns=""; echo "bench-dds: could not create network namespace" >&2; exit 2; }
  ip netns exec "$netns" ip link set lo up
  ip netns exec "$netns" ip link set lo multicast on
  ip netns exec "$netns" ip route add 224.0.0.0/4 dev lo
  netcfg="$out/netcfg"
  mkdir -p "$netcfg"
  "$root/scripts/dds-netconfig.sh" --vendor cyclonedds --address 127.0.0.1 --iface lo \
      --discovery multicast --out "$netcfg/cyclonedds_loopback.xml"
  "$root/scripts/dds-netconfig.sh" --vendor fastdds --address 127.0.0.1 --iface lo \
      --discovery multicast --data-multicast 239.255.0.2 --out "$netcfg/fastdds_loopback.xml"
  [ -z "$dds_config_dir" ] || netcfg=$dds_config_dir
  in_net=(ip netns exec "$netns" env "SWARM_DDS_CONFIG_DIR=$netcfg"
          "CYCLONEDDS_URI=file://$netcfg/cyclonedds_loopback.xml")
  log "network: namespace $netns, multicast on its loopback; configuration in $netcfg"
fi

started=$(date -u +%Y-%m-%dT%H:%M:%S)
log "swarm sizes [$agents], vendors [$vendors], $duration s each -> $out"
log "machine before: $(uptime)"
total_runs=0
for vendor in $vendors; do
 for mode in $modes; do
  v=$vendor
  case "$v" in cyclonedds) dom=$domain_base ;; fastdds) dom=$((domain_base + 1)) ;; *) dom=$((domain_base + 2)) ;; esac
  imarg=(--interest off)
  if [ "$mode" = on ]; then v="$vendor+im"; dom=$((dom + 4)); imarg=(--interest on); fi
  fails=0
  for n in $agents; do
    [ "$fails" -ge "$max_fail" ] && { log "$v: stopping after $fails consecutive failed sizes"; break; }
    d="$out/$v/n$n"
    rm -rf "$d"; mkdir -p "$d"
    extra=("${agent_args[@]}" "${set_args[@]}" "${imarg[@]}")
    dds=$vendor
    if [ "$vendor" = fastdds-shm ]; then
      dds=fastdds
      extra+=(--agent-arg="--network-config=$root/qos/fastdds_shm_loopback.xml")
    fi
    uptime > "$d/uptime_before.txt"
    read -r tot0 idle0 < <(cpu_stat)
    children_cpu "$d/times_before.txt"; c0=$(cat "$d/times_before.txt.s")
    t0=$(date +%s.%N)
    log "$v N=$n: running (domain $dom, $duration s) ..."
    set +e
    "${in_net[@]}" "$swarm" launch "$scenario" --agents "$n" --dds "$dds" --out "$d" --domain "$dom" \
        --duration "$duration" --seed 1 --no-progress --log-level warn "${extra[@]}" \
        > "$d/launch.log" 2>&1 &
    child=$!
    wait "$child"; rc=$?
    set -e
    child=""
    t1=$(date +%s.%N)
    children_cpu "$d/times_after.txt"; c1=$(cat "$d/times_after.txt.s")
    read -r tot1 idle1 < <(cpu_stat)
    uptime > "$d/uptime_after.txt"
    busy=$(awk -v a="$tot0" -v b="$tot1" -v i="$idle0" -v j="$idle1" 'BEGIN { t = b - a; printf "%.4f", (t > 0 ? 1 - (j - i) / t : 0) }')
    wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
    cpu=$(awk -v a="$c0" -v b="$c1" 'BEGIN { printf "%.3f", b - a }')
    echo "$n $v $rc $wall $cpu $busy" > "$d/run_info.txt"  # for --report-only
    line=$(analyse_run "$d" "$n" "$v" "$rc" "$wall" "$cpu" "$busy")
    log "$line (wall $wall s)"
    total_runs=$((total_runs + 1))
    case "$line" in *": PASS"*) fails=0 ;; *) fails=$((fails + 1)) ;; esac
  done
 done
done

# --- ddsperf ---------------------------------------------------------------------------------
ddsperf_one() {  # MODE_LABEL PING_ARGS... -> one JSON object on stdout
  local label=$1; shift
  local pdom=$((domain_base + 3)) f="$out/ddsperf_${label// /_}.txt"
  "${in_net[@]}" ddsperf -D $((ddsperf_duration + 5)) -i "$pdom" pong > "$out/ddsperf_pong.txt" 2>&1 &
  local pong=$!
  child=$pong
  "${in_net[@]}" ddsperf -D "$ddsperf_duration" -i "$pdom" -Qminmatch:1 -Qinitwait:5 ping "$@" > "$f" 2>&1 || true
  kill -TERM "$pong" 2>/dev/null || true
  wait "$pong" 2>/dev/null || true
  child=""
  /usr/bin/python3 - "$label" "$f" <<'PY'
import json, re, sys
label, f = sys.argv[1:3]
rows = []
for line in open(f):
    m = re.search(r"size (\d+) mean ([\d.]+)us min ([\d.]+)us 50% ([\d.]+)us 90% ([\d.]+)us "
                  r"99% ([\d.]+)us max ([\d.]+)us cnt (\d+)", line)
    if m: rows.append([float(x) for x in m.groups()])
def wmedian(pairs):
    pairs = sorted(pairs); total = sum(c for _, c in pairs); acc = 0
    for v, c in pairs:
        acc += c
        if acc * 2 >= total: return v
    return float("nan")
if rows:
    print(json.dumps({"mode": label, "size": rows[0][0], "count": int(sum(r[7] for r in rows)),
                      "p50_us": wmedian([(r[3], r[7]) for r in rows]),
                      "p99_us": wmedian([(r[5], r[7]) for r in rows]),
                      "max_us": max(r[6] for r in rows), "min_us": min(r[2] for r in rows),
                      "seconds": len(rows)}))
else:
    print(json.dumps({"mode": label, "count": 0, "p50_us": float("nan"), "p99_us": float("nan"),
                      "max_us": float("nan"), "min_us": float("nan"), "seconds": 0}))
PY
}
if [ "$ddsperf_duration" != 0 ] && command -v ddsperf > /dev/null; then
  log "ddsperf ping-pong, 50 Hz, 140 bytes, $ddsperf_duration s (domain $((domain_base + 3))) ..."
  uptime > "$out/ddsperf_uptime_before.txt"
  a=$(ddsperf_one "50 Hz" 50Hz size 140)
  log "ddsperf ping-pong, free-running, 140 bytes, $ddsperf_duration s ..."
  b=$(ddsperf_one "free-running" size 140)
  uptime > "$out/ddsperf_uptime_after.txt"
  echo "[$a, $b]" > "$out/ddsperf.json"
elif [ "$ddsperf_duration" != 0 ]; then
  log "ddsperf not found: skipped (apt: cyclonedds-tools)"
fi

log "machine after: $(uptime)"
ended=$(date -u +%Y-%m-%dT%H:%M:%S)
/usr/bin/python3 - "$out/meta.json" "$started" "$ended" "$duration" "$(nproc)" \
    "$(git rev-parse --short HEAD 2>/dev/null || echo unknown)" "$agents" "$vendors" "$net" <<'PY'
import json, sys
f, started, ended, duration, cpus, commit, agents, vendors, net = sys.argv[1:10]
json.dump({"started": started, "ended": ended, "duration": float(duration), "cpus": int(cpus),
           "commit": commit, "agents": agents, "vendors": vendors, "net": net},
          open(f, "w"), indent=1)
PY
report
