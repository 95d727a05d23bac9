#!/usr/bin/env bash
# Fail when an STM32 image exceeds the budget stated in docs/firmware.md (the line
# "Budget: **flash N bytes, RAM M bytes**"), when its computed worst-case stack exceeds its
# stack, or when it links a float helper or the heap; print the footprint of both images
# and the size of the Cortex-M0 core beside them.
# Usage: check_footprint.sh SOURCE_DIR
set -euo pipefail
: "${ONEAXIS_PYTHON:?the Python interpreter of the build (ctest sets it from the CMake variable ONEAXIS_PYTHON)}"
src=$1
doc=$src/docs/firmware.md
budget=$(grep -oE 'Budget: \*\*flash [0-9]+ bytes, RAM [0-9]+ bytes\*\*' "$doc" | head -1) ||
  { echo "footprint: no budget line in $doc"; exit 1; }
flash=$(echo "$budget" | sed -E 's/.*flash ([0-9]+) bytes.*/\1/')
ram=$(echo "$budget" | sed -E 's/.*RAM ([0-9]+) bytes.*/\1/')
echo "footprint: budget from docs/firmware.md: flash $flash bytes, RAM $ram bytes"
status=0
for img in oneaxis oneaxis-hil; do
  elf=$src/build/cortex-m3/hal/stm32f2/$img.elf
  [ -f "$elf" ] || { echo "footprint: $elf not built"; exit 1; }
  # The whole image, board code included, is integer-only and heap-free.
  bad=$(arm-none-eabi-nm "$elf" | awk '{print $NF}' | grep -E '^(__aeabi_[fd]|__aeabi_[fd]2|__.*[sd]f[0-9]?i?$|malloc$|calloc$|realloc$|free$|_malloc_r$|_free_r$|_sbrk$)' || true)
  if [ -n "$bad" ]; then
    echo "footprint: FAIL: $img.elf links float or heap symbols: $bad"
    status=1
  else
    echo "footprint: $img.elf: no float helper, no heap symbol"
  fi
  "$ONEAXIS_PYTHON" "$src/hal/stm32f2/tools/footprint.py" --elf "$elf" --objdir "$src/build/cortex-m3" \
    --budget-flash "$flash" --budget-ram "$ram" --check-stack || status=1
done
for cpu in cortex-m3 cortex-m0; do
  [ -d "$src/build/$cpu" ] || { echo "footprint: build/$cpu not built (cross.$cpu.core builds it)"; continue; }
  libs=$(find "$src/build/$cpu" -name 'liboa_base.a' -o -name 'liboa_core.a' -o -name 'liboa_drivers.a' -o -name 'liboa_app.a' | sort)
  if [ -n "$libs" ]; then
    arm-none-eabi-size -t $libs | tail -1 | awk -v p="$cpu" '{print "footprint: "p" core+drivers (all objects, before gc): text="$1" data="$2" bss="$3}'
  fi
done
exit $status
