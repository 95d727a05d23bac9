# The board-independent firmware, integer-only, no heap; every .c here is one module. Three
# libraries, one per layer (docs/architecture.md, "Layers"; tests/static/layers.py checks them):
#   oa_base   the base every other layer uses and that uses nothing: error codes, fixed point,
#             the ISR ring, the NMEA checksum, the options header oa_config.h
#   oa_core   the processing modules (line reader, parser, alignment, navigator, outputs...)
#   oa_app    the application: composes oa_core with the parts in drivers/ (oa_drivers)
# oa_drivers (drivers/) sits beside oa_core on oa_base; the HALs and tools link oa_app.
set(ONEAXIS_BASE_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/oa_checksum.c ${CMAKE_CURRENT_SOURCE_DIR}/oa_fix.c
  ${CMAKE_CURRENT_SOURCE_DIR}/oa_ring.c)
set(ONEAXIS_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/oa_app.c)
file(GLOB ONEAXIS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
list(REMOVE_ITEM ONEAXIS_CORE_SOURCES ${ONEAXIS_BASE_SOURCES} ${ONEAXIS_APP_SOURCES})

add_library(oa_base STATIC ${ONEAXIS_BASE_SOURCES})
target_include_directories(oa_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The board's options header (ONEAXIS_OPTIONS_HEADER, top-level CMakeLists.txt): on oa_base,
# the layer of oa_config.h, so every library above it, the images and the tests inherit it.
if(ONEAXIS_OPTIONS_HEADER)
  target_compile_definitions(oa_base PUBLIC "OA_OPTIONS_FILE=\"${ONEAXIS_OPTIONS_HEADER}\"")
endif()

add_library(oa_core STATIC ${ONEAXIS_CORE_SOURCES})
target_link_libraries(oa_core PUBLIC oa_base)

add_library(oa_app STATIC ${ONEAXIS_APP_SOURCES})
target_link_libraries(oa_app PUBLIC oa_core oa_drivers)

foreach(lib oa_base oa_core oa_app)
  target_compile_options(${lib} PRIVATE ${ONEAXIS_FIRMWARE_WARNINGS})
  if(NOT ONEAXIS_TARGET STREQUAL "host")
    # Freestanding: nothing from libc beyond string.h's mem* functions.
    target_compile_options(${lib} PRIVATE -ffreestanding)
  endif()
endforeach()
