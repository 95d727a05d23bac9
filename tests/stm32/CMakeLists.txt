# Host tests of the board-independent parts of hal/stm32f2 (label stm32): bxCAN bit timing
# and mailbox packing, the HIL feed parser; and the bit timing against can-utils'
# can-calc-bit-timing (the Linux kernel's algorithm).
set(STM32_HAL_DIR ${CMAKE_SOURCE_DIR}/hal/stm32f2)
find_program(CAN_CALC_BIT_TIMING can-calc-bit-timing REQUIRED)

foreach(name can_timing hil_feed)
  add_executable(test_stm32_${name} test_stm32_${name}.c ${STM32_HAL_DIR}/bxcan_timing.c ${STM32_HAL_DIR}/hil_feed.c)
  target_include_directories(test_stm32_${name} PRIVATE ${STM32_HAL_DIR})
  target_link_libraries(test_stm32_${name} PRIVATE oa_core PkgConfig::CMOCKA)
  target_compile_options(test_stm32_${name} PRIVATE -Wall -Wextra -Werror)
  add_test(NAME stm32.${name} COMMAND test_stm32_${name})
  set_tests_properties(stm32.${name} PROPERTIES LABELS stm32)
endforeach()

add_executable(stm32_bxcan_timing_cli bxcan_timing_cli.c ${STM32_HAL_DIR}/bxcan_timing.c)
target_include_directories(stm32_bxcan_timing_cli PRIVATE ${STM32_HAL_DIR})
target_link_libraries(stm32_bxcan_timing_cli PRIVATE oa_core)
add_test(NAME stm32.can_timing_vs_can_utils
  COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_can_timing.py
    $<TARGET_FILE:stm32_bxcan_timing_cli> ${CAN_CALC_BIT_TIMING})
set_tests_properties(stm32.can_timing_vs_can_utils PROPERTIES LABELS stm32)
