# Host test suite. Unit tests mirror firmware/ and drivers/: tests/unit/test_<module>.c.
# Other suites (reference, conformance, replay, qemu, vm, fuzz, static) live in their own
# folders with their own CMakeLists.txt and are picked up here.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

set(ONEAXIS_SHARED_DIR ${CMAKE_SOURCE_DIR}/../shared CACHE PATH "The shared/ folder with real data")
set(ONEAXIS_SHARED_DATA ${ONEAXIS_SHARED_DIR}/data)

file(GLOB ONEAXIS_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.c)
# `cmake --build ... --target unit_tests` builds these and nothing else (the host-board preset).
add_custom_target(unit_tests)
foreach(src ${ONEAXIS_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  add_dependencies(unit_tests ${name})
  target_link_libraries(${name} PRIVATE oa_app PkgConfig::CMOCKA m)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror)
  add_test(NAME unit.${name} COMMAND ${name})
  set_tests_properties(unit.${name} PROPERTIES LABELS unit)
endforeach()

# The same unit tests built with the STM32 board's options header (the host-board preset: only
# the unit_tests target is built, in build/host-board), so they run with the image's sizes and
# features. Not in the host-board tree itself (it would run itself).
if(NOT ONEAXIS_OPTIONS_HEADER)
  add_test(NAME unit.host_board
    COMMAND sh -c "cd '${CMAKE_SOURCE_DIR}' && log='${CMAKE_BINARY_DIR}/host-board.log' && { cmake --preset host-board && cmake --build --preset host-board -j2 && ctest --preset host-board; } > \"$log\" 2>&1 && tail -3 \"$log\" || { tail -60 \"$log\"; exit 1; }")
  set_tests_properties(unit.host_board PROPERTIES LABELS board TIMEOUT 900 PROCESSORS 2)
endif()

# test_oa_can once more, over oa_can.c built with the other CRC-8 table (OA_CAN_CRC8_TABLE_BYTES
# 256; the default 32 is the one in oa_core): both tables must give the bitwise CRC and the same
# frames. oa_can.c's object comes first, so oa_core's copy is never pulled from the archive.
add_executable(test_oa_can_crc256 ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_oa_can.c
  ${CMAKE_SOURCE_DIR}/firmware/oa_can.c)
target_compile_definitions(test_oa_can_crc256 PRIVATE OA_CAN_CRC8_TABLE_BYTES=256)
target_link_libraries(test_oa_can_crc256 PRIVATE oa_base PkgConfig::CMOCKA m)
target_compile_options(test_oa_can_crc256 PRIVATE -Wall -Wextra -Werror)
add_test(NAME unit.test_oa_can_crc256 COMMAND test_oa_can_crc256)
set_tests_properties(unit.test_oa_can_crc256 PROPERTIES LABELS unit)
add_dependencies(unit_tests test_oa_can_crc256) # the host-board preset builds and runs it too

file(GLOB ONEAXIS_TEST_SUITES CONFIGURE_DEPENDS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${ONEAXIS_TEST_SUITES})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
