# tools/bench/stm32: oneaxis-bench.elf, the Cortex-M3 cost bench (bench_main.c), built in the
# cortex-m3 tree beside the production images. It links the same oa_app (core, drivers, base)
# (same flags, same OA_UART_RING_SIZE as the board) and the board's start-up, clock probe
# and timer code from hal/stm32f2, unchanged; it is never flashed.
set(STM32_DIR ${CMAKE_SOURCE_DIR}/hal/stm32f2)
add_executable(oneaxis-bench.elf ${CMAKE_CURRENT_SOURCE_DIR}/bench_main.c
  ${STM32_DIR}/startup.c ${STM32_DIR}/stm32_board.c ${STM32_DIR}/stm32_tim.c)
target_include_directories(oneaxis-bench.elf PRIVATE ${STM32_DIR})
target_link_libraries(oneaxis-bench.elf PRIVATE oa_app)
target_compile_options(oneaxis-bench.elf PRIVATE ${ONEAXIS_FIRMWARE_WARNINGS} -ffreestanding)
# Two app handles (~10 KB) and a 4 KB stack: the bench is not held to the board's budget.
target_link_options(oneaxis-bench.elf PRIVATE -T${STM32_DIR}/stm32f205rf.ld -nostartfiles
  --specs=nano.specs --specs=nosys.specs -Wl,--defsym=OA_STACK_SIZE=4096
  -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/oneaxis-bench.map)
