# Static checks (label "static"): cppcheck and clang-tidy clean on firmware/, drivers/, hal/; the layers;
# the STM32 image heap-free; the integer-only / libc house rules. tests/static/static_checks.sh.
set(oa_static ${CMAKE_CURRENT_SOURCE_DIR}/static_checks.sh)
add_test(NAME static.cppcheck COMMAND ${oa_static} cppcheck ${CMAKE_SOURCE_DIR})
add_test(NAME static.clang_tidy COMMAND ${oa_static} tidy-host ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
add_test(NAME static.clang_tidy_stm32 COMMAND ${oa_static} tidy-stm32 ${CMAKE_SOURCE_DIR})
add_test(NAME static.image_no_heap COMMAND ${oa_static} image-heap ${CMAKE_SOURCE_DIR})
add_test(NAME static.house_rules COMMAND ${oa_static} house-rules ${CMAKE_SOURCE_DIR})
set_tests_properties(static.cppcheck static.clang_tidy static.clang_tidy_stm32 static.image_no_heap
  static.house_rules PROPERTIES LABELS static TIMEOUT 300)
# the image is the cross build's: never built by two tests at once, and after cross.cortex-m3.core
set_tests_properties(static.image_no_heap PROPERTIES RESOURCE_LOCK cross-cortex-m3 DEPENDS cross.cortex-m3.core)
# clang-tidy is the long one: it takes both cores (run-clang-tidy -j 2)
set_tests_properties(static.clang_tidy PROPERTIES PROCESSORS 2)
set_property(TEST static.clang_tidy APPEND PROPERTY ENVIRONMENT ONEAXIS_PYTHON=${ONEAXIS_PYTHON})

# The layers of docs/architecture.md (tests/static/layers.py): no include of a higher layer
# in firmware/ drivers/ hal/ tools/, no cycle in the oa_* library graph (cmake --graphviz of a
# fresh configure); and the checker's own self-test, which plants violations in a copy.
add_test(NAME static.layers COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layers.py
  ${CMAKE_SOURCE_DIR} --cmake-graph)
add_test(NAME static.layers_self_test COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layers.py
  --self-test ${CMAKE_SOURCE_DIR})
set_tests_properties(static.layers static.layers_self_test PROPERTIES LABELS static TIMEOUT 120)

# The README's main command (tools/demo.sh) builds the host-release preset: -O2 with -Werror
# sees warnings the Debug tree does not (format truncation), so the suite builds it too.
add_test(NAME static.host_release_build
  COMMAND sh -c "cd '${CMAKE_SOURCE_DIR}' && cmake --preset host-release > '${CMAKE_BINARY_DIR}/host-release-build.log' 2>&1 && cmake --build --preset host-release --target oneaxis -j2 >> '${CMAKE_BINARY_DIR}/host-release-build.log' 2>&1 || { cat '${CMAKE_BINARY_DIR}/host-release-build.log'; exit 1; }")
set_tests_properties(static.host_release_build PROPERTIES LABELS static TIMEOUT 600 PROCESSORS 2)

# Issue 15 item 1: each package set of tools/deps.sh (build, demo, test) against what its presets'
# configure finds (find_package, pkg_check_modules, find_program, ... resolved to their Debian
# packages by dpkg -S), with a planted fault (the build set without libgpiod-dev) that must be caught.
add_test(NAME static.deps_lists COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/deps_lists.py
  ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/deps_lists)
set_tests_properties(static.deps_lists PROPERTIES LABELS static TIMEOUT 300
  PASS_REGULAR_EXPRESSION "deps-lists: .* OK")

# The options' compile-time checks (tests/static/options_checks.py): each bad value or
# combination of oa_config.h's and the module headers' options fails the compile with the
# option's name; the host defaults and the STM32 board's options header compile.
add_test(NAME static.options_checks COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/options_checks.py
  ${CMAKE_SOURCE_DIR} ${CMAKE_C_COMPILER})
set_tests_properties(static.options_checks PROPERTIES LABELS static TIMEOUT 120)
