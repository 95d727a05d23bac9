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
