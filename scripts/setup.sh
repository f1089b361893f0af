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
  # MCAP chunk compression (swarm export/record --mcap-compression zstd|lz4)
  libzstd-dev liblz4-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # habits checked by the tests: formatting and static analysis
  clang-format clang-tidy
  # fuzzing (scripts/fuzz.sh, preset fuzz): clang-14 with libFuzzer and the sanitizer runtimes
  clang-14 libclang-rt-14-dev
  # plots (Debian's python3, /usr/bin/python3)
  python3 python3-numpy python3-matplotlib
  # sweep files in scripts/ring_delay_theory.py, scripts/study2_tables.py --self-test
  python3-yaml
  # bench/numpy_step.py: the numpy + cKDTree reference of the engine benchmark
  python3-scipy
  # deployment checks: compose validation and network namespaces
  docker-compose iproute2 procps
  # real transport loss in a network namespace (scripts/lossy-netns.sh: iptables statistic match)
  iptables
  # browser for the viewer test (`swarm view` pages in headless chromium)
  chromium
  # DDS Security keystores (`swarm keys` runs the openssl command line)
  openssl
)
# Node.js and npm (build and test time only: the MCAP reader check, three.js for `swarm view`,
# playwright-core). Debian's packages unless a node with npm is already installed (e.g. from
# NodeSource, whose nodejs bundles npm and conflicts with Debian's npm package).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  PACKAGES+=(nodejs npm)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# npm packages of tools/node (package-lock.json pins them): installed by `npm ci` when missing
# or older than the lock file.
npm_tools() {
  local dir
  dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/tools/node"
  if [ ! -f "$dir/node_modules/.package-lock.json" ] ||
     [ "$dir/package-lock.json" -nt "$dir/node_modules/.package-lock.json" ]; then
    echo "setup: npm ci in $dir"
    (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
  fi
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  npm_tools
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
npm_tools
echo "setup: done"
