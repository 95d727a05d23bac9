#!/bin/sh
# nmea_results.sh DUMP SOURCE_DIR DATA_DIR OUT [--update]: run nmea_results_dump over the
# fuzz corpora (in full), the real receivers' logs (hashed) and the generated sentences,
# and diff the result against tests/conformance/nmea_results.expected. A missing data
# folder is a failure, not a skip.
set -eu
dump=$1 src=$2 data=$3 out=$4
expected=$src/tests/conformance/nmea_results.expected
for d in "$data/gpsd" "$data/genivi-nmea"; do
    [ -d "$d" ] || { echo "nmea_results: data folder $d missing" >&2; exit 1; }
done
# sorted, so the order never depends on the file system
corpora=$(ls -d "$src"/tests/fuzz/corpus*/* | LC_ALL=C sort)
drives=$( (ls "$data"/gpsd/*.log; ls "$data"/genivi-nmea/*.txt "$data"/genivi-nmea/*.nmea) | grep -v LogFileFormat | grep -v LICENSE | LC_ALL=C sort)
# shellcheck disable=SC2086
"$dump" --full $corpora --hash $drives --generated 50000 > "$out"
if [ "${5:-}" = "--update" ]; then
    cp "$out" "$expected"
    echo "nmea_results: $expected rewritten ($(wc -l < "$out") lines)"
    exit 0
fi
if ! diff -u "$expected" "$out" > "$out.diff"; then
    echo "nmea_results: parse results differ from $expected (first differences; full diff in $out.diff):" >&2
    head -40 "$out.diff" >&2
    exit 1
fi
echo "nmea_results: $(wc -l < "$out") lines identical to $expected"
