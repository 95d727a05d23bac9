# Installable (issue 15 item 4, label install): `cmake --install` of this build into a
# temporary prefix and the installed tree used (install_tree.py), and `oneaxis run`'s
# sd_notify readiness and watchdog against a notify socket of the test's own (run_notify.py).
# Both need Debian's python3 with canmatrix and python-can, man-db and groff (tools/deps.sh
# test); systemd-analyze is used when the machine has it.
get_property(oa_have_systemd GLOBAL PROPERTY ONEAXIS_HAVE_SYSTEMD)
if(NOT oa_have_systemd)
  set(oa_have_systemd 0)
endif()
add_test(NAME install.tree COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/install_tree.py
         --build ${CMAKE_BINARY_DIR} --source ${CMAKE_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/tree
         --systemd ${oa_have_systemd} --version ${PROJECT_VERSION} --cmake ${CMAKE_COMMAND})
set_tests_properties(install.tree PROPERTIES LABELS install TIMEOUT 120
  PASS_REGULAR_EXPRESSION "install-tree: installed tree OK")
if(EXISTS ${CMAKE_SOURCE_DIR}/firmware/oa_app.c)
  add_test(NAME install.run_notify COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_notify.py
           --oneaxis $<TARGET_FILE:oneaxis> --work ${CMAKE_CURRENT_BINARY_DIR}/run_notify
           --systemd ${oa_have_systemd} --with ${ONEAXIS_WITH_SYSTEMD})
  set_tests_properties(install.run_notify PROPERTIES LABELS "install;linux" TIMEOUT 90
    PASS_REGULAR_EXPRESSION "run-notify: 3 passed, 0 failed")
endif()
# The man page generator (tools/dist/mkman.sh, usage2man.awk) on awkward help texts of a
# stand-in binary: nothing lost or taken as roff, and its errors name the binary.
add_test(NAME install.man_generator COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/man_generator.py
         --source ${CMAKE_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/man_generator)
set_tests_properties(install.man_generator PROPERTIES LABELS install TIMEOUT 60
  PASS_REGULAR_EXPRESSION "man-generator: OK")
