# Golden outputs (issue 17: regressions that fail a test): every simulated scenario and both real
# drives replayed with every strategy and a few option sets, plus the default scorecard; the
# SHA-256 of each output ($POAX/$IN* serial, candump, replay CSV and JSON) against the committed
# outputs.sha256. A deliberate output change updates that file in the same commit (see the
# script's header for the command). About 15 s.
add_test(NAME golden.outputs
         COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/golden_outputs.py --cli $<TARGET_FILE:oneaxis>
                 --data ${ONEAXIS_SHARED_DATA} --work ${CMAKE_CURRENT_BINARY_DIR}/work
                 --check ${CMAKE_CURRENT_SOURCE_DIR}/outputs.sha256)
set_tests_properties(golden.outputs PROPERTIES LABELS "golden;replay")
