#!/usr/bin/env bash
# Fault campaign (docs/robustness.md): seeded SIGKILL / SIGSTOP+SIGCONT of agents, the supervisor
# and the recorder during real realtime and lockstep `swarm launch` runs over DDS on loopback.
#
#   scripts/faults.sh [--seed S] [--runs R] [--faults K] [--agents N] [--duration S]
#                     [--dds V] [--domain D] [--modes realtime,lockstep] [--out DIR]
#
# Defaults: seed 1, 5 runs per mode, 4 faults per run, 6 agents, 20 s, cyclonedds, domain 55,
# out results/faults. Needs a build (scripts/build.sh default). Prints a line per fault and a
# results table; exits 1 if a run broke a rule (scripts/faults.py: a crash or hang instead of a
# named error, a recording that does not open, an uncounted fault, an orphan process).
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/bin/swarm ] || { echo "faults.sh: build/bin/swarm missing (scripts/build.sh default)"; exit 2; }
args=(--seed 1 --runs 5 --faults 4 --agents 6 --duration 20 --domain 55 --out results/faults)
exec python3 scripts/faults.py --swarm build/bin/swarm \
    --scenario scenarios/paper_table2_pointmass.yaml "${args[@]}" "$@"
