# Host-only tools: the `oneaxis` command and its helpers (may use float and libc).

# sd_notify for `oneaxis run` under systemd (readiness and watchdog) from Debian's libsystemd
# (libsystemd-dev, tools/deps.sh build). AUTO: used when found; without it `run` sends nothing
# and the installed unit is Type=simple with no watchdog (tools/dist, docs/linux.md "Install").
set(ONEAXIS_WITH_SYSTEMD "AUTO" CACHE STRING "sd_notify in oneaxis run: AUTO, ON (required) or OFF")
set_property(CACHE ONEAXIS_WITH_SYSTEMD PROPERTY STRINGS AUTO ON OFF)
set(ONEAXIS_HAVE_SYSTEMD 0)
if(NOT ONEAXIS_WITH_SYSTEMD STREQUAL "OFF")
  find_package(PkgConfig REQUIRED)
  if(ONEAXIS_WITH_SYSTEMD STREQUAL "ON")
    pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
  else()
    pkg_check_modules(SYSTEMD QUIET IMPORTED_TARGET libsystemd)
  endif()
  if(SYSTEMD_FOUND)
    set(ONEAXIS_HAVE_SYSTEMD 1)
  endif()
endif()
set_property(GLOBAL PROPERTY ONEAXIS_HAVE_SYSTEMD ${ONEAXIS_HAVE_SYSTEMD}) # tests/install reads it
if(ONEAXIS_HAVE_SYSTEMD)
  message(STATUS "oneaxis run: sd_notify readiness and watchdog (libsystemd ${SYSTEMD_VERSION}); unit Type=notify")
else()
  message(STATUS "oneaxis run: built without sd_notify (libsystemd-dev not found or ONEAXIS_WITH_SYSTEMD=OFF); "
                 "the installed unit is Type=simple with no watchdog")
endif()

add_subdirectory(oneaxis)
# cmake --install: the binary, man page, DBC, systemd unit, example arguments (tools/dist).
add_subdirectory(dist)
