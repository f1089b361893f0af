# Shared helpers of the netns deploy tests (sourced).
fail() { echo "FAIL: $*"; exit 1; }
need_netns() {
  [ "$(id -u)" -eq 0 ] || { echo "SKIP: needs root for network namespaces (ip netns)"; exit 77; }
  local probe="sf-probe-$$"
  ip netns add "$probe" 2>/dev/null || { echo "SKIP: ip netns add does not work here"; exit 77; }
  ip netns del "$probe"
}
# nothing_left OUT: the run recorded in OUT left no namespace, mount or process behind.
nothing_left() {
  local out="$1" tag pid
  tag="$(sed -n 's/.* start tag=\([^ ]*\).*/\1/p' "$out/events.log" | head -n1)"
  [ -n "$tag" ] || fail "no tag in $out/events.log"
  ! ip netns list | grep -q "^$tag-" || fail "namespaces of $tag left: $(ip netns list | grep "^$tag-")"
  ! grep -q "$tag" /proc/mounts || fail "mounts of $tag left"
  for pid in $(sed -n 's/.* pid=\([0-9]*\) .*/\1/p' "$out/hosts.txt"); do
    ! kill -0 "$pid" 2>/dev/null || fail "process $pid of $tag still running"
  done
}
