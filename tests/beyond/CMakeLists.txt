# Issue 9 (beyond the thesis): the measured targets, one line each (label "beyond").
# beyond.targets asserts that every case ran and printed (the figures are in
# docs/thesis-reproduction.md) and leaves them in work/targets.json; beyond.limits (issue 17
# item 5) holds them to tests/score/limits.json without a run of its own (a ctest fixture:
# `ctest -R beyond.limits` runs beyond.targets first). The same for beyond.asf / beyond.asf_limits.
set(LIMITS ${ONEAXIS_PYTHON} ${CMAKE_SOURCE_DIR}/tests/score/check_limits.py --limits ${CMAKE_SOURCE_DIR}/tests/score/limits.json)
if(EXISTS ${CMAKE_SOURCE_DIR}/firmware/oa_app.c)
  add_test(NAME beyond.targets
    COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/targets.py --cli $<TARGET_FILE:oneaxis>
            --data ${ONEAXIS_SHARED_DATA} --work ${CMAKE_CURRENT_BINARY_DIR}/work
            --figures ${CMAKE_CURRENT_BINARY_DIR}/work/targets.json)
  set_tests_properties(beyond.targets PROPERTIES LABELS beyond
    PASS_REGULAR_EXPRESSION "targets printed: 43\n" FIXTURES_SETUP beyond_figures)
  add_test(NAME beyond.limits
    COMMAND ${LIMITS} --source beyond --figures ${CMAKE_CURRENT_BINARY_DIR}/work/targets.json)
  set_tests_properties(beyond.limits PROPERTIES LABELS "beyond;limits" FIXTURES_REQUIRED beyond_figures)
endif()
# Issue 9 item 5: the scale factor estimated (oa_asf), and Table 4.1 on the real minute.
if(EXISTS ${CMAKE_SOURCE_DIR}/firmware/oa_asf.c)
  add_test(NAME beyond.asf
    COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/asf.py --cli $<TARGET_FILE:oneaxis>
            --data ${ONEAXIS_SHARED_DATA} --work ${CMAKE_CURRENT_BINARY_DIR}/work-asf
            --figures ${CMAKE_CURRENT_BINARY_DIR}/work-asf/targets.json)
  set_tests_properties(beyond.asf PROPERTIES LABELS beyond
    PASS_REGULAR_EXPRESSION "targets printed: 25\n" FIXTURES_SETUP asf_figures)
  add_test(NAME beyond.asf_limits
    COMMAND ${LIMITS} --source asf --figures ${CMAKE_CURRENT_BINARY_DIR}/work-asf/targets.json)
  set_tests_properties(beyond.asf_limits PROPERTIES LABELS "beyond;limits" FIXTURES_REQUIRED asf_figures)
endif()
