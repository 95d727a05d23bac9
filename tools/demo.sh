#!/usr/bin/env bash
# tools/demo.sh - the main job in one command: simulate a car-highway drive (tilt steps at
# 90-170 s and 220-300 s), replay it through the firmware core with the default estimator (the
# vehicle filter, docs/estimation.md),
# print the summary, and write plots into build/demo/.
#
# Works on a fresh clone of Debian 12 with gcc, cmake and git: tools/deps.sh installs the
# rest (the build packages, and python3-matplotlib for the plots).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/deps.sh demo
cmake --preset host-release >/dev/null
cmake --build --preset host-release -j2 >/dev/null
py=$(sed -n 's/^ONEAXIS_PYTHON:FILEPATH=//p' build/host-release/CMakeCache.txt) # the build's interpreter (CMake ONEAXIS_PYTHON)
cli=build/host-release/tools/oneaxis/oneaxis
out=build/demo
mkdir -p "$out"
"$cli" simulate --scenario car-highway --seed 1 --gyro -o "$out/car-highway.log" # with its pitch-rate gyro
"$cli" replay "$out/car-highway.log" --csv "$out/car-highway-default.csv" \
  --nmea-out "$out/car-highway.nmea" --candump "$out/car-highway.candump"
# the same drive with its gyro: the vehicle filter then estimates the pitch and the gyro's bias too
echo "demo: with the gyro (--gyro):"
"$cli" replay "$out/car-highway.log" --gyro --csv "$out/car-highway-gyro.csv" | grep -E "speed error|distance error"
# the thesis' two remedies for the tilt steps, for the plot
"$cli" replay "$out/car-highway.log" --quiet --strategy limit-nudge --limit 1 --csv "$out/car-highway-nudge.csv" >/dev/null
"$cli" replay "$out/car-highway.log" --quiet --strategy limit-relearn --limit 1 --csv "$out/car-highway-relearn.csv" >/dev/null
"$py" tools/plot_replay.py -o "$out" --prefix car-highway --title "car-highway (simulated)" \
  "default=$out/car-highway-default.csv" "default+gyro=$out/car-highway-gyro.csv" "limit-nudge=$out/car-highway-nudge.csv" \
  "limit-relearn=$out/car-highway-relearn.csv"
echo "demo: log, CSVs, serial output, candump and plots are in $out/"
