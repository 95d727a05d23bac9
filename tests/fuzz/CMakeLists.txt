# libFuzzer over the NMEA input path (line reader + parsers + alignment), built with
# Debian's clang (-fsanitize=fuzzer,address,undefined) apart from the gcc build.
# fuzz.nmea.smoke: a bounded run (-runs, -max_total_time 30) on the seed corpus; new inputs
# go to a scratch corpus in the build tree, never into tests/fuzz/corpus. A long run:
# docs/nmea.md. clang missing is a failure, not a skip.
find_program(ONEAXIS_CLANG NAMES clang-14 clang REQUIRED)
set(fuzz_src ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_nmea.c
    ${CMAKE_SOURCE_DIR}/firmware/oa_line.c ${CMAKE_SOURCE_DIR}/firmware/oa_nmea.c
    ${CMAKE_SOURCE_DIR}/firmware/oa_align.c ${CMAKE_SOURCE_DIR}/firmware/oa_fix.c)
set(fuzz_bin ${CMAKE_CURRENT_BINARY_DIR}/fuzz_nmea)
add_custom_command(OUTPUT ${fuzz_bin}
  COMMAND ${ONEAXIS_CLANG} -std=c11 -g -O1 -fsanitize=fuzzer,address,undefined
          -fno-sanitize-recover=undefined -I${CMAKE_SOURCE_DIR}/firmware ${fuzz_src} -o ${fuzz_bin}
  DEPENDS ${fuzz_src} ${CMAKE_SOURCE_DIR}/firmware/oa_line.h ${CMAKE_SOURCE_DIR}/firmware/oa_nmea.h
          ${CMAKE_SOURCE_DIR}/firmware/oa_align.h ${CMAKE_SOURCE_DIR}/firmware/oa_fix.h
          ${CMAKE_SOURCE_DIR}/firmware/oa_config.h
  COMMENT "clang libFuzzer: fuzz_nmea")
add_custom_target(fuzz_nmea ALL DEPENDS ${fuzz_bin})
set(scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch-corpus)
add_test(NAME fuzz.nmea.smoke
  COMMAND sh -c "mkdir -p '${scratch}' && exec '${fuzz_bin}' -runs=300000 -max_total_time=30 -max_len=512 -print_final_stats=1 '${scratch}' '${CMAKE_CURRENT_SOURCE_DIR}/corpus'")
set_tests_properties(fuzz.nmea.smoke PROPERTIES LABELS fuzz TIMEOUT 90)
