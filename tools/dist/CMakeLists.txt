# tools/dist: what `cmake --install` puts under the prefix (docs/linux.md, "Install"):
#   bin/oneaxis                                the command
#   share/man/man1/oneaxis.1                   its man page, generated here from its --help texts
#   share/oneaxis/oneaxis.dbc                  the CAN database (docs/can/oneaxis.dbc)
#   lib/systemd/system/oneaxis.service         `oneaxis run` as a service (Type=notify with libsystemd)
#   share/oneaxis/examples/oneaxis.default     the example ONEAXIS_ARGS file the unit reads
#   share/oneaxis/examples/oneaxis.conf        an example `oneaxis run --config` file
include(GNUInstallDirs)

# The man page: from `oneaxis --help` and `oneaxis COMMAND --help` at build time (mkman.sh).
set(ONEAXIS_MAN ${CMAKE_CURRENT_BINARY_DIR}/oneaxis.1)
add_custom_command(OUTPUT ${ONEAXIS_MAN}
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/mkman.sh $<TARGET_FILE:oneaxis> ${PROJECT_VERSION} ${ONEAXIS_MAN}
  DEPENDS oneaxis ${CMAKE_CURRENT_SOURCE_DIR}/mkman.sh ${CMAKE_CURRENT_SOURCE_DIR}/usage2man.awk
  COMMENT "Generating oneaxis.1 from oneaxis --help"
  VERBATIM)
add_custom_target(oneaxis_man ALL DEPENDS ${ONEAXIS_MAN})

set(ONEAXIS_SYSTEMD_UNITDIR "lib/systemd/system" CACHE STRING
    "Where cmake --install puts oneaxis.service (relative: under the prefix)")

install(TARGETS oneaxis RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${ONEAXIS_MAN} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${CMAKE_SOURCE_DIR}/docs/can/oneaxis.dbc DESTINATION ${CMAKE_INSTALL_DATADIR}/oneaxis)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/oneaxis.default ${CMAKE_CURRENT_SOURCE_DIR}/oneaxis.conf
        DESTINATION ${CMAKE_INSTALL_DATADIR}/oneaxis/examples)
# The unit is written at install time, for the prefix installed to (install_unit.cmake).
install(CODE "
set(ONEAXIS_UNIT_IN \"${CMAKE_CURRENT_SOURCE_DIR}/oneaxis.service.in\")
set(ONEAXIS_UNIT_OUT_DIR \"${CMAKE_CURRENT_BINARY_DIR}\")
set(ONEAXIS_HAVE_SYSTEMD ${ONEAXIS_HAVE_SYSTEMD})
set(ONEAXIS_UNITDIR \"${ONEAXIS_SYSTEMD_UNITDIR}\")
set(ONEAXIS_CONF_PREFIX \"${CMAKE_INSTALL_PREFIX}\")
set(ONEAXIS_CONF_FULL_BINDIR \"${CMAKE_INSTALL_FULL_BINDIR}\")
set(ONEAXIS_CONF_FULL_SYSCONFDIR \"${CMAKE_INSTALL_FULL_SYSCONFDIR}\")
set(ONEAXIS_BINDIR_REL \"${CMAKE_INSTALL_BINDIR}\")
set(ONEAXIS_SYSCONFDIR_REL \"${CMAKE_INSTALL_SYSCONFDIR}\")
set(ONEAXIS_DATADIR_REL \"${CMAKE_INSTALL_DATADIR}\")
include(\"${CMAKE_CURRENT_SOURCE_DIR}/install_unit.cmake\")
")
