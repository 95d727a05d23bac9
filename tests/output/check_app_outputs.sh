#!/usr/bin/env bash
# The outputs of the whole firmware app on real data: oneaxis imports the comma2k19 minute
# (real RAV4 accelerometer + u-blox GNSS), replays it through oa_app, and its serial and CAN
# output are judged by the ecosystem's decoders: every CAN frame decoded by canmatrix with the
# DBC (ids known, CRCs valid, counters continuous, values in range) and every $POAX line parsed
# by pynmea2 with its checksum.
# Usage: check_app_outputs.sh ONEAXIS_CLI SHARED_DATA WORKDIR PYTHON can_decode.py nmea_check.py DBC
set -euo pipefail
cli=$1 data=$2 work=$3 py=$4 decoder=$5 nmea=$6 dbc=$7
mkdir -p "$work"
"$cli" import comma2k19 "$data/comma2k19-rav4" -o "$work/app-comma.log"
"$cli" replay "$work/app-comma.log" --candump "$work/app.candump" --nmea-out "$work/app.nmea" --json >"$work/app.json"
echo "replay: $(cat "$work/app.json")"
status=0
"$py" "$decoder" --dbc "$dbc" "$work/app.candump" || status=1
"$py" "$nmea" --poax-only "$work/app.nmea" || status=1
exit $status
