# End-to-end replay tests (docs/replay.md): the log reader, the simulator and importers
# against real tools (pynmea2, numpy), and whole replays through the firmware core.
set(ONEAXIS_CLI $<TARGET_FILE:oneaxis>)

add_executable(test_replay_log test_replay_log.c)
target_link_libraries(test_replay_log PRIVATE oa_hal_replay oa_core PkgConfig::CMOCKA)
target_compile_options(test_replay_log PRIVATE -Wall -Wextra -Werror)
add_test(NAME replay.log_reader COMMAND test_replay_log)
set(ONEAXIS_REPLAY_TESTS replay.log_reader)

set(CHECK ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_replay.py --cli ${ONEAXIS_CLI}
    --data ${ONEAXIS_SHARED_DATA} --work ${CMAKE_CURRENT_BINARY_DIR})
foreach(t simulate_deterministic simulate_nmea simulate_physics import_comma2k19 import_nmea_csv import_rtklib_car import_phone_csv cli_errors cli_conventions)
  add_test(NAME replay.${t} COMMAND ${CHECK} ${t})
  list(APPEND ONEAXIS_REPLAY_TESTS replay.${t})
endforeach()

# whole replays through the core
foreach(t car_highway strategies outage bad_input record_roundtrip outputs comma2k19 comma2k19_outage progress_bar vehicle)
  add_test(NAME replay.${t} COMMAND ${CHECK} ${t})
  list(APPEND ONEAXIS_REPLAY_TESTS replay.${t})
endforeach()
# printed benchmark, not a timed assert
add_test(NAME replay.bench_1h COMMAND ${CHECK} bench_1h)
list(APPEND ONEAXIS_REPLAY_TESTS replay.bench_1h)
set_tests_properties(${ONEAXIS_REPLAY_TESTS} PROPERTIES LABELS replay)
