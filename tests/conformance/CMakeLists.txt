# Conformance on real receivers' logs: the firmware's line reader and parsers (through
# `oneaxis nmea --json`) against gpsd's regression output and GENIVI's converted drives.
# A missing Python module or data folder is a failure, not a skip.
add_test(NAME conformance.gpsd
  COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/gpsd_compare.py $<TARGET_FILE:oneaxis>
          ${ONEAXIS_SHARED_DATA}/gpsd 96)
add_test(NAME conformance.genivi
  COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/genivi_compare.py $<TARGET_FILE:oneaxis>
          ${ONEAXIS_SHARED_DATA}/genivi-nmea)
add_test(NAME conformance.garmin_setup_pynmea2
  COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/garmin_pynmea2.py $<TARGET_FILE:garmin_setup_dump>)
add_executable(garmin_setup_dump ${CMAKE_CURRENT_SOURCE_DIR}/garmin_setup_dump.c)
target_link_libraries(garmin_setup_dump PRIVATE oa_app)
set_tests_properties(conformance.gpsd conformance.genivi conformance.garmin_setup_pynmea2 PROPERTIES LABELS conformance TIMEOUT 120)
add_test(NAME conformance.nmea_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/nmea_cli.sh $<TARGET_FILE:oneaxis> ${ONEAXIS_SHARED_DATA})
set_tests_properties(conformance.nmea_cli PROPERTIES LABELS conformance TIMEOUT 60)
add_executable(nmea_bench ${CMAKE_CURRENT_SOURCE_DIR}/nmea_bench.c)
target_link_libraries(nmea_bench PRIVATE oa_core)
add_test(NAME conformance.nmea_bench COMMAND nmea_bench ${ONEAXIS_SHARED_DATA}/genivi-nmea/20100403_Z205_Switzerland.txt)
set_tests_properties(conformance.nmea_bench PROPERTIES LABELS "conformance;bench" TIMEOUT 60)
set_property(TEST conformance.nmea_cli APPEND PROPERTY ENVIRONMENT ONEAXIS_PYTHON=${ONEAXIS_PYTHON})

# conformance.nmea_results (issue 16 item 2): every parse result of the input path, in full,
# against the results recorded with main's parsers before the lean-core rewrite
# (nmea_results.expected): the fuzz corpora event by event, the real receivers' logs and
# 350 000 generated sentences as one hash each. Regenerate only when a result is meant to
# change: nmea_results.sh --update (say why in the commit).
add_executable(nmea_results_dump ${CMAKE_CURRENT_SOURCE_DIR}/nmea_results_dump.c)
target_link_libraries(nmea_results_dump PRIVATE oa_core)
add_test(NAME conformance.nmea_results
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/nmea_results.sh $<TARGET_FILE:nmea_results_dump> ${CMAKE_SOURCE_DIR}
          ${ONEAXIS_SHARED_DATA} ${CMAKE_CURRENT_BINARY_DIR}/nmea_results.out)
set_tests_properties(conformance.nmea_results PROPERTIES LABELS conformance TIMEOUT 120)
