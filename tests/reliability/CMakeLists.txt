# Fault scenarios through the whole core (label "reliability"), issue 8. docs/reliability.md.
#   reliability.simulate     the clean car-highway drive (fixture, cached in the build tree)
#   reliability.<scenario>   oneaxis fault + replay --json --csv --nmea-out --candump, checked by
#                            scenarios.py: speed error bound, status flags in CSV/$POAX/CAN,
#                            recovery seconds, 10 Hz outputs, CAN counters (tests/output/can_decode.py)
#   reliability.fault_log    the injected sentences read back with pynmea2 (check_fault_log.py)
#   reliability.fault_cli    bad options/files, same seed same bytes
#   reliability.asan         oneaxis built with ASan+UBSan in its own tree, every scenario run on it
# Debian's python3 has pynmea2, canmatrix and python-can (tools/deps.sh); missing ones fail.
set(OA_REL_PY /usr/bin/python3)
set(OA_REL_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
set(OA_REL_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/scenarios.py)
set(OA_REL_CLEAN ${OA_REL_WORK}/car-highway.log)

add_test(NAME reliability.simulate
  COMMAND sh -c "mkdir -p '${OA_REL_WORK}' && '$<TARGET_FILE:oneaxis>' simulate --scenario car-highway --seed 1 -o '${OA_REL_CLEAN}'")
set_tests_properties(reliability.simulate PROPERTIES FIXTURES_SETUP reliability_clean LABELS reliability)

execute_process(COMMAND ${OA_REL_PY} ${OA_REL_SCRIPT} --list OUTPUT_VARIABLE oa_rel_names
                RESULT_VARIABLE oa_rel_rc OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT oa_rel_rc EQUAL 0)
  message(FATAL_ERROR "tests/reliability/scenarios.py --list failed (needs /usr/bin/python3 with pynmea2: tools/deps.sh)")
endif()
string(REPLACE "\n" ";" oa_rel_names "${oa_rel_names}")
foreach(name ${oa_rel_names})
  add_test(NAME reliability.${name}
    COMMAND ${OA_REL_PY} ${OA_REL_SCRIPT} --oneaxis $<TARGET_FILE:oneaxis> --work ${OA_REL_WORK} --scenario ${name})
  set_tests_properties(reliability.${name} PROPERTIES FIXTURES_REQUIRED reliability_clean LABELS reliability
    TIMEOUT 120 PASS_REGULAR_EXPRESSION "reliability: 1 passed, 0 failed")
endforeach()

add_test(NAME reliability.fault_log
  COMMAND ${OA_REL_PY} ${CMAKE_CURRENT_SOURCE_DIR}/check_fault_log.py --oneaxis $<TARGET_FILE:oneaxis>
          --work ${OA_REL_WORK}/fault-log ${OA_REL_CLEAN})
add_test(NAME reliability.fault_cli
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_errors.sh $<TARGET_FILE:oneaxis> ${OA_REL_CLEAN} ${OA_REL_WORK}/cli)
set_tests_properties(reliability.fault_log reliability.fault_cli PROPERTIES FIXTURES_REQUIRED reliability_clean
  LABELS reliability)

# The scenarios under ASan + UBSan: the tool and the core rebuilt with the sanitizers in a
# tree of their own (in the host-asan preset every test already runs sanitized).
if(NOT ONEAXIS_SANITIZE)
  set(OA_REL_ASAN ${CMAKE_CURRENT_BINARY_DIR}/asan-build)
  add_test(NAME reliability.asan
    COMMAND sh -c "set -e
      '${CMAKE_COMMAND}' -S '${CMAKE_SOURCE_DIR}' -B '${OA_REL_ASAN}' -DCMAKE_BUILD_TYPE=Debug -DONEAXIS_TARGET=host \
        -DONEAXIS_TESTS=OFF -DONEAXIS_SANITIZE=ON -DONEAXIS_SHARED_DIR='${ONEAXIS_SHARED_DIR}' >'${OA_REL_ASAN}.log'
      '${CMAKE_COMMAND}' --build '${OA_REL_ASAN}' --target oneaxis -j2 >>'${OA_REL_ASAN}.log'
      ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
        '${OA_REL_PY}' '${OA_REL_SCRIPT}' --oneaxis '${OA_REL_ASAN}/tools/oneaxis/oneaxis' --work '${OA_REL_WORK}/asan'")
  set_tests_properties(reliability.asan PROPERTIES LABELS "reliability;asan" TIMEOUT 300
    PASS_REGULAR_EXPRESSION "reliability: [0-9]+ passed, 0 failed")
endif()

# `oneaxis simulate --fault K` is `oneaxis simulate` then `oneaxis fault --kind K`, byte for byte
add_test(NAME reliability.simulate_fault
  COMMAND sh -c "set -e; b='$<TARGET_FILE:oneaxis>'; d='${OA_REL_WORK}/simfault'; mkdir -p \"$d\"
    \"$b\" simulate --scenario car-level --fault corrupt --fault adc-gap:30:2 -o \"$d/a.log\"
    \"$b\" simulate --scenario car-level -o \"$d/b.log\"
    \"$b\" fault --kind corrupt --kind adc-gap:30:2 \"$d/b.log\" \"$d/c.log\" 2>/dev/null
    cmp \"$d/a.log\" \"$d/c.log\" && echo 'simulate --fault: identical to simulate | fault'")
set_tests_properties(reliability.simulate_fault PROPERTIES LABELS reliability
  PASS_REGULAR_EXPRESSION "identical to simulate")

# Issue 14 items 1-2: an implausible GPS time or speed costs one epoch, is counted and flagged.
#   reliability.gps_time_unit / gps_speed_unit   cmocka: oa_align's hold-and-confirm of UTC steps,
#                                                its speed and acceleration limits, through oa_app
#   reliability.gps_time / gps_speed             the issue's repros replayed (gps_glitch.py): the
#                                                epochs, the speed error, the counters in JSON/summary
foreach(name gps_time gps_speed)
  add_executable(test_rel_${name} ${CMAKE_CURRENT_SOURCE_DIR}/test_rel_${name}.c)
  target_link_libraries(test_rel_${name} PRIVATE oa_drivers oa_core PkgConfig::CMOCKA m)
  target_compile_options(test_rel_${name} PRIVATE -Wall -Wextra -Werror)
  add_test(NAME reliability.${name}_unit COMMAND test_rel_${name})
  set_tests_properties(reliability.${name}_unit PROPERTIES LABELS reliability)
endforeach()
set(OA_REL_GLITCH ${OA_REL_PY} ${CMAKE_CURRENT_SOURCE_DIR}/gps_glitch.py --oneaxis $<TARGET_FILE:oneaxis>
    --clean ${OA_REL_CLEAN})
add_test(NAME reliability.gps_time
  COMMAND ${OA_REL_GLITCH} --work ${OA_REL_WORK}/gps-time --case utc-ahead --case gga-midnight --case utc-back)
add_test(NAME reliability.gps_speed
  COMMAND ${OA_REL_GLITCH} --work ${OA_REL_WORK}/gps-speed --case pgrmv-huge --case rmc-fast --case spike)
set_tests_properties(reliability.gps_time reliability.gps_speed PROPERTIES FIXTURES_REQUIRED reliability_clean
  LABELS reliability TIMEOUT 120 PASS_REGULAR_EXPRESSION "gps-glitch: 3 passed, 0 failed")

# Issue 14 item 9: the logger keeps what it recorded. `oneaxis run --record` live on a pty
# (run_record.py): kill -9 at seeded random moments and every byte prefix of the records
# replay strictly to their last whole record; SIGHUP after a rename starts a new file;
# --record-max-mb / --record-rotate-s rotate; CR CR LF and garbage lines replay to the live
# core's counts and serial bytes; a file size limit (a full disk) loses nothing once lifted.
# Needs the firmware core (oneaxis run).
if(EXISTS ${CMAKE_SOURCE_DIR}/firmware/oa_app.c)
  foreach(case kill9 sighup rotate crcrlf garbage diskfull)
    add_test(NAME reliability.run_record.${case}
      COMMAND ${OA_REL_PY} ${CMAKE_CURRENT_SOURCE_DIR}/run_record.py --oneaxis $<TARGET_FILE:oneaxis>
              --work ${OA_REL_WORK}/run-record --case ${case})
    set_tests_properties(reliability.run_record.${case} PROPERTIES LABELS "reliability;linux" TIMEOUT 120
      PASS_REGULAR_EXPRESSION "run-record: 1 passed, 0 failed")
  endforeach()
endif()
