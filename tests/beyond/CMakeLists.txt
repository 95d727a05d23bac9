# Issue 9 (beyond the thesis): the measured targets, one line each (label "beyond").
# Asserts only that every case ran and printed; the figures are in docs/thesis-reproduction.md.
if(EXISTS ${CMAKE_SOURCE_DIR}/firmware/oa_app.c)
  add_test(NAME beyond.targets
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/targets.py --cli $<TARGET_FILE:oneaxis>
            --data ${ONEAXIS_SHARED_DATA} --work ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(beyond.targets PROPERTIES LABELS beyond
    PASS_REGULAR_EXPRESSION "targets printed: 37\n")
endif()
