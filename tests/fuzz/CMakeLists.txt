# libFuzzer over the NMEA input path (line reader + parsers + alignment), built with
# Debian's clang (-fsanitize=fuzzer,address,undefined) apart from the gcc build.
# fuzz.nmea.smoke: a bounded run (-runs, -max_total_time 30) on the seed corpus; new inputs
# go to a scratch corpus in the build tree, never into tests/fuzz/corpus. A long run:
# docs/nmea.md. clang missing is a failure, not a skip.
find_program(ONEAXIS_CLANG NAMES clang-14 clang REQUIRED)
set(fuzz_src ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_nmea.c
    ${CMAKE_SOURCE_DIR}/firmware/oa_line.c ${CMAKE_SOURCE_DIR}/firmware/oa_nmea.c
    ${CMAKE_SOURCE_DIR}/firmware/oa_align.c ${CMAKE_SOURCE_DIR}/firmware/oa_fix.c
    ${CMAKE_SOURCE_DIR}/firmware/oa_input.c)
set(fuzz_bin ${CMAKE_CURRENT_BINARY_DIR}/fuzz_nmea)
add_custom_command(OUTPUT ${fuzz_bin}
  COMMAND ${ONEAXIS_CLANG} -std=c11 -g -O1 -fsanitize=fuzzer,address,undefined
          -fno-sanitize-recover=undefined -I${CMAKE_SOURCE_DIR}/firmware ${fuzz_src} -o ${fuzz_bin}
  DEPENDS ${fuzz_src} ${CMAKE_SOURCE_DIR}/firmware/oa_line.h ${CMAKE_SOURCE_DIR}/firmware/oa_nmea.h
          ${CMAKE_SOURCE_DIR}/firmware/oa_align.h ${CMAKE_SOURCE_DIR}/firmware/oa_fix.h
          ${CMAKE_SOURCE_DIR}/firmware/oa_config.h ${CMAKE_SOURCE_DIR}/firmware/oa_input.h
  COMMENT "clang libFuzzer: fuzz_nmea")
add_custom_target(fuzz_nmea ALL DEPENDS ${fuzz_bin})
set(scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch-corpus)
add_test(NAME fuzz.nmea.smoke
  COMMAND sh -c "mkdir -p '${scratch}' && exec '${fuzz_bin}' -runs=300000 -max_total_time=30 -max_len=512 -print_final_stats=1 '${scratch}' '${CMAKE_CURRENT_SOURCE_DIR}/corpus'")
set_tests_properties(fuzz.nmea.smoke PROPERTIES LABELS fuzz TIMEOUT 90)

# ---- fuzz_log and fuzz_estimator (reliability, docs/reliability.md) ----
# fuzz_log: the replay log reader + virtual clock driving the whole core (hal/replay, oa_app);
# fuzz_estimator: sample/epoch programs into oa_app (oa_nav and every encoder). Both assert
# the output invariants of fuzz_outputs.h. Seeds in corpus-log/ and corpus-estimator/; new
# inputs go to scratch corpora in the build tree. fuzz.<name>.smoke: <= 30 s each.
file(GLOB oa_fuzz_core CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/firmware/*.c ${CMAKE_SOURCE_DIR}/drivers/*.c)
file(GLOB oa_fuzz_core_h CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/firmware/*.h ${CMAKE_SOURCE_DIR}/drivers/*.h)
set(oa_fuzz_replay ${CMAKE_SOURCE_DIR}/hal/replay/oa_replay_log.c ${CMAKE_SOURCE_DIR}/hal/replay/oa_replay.c)
foreach(name log estimator)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.c ${oa_fuzz_core})
  if(name STREQUAL "log")
    list(APPEND src ${oa_fuzz_replay})
  endif()
  set(bin ${CMAKE_CURRENT_BINARY_DIR}/fuzz_${name})
  add_custom_command(OUTPUT ${bin}
    COMMAND ${ONEAXIS_CLANG} -std=c11 -g -O1 -fsanitize=fuzzer,address,undefined
            -fno-sanitize-recover=undefined -I${CMAKE_SOURCE_DIR}/firmware -I${CMAKE_SOURCE_DIR}/drivers
            -I${CMAKE_SOURCE_DIR}/hal/replay -I${CMAKE_CURRENT_SOURCE_DIR} ${src} -lm -o ${bin}
    DEPENDS ${src} ${oa_fuzz_core_h} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_outputs.h
            ${CMAKE_SOURCE_DIR}/hal/replay/oa_replay_log.h ${CMAKE_SOURCE_DIR}/hal/replay/oa_replay.h
    COMMENT "clang libFuzzer: fuzz_${name}")
  add_custom_target(fuzz_${name} ALL DEPENDS ${bin})
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch-${name})
  add_test(NAME fuzz.${name}.smoke
    COMMAND sh -c "mkdir -p '${scratch}' && exec '${bin}' -runs=200000 -max_total_time=30 -max_len=4096 -print_final_stats=1 '${scratch}' '${CMAKE_CURRENT_SOURCE_DIR}/corpus-${name}'")
  set_tests_properties(fuzz.${name}.smoke PROPERTIES LABELS fuzz TIMEOUT 90)
endforeach()

# ---- fuzz_npy (issue 14 item 7, docs/reliability.md): the .npy reader of `oneaxis import
# comma2k19` (tools/oneaxis/lib_npy.c) over in-memory streams. Seeds in corpus-npy/ (small
# arrays as numpy writes them, and the bad shapes and sizes of import_errors.py).
set(npy_src ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_npy.c ${CMAKE_SOURCE_DIR}/tools/oneaxis/lib_npy.c)
set(npy_bin ${CMAKE_CURRENT_BINARY_DIR}/fuzz_npy)
add_custom_command(OUTPUT ${npy_bin}
  COMMAND ${ONEAXIS_CLANG} -std=c11 -g -O1 -fsanitize=fuzzer,address,undefined
          -fno-sanitize-recover=undefined -I${CMAKE_SOURCE_DIR}/tools/oneaxis ${npy_src} -o ${npy_bin}
  DEPENDS ${npy_src} ${CMAKE_SOURCE_DIR}/tools/oneaxis/lib_npy.h
  COMMENT "clang libFuzzer: fuzz_npy")
add_custom_target(fuzz_npy ALL DEPENDS ${npy_bin})
set(npy_scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch-npy)
add_test(NAME fuzz.npy.smoke
  COMMAND sh -c "mkdir -p '${npy_scratch}' && exec '${npy_bin}' -runs=200000 -max_total_time=30 -max_len=4096 -print_final_stats=1 '${npy_scratch}' '${CMAKE_CURRENT_SOURCE_DIR}/corpus-npy'")
set_tests_properties(fuzz.npy.smoke PROPERTIES LABELS fuzz TIMEOUT 90)
