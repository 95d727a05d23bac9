# Fault scenarios through the whole core (label "reliability"), issue 8. docs/reliability.md.
#   reliability.simulate     the clean car-highway drive (fixture, cached in the build tree)
#   reliability.<scenario>   oneaxis fault + replay --json --csv --nmea-out --candump, checked by
#                            scenarios.py: speed error bound, status flags in CSV/$POAX/CAN,
#                            recovery seconds, 10 Hz outputs, CAN counters (tests/output/can_decode.py)
#   reliability.fault_log    the injected sentences read back with pynmea2 (check_fault_log.py)
#   reliability.fault_cli    bad options/files, same seed same bytes
#   reliability.asan         oneaxis built with ASan+UBSan in its own tree, every scenario run on it
# Debian's python3 has pynmea2, canmatrix and python-can (tools/deps.sh); missing ones fail.
set(OA_REL_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
set(OA_REL_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/scenarios.py)
set(OA_REL_CLEAN ${OA_REL_WORK}/car-highway.log)

add_test(NAME reliability.simulate
  COMMAND sh -c "mkdir -p '${OA_REL_WORK}' && '$<TARGET_FILE:oneaxis>' simulate --scenario car-highway --seed 1 -o '${OA_REL_CLEAN}'")
set_tests_properties(reliability.simulate PROPERTIES FIXTURES_SETUP reliability_clean LABELS reliability)

execute_process(COMMAND ${ONEAXIS_PYTHON} ${OA_REL_SCRIPT} --list OUTPUT_VARIABLE oa_rel_names
                RESULT_VARIABLE oa_rel_rc OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT oa_rel_rc EQUAL 0)
  message(FATAL_ERROR "tests/reliability/scenarios.py --list failed (needs ${ONEAXIS_PYTHON} with pynmea2: tools/deps.sh)")
endif()
string(REPLACE "\n" ";" oa_rel_names "${oa_rel_names}")
foreach(name ${oa_rel_names})
  add_test(NAME reliability.${name}
    COMMAND ${ONEAXIS_PYTHON} ${OA_REL_SCRIPT} --oneaxis $<TARGET_FILE:oneaxis> --work ${OA_REL_WORK} --scenario ${name})
  set_tests_properties(reliability.${name} PROPERTIES FIXTURES_REQUIRED reliability_clean LABELS reliability
    TIMEOUT 120 PASS_REGULAR_EXPRESSION "reliability: 1 passed, 0 failed")
endforeach()

add_test(NAME reliability.fault_log
  COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_fault_log.py --oneaxis $<TARGET_FILE:oneaxis>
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
        '${ONEAXIS_PYTHON}' '${OA_REL_SCRIPT}' --oneaxis '${OA_REL_ASAN}/tools/oneaxis/oneaxis' --work '${OA_REL_WORK}/asan'")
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
# (item 4, NMEA meaning: reliability.nmea_meaning_unit, the same cmocka bench: GGA quality 6-9 and
#  RMC mode E/M/N/S/V no fix, impossible dates, the leap second only at 23:59:60 and through
#  midnight, speed fields out of range, the last line without its LF counted)
#   reliability.gps_time_unit / gps_speed_unit   cmocka: oa_align's hold-and-confirm of UTC steps,
#                                                its speed and acceleration limits, through oa_app
#   reliability.gps_time / gps_speed             the issue's repros replayed (gps_glitch.py): the
#                                                epochs, the speed error, the counters in JSON/summary
foreach(name gps_time gps_speed nmea_meaning)
  add_executable(test_rel_${name} ${CMAKE_CURRENT_SOURCE_DIR}/test_rel_${name}.c)
  target_link_libraries(test_rel_${name} PRIVATE oa_app PkgConfig::CMOCKA m)
  target_compile_options(test_rel_${name} PRIVATE -Wall -Wextra -Werror)
  add_test(NAME reliability.${name}_unit COMMAND test_rel_${name})
  set_tests_properties(reliability.${name}_unit PROPERTIES LABELS reliability)
endforeach()
set(OA_REL_GLITCH ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/gps_glitch.py --oneaxis $<TARGET_FILE:oneaxis>
    --clean ${OA_REL_CLEAN})
add_test(NAME reliability.gps_time
  COMMAND ${OA_REL_GLITCH} --work ${OA_REL_WORK}/gps-time --case utc-ahead --case gga-midnight --case utc-back)
add_test(NAME reliability.gps_speed
  COMMAND ${OA_REL_GLITCH} --work ${OA_REL_WORK}/gps-speed --case pgrmv-huge --case rmc-fast --case spike)
set_tests_properties(reliability.gps_time reliability.gps_speed PROPERTIES FIXTURES_REQUIRED reliability_clean
  LABELS reliability TIMEOUT 120 PASS_REGULAR_EXPRESSION "gps-glitch: 3 passed, 0 failed")

# Issue 14 item 7: bad input to `oneaxis import` is an error naming the file and the reason, or
# a skip counted in the import's summary line (import_errors.py: 23 cases on copies of the real
# comma2k19 minute and Garmin capture). --limits: each import under RLIMIT_AS 1 GiB and
# RLIMIT_CPU 60 s, so a runaway import fails its case (not under ASan, whose shadow needs more).
set(OA_REL_IMPORT ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/import_errors.py --oneaxis $<TARGET_FILE:oneaxis>
    --data ${ONEAXIS_SHARED_DATA})
if(NOT ONEAXIS_SANITIZE)
  list(APPEND OA_REL_IMPORT --limits)
endif()
add_test(NAME reliability.import_nmea_csv
  COMMAND ${OA_REL_IMPORT} --work ${OA_REL_WORK}/import-nmea --case accel-span --case accel-gap
          --case gnss-csv-far --case gnss-csv-before --case gnss-csv-huge --case gnss-csv-nan-row --case gnss-csv-coarse
          --case bad-date
          --case bad-checksum --case utc-malformed --case long-line --case binary-line --case unreadable
          --case epoch-overrun --case cr-only --case nmea-days --case utc-glitch)
add_test(NAME reliability.import_comma2k19
  COMMAND ${OA_REL_IMPORT} --work ${OA_REL_WORK}/import-comma --case imu-far --case imu-backwards
          --case gnss-before-t0 --case accel-nan --case gnss-nan --case can-gyro-nan --case shape-3d --case shape-py2)
set_tests_properties(reliability.import_nmea_csv PROPERTIES LABELS reliability TIMEOUT 300
  PASS_REGULAR_EXPRESSION "import-errors: 17 passed, 0 failed")
set_tests_properties(reliability.import_comma2k19 PROPERTIES LABELS reliability TIMEOUT 300
  PASS_REGULAR_EXPRESSION "import-errors: 8 passed, 0 failed")
# Issue 14 item 3: a day of driving fits every output, and 0x300 says SATURATED wherever $POAX does
#   reliability.outputs_range   outputs_range.py: a 2 h car-highway drive with outages decoded with
#                               the DBC (no Saturated frame, distance sigma and epochs extrapolated
#                               to 24 h inside their signals); a log whose speed passes $POAX's
#                               999.999 m/s (every saturated sentence saturated on 0x300 too)
add_test(NAME reliability.outputs_range
  COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/outputs_range.py --oneaxis $<TARGET_FILE:oneaxis>
          --work ${OA_REL_WORK}/outputs-range)
set_tests_properties(reliability.outputs_range PROPERTIES LABELS reliability TIMEOUT 180
  PASS_REGULAR_EXPRESSION "outputs-range: 2 passed, 0 failed")

# Issue 14 item 4 through the CLI and beside gpsd (nmea_meaning.py): `oneaxis nmea --json
# --epochs` and gpsdecode on GGA quality 0-9, RMC modes, impossible dates, the leap second,
# speed fields out of range and a CR-only last line
add_test(NAME reliability.nmea_meaning
  COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/nmea_meaning.py --oneaxis $<TARGET_FILE:oneaxis>
          --work ${OA_REL_WORK}/nmea-meaning)
set_tests_properties(reliability.nmea_meaning PROPERTIES LABELS reliability TIMEOUT 120
  PASS_REGULAR_EXPRESSION "nmea-meaning: 5 passed, 0 failed")
# Issue 14 item 5: the simulator's UTC wraps at midnight and the RMC date advances
# (--start-utc 23:58:00 replays with 0 sentences rejected; --seconds 86400 has no time >= 240000
# and replays with 0 rejected, within 100 m of the truth).
add_test(NAME reliability.sim_midnight
  COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sim_midnight.py --oneaxis $<TARGET_FILE:oneaxis>
          --work ${OA_REL_WORK}/sim-midnight --day)
set_tests_properties(reliability.sim_midnight PROPERTIES LABELS reliability TIMEOUT 180
  PASS_REGULAR_EXPRESSION "sim-midnight: passed")

# Issue 14 items 6 and 8: the log reader on bad input (metadata after 9 KB, CR-only lines, a
# bad header, a NUL in a record, T inf: clear errors or counted skips, strict JSON) and on
# endless input (peak RSS of a 10x longer log within +20 MB; a 2 GB sparse file, a header
# followed by zeros, /dev/zero: refused with bounded reading and memory). tests/reliability/log_reader.py
add_test(NAME reliability.log_reader
  COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/log_reader.py --oneaxis $<TARGET_FILE:oneaxis>
          --work ${OA_REL_WORK}/log-reader --clean ${OA_REL_CLEAN})
set_tests_properties(reliability.log_reader PROPERTIES FIXTURES_REQUIRED reliability_clean LABELS reliability
  TIMEOUT 300 PASS_REGULAR_EXPRESSION "log-reader: 9 passed, 0 failed")
# Issue 14 item 9: the logger keeps what it recorded. `oneaxis run --record` live on a pty
# (run_record.py): kill -9 at seeded random moments and every byte prefix of the records
# replay strictly to their last whole record; SIGHUP after a rename starts a new file;
# --record-max-mb / --record-rotate-s rotate; CR CR LF and garbage lines replay to the live
# core's counts and serial bytes; a file size limit (a full disk) loses nothing once lifted.
# Needs the firmware core (oneaxis run).
if(EXISTS ${CMAKE_SOURCE_DIR}/firmware/oa_app.c)
  foreach(case kill9 sighup rotate crcrlf garbage diskfull diskfull_exit)
    add_test(NAME reliability.run_record.${case}
      COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_record.py --oneaxis $<TARGET_FILE:oneaxis>
              --work ${OA_REL_WORK}/run-record --case ${case})
    set_tests_properties(reliability.run_record.${case} PROPERTIES LABELS "reliability;linux" TIMEOUT 120
      PASS_REGULAR_EXPRESSION "run-record: 1 passed, 0 failed")
  endforeach()
endif()
