# VM tests (label vm): boot Debian's 6.1 kernel (which has SocketCAN; this machine's has not)
# in QEMU with vcan and an out-of-tree gpio-sim, run hal/linux and oneaxis against them, and
# judge the serial console on the host. One boot (vm.boot) serves every check after it.
# Shared by every preset's build tree (the .debs are 210 MB).
set(ONEAXIS_VM_CACHE ${CMAKE_SOURCE_DIR}/build/vm-cache CACHE PATH "Kernel .debs, unpacked tree and gpio-sim module")
set(ONEAXIS_VM_OUT ${CMAKE_CURRENT_BINARY_DIR})

add_executable(oa_vm_probe oa_vm_probe.c)
target_link_libraries(oa_vm_probe PRIVATE oa_hal_linux)
target_compile_options(oa_vm_probe PRIVATE -Wall -Wextra -Werror)
target_compile_definitions(oa_vm_probe PRIVATE _GNU_SOURCE)

# Inputs for the guest, made fresh on the host each run: the real encoders' frames.
set(vm_data ${ONEAXIS_VM_OUT}/data)
add_test(NAME vm.data COMMAND ${CMAKE_COMMAND} -E make_directory ${vm_data})
set(vm_requires vm_data)
# (fixtures, not only DEPENDS, so that any one of these run alone gets its directory and inputs)
set_tests_properties(vm.data PROPERTIES LABELS vm FIXTURES_SETUP vm_dir)
add_test(NAME vm.data.encoders COMMAND gen_outputs ${vm_data} 60)
set_tests_properties(vm.data.encoders PROPERTIES LABELS vm FIXTURES_REQUIRED vm_dir FIXTURES_SETUP vm_data)

# With the firmware core: a simulated drive for `oneaxis replay --can` and, as NMEA
# blocks, for the GPS feeder of `oneaxis run` (guest-core.sh).
set(vm_core_checks)
if(EXISTS ${CMAKE_SOURCE_DIR}/firmware/oa_app.c)
  add_test(NAME vm.data.sim COMMAND $<TARGET_FILE:oneaxis> simulate --scenario car-level --seconds 60
           -o ${vm_data}/sim.log)
  add_test(NAME vm.data.sim3 COMMAND $<TARGET_FILE:oneaxis> simulate --scenario car-level --seconds 3
           -o ${vm_data}/sim3.log)
  add_test(NAME vm.data.feed COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make-feed.sh ${vm_data}/sim.log ${vm_data}/gps.feed)
  set_tests_properties(vm.data.sim PROPERTIES LABELS vm FIXTURES_REQUIRED vm_dir FIXTURES_SETUP "vm_data;vm_sim")
  set_tests_properties(vm.data.sim3 PROPERTIES LABELS vm FIXTURES_REQUIRED vm_dir FIXTURES_SETUP vm_data)
  set_tests_properties(vm.data.feed PROPERTIES LABELS vm FIXTURES_REQUIRED "vm_dir;vm_sim" FIXTURES_SETUP vm_data)
  set(vm_core_checks replay.can replay.realtime run.live)
endif()

set(vm_bins $<TARGET_FILE:oa_vm_probe> $<TARGET_FILE:oneaxis>)
add_test(NAME vm.boot COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-vm.sh ${ONEAXIS_VM_CACHE} ${ONEAXIS_VM_OUT} ${vm_bins})
set_tests_properties(vm.boot PROPERTIES LABELS vm FIXTURES_SETUP vm FIXTURES_REQUIRED vm_data
  TIMEOUT 400 RESOURCE_LOCK vm ENVIRONMENT "ONEAXIS_VM_DATA=${vm_data}")

set(vm_checks can.tools can.hal.send can.hal.errors can.hal.downup can.hal.absent can.hal.appears can.hal.enobufs
  gpio.pps gpio.led)
foreach(check ${vm_checks})
  add_test(NAME vm.${check} COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_vm.py
           ${ONEAXIS_VM_OUT}/console.txt ${check})
  set_tests_properties(vm.${check} PROPERTIES LABELS vm FIXTURES_REQUIRED vm)
endforeach()

add_test(NAME vm.can.encoded COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_vm.py
         ${ONEAXIS_VM_OUT}/console.txt can.encoded ${vm_data}/frames.log ${vm_data}/frames.jsonl
         ${CMAKE_SOURCE_DIR}/docs/can/oneaxis.dbc ${CMAKE_SOURCE_DIR}/tests/output/can_decode.py)
set_tests_properties(vm.can.encoded PROPERTIES LABELS vm FIXTURES_REQUIRED vm)

foreach(check ${vm_core_checks})
  add_test(NAME vm.${check} COMMAND ${ONEAXIS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_vm.py
           ${ONEAXIS_VM_OUT}/console.txt ${check} $<TARGET_FILE:oneaxis>
           ${CMAKE_SOURCE_DIR}/docs/can/oneaxis.dbc ${CMAKE_SOURCE_DIR}/tests/output/can_decode.py
           ${CMAKE_SOURCE_DIR}/tests/output/nmea_check.py)
  set_tests_properties(vm.${check} PROPERTIES LABELS vm FIXTURES_REQUIRED vm)
endforeach()
