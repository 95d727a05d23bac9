# hal/ knows no algorithm: it moves bytes, samples and frames between a board and the core.
if(ONEAXIS_TARGET STREQUAL "host")
  add_subdirectory(replay)
  add_subdirectory(linux)
elseif(ONEAXIS_TARGET STREQUAL "cortex-m3")
  add_subdirectory(stm32f2)
endif()
