#!/usr/bin/env bash
# The generated log is what can-utils reads: log2asc (can-utils) must convert every line of
# frames.log, with the same identifier (29-bit ones marked "x") and the same data bytes.
# Usage: check_candump.sh OUTDIR
set -euo pipefail
dir=$1
command -v log2asc >/dev/null || { echo "check_candump: log2asc (can-utils) missing: tools/deps.sh" >&2; exit 1; }
log=$dir/frames.log
asc=$dir/frames.asc
log2asc -I "$log" vcan0 >"$asc" || { echo "candump-format: FAIL: log2asc rejected $log" >&2; exit 1; }
# candump -L "(t) vcan0 ID#HEX"  ->  "ID DLC B0 B1 ..." ; ASC "t 1 ID[x] Rx d DLC B0 ..." -> same
want=$(awk '{ split($3, a, "#"); id = a[1]; if (length(id) == 8) id = id "x"; sub(/^0+/, "", id);
              d = a[2]; n = length(d) / 2; s = id " " n; for (i = 0; i < n; i++) s = s " " substr(d, 2 * i + 1, 2); print s }' "$log")
got=$(awk '$4 == "Rx" && $5 == "d" { s = $3 " " $6; for (i = 7; i <= NF; i++) s = s " " $i; sub(/^0+/, "", s); print s }' "$asc")
lines=$(printf '%s\n' "$want" | grep -c .)
conv=$(printf '%s\n' "$got" | grep -c . || true)
ext=$(printf '%s\n' "$got" | awk '$1 ~ /x$/' | grep -c . || true)
if [ "$want" != "$got" ]; then
  diff <(printf '%s\n' "$want") <(printf '%s\n' "$got") | head -10
  echo "candump-format lines=$lines converted=$conv extended=$ext: FAIL (log2asc disagrees)"
  exit 1
fi
echo "candump-format lines=$lines converted=$conv extended=$ext: OK (can-utils log2asc reads every frame back unchanged)"
