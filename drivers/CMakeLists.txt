# One part each: the analog accelerometer, the Garmin receiver, the rate gyro. Drivers use
# the base layer only (oa_base: oa_err, oa_fix, oa_config.h); the app (oa_app) composes them.
file(GLOB ONEAXIS_DRIVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(oa_drivers STATIC ${ONEAXIS_DRIVER_SOURCES})
target_include_directories(oa_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(oa_drivers PUBLIC oa_base)
target_compile_options(oa_drivers PRIVATE ${ONEAXIS_FIRMWARE_WARNINGS})
if(NOT ONEAXIS_TARGET STREQUAL "host")
  target_compile_options(oa_drivers PRIVATE -ffreestanding)
endif()
