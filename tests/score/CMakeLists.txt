# oneaxis score (docs/real-drives.md): the scorecard of both real drives.
#   score.json        runs it, checks every JSON key is there and finite, the target lines and
#                     the plots (label replay, with the other replay tooling)
#   score.robustness  issue 13's robustness assert on the real drives: no car speed below
#                     -0.5 m/s in any outage, no outage error beyond 3 sigma of the core's own
#                     sigma. Label "score", apart from the rest (`ctest -L score`; `-LE score`
#                     leaves it out): it is what the new default estimator must pass.
set(SCORE ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_score.py --cli $<TARGET_FILE:oneaxis>
    --data ${ONEAXIS_SHARED_DATA} --work ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME score.json COMMAND ${SCORE} json)
set_tests_properties(score.json PROPERTIES LABELS replay FIXTURES_SETUP score_figures)
# score.limits (issue 17 item 5): the real-drive targets and the scorecard's summaries (worst,
# median, p90, distance worst and median, within 2 sigma per drive and outage set) held to
# limits.json; it reads what score.json left in its work folder (a ctest fixture), no second
# scorecard run. check_limits.py says how to tighten a limit.
add_test(NAME score.limits COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_limits.py
  --limits ${CMAKE_CURRENT_SOURCE_DIR}/limits.json --source score --score-dir ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(score.limits PROPERTIES LABELS "replay;limits" FIXTURES_REQUIRED score_figures)
add_test(NAME score.robustness COMMAND ${SCORE} robustness)
set_tests_properties(score.robustness PROPERTIES LABELS score)
# The limits checker's own verdicts (a figure beyond its limit, a met target lost, a figure gone
# or new: fail; better: pass with "improved"), on figures rebuilt from limits.json. Under 1 s.
add_test(NAME limits.self_test COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_limits.py
  --limits ${CMAKE_CURRENT_SOURCE_DIR}/limits.json --self-test)
set_tests_properties(limits.self_test PROPERTIES LABELS "limits")
