# hal/stm32f2: the STM32F205RF image (Cortex-M3), built when ONEAXIS_TARGET is cortex-m3.
#
#   oneaxis.elf      samples from ADC1 at 10 Hz (TIM2); the production image
#   oneaxis-hil.elf  samples from recorded ADC codes on USART3 (HIL bench, QEMU test)
#
# Both run on hardware and under QEMU netduino2 (a run-time probe skips bxCAN, IWDG and
# GPIO there). After each link the footprint is printed: arm-none-eabi-size per module
# and for the image, and the worst-case stack from the -fstack-usage/-fcallgraph-info files
# (tools/stack_depth.py here).
enable_language(ASM)

set(STM32_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(STM32_BOARD_SOURCES
  ${STM32_DIR}/startup.c ${STM32_DIR}/stm32_board.c ${STM32_DIR}/stm32_usart.c
  ${STM32_DIR}/stm32_tim.c ${STM32_DIR}/stm32_adc.c ${STM32_DIR}/stm32_iwdg.c
  ${STM32_DIR}/stm32_bxcan.c ${STM32_DIR}/bxcan_timing.c ${STM32_DIR}/hil_feed.c)

set(STM32_LDSCRIPT ${STM32_DIR}/stm32f205rf.ld)
# Main stack (MSP, interrupts nest on it): at least the worst case the footprint script
# computes from the call graphs (it fails the build's check otherwise).
set(STM32_STACK_SIZE 2560 CACHE STRING "Main stack bytes of the STM32 image")

# Board-level core options (oa_config.h), to fit the 8 KB RAM budget:
# - no vehicle filter (OA_WITH_VKF 0) until issue 16's lean core makes room for it (3.5 KB of
#   flash, 140 B of RAM over the budget with it in);
# - the GPS byte ring holds 256 bytes = 267 ms at 9600 baud, far more than the main loop's
#   longest pass (an LS epoch, ~1 ms at 120 MHz), instead of 1024;
# - LS windows up to 20 s instead of 60 (thesis: 3 s): the epoch ring (24 B per epoch) and
#   oa_ls_solve's two per-epoch stack arrays (16 B per epoch) shrink by 40 epochs, 1.6 KB.
#   A solve uses only the newest window's epochs, so results equal the host's for any
#   window the board accepts (oa_nav_init refuses a longer one: OA_ERR_INVAL).
# - no scale-factor estimator (OA_WITH_ASF_EST 0): its history and state (680 B RAM, 2 KB
#   flash) do not fit; oa_app_init refuses asf_est != 0 on the board (docs/firmware.md).
# - no GPS road grade (OA_WITH_GRADE 0, issue 14): the board runs grade source OFF, and the
#   0.8 KiB it frees hold oa_align's GPS time and speed plausibility checks within 32 KiB;
#   oa_app_init refuses a grade source on the board.
target_compile_definitions(oa_core PUBLIC OA_UART_RING_SIZE=256 OA_LS_WINDOW_MAX_S=20 OA_WITH_DR=0
  OA_WITH_LATENCY_EST=0 OA_WITH_ASF_EST=0 OA_WITH_VKF=0 OA_WITH_GRADE=0)

find_package(Python3 COMPONENTS Interpreter)
set(STM32_PYTHON /usr/bin/python3)

foreach(variant oneaxis oneaxis-hil)
  add_executable(${variant}.elf ${STM32_DIR}/main.c ${STM32_BOARD_SOURCES})
  target_include_directories(${variant}.elf PRIVATE ${STM32_DIR})
  target_link_libraries(${variant}.elf PRIVATE oa_drivers oa_core)
  target_compile_options(${variant}.elf PRIVATE ${ONEAXIS_FIRMWARE_WARNINGS} -ffreestanding
    -fcallgraph-info=su)
  if(variant STREQUAL "oneaxis-hil")
    target_compile_definitions(${variant}.elf PRIVATE OA_BOARD_HIL=1)
  endif()
  target_link_options(${variant}.elf PRIVATE -T${STM32_LDSCRIPT} -nostartfiles --specs=nano.specs
    --specs=nosys.specs -Wl,--defsym=OA_STACK_SIZE=${STM32_STACK_SIZE}
    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${variant}.map -Wl,--print-memory-usage)
  set_target_properties(${variant}.elf PROPERTIES LINK_DEPENDS ${STM32_LDSCRIPT})
  add_custom_command(TARGET ${variant}.elf POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${variant}.elf> ${CMAKE_CURRENT_BINARY_DIR}/${variant}.bin
    COMMAND ${STM32_PYTHON} ${STM32_DIR}/tools/footprint.py --size arm-none-eabi-size
      --elf $<TARGET_FILE:${variant}.elf> --objdir ${CMAKE_BINARY_DIR}
      --out ${CMAKE_CURRENT_BINARY_DIR}/${variant}.footprint.txt
    VERBATIM)
endforeach()

# Call graphs of the core too, so the worst-case stack covers every frame.
target_compile_options(oa_core PRIVATE -fcallgraph-info=su)
target_compile_options(oa_drivers PRIVATE -fcallgraph-info=su)

# oneaxis-full-hil.elf: the HIL image with the core the host runs by default (the vehicle
# filter and the GPS grade, issue 13), so the QEMU bit-exact comparison covers the default
# estimator while the reference images above keep to the 32 KB / 8 KB budget without it
# (issue 16's lean core is what makes room). A second copy of the core and the drivers, built
# with the host's estimator options; no call-graph files, so the reference images' stack
# analysis sees only their own frames. It fits the STM32F205RF (768 KB flash, 128 KB RAM).
file(GLOB STM32_FULL_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/firmware/*.c ${CMAKE_SOURCE_DIR}/drivers/*.c)
add_library(oa_core_full STATIC ${STM32_FULL_SOURCES})
target_include_directories(oa_core_full PUBLIC ${CMAKE_SOURCE_DIR}/firmware ${CMAKE_SOURCE_DIR}/drivers)
target_compile_options(oa_core_full PRIVATE ${ONEAXIS_FIRMWARE_WARNINGS} -ffreestanding)
target_compile_definitions(oa_core_full PUBLIC OA_UART_RING_SIZE=256 OA_LS_WINDOW_MAX_S=20 OA_WITH_DR=0
  OA_WITH_LATENCY_EST=0 OA_WITH_ASF_EST=0)
add_executable(oneaxis-full-hil.elf ${STM32_DIR}/main.c ${STM32_BOARD_SOURCES})
target_include_directories(oneaxis-full-hil.elf PRIVATE ${STM32_DIR})
target_link_libraries(oneaxis-full-hil.elf PRIVATE oa_core_full)
target_compile_options(oneaxis-full-hil.elf PRIVATE ${ONEAXIS_FIRMWARE_WARNINGS} -ffreestanding)
target_compile_definitions(oneaxis-full-hil.elf PRIVATE OA_BOARD_HIL=1)
target_link_options(oneaxis-full-hil.elf PRIVATE -T${STM32_LDSCRIPT} -nostartfiles --specs=nano.specs
  --specs=nosys.specs -Wl,--defsym=OA_STACK_SIZE=${STM32_STACK_SIZE}
  -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/oneaxis-full-hil.map -Wl,--print-memory-usage)
set_target_properties(oneaxis-full-hil.elf PROPERTIES LINK_DEPENDS ${STM32_LDSCRIPT})
