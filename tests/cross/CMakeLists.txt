# The core cross-compiles for Cortex-M3 and M0 and references no float helper and no heap.
foreach(cpu cortex-m3 cortex-m0)
  add_test(NAME cross.${cpu}.core COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_core.sh ${CMAKE_SOURCE_DIR} ${cpu})
  set_tests_properties(cross.${cpu}.core PROPERTIES LABELS cross RESOURCE_LOCK cross-${cpu})
endforeach()
