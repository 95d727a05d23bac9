# Coverage of firmware/ and drivers/ (label "coverage"): its own --coverage tree under the
# build dir, unit tests + replays with every fault kind, gcovr's table printed. coverage.sh.
add_test(NAME coverage.firmware
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/coverage.sh ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(coverage.firmware PROPERTIES LABELS coverage TIMEOUT 600 PROCESSORS 2
  PASS_REGULAR_EXPRESSION "coverage: lines=[0-9.]+% branches=[0-9.]+%")
