# oneaxis: fixed-point single-axis INS aided by GPS velocity.
#
# One tree, two kinds of build:
#   host   (ONEAXIS_TARGET=host)    firmware core + drivers + Linux/replay HALs + tools + tests
#   target (ONEAXIS_TARGET=cortex-m3 | cortex-m0)  firmware core + drivers (+ the STM32F2 image on M3)
# Pick one with `cmake --preset <name>`; see CMakePresets.json.
cmake_minimum_required(VERSION 3.25)
project(oneaxis VERSION 0.1.0 LANGUAGES C)

set(ONEAXIS_TARGET "host" CACHE STRING "host, cortex-m3 or cortex-m0")
set_property(CACHE ONEAXIS_TARGET PROPERTY STRINGS host cortex-m3 cortex-m0)
option(ONEAXIS_TESTS "Build the host test suite" ON)
option(ONEAXIS_SANITIZE "Build host code with ASan and UBSan" OFF)
# The board's options header (firmware/oa_config.h reads it first, through OA_OPTIONS_FILE):
# the STM32 board's for cortex-m3, none (the defaults of oa_config.h and the modules) elsewhere.
# The host-board preset sets it on a host build, to run the unit tests with the image's options.
if(ONEAXIS_TARGET STREQUAL "cortex-m3")
  set(ONEAXIS_OPTIONS_DEFAULT ${CMAKE_SOURCE_DIR}/hal/stm32f2/oa_board_options.h)
else()
  set(ONEAXIS_OPTIONS_DEFAULT "")
endif()
set(ONEAXIS_OPTIONS_HEADER "${ONEAXIS_OPTIONS_DEFAULT}" CACHE FILEPATH
  "Options header read first by oa_config.h (empty: the defaults)")
if(ONEAXIS_OPTIONS_HEADER AND NOT EXISTS "${ONEAXIS_OPTIONS_HEADER}")
  message(FATAL_ERROR "ONEAXIS_OPTIONS_HEADER: no file ${ONEAXIS_OPTIONS_HEADER}")
endif()

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The one Python interpreter of the build, the tests and the `oneaxis` command's helpers:
# Debian's, which has the python3-* packages tools/deps.sh installs (a pyenv or venv python3
# on PATH would lack them). Used as ${ONEAXIS_PYTHON} by every CMake file, passed to shell
# scripts as the environment variable ONEAXIS_PYTHON, compiled into tools/oneaxis/lib_py.c.
set(ONEAXIS_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter for scripts and tests")

# Warnings that every line of firmware/ and drivers/ must pass, host and target alike.
set(ONEAXIS_FIRMWARE_WARNINGS -Wall -Wextra -Wconversion -Wshadow -Wdouble-promotion
    -Wundef -Wstrict-prototypes -Wmissing-prototypes -Werror)

if(ONEAXIS_SANITIZE AND ONEAXIS_TARGET STREQUAL "host")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(firmware)
add_subdirectory(drivers)
add_subdirectory(hal)
# The Cortex-M3 cost bench image (oneaxis bench, docs/performance.md).
if(ONEAXIS_TARGET STREQUAL "cortex-m3" AND EXISTS ${CMAKE_SOURCE_DIR}/tools/bench/stm32/CMakeLists.txt)
  add_subdirectory(tools/bench/stm32)
endif()

if(ONEAXIS_TARGET STREQUAL "host")
  add_subdirectory(tools)
  if(ONEAXIS_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
endif()
