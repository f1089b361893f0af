#!/usr/bin/env bash
# Round-trip latency of a state sample over loopback for every vendor pair (a benchmark: prints
# numbers, never fails on time). Usage: latency.sh PROBE [COUNT] [QOS] [DOMAIN]
set -u
probe=$1 count=${2:-1000} qos=${3:-state_lockstep} domain=${4:-20}
for ping in fastdds cyclonedds; do
  for pong in fastdds cyclonedds; do
    "$probe" pong --dds "$pong" --domain "$domain" --qos "$qos" --seconds 120 &
    pong_pid=$!
    printf '%-10s -> %-10s -> back (%s): ' "$ping" "$pong" "$qos"
    "$probe" ping --dds "$ping" --domain "$domain" --qos "$qos" --count "$count"
    wait "$pong_pid"
  done
done
