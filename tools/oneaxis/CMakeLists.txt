# The `oneaxis` host command. Each sub-command is one file cmd_<name>.c defining
# `int oa_cmd_<name>(int argc, char **argv)`; main.c lists every one.
file(GLOB ONEAXIS_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.c)
file(GLOB ONEAXIS_TOOL_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib_*.c)
# The tools' libraries (lib_*.c) as one object library, compiled once: the command links it (an
# object library linked directly adds its objects, so the binary is built from the same objects
# as before) and so do the unit tests of tests/tools (lib_fom, lib_fault, lib_sim through lib_*.h).
add_library(oneaxis_tool_libs OBJECT ${ONEAXIS_TOOL_LIB_SOURCES})
target_include_directories(oneaxis_tool_libs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(oneaxis_tool_libs PUBLIC oa_hal_replay oa_hal_linux oa_app m)
target_compile_options(oneaxis_tool_libs PRIVATE -Wall -Wextra -Werror)
target_compile_definitions(oneaxis_tool_libs PRIVATE ONEAXIS_VERSION="${PROJECT_VERSION}" ONEAXIS_PYTHON="${ONEAXIS_PYTHON}")
# lib_notify.c: sd_notify for `oneaxis run` when libsystemd was found (tools/CMakeLists.txt).
target_compile_definitions(oneaxis_tool_libs PRIVATE ONEAXIS_HAVE_SYSTEMD=${ONEAXIS_HAVE_SYSTEMD})
if(ONEAXIS_HAVE_SYSTEMD)
  target_link_libraries(oneaxis_tool_libs PUBLIC PkgConfig::SYSTEMD)
endif()

add_executable(oneaxis ${CMAKE_CURRENT_SOURCE_DIR}/main.c ${ONEAXIS_CMD_SOURCES})
target_include_directories(oneaxis PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(oneaxis PRIVATE oneaxis_tool_libs oa_hal_replay oa_hal_linux oa_app m)
target_compile_options(oneaxis PRIVATE -Wall -Wextra -Werror)
target_compile_definitions(oneaxis PRIVATE ONEAXIS_VERSION="${PROJECT_VERSION}" ONEAXIS_PYTHON="${ONEAXIS_PYTHON}")
target_compile_definitions(oneaxis PRIVATE ONEAXIS_HAVE_SYSTEMD=${ONEAXIS_HAVE_SYSTEMD})
if(ONEAXIS_HAVE_SYSTEMD)
  target_link_libraries(oneaxis PRIVATE PkgConfig::SYSTEMD)
endif()
