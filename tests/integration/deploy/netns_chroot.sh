#!/usr/bin/env bash
# scripts/netns-launch.sh inside a Debian 12 chroot (as package builders and some CIs run the
# tests): the processes it starts in its namespace hosts must see the chroot's files, not the
# real root's. (`nsenter --mount` resets the root to the mount namespace's root, the real one:
# before the fix, /project/... was "No such file or directory" in every netns test in a chroot.)
# The chroot is the debootstrap tree of the container tests (docker/make-base-image.sh
# --no-import, kept in BUILD_DIR/docker-test) plus iproute2, with this checkout bind-mounted
# read-only at /project; everything is mounted in a private mount namespace, gone at the end.
# Usage: netns_chroot.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src="$1" build="$2"
. "$(dirname "$0")/common.sh"
need_netns
command -v debootstrap >/dev/null \
  || DEBIAN_FRONTEND=noninteractive apt-get install -y -qq debootstrap >/dev/null 2>&1 \
  || { echo "SKIP: debootstrap is not installed and could not be installed"; exit 77; }
state="$build/docker-test"
base="$state/rootfs" tree="$state/chroot-netns"
mkdir -p "$state"
if [ ! -f "$tree/.complete" ]; then
  "$src/docker/make-base-image.sh" --rootfs "$base" --no-import \
    || { echo "SKIP: debootstrap could not make a Debian 12 tree here"; exit 77; }
  rm -rf "$tree"; cp -a "$base" "$tree"
  cp /etc/resolv.conf "$tree/etc/resolv.conf"
  unshare --mount --propagation private sh -c "
    mount -t proc proc '$tree/proc' &&
    chroot '$tree' sh -c 'apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
      apt-get install -y -qq --no-install-recommends iproute2 >/dev/null && apt-get clean'" \
    || { echo "SKIP: could not install iproute2 in the chroot"; exit 77; }
  touch "$tree/.complete"
fi
# A file only the chroot has: a process that sees the real root does not find it.
marker="/.sf-chroot-$$"
echo chroot >"$tree$marker"
trap 'rm -f "$tree$marker"' EXIT
[ ! -e "$marker" ] || fail "$marker exists outside the chroot too"

# In the chroot: its root a mount point, proc, the host's /dev (veth and netns need no device nodes beyond the usual),
# a private /run (the namespaces' bind mounts land there), the checkout at /project.
out="$(unshare --mount --propagation private bash -c "
  set -e
  # The chroot's root is a mount point, as schroot and pbuilder make it (ip netns remounts /).
  mount --bind '$tree' '$tree'
  mount -t proc proc '$tree/proc'
  mount -t sysfs sysfs '$tree/sys'
  mount --rbind /dev '$tree/dev'
  mount -t tmpfs tmpfs '$tree/run'
  mkdir -p '$tree/project' '$tree/tmp/o'
  mount --bind -o ro '$src' '$tree/project'
  chroot '$tree' /project/scripts/netns-launch.sh --hosts 2 --out /tmp/o --timeout 30 \
    --run '1:test -f $marker && test -x /project/scripts/netns-launch.sh && echo h1 sees the chroot' \
    --run '2:test -f $marker && cat /proc/sys/kernel/hostname && echo h2 sees the chroot' \
    || { cat '$tree'/tmp/o/logs/*; exit 1; }
  cat '$tree'/tmp/o/logs/*
  grep -q 'cleanup rc=0' '$tree/tmp/o/events.log'
  [ -z \"\$(ls -A '$tree/run/netns' 2>/dev/null)\" ] || { echo namespaces left in the chroot; exit 1; }
  rm -rf '$tree/tmp/o'
" 2>&1)" || { echo "$out"; fail "netns-launch.sh in a chroot: its processes do not see the chroot"; }
echo "$out"
grep -q 'h1 sees the chroot' <<<"$out" && grep -q 'h2 sees the chroot' <<<"$out" \
  || fail "the namespace hosts did not report"
echo "netns-launch.sh works in a chroot"
