#!/usr/bin/env bash
# Replace the configuration tables in docs/training.md (between <!-- config-keys:begin --> and
# <!-- config-keys:end -->) by the program's own: ./paco_mt10 config --markdown. Run it after
# adding or changing a config key, preset or profile; test_train_config checks the two agree.
# usage: run/config_docs.sh [BINARY] [DOC]    (defaults: ./paco_mt10 docs/training.md)
set -euo pipefail
bin=${1:-./paco_mt10}
doc=${2:-docs/training.md}
grep -q '^<!-- config-keys:begin -->$' "$doc" && grep -q '^<!-- config-keys:end -->$' "$doc" ||
  { echo "config_docs.sh: $doc has no config-keys markers" >&2; exit 2; }
tables=$(mktemp)
trap 'rm -f "$tables" "$doc.tmp"' EXIT
"$bin" config --markdown > "$tables"
# the markers kept, everything between them replaced
awk -v tables="$tables" '
  /^<!-- config-keys:begin -->$/ {
    print
    while ((getline line < tables) > 0) print line
    skip = 1
    next
  }
  /^<!-- config-keys:end -->$/ { skip = 0 }
  !skip { print }' "$doc" > "$doc.tmp"
mv "$doc.tmp" "$doc"
