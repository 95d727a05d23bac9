# Cross toolchain for the Cortex-M targets (Debian's gcc-arm-none-eabi with newlib).
# The CPU comes from ONEAXIS_TARGET (cortex-m3 or cortex-m0), set by the preset.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_AR arm-none-eabi-ar)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy)
set(CMAKE_SIZE arm-none-eabi-size)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

if(NOT DEFINED ONEAXIS_TARGET OR ONEAXIS_TARGET STREQUAL "")
  set(ONEAXIS_TARGET cortex-m3)
endif()
set(ONEAXIS_CPU_FLAGS "-mcpu=${ONEAXIS_TARGET} -mthumb -mfloat-abi=soft")
set(CMAKE_C_FLAGS_INIT "${ONEAXIS_CPU_FLAGS} -ffunction-sections -fdata-sections -fstack-usage")
set(CMAKE_ASM_FLAGS_INIT "${ONEAXIS_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${ONEAXIS_CPU_FLAGS} -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
