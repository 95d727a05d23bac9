# Unit tests of the host tools' libraries (issue 17 item 5): tools/oneaxis/lib_fom, lib_fault,
# lib_sim, lib_opts (the option table, issue 15) and lib_init_error (issue 17 item 3) through
# their lib_*.h, linked from the object library the `oneaxis` command is built from
# (tools/oneaxis/CMakeLists.txt). Independent references: hand-worked series, numpy
# (fom_reference.py, sim_reference.py) and pynmea2, run with ONEAXIS_PYTHON. Label "unit".
foreach(name test_lib_fom test_lib_fault test_lib_sim test_lib_opts test_lib_init_error)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.c)
    add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.c)
    target_link_libraries(${name} PRIVATE oneaxis_tool_libs PkgConfig::CMOCKA m)
    target_compile_options(${name} PRIVATE -Wall -Wextra -Werror)
    target_compile_definitions(${name} PRIVATE ONEAXIS_PYTHON="${ONEAXIS_PYTHON}"
      FOM_REFERENCE="${CMAKE_CURRENT_SOURCE_DIR}/fom_reference.py"
      SIM_REFERENCE="${CMAKE_CURRENT_SOURCE_DIR}/sim_reference.py")
    string(REPLACE "test_" "" short ${name})
    add_test(NAME tools.${short} COMMAND ${name})
    set_tests_properties(tools.${short} PROPERTIES LABELS "unit;tools")
  endif()
endforeach()
