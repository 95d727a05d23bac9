# Bench suite (label bench): `oneaxis bench --quick --json` must print every figure of
# docs/performance.md (check_bench.py). No timed assertion: the numbers are printed, never
# compared to a limit (the footprint budget is qemu.footprint's check, not repeated here).
enable_language(CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_program(BENCH_QEMU qemu-system-arm REQUIRED)
find_program(BENCH_VALGRIND valgrind REQUIRED)
find_program(BENCH_GPSDECODE gpsdecode REQUIRED)

# The fixed core against the double reference of tests/reference (its sources, not a copy).
set(REF_DIR ${CMAKE_SOURCE_DIR}/tests/reference)
add_executable(bench_fixed_double ${CMAKE_CURRENT_SOURCE_DIR}/fixed_vs_double.cpp
  ${REF_DIR}/ref_nav.cpp ${REF_DIR}/ref_vkf.cpp ${REF_DIR}/scenario.cpp)
target_include_directories(bench_fixed_double PRIVATE ${REF_DIR})
set_target_properties(bench_fixed_double PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_link_libraries(bench_fixed_double PRIVATE oa_app Eigen3::Eigen)
target_compile_options(bench_fixed_double PRIVATE -Wall -Wextra -Werror)

add_test(NAME bench.quick
  COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_bench.py $<TARGET_FILE:oneaxis>
          ${CMAKE_CURRENT_BINARY_DIR}/quick)
# It builds and runs the cortex-m3/m0 trees: never beside the other users of those trees.
set_tests_properties(bench.quick PROPERTIES LABELS bench TIMEOUT 240
  FIXTURES_REQUIRED qemu_image RESOURCE_LOCK "cross-cortex-m3;cross-cortex-m0"
  ENVIRONMENT "ONEAXIS_SHARED_DATA=${ONEAXIS_SHARED_DATA}")
