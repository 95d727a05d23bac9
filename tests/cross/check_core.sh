#!/usr/bin/env bash
# Cross-compile the core for a Cortex-M CPU through its preset and prove the objects are
# integer-only and heap-free: no soft-float helper (__aeabi_f*, __aeabi_d*, the libgcc
# __*sf*/__*df* names) and no malloc/calloc/realloc/free referenced.
# Usage: check_core.sh SOURCE_DIR PRESET
set -euo pipefail
src=$1 preset=$2
cd "$src"
cmake --workflow --preset "$preset" >"build/$preset.log" 2>&1 || { cat "build/$preset.log"; exit 1; }
bin="build/$preset"
libs=$(find "$bin" -name 'liboa_base.a' -o -name 'liboa_core.a' -o -name 'liboa_drivers.a' -o -name 'liboa_app.a' | sort)
[ -n "$libs" ] || { echo "no core libraries built under $bin"; exit 1; }
status=0
for lib in $libs; do
  undef=$(arm-none-eabi-nm -u "$lib" | awk '/ U /{print $2}' | sort -u)
  bad=$(printf '%s\n' "$undef" | grep -E '^(__aeabi_[fd]|__aeabi_[fd]2|__.*[sd]f[0-9]?$|__.*[sd]f[0-9]?i?$|malloc$|calloc$|realloc$|free$|_malloc_r$|_free_r$)' || true)
  echo "$preset: $(basename "$lib"): $(printf '%s\n' "$undef" | grep -c . || true) undefined symbol(s): $(printf '%s ' $undef)"
  if [ -n "$bad" ]; then
    echo "$preset: FAIL: $(basename "$lib") references float or heap: $bad"
    status=1
  fi
done
arm-none-eabi-size -t $libs | tail -1 | awk -v p="$preset" '{print p": core text="$1" data="$2" bss="$3" (arm-none-eabi-size -t, all objects)"}'
[ $status -eq 0 ] && echo "$preset: OK: no float helper, no heap"
exit $status
