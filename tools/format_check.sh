#!/usr/bin/env bash
# Every C++ file git tracks is as .clang-format says (clang-format 14, Debian's): prints each file
# that is not, with the first lines of the change it needs, and exits 1; exits 0 when all are.
#   tools/format_check.sh            check
#   tools/format_check.sh --fix      reformat them in place
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || { echo "format_check: clang-format is not installed (tools/setup.sh installs it)" >&2; exit 1; }
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h' '*.cc')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
bad=0
for f in "${files[@]}"; do
  if ! out=$(clang-format "$f" | diff -u "$f" - ); then
    echo "format_check: $f is not formatted (tools/format_check.sh --fix):"
    head -n 12 <<<"$out"
    bad=$((bad + 1))
  fi
done
echo "format_check: ${#files[@]} files, $bad not formatted"
[ "$bad" -eq 0 ]
