# Host-only tools: the `oneaxis` command and its helpers (may use float and libc).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/oneaxis/CMakeLists.txt)
  add_subdirectory(oneaxis)
endif()
