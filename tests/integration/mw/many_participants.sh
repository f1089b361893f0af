#!/usr/bin/env bash
# More participants on one host than Cyclone's default participant-index range (10) allows
# without multicast, mixed vendors: one Fast DDS `pub` and N_CYC Cyclone + N_FAST Fast DDS `sub`
# processes on the loopback configs; every subscriber must get the commands and all states.
# Usage: many_participants.sh PROBE DOMAIN N_CYC N_FAST
set -u
probe=$1 domain=$2 n_cyc=$3 n_fast=$4
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT
"$probe" pub --dds fastdds --domain "$domain" --agents 12 --seconds 40 >/dev/null &
pub_pid=$!
sub_pids=()
for ((i = 0; i < n_cyc + n_fast; i++)); do
  vendor=cyclonedds
  (( i >= n_cyc )) && vendor=fastdds
  "$probe" sub --dds "$vendor" --domain "$domain" --agents 12 --seconds 35 > /dev/null &
  sub_pids+=($!)
done
pids=("$pub_pid" "${sub_pids[@]}")
failed=0
for p in "${sub_pids[@]}"; do wait "$p" || failed=$((failed + 1)); done
kill "$pub_pid" 2>/dev/null; wait "$pub_pid" 2>/dev/null
trap - EXIT
echo "subscribers: $((n_cyc + n_fast)), failed: $failed"
[[ $failed -eq 0 ]]
