#!/usr/bin/env bash
# Rewrites every C++ file of src/ and test/ in the house style (.clang-format); ctest `format`
# checks it. Usage: run/format.sh
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || { echo "format.sh: clang-format is not installed" >&2; exit 2; }
find src test -name '*.cpp' -o -name '*.h' | xargs clang-format --style=file -i
echo "format.sh: done"
