# hal/linux on this machine's kernel (label linux): a pty for the UART, a plain file tree for
# IIO, a real timerfd, and what can be checked of CAN and GPIO without those subsystems (the
# real ones run in the VM, tests/vm).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA_LINUX REQUIRED IMPORTED_TARGET cmocka)
add_executable(test_oa_linux_hal test_oa_linux_hal.c)
target_link_libraries(test_oa_linux_hal PRIVATE oa_hal_linux PkgConfig::CMOCKA_LINUX util)
target_compile_definitions(test_oa_linux_hal PRIVATE _GNU_SOURCE)
target_compile_options(test_oa_linux_hal PRIVATE -Wall -Wextra -Werror)
add_test(NAME linux.hal COMMAND test_oa_linux_hal)
set_tests_properties(linux.hal PROPERTIES LABELS linux)

# `oneaxis run` refuses bad options with a message that names the problem.
set(run_cmd $<TARGET_FILE:oneaxis> run)
add_test(NAME linux.run.needs_uart_adc COMMAND ${run_cmd} --baud 4800)
set_tests_properties(linux.run.needs_uart_adc PROPERTIES PASS_REGULAR_EXPRESSION "--uart and --adc are required")
add_test(NAME linux.run.bad_baud COMMAND ${run_cmd} --uart /dev/null --adc /dev/null --baud 12345)
set_tests_properties(linux.run.bad_baud PROPERTIES PASS_REGULAR_EXPRESSION "--baud 12345: not a standard rate")
add_test(NAME linux.run.absent_uart COMMAND ${run_cmd} --uart /dev/oneaxis-no-such-tty --adc /dev/null)
set_tests_properties(linux.run.absent_uart PROPERTIES
  PASS_REGULAR_EXPRESSION "uart: cannot open /dev/oneaxis-no-such-tty \\(No such file or directory\\)")
add_test(NAME linux.run.bad_pps COMMAND ${run_cmd} --uart /dev/ptmx --adc /dev/null --pps gpiochip0)
set_tests_properties(linux.run.bad_pps PROPERTIES PASS_REGULAR_EXPRESSION "gpio: bad line 'gpiochip0' \\(want CHIP:LINE")
add_test(NAME linux.replay.realtime_needs_can COMMAND $<TARGET_FILE:oneaxis> replay /dev/null --realtime)
set_tests_properties(linux.replay.realtime_needs_can PROPERTIES PASS_REGULAR_EXPRESSION "--realtime paces --can")
add_test(NAME linux.run.bad_record_max COMMAND ${run_cmd} --uart /dev/ptmx --adc /dev/null --record x.rec
         --record-max-mb 0)
set_tests_properties(linux.run.bad_record_max PROPERTIES
  PASS_REGULAR_EXPRESSION "--record-max-mb 0: below 0.001 MB")
add_test(NAME linux.run.rotate_needs_record COMMAND ${run_cmd} --uart /dev/ptmx --adc /dev/null --record-rotate-s 60)
set_tests_properties(linux.run.rotate_needs_record PROPERTIES
  PASS_REGULAR_EXPRESSION "rotate --record FILE, which is not given")
add_test(NAME linux.run.gps_pty_not_a_link COMMAND ${run_cmd} --uart /dev/ptmx --adc /dev/null
         --gps-pty ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
set_tests_properties(linux.run.gps_pty_not_a_link PROPERTIES
  PASS_REGULAR_EXPRESSION "gps-pty: .*CMakeLists.txt exists and is not a symlink; not replaced")
# Every ADC value rejected (a 16-bit reading for the 12-bit core): exit 1 with one line, not 0.
add_test(NAME linux.run.all_samples_rejected COMMAND sh -c
  "d=$1; mkdir -p \"$d\"; echo 40000 > \"$d/in_voltage0_raw\"; if \"$0\" run --uart /dev/ptmx --adc \"$d/in_voltage0_raw\" --seconds 1 >/dev/null 2>\"$d/err\"; then echo 'run: exit 0'; exit 1; fi; cat \"$d/err\"; grep -q 'in_voltage0_raw: no accelerometer sample accepted' \"$d/err\""
  $<TARGET_FILE:oneaxis> ${CMAKE_CURRENT_BINARY_DIR}/all_rejected)
add_test(NAME linux.run.record_not_stdout COMMAND ${run_cmd} --uart /dev/ptmx --adc /dev/null --record -)
set_tests_properties(linux.run.record_not_stdout PROPERTIES PASS_REGULAR_EXPRESSION "--record -: the record is renamed aside")
set_tests_properties(linux.run.needs_uart_adc linux.run.bad_baud linux.run.absent_uart linux.run.bad_pps linux.run.all_samples_rejected linux.run.record_not_stdout
  linux.replay.realtime_needs_can linux.run.bad_record_max linux.run.rotate_needs_record linux.run.gps_pty_not_a_link
  PROPERTIES LABELS linux)

# The live loop end to end on this machine (pty + IIO file tree + timerfd), and its record
# replayed to the same output. Needs the firmware core.
if(EXISTS ${CMAKE_SOURCE_DIR}/firmware/oa_app.c)
  add_test(NAME linux.run.pty_record_replays COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_pty.sh
           $<TARGET_FILE:oneaxis> ${CMAKE_CURRENT_BINARY_DIR}/run_pty)
  set_tests_properties(linux.run.pty_record_replays PROPERTIES LABELS linux TIMEOUT 60)
  # run's option layer (issue 15 item 2, tests/linux/run_options.py): the option table (one help
  # line per option, --opt=value, the range messages), --config with --print-config (sources,
  # round trip, FILE:LINE errors), the receiver profiles on a pty (only garmin is sent the
  # $PGRMO/$PGRMC1 set-up), the ADC's bits and scale (a 16-bit IIO channel).
  foreach(c table config receivers adc)
    add_test(NAME linux.run.options_${c} COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_options.py
             --oneaxis $<TARGET_FILE:oneaxis> --work ${CMAKE_CURRENT_BINARY_DIR}/run_options_${c} ${c})
    set_tests_properties(linux.run.options_${c} PROPERTIES LABELS "linux;cli" TIMEOUT 120
      PASS_REGULAR_EXPRESSION "run-options: 1 passed, 0 failed")
  endforeach()
  # gpsd beside oneaxis (issue 15 item 3): Debian's gpsd reads run --gps-pty, gpspipe -w -r
  # shows the receiver's lines unchanged and TPV reports with oneaxis' speed (run_gpsd.py).
  # gpsd missing is a failure (tools/deps.sh test installs it), not a skip.
  add_test(NAME linux.run.gpsd COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_gpsd.py
           --oneaxis $<TARGET_FILE:oneaxis> --work ${CMAKE_CURRENT_BINARY_DIR}/run_gpsd)
  set_tests_properties(linux.run.gpsd PROPERTIES LABELS linux TIMEOUT 90 PASS_REGULAR_EXPRESSION "run-gpsd: gpsd")
endif()
