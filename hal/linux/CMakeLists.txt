# hal/linux: the Linux board - termios UART, SocketCAN, libgpiod (1.6 API), timerfd, IIO sysfs.
# No algorithm here: each file moves bytes, frames, edges or samples between the kernel and
# the core's entry points (tools/oneaxis/cmd_run.c wires them together).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod)
add_library(oa_hal_linux STATIC
  oa_linux_uart.c oa_linux_can.c oa_linux_gpio.c oa_linux_timer.c oa_linux_iio.c oa_linux_pty.c)
target_include_directories(oa_hal_linux PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(oa_hal_linux PUBLIC oa_core PkgConfig::GPIOD)
target_compile_definitions(oa_hal_linux PRIVATE _GNU_SOURCE)
target_compile_options(oa_hal_linux PRIVATE -Wall -Wextra -Wconversion -Wshadow -Wundef
  -Wstrict-prototypes -Wmissing-prototypes -Werror)
