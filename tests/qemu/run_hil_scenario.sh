#!/usr/bin/env bash
# One HIL comparison: simulate SCENARIO as a oneaxis log, run it through the host build of
# the app and through oneaxis-hil.elf on QEMU netduino2 (lockstep feed), compare outputs.
#
# Usage: run_hil_scenario.sh SCENARIO HIL_ELF WORKDIR oneaxis ONEAXIS_TOOL
#        run_hil_scenario.sh SCENARIO HIL_ELF WORKDIR stand-in HOST_REF
# "oneaxis": `oneaxis simulate` writes the log and `oneaxis replay --nmea-out` is the host
# run (once firmware/oa_app.c and both commands exist); "stand-in": gen_scenario.py and
# host_ref (the stand-in app of tests/qemu/stand_in).
set -euo pipefail
scenario=$1 elf=$2 work=$3 mode=$4 tool=$5
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"
log=$work/$scenario.log
host_out=$work/$scenario.host.out
if [ "$mode" = oneaxis ]; then
  "$tool" simulate --scenario "$scenario" --seconds 120 -o "$log"
  "$tool" replay "$log" --quiet --nmea-out "$host_out"
else
  /usr/bin/python3 "$here/gen_scenario.py" --scenario "$scenario" --out "$log"
  "$tool" "$log" "$host_out"
fi
/usr/bin/python3 "$here/qemu_run.py" --elf "$elf" --mode hil --events "$log" \
  --out "$work/$scenario.qemu.out" --timeout 90
/usr/bin/python3 "$here/compare_outputs.py" "$host_out" "$work/$scenario.qemu.out" \
  --min-sentences "$(grep -c '^[0-9]* A ' "$log")"
