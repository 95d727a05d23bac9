#!/usr/bin/env bash
# One HIL comparison: `oneaxis simulate` a SCENARIO as a oneaxis log, run it on the host
# (`oneaxis replay LOG --nmea-out`, and host_ref for the full-precision solutions) and on
# oneaxis-hil.elf under QEMU netduino2 (lockstep feed), and compare: every serial sentence,
# every per-sample solution value.
# Usage: run_hil_scenario.sh SCENARIO HIL_ELF WORKDIR ONEAXIS HOST_REF
set -euo pipefail
scenario=$1 elf=$2 work=$3 oneaxis=$4 host_ref=$5
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"
log=$work/$scenario.log
"$oneaxis" simulate --scenario "$scenario" --seconds 120 -o "$log"
"$oneaxis" replay "$log" --quiet --nmea-out "$work/$scenario.replay.out"
"$host_ref" "$log" "$work/$scenario.host.sol" "$work/$scenario.host_ref.out"
# host_ref must be the replay (same calls, same output) for its solutions to stand for it
cmp "$work/$scenario.replay.out" "$work/$scenario.host_ref.out"
/usr/bin/python3 "$here/qemu_run.py" --elf "$elf" --mode hil --events "$log" \
  --out "$work/$scenario.qemu.out" --costs "$work/$scenario.costs" --solutions "$work/$scenario.qemu.sol" --timeout 90
/usr/bin/python3 "$here/compare_outputs.py" "$work/$scenario.replay.out" "$work/$scenario.qemu.out" \
  --min-sentences "$(grep -c '^[0-9]* A ' "$log")" --solutions "$work/$scenario.host.sol" "$work/$scenario.qemu.sol"
