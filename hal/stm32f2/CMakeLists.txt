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

# The board's core options (ring sizes, the longest LS window, the features built in or out)
# are in oa_board_options.h here, which oa_config.h reads first: the top-level CMakeLists.txt
# points ONEAXIS_OPTIONS_HEADER at it for cortex-m3. One knob stays a CMake variable:
# -DSTM32_WITH_VKF=0 builds the vehicle filter and the GPS grade out and the thesis' RLS
# strategy back in (oa_board_options.h derives OA_WITH_GRADE and OA_WITH_RLS from OA_WITH_VKF).
if(DEFINED STM32_WITH_VKF AND NOT STM32_WITH_VKF)
  target_compile_definitions(oa_base PUBLIC OA_WITH_VKF=0)
endif()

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
