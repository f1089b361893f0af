#!/usr/bin/env bash
# Idempotent install of every Debian 12 package swarmfield needs to build, test, plot and deploy.
# Safe to run again: it installs only what is missing and runs `apt-get update` at most once.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git
  # middleware: Fast DDS 2.9 (+ generator, CLI tools) and Cyclone DDS 0.10 (C API, idlc, ddsperf)
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools cyclonedds-dev cyclonedds-tools
  # maths, neighbour search, logging, config, command line, JSON, storage
  libeigen3-dev libnanoflann-dev libspdlog-dev libfmt-dev libyaml-cpp-dev libcli11-dev
  nlohmann-json3-dev libsqlite3-dev sqlite3
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # plots (Debian's python3, /usr/bin/python3)
  python3 python3-numpy python3-matplotlib
  # deployment checks: compose validation and network namespaces
  docker-compose iproute2 procps
  # DDS Security keystores (`swarm keys` runs the openssl command line)
  openssl
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${#missing[@]} missing packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
# Update the package lists once if they are absent or older than a day.
if [ -z "$(find /var/lib/apt/lists -maxdepth 1 -name '*Packages*' -mmin -1440 2>/dev/null | head -n1)" ]; then
  $SUDO apt-get update -qq
fi
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
