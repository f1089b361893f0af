#!/usr/bin/env bash
# Print the Debian packages that provide the shared libraries of the given executables, one per
# line, sorted: the runtime image installs exactly these (no -dev packages, no compilers).
# Usage: docker/runtime-packages.sh BIN...
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 BIN..." >&2; exit 2; }
for bin in "$@"; do
  [ -x "$bin" ] || { echo "runtime-packages: '$bin' is not an executable" >&2; exit 2; }
  # "libx.so.1 => /lib/x86_64-linux-gnu/libx.so.1 (0x...)": keep the resolved paths.
  ldd "$bin" | awk '/=> \// { print $3 }' | while read -r lib; do
    lib="$(realpath -s "$lib")"; real="$(readlink -f "$lib")"
    # dpkg knows the path under which the package installed it (/lib vs /usr/lib: merged /usr).
    dpkg -S "$lib" 2>/dev/null || dpkg -S "$real" 2>/dev/null || dpkg -S "/usr$lib" 2>/dev/null \
      || dpkg -S "${lib#/usr}" 2>/dev/null || dpkg -S "${real#/usr}" 2>/dev/null \
      || { echo "runtime-packages: no package owns $lib" >&2; exit 1; }
  done
done | cut -d: -f1 | sort -u
