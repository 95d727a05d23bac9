#!/usr/bin/env bash
# One HIL comparison: simulate SCENARIO as a oneaxis log, run it through the host build of
# the app and through oneaxis-hil.elf on QEMU netduino2 (lockstep feed), compare outputs.
#
# Usage: run_hil_scenario.sh SCENARIO HIL_ELF WORKDIR SIMULATOR HOST_MODE HOST_TOOL
#   SIMULATOR  the oneaxis tool (`oneaxis simulate --scenario S --seconds 120 -o LOG`),
#              or "gen" for tests/qemu/gen_scenario.py
#   HOST_MODE  "replay": HOST_TOOL is oneaxis (`oneaxis replay LOG --nmea-out FILE`);
#              "host-ref": HOST_TOOL is host_ref (the stand-in app on the host)
set -euo pipefail
scenario=$1 elf=$2 work=$3 sim=$4 mode=$5 tool=$6
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"
log=$work/$scenario.log
host_out=$work/$scenario.host.out
if [ "$sim" = gen ]; then
  /usr/bin/python3 "$here/gen_scenario.py" --scenario "$scenario" --out "$log"
else
  "$sim" simulate --scenario "$scenario" --seconds 120 -o "$log"
fi
if [ "$mode" = replay ]; then
  "$tool" replay "$log" --quiet --nmea-out "$host_out"
else
  "$tool" "$log" "$host_out"
fi
/usr/bin/python3 "$here/qemu_run.py" --elf "$elf" --mode hil --events "$log" \
  --out "$work/$scenario.qemu.out" --costs "$work/$scenario.costs" --timeout 90
/usr/bin/python3 "$here/compare_outputs.py" "$host_out" "$work/$scenario.qemu.out" \
  --min-sentences "$(grep -c '^[0-9]* A ' "$log")"
