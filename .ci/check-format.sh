#!/usr/bin/env bash
# Fails when a C++ file differs from .clang-format.
set -euo pipefail
cd "$(dirname "$0")/.."
fmt=$(command -v clang-format-14 || command -v clang-format)
files=$(git ls-files '*.cpp' '*.hpp')
bad=$($fmt --dry-run $files 2>&1 | grep -c "warning:" || true)
if [ "$bad" != "0" ]; then
  $fmt --dry-run $files 2>&1 | grep "warning:" | cut -d: -f1 | sort -u
  echo "clang-format: the files above need formatting (run: clang-format -i FILE)"
  exit 1
fi
echo "clang-format: ok"
