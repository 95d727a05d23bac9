#!/usr/bin/env bash
# The outputs of the whole firmware app on real data: oneaxis imports the comma2k19 minute
# (real RAV4 accelerometer + u-blox GNSS) and replays it through oa_app; its serial and CAN
# output are judged by the ecosystem's decoders: every CAN frame decoded by canmatrix with the
# DBC (ids known, CRCs valid, counters continuous, values in range), every $POAX line parsed by
# pynmea2 with its checksum, and every decoded value compared with the solution the core
# reported for that sample (replay --csv).
# Usage: check_app_outputs.sh ONEAXIS_CLI SHARED_DATA WORKDIR PYTHON TESTS_OUTPUT_DIR DBC
set -euo pipefail
cli=$1 data=$2 work=$3 py=$4 here=$5 dbc=$6
mkdir -p "$work"
"$cli" import comma2k19 "$data/comma2k19-rav4" -o "$work/app-comma.log"
"$cli" replay "$work/app-comma.log" --candump "$work/app.candump" --nmea-out "$work/app.nmea" \
  --csv "$work/app.csv" --json >"$work/app.json"
echo "replay: $(cat "$work/app.json")"
status=0
"$py" "$here/can_decode.py" --dbc "$dbc" "$work/app.candump" || status=1
"$py" "$here/nmea_check.py" --poax-only "$work/app.nmea" || status=1
"$py" "$here/app_values.py" --dbc "$dbc" "$work/app.csv" "$work/app.candump" "$work/app.nmea" || status=1
exit $status
