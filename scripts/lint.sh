#!/usr/bin/env bash
# clang-format over the C++ sources: reports files that differ (exit 1), or rewrites
# them with --fix.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v clang-format >/dev/null; then
  echo "lint: clang-format not found (apt-get install clang-format)" >&2
  exit 2
fi
mapfile -t files < <(git ls-files '*.cc' '*.h')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
status=0
for file in "${files[@]}"; do
  if ! clang-format --dry-run --Werror "$file" >/dev/null 2>&1; then
    echo "lint: $file needs clang-format (make format)"
    status=1
  fi
done
[ $status -eq 0 ] && echo "lint: ${#files[@]} files clean"
exit $status
