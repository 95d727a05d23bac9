#!/usr/bin/env bash
# One HIL comparison: simulate SCENARIO, run it through the host build of the app and
# through oneaxis-hil.elf on QEMU netduino2 (lockstep feed), and compare the outputs.
# Usage: run_hil_scenario.sh SCENARIO HIL_ELF HOST_REF WORKDIR
set -euo pipefail
scenario=$1 elf=$2 host_ref=$3 work=$4
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"
events=$work/$scenario.log
/usr/bin/python3 "$here/gen_scenario.py" --scenario "$scenario" --out "$events"
"$host_ref" "$events" "$work/$scenario.host.out"
/usr/bin/python3 "$here/qemu_run.py" --elf "$elf" --mode hil --events "$events" \
  --out "$work/$scenario.qemu.out" --timeout 90
/usr/bin/python3 "$here/compare_outputs.py" "$work/$scenario.host.out" "$work/$scenario.qemu.out" \
  --min-sentences "$(grep -c '^[0-9]* A ' "$events")"
