# One part each: the analog accelerometer, the Garmin receiver, the rate gyro.
file(GLOB ONEAXIS_DRIVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(oa_drivers STATIC ${ONEAXIS_DRIVER_SOURCES})
target_include_directories(oa_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(oa_drivers PUBLIC oa_core)
target_compile_options(oa_drivers PRIVATE ${ONEAXIS_FIRMWARE_WARNINGS})
if(NOT ONEAXIS_TARGET STREQUAL "host")
  target_compile_options(oa_drivers PRIVATE -ffreestanding)
endif()
# The app (firmware/oa_app.c) composes the core with the parts it was built for: the two
# static libraries reference each other, which CMake resolves by repeating them at link.
target_link_libraries(oa_core PUBLIC oa_drivers)
