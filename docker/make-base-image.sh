#!/usr/bin/env bash
# Make the `debian:12` base image locally, for an engine that reaches no registry (Debian's
# packages only): debootstrap --variant=minbase bookworm from the mirror this host's apt uses,
# this host's apt sources (bookworm, -updates, -security on a Debian 12 host, as in the official
# image), then `docker import`.
# Usage: docker/make-base-image.sh [--rootfs DIR] [--tag NAME] [--mirror URL] [--no-import]
#   --rootfs DIR  where the tree is made; kept, and reused when it is complete (default: a
#                 temporary directory, removed after)
#   --tag NAME    image name (default debian:12)
#   --no-import   only make the tree (e.g. for a chroot; needs --rootfs)
#   --mirror URL  Debian mirror for debootstrap (default: the first URIs of this host's
#                 debian.sources, else debootstrap's own default)
# Needs root and debootstrap; talks to the engine DOCKER_HOST names (as `docker` does).
set -euo pipefail
die() { echo "make-base-image: $*" >&2; exit 2; }
rootfs="" tag="debian:12" mirror="" docker="${DOCKER:-docker}" import=1
while [ $# -gt 0 ]; do
  case "$1" in
    --rootfs) rootfs="${2:?}"; shift 2 ;;
    --tag) tag="${2:?}"; shift 2 ;;
    --mirror) mirror="${2:?}"; shift 2 ;;
    --no-import) import=0; shift ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) die "unknown argument '$1'" ;;
  esac
done
[ "$(id -u)" -eq 0 ] || die "needs root (debootstrap)"
command -v debootstrap >/dev/null || die "debootstrap not installed (apt-get install debootstrap)"
keep=1
if [ -z "$rootfs" ]; then
  [ "$import" = 1 ] || die "--no-import needs --rootfs DIR"
  rootfs="$(mktemp -d)"; keep=0
fi
trap '[ "$keep" = 1 ] || rm -rf "$rootfs"' EXIT
# A tree debootstrap finished has this marker (written last, below).
if [ ! -f "$rootfs/.swarmfield-base-complete" ]; then
  rm -rf "$rootfs"; mkdir -p "$rootfs"
  sources=/etc/apt/sources.list.d/debian.sources
  if [ -z "$mirror" ] && [ -f "$sources" ]; then
    mirror="$(awk '$1 == "URIs:" && $2 !~ /security/ { print $2; exit }' "$sources")"
  fi
  debootstrap --variant=minbase bookworm "$rootfs" ${mirror:+"$mirror"} >&2
  if [ -f "$sources" ]; then
    rm -f "$rootfs/etc/apt/sources.list"
    cp "$sources" "$rootfs/etc/apt/sources.list.d/debian.sources"
  fi
  (cd "$rootfs" && rm -rf var/cache/apt/archives/*.deb var/cache/apt/*.bin var/lib/apt/lists/*)
  touch "$rootfs/.swarmfield-base-complete"
fi
[ "$import" = 1 ] || exit 0
tar -C "$rootfs" --exclude=./.swarmfield-base-complete -c . \
  | "$docker" import --change 'CMD ["bash"]' - "$tag" >/dev/null
echo "make-base-image: $tag from $rootfs ($(du -sh "$rootfs" | cut -f1))" >&2
