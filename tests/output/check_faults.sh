#!/usr/bin/env bash
# can_decode.py must catch what it is there to catch: a lost frame (counter gap), a corrupted
# byte (CRC error) and a DBC that drifted from the code (one factor changed); nmea_check.py
# a sentence whose checksum no longer matches.
# Usage: check_faults.sh PYTHON can_decode.py nmea_check.py DBC OUTDIR
set -euo pipefail
py=$1 decoder=$2 nmea=$3 dbc=$4 dir=$5
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
status=0
# the first 1000 frames (about 30 s of boundary values) are enough to show each fault, and quick
head -n 1000 "$dir/frames.log" >"$tmp/frames.log"
head -n 1000 "$dir/frames.jsonl" >"$tmp/frames.jsonl"

# drop the 3rd OA_Motion frame; flip the first data nibble of the 2nd OA_Distance frame
awk '/ 300#/ { m++; if (m == 3) next }
     / 301#/ { d++; if (d == 2) { split($3, a, "#"); c = substr(a[2], 1, 1); c = (c == "0") ? "1" : "0";
                                   $3 = a[1] "#" c substr(a[2], 2) } }
     { print }' "$tmp/frames.log" >"$tmp/tampered.log"
out=$("$py" "$decoder" --dbc "$dbc" "$tmp/tampered.log" 2>/dev/null) && rc=0 || rc=$?
echo "tampered log: $out (exit $rc)"
if [ $rc -eq 0 ] || ! grep -q 'counter_gaps=1 crc_errors=1 ' <<<"$out"; then
  echo "check_faults: FAIL: a dropped frame and a corrupted byte must give counter_gaps=1 crc_errors=1"
  status=1
fi

# the DBC says 0.01 m/s per bit for Motion_Speed while the code packs 0.001
sed 's/SG_ Motion_Speed : 0|24@1- (0.001,0)/SG_ Motion_Speed : 0|24@1- (0.01,0)/' "$dbc" >"$tmp/drifted.dbc"
if cmp -s "$dbc" "$tmp/drifted.dbc"; then
  echo "check_faults: FAIL: could not alter Motion_Speed in $dbc"
  status=1
fi
out=$("$py" "$decoder" --dbc "$tmp/drifted.dbc" "$tmp/frames.log" --expect "$tmp/frames.jsonl" 2>/dev/null) && rc=0 || rc=$?
echo "drifted DBC: $out (exit $rc)"
if [ $rc -eq 0 ] || grep -q ' mismatches=0 ' <<<"$out"; then
  echo "check_faults: FAIL: a changed factor must give mismatches"
  status=1
fi
# one changed character in the 5th sentence: pynmea2 must refuse its checksum
awk 'NR == 5 { sub(/,/, ",1") } { print }' "$dir/sentences.nmea" >"$tmp/tampered.nmea"
out=$("$py" "$nmea" "$tmp/tampered.nmea" 2>/dev/null) && rc=0 || rc=$?
echo "tampered sentence: $out (exit $rc)"
if [ $rc -eq 0 ] || ! grep -q 'checksum_errors=1 ' <<<"$out"; then
  echo "check_faults: FAIL: a changed sentence must give checksum_errors=1"
  status=1
fi
[ $status -eq 0 ] && echo "check_faults: OK"
exit $status
