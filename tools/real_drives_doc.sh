#!/bin/bash
# Regenerate docs/real-drives.md's scorecard: the text between the two markers is replaced by
# what `oneaxis score --markdown` prints (default estimator, no options; and the thesis' --strategy window) on this checkout.
# usage: tools/real_drives_doc.sh [ONEAXIS]   (default build/host/tools/oneaxis/oneaxis)
set -euo pipefail
cd "$(dirname "$0")/.."
cli=${1:-build/host/tools/oneaxis/oneaxis}
doc=docs/real-drives.md
# two cards: the core's default (the vehicle filter) and the thesis' baseline (--strategy window)
card=$("$cli" score --markdown 2>/dev/null)
card_vehicle=$("$cli" score --markdown --strategy window 2>/dev/null)
awk -v card="$card" -v card_vehicle="$card_vehicle" '
  /<!-- scorecard: begin/ { print; print card; skip = 1; next }
  /<!-- scorecard: end/ { skip = 0 }
  /<!-- scorecard-vehicle: begin/ { print; print card_vehicle; skip = 1; next }
  /<!-- scorecard-vehicle: end/ { skip = 0 }
  !skip { print }' "$doc" > "$doc.tmp"
mv "$doc.tmp" "$doc"
echo "updated $doc"
