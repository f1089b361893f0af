#!/usr/bin/env bash
# Two-process cross-vendor test: `mw_probe pub` on one vendor, then (a late joiner, 1 s later)
# `mw_probe sub` on the other. Passes if sub receives the TRANSIENT_LOCAL commands and run
# control written before it existed, and a state of every one of the keyed agents.
# Usage: two_process.sh PROBE PUB_VENDOR SUB_VENDOR DOMAIN AGENTS
set -u
probe=$1 pub_vendor=$2 sub_vendor=$3 domain=$4 agents=$5
"$probe" pub --dds "$pub_vendor" --domain "$domain" --agents "$agents" --seconds 25 &
pub_pid=$!
cleanup() { kill "$pub_pid" 2>/dev/null; wait "$pub_pid" 2>/dev/null; }
trap cleanup EXIT
sleep 1
"$probe" sub --dds "$sub_vendor" --domain "$domain" --agents "$agents" --seconds 20
sub_rc=$?
wait "$pub_pid"
pub_rc=$?
trap - EXIT
echo "pub rc=$pub_rc sub rc=$sub_rc"
[[ $sub_rc -eq 0 && $pub_rc -eq 0 ]]
