#!/usr/bin/env bash
# Static checks of firmware/, drivers/ and hal/ (ctest label "static", docs/reliability.md).
# Usage: static_checks.sh MODE SOURCE_DIR [HOST_BUILD_DIR]
#   cppcheck      cppcheck --enable=warning,style,performance,portability, inline suppressions
#                 only (each one commented where it stands)
#   tidy-host     clang-tidy (.clang-tidy: bugprone-*, cert-*, clang-analyzer-*) over every
#                 firmware/drivers/hal file of the host build's compile_commands.json
#   tidy-stm32    the same for the hal/stm32f2 files only the cross build compiles, as
#                 thumbv7m-none-eabi, freestanding
#   image-heap    the STM32 images (build/cortex-m3/hal/stm32f2/*.elf, built here if absent)
#                 define and reference no malloc/free/realloc/calloc/_sbrk
#   house-rules   firmware/ and drivers/: no float/double, only <stdint.h> <stdbool.h>
#                 <stddef.h> <string.h> from libc (and the freestanding <stdatomic.h>)
# A missing tool is a failure, not a skip (tools/deps.sh installs them).
set -euo pipefail
mode=$1 src=$2 host=${3:-}
cd "$src"
need() { command -v "$1" >/dev/null || { echo "static: $1 missing: tools/deps.sh" >&2; exit 1; }; }
case "$mode" in
cppcheck)
  need cppcheck
  out=$(cppcheck --enable=warning,style,performance,portability --error-exitcode=1 --inline-suppr -q --std=c11 \
        -Ifirmware -Idrivers -Ihal/replay -Ihal/linux -Ihal/stm32f2 \
        --template='{file}:{line}: {severity} {id}: {message}' firmware drivers hal 2>&1) && rc=0 || rc=$?
  files=$(find firmware drivers hal -name '*.c' | wc -l)
  supp=$(grep -rc 'cppcheck-suppress' firmware drivers hal | awk -F: '{s += $2} END {print s}')
  [ -n "$out" ] && printf '%s\n' "$out"
  echo "cppcheck $(cppcheck --version | awk '{print $2}'): files=$files findings=$(printf '%s' "$out" | grep -c ': ' || true) inline_suppressions=$supp rc=$rc"
  exit $rc
  ;;
tidy-host)
  need run-clang-tidy; need clang-tidy
  [ -f "$host/compile_commands.json" ] || { echo "static: no $host/compile_commands.json" >&2; exit 1; }
  : "${ONEAXIS_PYTHON:?the Python interpreter of the build (ctest sets it from the CMake variable ONEAXIS_PYTHON)}"
  files=$("$ONEAXIS_PYTHON" -c "import json,sys; print(len({e['file'] for e in json.load(open(sys.argv[1])) if any(d in e['file'] for d in ('/firmware/','/drivers/','/hal/'))}))" "$host/compile_commands.json")
  out=$(run-clang-tidy -p "$host" -j 2 -quiet "$src/(firmware|drivers|hal)/" 2>&1) && rc=0 || rc=$?
  findings=$(printf '%s\n' "$out" | sed 's/\x1b\[[0-9;]*m//g' | grep -E '^/.*: (warning|error): ' | sort -u || true)
  [ -n "$findings" ] && printf '%s\n' "$findings"
  echo "clang-tidy $(clang-tidy --version | awk '/version/{print $NF}') host: files=$files findings=$(printf '%s' "$findings" | grep -c . || true) rc=$rc"
  exit $rc
  ;;
tidy-stm32)
  need clang-tidy; need clang
  files=(hal/stm32f2/main.c hal/stm32f2/startup.c hal/stm32f2/stm32_adc.c hal/stm32f2/stm32_board.c
         hal/stm32f2/stm32_bxcan.c hal/stm32f2/stm32_iwdg.c hal/stm32f2/stm32_tim.c hal/stm32f2/stm32_usart.c)
  out=$(clang-tidy -quiet "${files[@]}" -- --target=thumbv7m-none-eabi -ffreestanding -nostdinc \
        -isystem "$(clang -print-resource-dir)/include" -std=c11 -Ihal/stm32f2 -Ifirmware -Idrivers \
        -DOA_OPTIONS_FILE='"oa_board_options.h"' 2>&1) && rc=0 || rc=$?
  findings=$(printf '%s\n' "$out" | sed 's/\x1b\[[0-9;]*m//g' | grep -E ': (warning|error): ' | sort -u || true)
  [ -n "$findings" ] && printf '%s\n' "$findings"
  echo "clang-tidy stm32f2 (thumbv7m): files=${#files[@]} findings=$(printf '%s' "$findings" | grep -c . || true) rc=$rc"
  exit $rc
  ;;
image-heap)
  need arm-none-eabi-nm
  if ! ls build/cortex-m3/hal/stm32f2/*.elf >/dev/null 2>&1; then
    cmake --workflow --preset cortex-m3 >build/cortex-m3-static.log 2>&1 || { tail -20 build/cortex-m3-static.log; exit 1; }
  fi
  status=0 n=0
  for elf in build/cortex-m3/hal/stm32f2/*.elf; do
    n=$((n + 1))
    bad=$(arm-none-eabi-nm "$elf" | awk '{print $NF}' | grep -xE '(_?malloc|_?free|_?realloc|_?calloc|_malloc_r|_free_r|_realloc_r|_calloc_r|_sbrk|_sbrk_r)' | sort -u || true)
    if [ -n "$bad" ]; then
      echo "image-heap: FAIL: $elf has $(echo $bad)"
      status=1
    else
      echo "image-heap: $(basename "$elf"): no malloc/free/realloc/calloc/_sbrk ($(arm-none-eabi-nm "$elf" | wc -l) symbols)"
    fi
  done
  [ $n -gt 0 ] || { echo "image-heap: no image under build/cortex-m3/hal/stm32f2"; exit 1; }
  exit $status
  ;;
house-rules)
  # comments stripped first (they may say "float"); string literals are kept
  bad=0
  for f in firmware/*.[ch] drivers/*.[ch]; do
    code=$(sed -e 's://.*$::' "$f" | perl -0pe 's:/\*.*?\*/::gs')
    if printf '%s\n' "$code" | grep -nwE 'float|double|long double' >/dev/null; then
      echo "house-rules: $f uses float/double:"; printf '%s\n' "$code" | grep -nwE 'float|double' | head -3; bad=1
    fi
    # <stdatomic.h>: a C11 freestanding header (no libc code), used by oa_ring on hosts only
    inc=$(grep -oE '^ *#include <[^>]+>' "$f" | grep -vE '<(stdint|stdbool|stddef|string|stdatomic)\.h>' || true)
    if [ -n "$inc" ]; then
      echo "house-rules: $f includes $inc"; bad=1
    fi
  done
  echo "house-rules: $(ls firmware/*.[ch] drivers/*.[ch] | wc -l) files, $([ $bad -eq 0 ] && echo OK || echo FAIL)"
  exit $bad
  ;;
*) echo "usage: static_checks.sh cppcheck|tidy-host|tidy-stm32|image-heap|house-rules SOURCE_DIR [HOST_BUILD_DIR]" >&2; exit 2 ;;
esac
