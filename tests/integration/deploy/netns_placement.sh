#!/usr/bin/env bash
# scripts/netns-launch.sh's swarm mode with a stand-in `swarm` (a script): agent i runs on host
# 1 + i mod K with the vendor of --dds mixed (even ids Cyclone, odd Fast DDS), supervisor and
# recorder on host 1, each process with its host's address, hostname and DDS config directory;
# the run ends when the supervisor and agents have exited, the recorder is then stopped, and a
# failing agent makes the launcher fail. Nothing may be left behind.
# Usage: netns_placement.sh SOURCE_DIR
set -euo pipefail
src="$1"
. "$(dirname "$0")/common.sh"
need_netns
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
fake="$work/swarm"
cat >"$fake" <<'EOT'
#!/usr/bin/env bash
# Stand-in: reports where it runs, then behaves like the role (agents exit after 1 s; agent 4
# fails when FAIL_AGENT4 exists; the supervisor after 2 s; the recorder runs until SIGINT).
case "$1" in
  --help) printf 'Subcommands:\n  agent  x\n  supervisor  x\n  record  x\n'; exit 0 ;;
  supervisor) [ "${2:-}" != --help ] || { echo "--wait-agents"; exit 0; } ;;
esac
role="$1"; shift
echo "$role $* | host=$SWARM_HOST addr=$SWARM_ADDR uname=$(hostname) dir=$SWARM_DDS_CONFIG_DIR"
grep -q "$SWARM_ADDR" "$SWARM_DDS_CONFIG_DIR/fastdds_loopback.xml" || exit 3
case "$role" in
  agent) sleep 1; [[ "$*" == *"--id 4 "* && -e "$(dirname "$0")/FAIL_AGENT4" ]] && exit 1; exit 0 ;;
  supervisor) sleep 2; exit 0 ;;
  record) trap 'echo recorder stopped; exit 0' INT TERM; while :; do sleep 0.1; done ;;
esac
EOT
chmod +x "$fake"
scen="$work/s.yaml"; echo "name: stand-in" >"$scen"
out="$work/ok"
"$src/scripts/netns-launch.sh" --hosts 3 --dds mixed --out "$out" --swarm "$fake" \
  --scenario "$scen" --agents 7 --grace 2 --timeout 30 || fail "stand-in swarm run failed"
nothing_left "$out"
for i in $(seq 0 6); do
  h=$(( 1 + i % 3 )); v=cyclonedds; [ $((i % 2)) -eq 1 ] && v=fastdds
  line="$(cat "$out/logs/h$h-agent$i.log")"
  grep -q -- "--id $i .*--dds $v" <<<"$line" || fail "agent $i: $line"
  grep -q "host=h$h addr=10.77.0.$h uname=sf-[0-9]*-h$h dir=$out/dds/h$h" <<<"$line" \
    || fail "agent $i not on host $h: $line"
done
grep -q -- "--wait-agents 7" "$out/logs/h1-supervisor.log" || fail "supervisor not waiting for 7"
grep -q "host=h1" "$out/logs/h1-recorder.log" || fail "recorder not on host 1"
grep -q "recorder stopped" "$out/logs/h1-recorder.log" || fail "recorder not stopped at the end"
echo "placement: 7 agents over 3 hosts, vendors alternating, supervisor+recorder on h1"

touch "$work/FAIL_AGENT4"
rc=0; "$src/scripts/netns-launch.sh" --hosts 2 --out "$work/bad" --swarm "$fake" \
  --scenario "$scen" --agents 5 --grace 2 --timeout 30 2>"$work/err" || rc=$?
[ "$rc" -eq 1 ] && grep -q 'h1-agent4 exited with 1' "$work/err" \
  || fail "a failing agent did not fail the run (rc=$rc): $(cat "$work/err")"
nothing_left "$work/bad"
echo "a failing agent fails the run"
