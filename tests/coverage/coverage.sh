#!/usr/bin/env bash
# Line and branch coverage of firmware/ and drivers/ by the host tests (ctest label "coverage").
# Usage: coverage.sh SOURCE_DIR WORK_DIR
# Builds the unit tests and the oneaxis tool with gcc --coverage in WORK_DIR (its own tree,
# -O0), runs every unit test (ctest -L unit) and whole replays of car-highway with every
# fault kind of oneaxis fault (the reliability scenarios' inputs), then prints gcovr's table
# for firmware/ and drivers/ and a last line "coverage: lines=N% branches=N%".
# Figures are printed, not asserted (docs/reliability.md lists what is not covered and why).
set -euo pipefail
src=$(cd "$1" && pwd) work=$(mkdir -p "$2" && cd "$2" && pwd)
command -v gcovr >/dev/null || { echo "coverage: gcovr missing: tools/deps.sh" >&2; exit 1; }

bld=$work/build
cmake -S "$src" -B "$bld" -DCMAKE_BUILD_TYPE=Debug -DONEAXIS_TARGET=host -DONEAXIS_TESTS=ON \
  -DCMAKE_C_FLAGS="--coverage -O0" -DCMAKE_CXX_FLAGS="--coverage -O0" -DCMAKE_EXE_LINKER_FLAGS="--coverage" \
  -DONEAXIS_SHARED_DIR="$src/../shared" >"$work/configure.log" 2>&1 || { tail -20 "$work/configure.log"; exit 1; }
# every unit test (the unit_tests target: tests/unit and its variants) and the tools' library
# tests, so that `ctest -L unit` below finds each one it lists built
tools=$(cd "$src/tests/tools" && ls test_*.c | sed 's/\.c$//')
# shellcheck disable=SC2086
cmake --build "$bld" -j2 --target oneaxis unit_tests $tools >"$work/build.log" 2>&1 || { tail -20 "$work/build.log"; exit 1; }
find "$bld" -name '*.gcda' -delete
(cd "$bld" && ctest -L unit -j2 --output-on-failure >"$work/unit.log" 2>&1) || { tail -30 "$work/unit.log"; exit 1; }
tool=$bld/tools/oneaxis/oneaxis
"$tool" simulate --scenario car-highway --seed 1 -o "$work/hw.log"
"$tool" simulate --scenario car-tilt --seed 2 --gyro -o "$work/tilt.log"
n=0
for kind in outage fix-lost corrupt drop-lf overrun adc-gap adc-dup adc-rail spike time-back midnight receiver-reset; do
  "$tool" fault --kind "$kind" "$work/hw.log" "$work/f.log" 2>/dev/null
  "$tool" replay "$work/f.log" --json --quiet --nmea-out /dev/null --candump /dev/null >/dev/null
  n=$((n + 1))
done
for s in window open-loop limit limit-nudge limit-relearn rls; do
  "$tool" replay "$work/tilt.log" --strategy "$s" --json --quiet >/dev/null
  n=$((n + 1))
done
# the beyond-the-thesis paths (issue 9), each switched on in a replay of its own: a hilly drive
# with gyro and PPS, an outage, a multipath spike every 10th fix
"$tool" simulate --scenario car-hilly --seed 3 --gyro --pps --outage 200:260 --spikes 10 -o "$work/beyond.log"
while read -r opts; do
  # shellcheck disable=SC2086
  "$tool" replay "$work/beyond.log" $opts --json --quiet >/dev/null
  n=$((n + 1))
done <<'OPTS'
--grade auto --gate 5 --zupt --sigma-noise 0.25 --nmea-out /dev/null
--grade alt --latency-est use --close-on-velocity --nmea-out /dev/null
--strategy rls --lambda 0.97 --process-noise 0.085:0.002 --sigma-noise 0.085 --jump-sigmas 3 --gyro --gyro-deadband 0.075 --dead-reckon --nmea-out /dev/null
--strategy window --window 20 --window-slide --bias-rate --gyro --asf-est use --nmea-out /dev/null
--strategy limit-relearn --asf-est report --record-raw /dev/null
--strategy limit-nudge --grade up --gate 3 --nmea-out /dev/null
--strategy rls --zupt --gate 5 --latency-est report --dead-reckon --candump /dev/null
--strategy open-loop --grade alt --sigma-noise 0.1 --dead-reckon --nmea-out /dev/null
OPTS
echo "coverage: unit tests + $n replays"
gcovr -r "$src" --object-directory "$bld" --filter "$src/firmware/" --filter "$src/drivers/" \
  --exclude-directories ".*/CMakeFiles/[0-9.]+/.*" --exclude-unreachable-branches \
  --txt "$work/coverage.txt" --print-summary >"$work/summary.txt" 2>"$work/gcovr.log"
cat "$work/coverage.txt"
lines=$(awk '/^lines:/{print $2}' "$work/summary.txt")
branches=$(awk '/^branches:/{print $2}' "$work/summary.txt")
echo "coverage: lines=$lines branches=$branches (firmware/ and drivers/, gcovr $(gcovr --version | head -1 | awk '{print $2}'))"
