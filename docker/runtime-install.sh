#!/usr/bin/env bash
# The runtime image's packages: the shared-library packages listed in FILE (from
# docker/runtime-packages.sh), iproute2 (the entrypoint reads the container's address) and tini
# (PID 1: reaps and forwards signals). No compilers, no -dev packages. Usage: runtime-install.sh FILE
set -euo pipefail
mapfile -t pkgs <"$1"
apt-get update -qq
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
  "${pkgs[@]}" iproute2 tini >/dev/null
apt-get clean
rm -rf /var/lib/apt/lists/*
