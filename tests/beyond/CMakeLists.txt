# Issue 9 (beyond the thesis): the measured targets, one line each (label "beyond").
# Asserts only that every case ran and printed; the figures are in docs/thesis-reproduction.md.
if(EXISTS ${CMAKE_SOURCE_DIR}/firmware/oa_app.c)
  add_test(NAME beyond.targets
    COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/targets.py --cli $<TARGET_FILE:oneaxis>
            --data ${ONEAXIS_SHARED_DATA} --work ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(beyond.targets PROPERTIES LABELS beyond
    PASS_REGULAR_EXPRESSION "targets printed: 43\n")
endif()
# Issue 9 item 5: the scale factor estimated (oa_asf), and Table 4.1 on the real minute.
if(EXISTS ${CMAKE_SOURCE_DIR}/firmware/oa_asf.c)
  add_test(NAME beyond.asf
    COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/asf.py --cli $<TARGET_FILE:oneaxis>
            --data ${ONEAXIS_SHARED_DATA} --work ${CMAKE_CURRENT_BINARY_DIR}/work-asf)
  set_tests_properties(beyond.asf PROPERTIES LABELS beyond
    PASS_REGULAR_EXPRESSION "targets printed: 25\n")
endif()
