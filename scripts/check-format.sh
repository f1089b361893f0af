#!/usr/bin/env bash
# Fails (listing the files) if any tracked C++ file differs from the project's .clang-format.
# Usage: scripts/check-format.sh [CLANG_FORMAT]   (a test of the default test command)
set -euo pipefail
cd "$(dirname "$0")/.."
clang_format="${1:-clang-format}"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h' '*.cc')
else
  mapfile -t files < <(find . -path ./build -prune -o \( -name '*.cpp' -o -name '*.hpp' \) -print)
fi
out=$("$clang_format" --dry-run --Werror "${files[@]}" 2>&1) && {
  echo "clang-format clean: ${#files[@]} files"
  exit 0
}
echo "not clang-format clean (run clang-format -i on these):"
grep -oE '^[^:]+:[0-9]+:[0-9]+: error' <<<"$out" | cut -d: -f1 | sort -u | sed 's/^/  /'
exit 1
