# QEMU image tests (label qemu): the STM32F205 image on Debian's qemu-system-arm
# (-M netduino2, -icount shift=0,sleep=off, semihosting exit), run from the host tree.
#
#   qemu.image              cross-build build/cortex-m3 (cmake --workflow --preset cortex-m3)
#   qemu.footprint          both images within the budget of docs/firmware.md
#   qemu.hil.<scenario>     oneaxis-hil.elf (its default: the vehicle filter and the GPS grade,
#                           as the host's) fed a simulated drive in lockstep; its serial
#                           output must equal `oneaxis replay`'s, sentence for sentence, and
#                           its solution after every sample the host's, value for value
#   qemu.adc                oneaxis.elf sampling the emulated ADC at 10 Hz, end to end
find_program(QEMU_SYSTEM_ARM qemu-system-arm REQUIRED)
find_program(ARM_NONE_EABI_GCC arm-none-eabi-gcc REQUIRED)

set(QEMU_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(QEMU_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
set(QEMU_ELF_DIR ${CMAKE_SOURCE_DIR}/build/cortex-m3/hal/stm32f2)

# The host side: `oneaxis simulate` writes the log, `oneaxis replay --nmea-out` is the host
# run of the serial output; host_ref (same calls as the replay) adds the full-precision
# solution after every sample, which the HIL image reports in its acks.
add_executable(qemu_host_ref host_ref.c)
target_link_libraries(qemu_host_ref PRIVATE oa_app)
target_compile_options(qemu_host_ref PRIVATE -Wall -Wextra -Werror)

add_test(NAME qemu.image
  COMMAND sh -c "cmake --workflow --preset cortex-m3 > build/cortex-m3.qemu-image.log 2>&1 || { cat build/cortex-m3.qemu-image.log; exit 1; }"
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(qemu.image PROPERTIES LABELS qemu FIXTURES_SETUP qemu_image
  RESOURCE_LOCK cross-cortex-m3 TIMEOUT 300)

add_test(NAME qemu.footprint COMMAND ${QEMU_DIR}/check_footprint.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(qemu.footprint PROPERTIES LABELS "qemu;footprint" FIXTURES_REQUIRED qemu_image
  RESOURCE_LOCK cross-cortex-m3 TIMEOUT 60)

foreach(scenario car-level car-highway)
  add_test(NAME qemu.hil.${scenario}
    COMMAND ${QEMU_DIR}/run_hil_scenario.sh ${scenario} ${QEMU_ELF_DIR}/oneaxis-hil.elf ${QEMU_WORK}
      $<TARGET_FILE:oneaxis> $<TARGET_FILE:qemu_host_ref>)
  set_tests_properties(qemu.hil.${scenario} PROPERTIES LABELS qemu FIXTURES_REQUIRED qemu_image TIMEOUT 120)
endforeach()

# Malformed feed records are counted and dropped; nothing accepted is lost (same results).
add_test(NAME qemu.hil.bad-records
  COMMAND ${QEMU_DIR}/run_hil_scenario.sh car-level ${QEMU_ELF_DIR}/oneaxis-hil.elf ${QEMU_WORK}
    $<TARGET_FILE:oneaxis> $<TARGET_FILE:qemu_host_ref> 20 3)
set_tests_properties(qemu.hil.bad-records PROPERTIES LABELS qemu FIXTURES_REQUIRED qemu_image TIMEOUT 60)

# The budget check itself: a budget below the image must fail.
add_test(NAME qemu.footprint.over-budget
  COMMAND sh -c "${ONEAXIS_PYTHON} '${CMAKE_SOURCE_DIR}/hal/stm32f2/tools/footprint.py' --elf '${QEMU_ELF_DIR}/oneaxis.elf' --objdir '${CMAKE_SOURCE_DIR}/build/cortex-m3' --budget-flash 16384 --budget-ram 4096 > over-budget.txt; rc=$?; grep 'FAIL' over-budget.txt; grep -q 'FAIL flash [0-9]* > budget 16384' over-budget.txt && grep -q 'FAIL ram [0-9]* > budget 4096' over-budget.txt && [ $rc -eq 1 ]"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(qemu.footprint.over-budget PROPERTIES LABELS "qemu;footprint" FIXTURES_REQUIRED qemu_image
  RESOURCE_LOCK cross-cortex-m3 TIMEOUT 60)

add_test(NAME qemu.adc
  COMMAND ${ONEAXIS_PYTHON} ${QEMU_DIR}/qemu_run.py --elf ${QEMU_ELF_DIR}/oneaxis.elf --mode adc
    --samples 600 --out ${QEMU_WORK}/adc.qemu.out --timeout 60)
set_tests_properties(qemu.adc PROPERTIES LABELS qemu FIXTURES_REQUIRED qemu_image TIMEOUT 90)

# The shell scripts above run Python helpers with the build's interpreter.
set_property(TEST qemu.footprint qemu.hil.car-level qemu.hil.car-highway qemu.hil.bad-records
  APPEND PROPERTY ENVIRONMENT ONEAXIS_PYTHON=${ONEAXIS_PYTHON})
