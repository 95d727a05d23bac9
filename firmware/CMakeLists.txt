# The board-independent core: integer-only, no heap. Every .c here is one module.
file(GLOB ONEAXIS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(oa_core STATIC ${ONEAXIS_CORE_SOURCES})
target_include_directories(oa_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(oa_core PRIVATE ${ONEAXIS_FIRMWARE_WARNINGS})
if(NOT ONEAXIS_TARGET STREQUAL "host")
  # Freestanding: nothing from libc beyond string.h's mem* functions.
  target_compile_options(oa_core PRIVATE -ffreestanding)
endif()
