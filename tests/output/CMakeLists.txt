# Output encoders checked with the ecosystem's own decoders (label "output"):
#   gen_outputs runs the real encoders (firmware/oa_can.c, oa_sentence.c) over a deterministic
#   sequence and writes a candump -L log, $POAX sentences and the inputs it gave them;
#   can_decode.py decodes the log with canmatrix and docs/can/oneaxis.dbc, nmea_check.py parses
#   the sentences with pynmea2, and both compare every value with the input.
# Debian's python3 (ONEAXIS_PYTHON) has canmatrix, python-can and pynmea2 (tools/deps.sh);
# a missing module fails the test.
set(OA_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/data)
set(OA_DBC ${CMAKE_SOURCE_DIR}/docs/can/oneaxis.dbc)

add_executable(gen_outputs gen_outputs.c)
target_link_libraries(gen_outputs PRIVATE oa_core)
target_compile_options(gen_outputs PRIVATE -Wall -Wextra -Werror)

add_test(NAME output.generate COMMAND ${CMAKE_COMMAND} -E make_directory ${OA_OUT_DIR})
add_test(NAME output.gen_outputs COMMAND gen_outputs ${OA_OUT_DIR} 60)
set_tests_properties(output.gen_outputs PROPERTIES DEPENDS output.generate FIXTURES_SETUP output_data)
set_tests_properties(output.generate PROPERTIES FIXTURES_SETUP output_data)

# the same with a non-default base identifier and J1939 source address
set(OA_OUT_CUSTOM ${CMAKE_CURRENT_BINARY_DIR}/data-custom)
add_test(NAME output.gen_outputs_custom
  COMMAND sh -c "mkdir -p '${OA_OUT_CUSTOM}' && '$<TARGET_FILE:gen_outputs>' '${OA_OUT_CUSTOM}' 10 0x120 0x1C")
set_tests_properties(output.gen_outputs_custom PROPERTIES FIXTURES_SETUP output_custom)
add_test(NAME output.can_decode_custom
  COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/can_decode.py --dbc ${OA_DBC} --base-id 0x120
          ${OA_OUT_CUSTOM}/frames.log --expect ${OA_OUT_CUSTOM}/frames.jsonl)
set_tests_properties(output.can_decode_custom PROPERTIES FIXTURES_REQUIRED output_custom
  PASS_REGULAR_EXPRESSION "ids=120,121,122,123,124,18FEE81C counter_gaps=0 crc_errors=0 mismatches=0 unknown_ids=0 range_errors=0 ")
# (a PASS_REGULAR_EXPRESSION replaces the exit-status check, so it names every problem count)

add_test(NAME output.can_decode
  COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/can_decode.py --dbc ${OA_DBC}
          ${OA_OUT_DIR}/frames.log --expect ${OA_OUT_DIR}/frames.jsonl)
add_test(NAME output.can_decode_log_only
  COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/can_decode.py --dbc ${OA_DBC} ${OA_OUT_DIR}/frames.log)
add_test(NAME output.detects_faults
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_faults.sh ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/can_decode.py
          ${CMAKE_CURRENT_SOURCE_DIR}/nmea_check.py
          ${OA_DBC} ${OA_OUT_DIR})
add_test(NAME output.candump_format
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_candump.sh ${OA_OUT_DIR})
add_test(NAME output.nmea_pynmea2
  COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/nmea_check.py ${OA_OUT_DIR}/sentences.nmea
          --expect ${OA_OUT_DIR}/sentences.jsonl)
set_tests_properties(output.can_decode output.can_decode_log_only output.detects_faults
  output.candump_format output.nmea_pynmea2 PROPERTIES FIXTURES_REQUIRED output_data)

# The whole app's outputs on real data, once firmware/oa_app.c is in the tree (the replay
# tool has no core to run without it; tests/replay gates its replays the same way).
if(EXISTS ${CMAKE_SOURCE_DIR}/firmware/oa_app.c)
  add_test(NAME output.app_real_data
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_app_outputs.sh $<TARGET_FILE:oneaxis> ${ONEAXIS_SHARED_DATA}
            ${CMAKE_CURRENT_BINARY_DIR}/app ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR} ${OA_DBC})
  set_tests_properties(output.app_real_data PROPERTIES LABELS output)
  # the dead-reckoned position ($INGGA quality 6, $INGST) read back by gpsd and pynmea2
  add_test(NAME output.dr_gpsd
    COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/dr_check.py --cli $<TARGET_FILE:oneaxis>
            --work ${CMAKE_CURRENT_BINARY_DIR}/dr)
  set_tests_properties(output.dr_gpsd PROPERTIES LABELS output PASS_REGULAR_EXPRESSION "dr-check gga=")
endif()

set_tests_properties(output.generate output.gen_outputs output.gen_outputs_custom output.can_decode_custom
  output.can_decode output.can_decode_log_only
  output.detects_faults output.candump_format output.nmea_pynmea2 PROPERTIES LABELS output)
