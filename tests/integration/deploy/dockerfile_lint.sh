#!/usr/bin/env bash
# "Lint" docker/Dockerfile without a Docker engine: every file it COPYs from the context and every
# project script its RUN lines call exists (scripts executable), the build stage's
# scripts/setup.sh runs idempotently on this host (everything installed: a fast no-op), and
# docker/runtime-packages.sh derives the runtime image's package list from the built binary.
# Usage: dockerfile_lint.sh SOURCE_DIR SWARM_BIN
set -euo pipefail
src="$1" bin="$2"; cd "$src"
df=docker/Dockerfile
fail() { echo "FAIL: $*"; exit 1; }
[ -f "$df" ] || fail "$df missing"

# Join continuation lines, then look at each instruction.
instructions="$(sed -e ':a' -e '/\\$/N; s/\\\n/ /; ta' "$df" | grep -vE '^\s*(#|$)')"
grep -qE '^FROM debian:12(-slim)? AS build' <<<"$instructions" || fail "build stage is not Debian 12"
grep -qE '^FROM debian:12(-slim)? AS runtime' <<<"$instructions" || fail "runtime stage is not Debian 12"
[ "$(grep -cE '^FROM ' <<<"$instructions")" -eq 2 ] || fail "expected a two-stage build"

# COPY sources from the build context (not --from=stage) must exist.
while read -r line; do
  read -ra words <<<"$line"
  srcs=("${words[@]:1:${#words[@]}-2}")
  for s in "${srcs[@]}"; do
    # shellcheck disable=SC2086
    compgen -G "$s" >/dev/null || [ -e "$s" ] || fail "COPY source '$s' does not exist"
  done
done < <(grep -E '^COPY ' <<<"$instructions" | grep -v -- '--from=')

# Project scripts named in RUN lines exist and are executable; so does the entrypoint.
scripts="$(grep -E '^RUN ' <<<"$instructions" | grep -oE '(scripts|docker)/[A-Za-z0-9_./-]+\.sh' | sort -u)"
[ -n "$scripts" ] || fail "no project script in any RUN line (expected scripts/setup.sh)"
grep -qx 'scripts/setup.sh' <<<"$scripts" || fail "the build stage does not run scripts/setup.sh"
for s in $scripts docker/entrypoint.sh scripts/dds-netconfig.sh; do
  [ -x "$s" ] || fail "'$s' (used by the Dockerfile) is missing or not executable"
  bash -n "$s" || fail "'$s' has a syntax error"
done

# The tests' image (Dockerfile.prebuilt) is the runtime stage, with its files from a directory
# docker/stage.sh filled instead of the build stage's /stage: the same instructions otherwise.
runtime_stage() { sed -n '/^FROM .* AS runtime/,$p' <<<"$1" | sed -e 's|--from=build /stage/||' -e 's| /stage/| |g'; }
pre="$(sed -e ':a' -e '/\\$/N; s/\\\n/ /; ta' docker/Dockerfile.prebuilt | grep -vE '^\s*(#|$)')"
[ "$(runtime_stage "$instructions")" = "$(runtime_stage "$pre")" ] \
  || fail "docker/Dockerfile.prebuilt differs from the runtime stage of $df:
$(diff <(runtime_stage "$instructions") <(runtime_stage "$pre"))"

# The root .dockerignore (the only one the legacy builder reads) keeps build trees, recordings
# and git history out of the build context.
[ -f .dockerignore ] || fail "no root .dockerignore: the legacy builder sends the whole checkout"
for p in 'build\*' out results .git; do
  grep -qxE "/?$p/?" .dockerignore || fail ".dockerignore does not exclude ${p//\\/}"
done

# Data the image ships (copied in the build stage): scenarios and the vendor XML defaults.
for d in 'scenarios/*.yaml' 'qos/*.xml'; do
  compgen -G "$d" >/dev/null || echo "NOTE: no $d in the tree yet: an image build would stop there"
done

# The same setup script on the host: idempotent and quick when everything is installed.
start=$(date +%s)
first="$(scripts/setup.sh)" || fail "scripts/setup.sh failed on the host"
second="$(scripts/setup.sh)" || fail "scripts/setup.sh failed when run again"
grep -q 'all .* packages present' <<<"$second" || fail "second setup run was not a no-op: $second"
echo "setup.sh twice in $(( $(date +%s) - start )) s: $second"

# The runtime package list: every library of the binary is owned by an installed package, and no
# development package slips in.
pkgs="$(docker/runtime-packages.sh "$bin")" || fail "runtime-packages.sh failed on $bin"
[ -n "$pkgs" ] || fail "no runtime package found for $bin"
for p in $pkgs; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' \
    || fail "runtime package '$p' is not installed"
  case "$p" in *-dev) fail "runtime package list holds development package $p" ;; esac
done
if ldd "$bin" | grep -q libfastrtps; then grep -qx 'libfastrtps2.9' <<<"$pkgs" || fail "libfastrtps missing"; fi
if ldd "$bin" | grep -q libddsc; then grep -qx 'libddsc0debian' <<<"$pkgs" || fail "libddsc missing"; fi
echo "runtime packages: $(tr '\n' ' ' <<<"$pkgs")"
echo "Dockerfile lint passed"
