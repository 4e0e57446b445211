#!/usr/bin/env bash
# The house style: every C++ file of src/ and test/ is as clang-format (the repository's
# .clang-format) writes it. Skipped where clang-format is not installed.
# Usage: format_test.sh REPO_ROOT      Fix a failure with: run/format.sh
set -euo pipefail
root=$1
if ! command -v clang-format >/dev/null; then
  echo "SKIP (format): clang-format is not installed (Debian: apt-get install clang-format)"
  exit 0
fi
cd "$root"
bad=0
while IFS= read -r f; do
  if ! clang-format --style=file --dry-run --Werror "$f" >/dev/null 2>&1; then
    echo "format: $f differs from clang-format's output (run run/format.sh)"
    bad=$((bad + 1))
  fi
done < <(find src test -name '*.cpp' -o -name '*.h' | sort)
echo "format: $bad file(s) not in the house style ($(clang-format --version | head -1))"
[ "$bad" -eq 0 ]
