#!/usr/bin/env bash
# One HIL comparison: `oneaxis simulate` a SCENARIO as a oneaxis log, run it on the host
# (`oneaxis replay LOG --nmea-out`, and host_ref for the full-precision solutions) and on
# oneaxis-hil.elf under QEMU netduino2 (lockstep feed), and compare: every serial sentence,
# every per-sample solution value.
# Usage: run_hil_scenario.sh SCENARIO HIL_ELF WORKDIR ONEAXIS HOST_REF [SECONDS [BAD_RECORDS]]
# With BAD_RECORDS > 0, that many malformed HIL records are mixed into the feed: the board
# must count them, exit 1, and still produce exactly the host's results.
set -euo pipefail
: "${ONEAXIS_PYTHON:?the Python interpreter of the build (ctest sets it from the CMake variable ONEAXIS_PYTHON)}"
scenario=$1 elf=$2 work=$3 oneaxis=$4 host_ref=$5 seconds=${6:-120} bad=${7:-0}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"
name=$scenario
[ "$bad" = 0 ] || name=$scenario-bad$bad
log=$work/$name.log
"$oneaxis" simulate --scenario "$scenario" --seconds "$seconds" -o "$log"
"$oneaxis" replay "$log" --quiet --nmea-out "$work/$name.replay.out"
"$host_ref" "$log" "$work/$name.host.sol" "$work/$name.host_ref.out"
# host_ref must be the replay (same calls, same output) for its solutions to stand for it
cmp "$work/$name.replay.out" "$work/$name.host_ref.out"
"$ONEAXIS_PYTHON" "$here/qemu_run.py" --elf "$elf" --mode hil --events "$log" \
  --out "$work/$name.qemu.out" --costs "$work/$name.costs" --solutions "$work/$name.qemu.sol" --inject-bad "$bad" --timeout 90
"$ONEAXIS_PYTHON" "$here/compare_outputs.py" "$work/$name.replay.out" "$work/$name.qemu.out" \
  --min-sentences "$(grep -c '^[0-9]* A ' "$log")" --solutions "$work/$name.host.sol" "$work/$name.qemu.sol"
