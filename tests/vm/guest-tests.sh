# guest-tests.sh - the tests that run inside the VM, each between markers the host parses:
#   @@OA-BEGIN name@@ ... output ... @@OA-END name rc=N@@
# The host-side checks (check_vm.py) judge the output; rc is the in-guest command's status.

# busybox sh prefers its own applets (its ip lacks -details): name iproute2 by path.
IP=/sbin/ip

# Wait until process $1 holds a socket (candump is ready), at most 5 s - exec under TCG is slow.
wait_socket() {
    i=0
    while [ $i -lt 50 ]; do
        ls -l /proc/$1/fd 2>/dev/null | grep -q 'socket:' && return 0
        sleep 0.1; i=$((i+1))
    done
    echo "wait_socket: pid $1 opened no socket"; return 1
}

section() { # name command...
    name=$1; shift
    echo "@@OA-BEGIN $name@@"
    "$@" 2>&1
    rc=$?
    echo "@@OA-END $name rc=$rc uptime=$(cut -d' ' -f1 /proc/uptime)@@"
}

modules() { lsmod; ls /sys/class/net; }

can_setup() {
    $IP link add dev vcan0 type vcan && $IP link set up vcan0 && $IP -details link show vcan0
}

# cansend -> candump through the kernel (the tools themselves, no oneaxis code).
can_tools_roundtrip() {
    candump -L vcan0 > /tmp/rt.log &
    dump=$!
    wait_socket $dump
    cansend vcan0 123#DEADBEEF
    cansend vcan0 1F334455#1122334455667788
    sleep 0.3
    kill $dump; wait $dump 2>/dev/null
    cat /tmp/rt.log
}

# oa_linux_can_send -> candump -L: the HAL's frames as the kernel saw them.
can_hal_send() {
    candump -L vcan0 > /tmp/hal.log &
    dump=$!
    wait_socket $dump
    oa_vm_probe can-send vcan0 200 18FEF100
    rc=$?
    sleep 0.3
    kill $dump; wait $dump 2>/dev/null
    echo "--- candump"
    cat /tmp/hal.log
    return $rc
}

# Error frames injected with cansend (CAN_ERR_FLAG ids) are read and counted by the HAL.
can_hal_errors() {
    oa_vm_probe can-errors vcan0 3 5 > /tmp/err.out &
    probe=$!
    i=0; while ! grep -q listening /tmp/err.out && [ $i -lt 50 ]; do sleep 0.1; i=$((i+1)); done
    cansend vcan0 20000004#0004000000000000   # controller problem: tx error warning
    cansend vcan0 20000040#0000000000000000   # bus-off
    cansend vcan0 20000100#0000000000000000   # restarted
    wait $probe; rc=$?
    cat /tmp/err.out
    return $rc
}

# The link goes down mid-stream and comes back: failures counted, one message each way,
# sending resumes by itself.
can_hal_down_up() {
    oa_vm_probe can-stream vcan0 100 20 > /tmp/stream.out 2>/tmp/stream.err &
    probe=$!
    sleep 0.4
    $IP link set vcan0 down
    echo "link down at $(cut -d' ' -f1 /proc/uptime)"
    sleep 0.4
    $IP link set vcan0 up
    echo "link up at $(cut -d' ' -f1 /proc/uptime)"
    candump -L vcan0 > /tmp/after.log &
    dump=$!
    wait_socket $dump
    wait $probe; rc=$?
    sleep 0.2
    kill $dump; wait $dump 2>/dev/null
    cat /tmp/stream.out
    echo "--- stderr"
    cat /tmp/stream.err
    echo "--- candump after up"
    cat /tmp/after.log
    return $rc
}

# Frames of the real encoders (tests/output's gen_outputs, staged in /data) through the HAL
# and the kernel; the host decodes the capture with the DBC.
can_encoded() {
    candump -L -r 8000000 vcan0 > /tmp/enc.log &
    dump=$!
    wait_socket $dump
    oa_vm_probe can-play vcan0 /data/frames.log 0
    rc=$?
    sleep 0.5
    kill $dump; wait $dump 2>/dev/null
    echo "--- candump"
    cat /tmp/enc.log
    return $rc
}

# A device queue that fills (tbf qdisc at 8 kbit/s, ~60 frames/s) makes the kernel answer
# ENOBUFS, as a busy real bus does: the HAL backs off and retries instead of dropping.
can_hal_enobufs() {
    $IP link add dev vcan1 type vcan && $IP link set up vcan1 &&
        /usr/sbin/tc qdisc add dev vcan1 root tbf rate 8kbit burst 200 limit 300 || return 1
    candump -L vcan1 > /tmp/nobufs.log &
    dump=$!
    wait_socket $dump
    oa_vm_probe can-send vcan1 100 123
    rc=$?
    sleep 0.5
    kill $dump; wait $dump 2>/dev/null
    echo "--- candump"
    cat /tmp/nobufs.log
    return $rc
}

# The interface does not exist when sending starts, appears, is deleted, and is created
# again: each time the HAL re-opens it by name and sending resumes.
can_hal_appears() {
    oa_vm_probe can-stream vcan2 150 20 > /tmp/appear.out 2> /tmp/appear.err &
    probe=$!
    sleep 0.3
    $IP link add dev vcan2 type vcan && $IP link set up vcan2 && echo "vcan2 created"
    sleep 0.5
    $IP link del dev vcan2 && echo "vcan2 deleted"
    sleep 0.3
    $IP link add dev vcan2 type vcan && $IP link set up vcan2 && echo "vcan2 created again"
    candump -L vcan2 > /tmp/appear.log &
    dump=$!
    wait_socket $dump
    wait $probe; rc=$?
    sleep 0.2
    kill $dump; wait $dump 2>/dev/null
    cat /tmp/appear.out
    echo "--- stderr"; cat /tmp/appear.err
    echo "--- candump after"; cat /tmp/appear.log
    return $rc
}

can_absent() {
    oa_vm_probe can-open vcan9
}

gpio_setup() {
    d=/sys/kernel/config/gpio-sim/oa
    mkdir $d && mkdir $d/bank0 && echo 8 > $d/bank0/num_lines && echo oa-sim > $d/bank0/label &&
        echo 1 > $d/live || return 1
    echo "dev_name=$(cat $d/dev_name) chip_name=$(cat $d/bank0/chip_name)"
    ls /dev/gpiochip*
}

gpio_paths() {
    d=/sys/kernel/config/gpio-sim/oa
    SIM=/sys/devices/platform/$(cat $d/dev_name)/$(cat $d/bank0/chip_name)
    CHIP=$(cat $d/bank0/chip_name)
}

gpio_pps() {
    gpio_paths
    oa_vm_probe gpio-pps "$CHIP:3" "$SIM/sim_gpio3/pull" 5
}

gpio_led() {
    gpio_paths
    oa_vm_probe gpio-led "$CHIP:5" "$SIM/sim_gpio5/value"
}

section modules modules
section can.setup can_setup
section can.tools can_tools_roundtrip
section can.hal.send can_hal_send
section can.hal.errors can_hal_errors
section can.hal.downup can_hal_down_up
section can.hal.absent can_absent
section can.hal.appears can_hal_appears
section can.hal.enobufs can_hal_enobufs
[ -f /data/frames.log ] && section can.encoded can_encoded
section gpio.setup gpio_setup
section gpio.pps gpio_pps
section gpio.led gpio_led
[ -f /data/sim.log ] && . /guest-core.sh
[ -f /guest-extra.sh ] && . /guest-extra.sh
