#!/usr/bin/env bash
# The project's linters: clang-format over the C++ sources, ruff over the Python code, mypy
# over the client package's typed API. Reports what differs (exit 1), or with --fix rewrites
# the C++ formatting and applies ruff's safe fixes.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v clang-format >/dev/null; then
  echo "lint: clang-format not found (apt-get install clang-format)" >&2
  exit 2
fi
for tool in ruff mypy; do
  if [ ! -x ".venv/bin/$tool" ]; then
    echo "lint: .venv/bin/$tool not found (make setup)" >&2
    exit 2
  fi
done
python_paths=(client_py tests/python benchmarks proto scripts)
# Untracked sources count too: they are the ones about to be committed.
mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.cc' '*.h')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  .venv/bin/ruff check --fix "${python_paths[@]}"
  exit 0
fi
status=0
for file in "${files[@]}"; do
  if ! clang-format --dry-run --Werror "$file" >/dev/null 2>&1; then
    echo "lint: $file needs clang-format (make format)"
    status=1
  fi
done
[ $status -eq 0 ] && echo "lint: ${#files[@]} C++ files clean"
.venv/bin/ruff check "${python_paths[@]}" || status=1
(cd client_py && ../.venv/bin/mypy) || status=1
exit $status
