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
  ${STM32_DIR}/stm32_bxcan.c ${STM32_DIR}/bxcan_timing.c ${STM32_DIR}/hil_feed.c
  ${STM32_DIR}/libc_min.c)
# The size-written mem*/strlen/__udivmoddi4 (libc_min.c): their loops must stay loops, not
# become calls of memcpy/memset (themselves).
set_source_files_properties(${STM32_DIR}/libc_min.c PROPERTIES COMPILE_OPTIONS -fno-tree-loop-distribute-patterns)

set(STM32_LDSCRIPT ${STM32_DIR}/stm32f205rf.ld)
# Main stack (MSP, interrupts nest on it): at least the worst case the footprint script
# computes from the call graphs (it fails the build's check otherwise).
set(STM32_STACK_SIZE 2560 CACHE STRING "Main stack bytes of the STM32 image")

# Board-level core options (oa_config.h), to fit the 8 KB RAM budget with the vehicle filter in:
# - the vehicle filter (OA_WITH_VKF, STM32_WITH_VKF below; 0 builds it out for a smaller part);
# - the GPS byte ring holds 256 bytes = 267 ms at 9600 baud, far more than the main loop's
#   longest pass (an LS epoch, ~1.5 ms at 120 MHz), instead of 1024;
# - the sample ring holds 8 samples (0.8 s at 10 Hz) instead of 32: the main loop takes a sample
#   every pass and its longest pass is that ~1.5 ms epoch, so one slot is ever in use (the HIL
#   image pushes one and polls until idle); 192 B of RAM;
# - LS windows up to 10 s instead of 60 (thesis and board default: 3 s): the epoch ring (24 B
#   per epoch) holds 11 epochs, 1.2 KB less (240 B less than the former 20 s). A solve uses only
#   the newest window's epochs, so results equal the host's for any window the board accepts
#   (oa_nav_init refuses a longer one: OA_ERR_INVAL).
# - no scale-factor estimator (OA_WITH_ASF_EST 0): its history and state (680 B RAM, 2 KB
#   flash) do not fit; oa_app_init refuses asf_est != 0 on the board (docs/firmware.md).
# OA_DELAY_BUFFER_SAMPLES stays at the host's 64: an epoch is applied when the next second's
# first sentence closes it, 10 ticks after it opened, so its GPS speed is latency (20) + 10 =
# 30 ticks old, and 40 after one skipped second; 32 would reject that one where the host
# accepts it (docs/firmware.md).
# - the vehicle filter and the GPS grade it needs (STM32_WITH_VKF: OA_WITH_VKF, OA_WITH_GRADE),
#   the board's default; the thesis' RLS strategy (OA_WITH_RLS 0) is built out to make room
#   for them (2.5 KB; the other five thesis strategies stay). -DSTM32_WITH_VKF=0 builds the
#   filter and grade out and RLS back in (the thesis' baseline is then the board's default).
#   (RLS on the board: -DSTM32_WITH_VKF=0.)
# - no pitch states in the vehicle filter (OA_WITH_VKF_PITCH 0): the board has no gyro input
#   (hal/stm32f2 feeds no G records), and the raw-angle history is 512 B of RAM; oa_app_init
#   refuses gyro_pitch with the vehicle filter on it.
if(NOT DEFINED STM32_WITH_VKF)
  set(STM32_WITH_VKF 1)
endif()
if(STM32_WITH_VKF)
  set(STM32_WITH_RLS 0)
else()
  set(STM32_WITH_RLS 1)
endif()
set(STM32_CORE_OPTIONS OA_UART_RING_SIZE=256 OA_ADC_RING_SIZE=8 OA_LS_WINDOW_MAX_S=10
  OA_WITH_DR=0 OA_WITH_LATENCY_EST=0 OA_WITH_ASF_EST=0 OA_WITH_VKF_PITCH=0)
# On oa_base, the layer that holds oa_config.h: every library above it (core, drivers, app)
# and the images inherit them.
target_compile_definitions(oa_base PUBLIC ${STM32_CORE_OPTIONS} OA_WITH_VKF=${STM32_WITH_VKF}
  OA_WITH_GRADE=${STM32_WITH_VKF} OA_WITH_RLS=${STM32_WITH_RLS})

# -Os still runs the second instruction-scheduling pass, whose reordering lengthens register
# lifetimes (more spills) for a pipeline with little to hide on the M3: ~60 B of the image.
# On the core (the bench image links the same library), the drivers and both images.
set(STM32_SIZE_FLAGS -fno-schedule-insns2)


foreach(variant oneaxis oneaxis-hil)
  add_executable(${variant}.elf ${STM32_DIR}/main.c ${STM32_BOARD_SOURCES})
  target_include_directories(${variant}.elf PRIVATE ${STM32_DIR})
  target_link_libraries(${variant}.elf PRIVATE oa_app)
  target_compile_options(${variant}.elf PRIVATE ${ONEAXIS_FIRMWARE_WARNINGS} -ffreestanding
    -fcallgraph-info=su ${STM32_SIZE_FLAGS})
  if(variant STREQUAL "oneaxis-hil")
    target_compile_definitions(${variant}.elf PRIVATE OA_BOARD_HIL=1)
  endif()
  target_link_options(${variant}.elf PRIVATE -T${STM32_LDSCRIPT} -nostartfiles --specs=nano.specs
    --specs=nosys.specs -Wl,--defsym=OA_STACK_SIZE=${STM32_STACK_SIZE}
    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${variant}.map -Wl,--print-memory-usage)
  set_target_properties(${variant}.elf PROPERTIES LINK_DEPENDS ${STM32_LDSCRIPT})
  add_custom_command(TARGET ${variant}.elf POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${variant}.elf> ${CMAKE_CURRENT_BINARY_DIR}/${variant}.bin
    COMMAND ${ONEAXIS_PYTHON} ${STM32_DIR}/tools/footprint.py --size arm-none-eabi-size
      --elf $<TARGET_FILE:${variant}.elf> --objdir ${CMAKE_BINARY_DIR}
      --out ${CMAKE_CURRENT_BINARY_DIR}/${variant}.footprint.txt
    VERBATIM)
endforeach()

# Call graphs of every firmware library too, so the worst-case stack covers every frame.
foreach(lib oa_base oa_core oa_drivers oa_app)
  target_compile_options(${lib} PRIVATE -fcallgraph-info=su)
endforeach()
