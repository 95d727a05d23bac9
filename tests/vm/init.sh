#!/bin/busybox sh
# /init of the test VM: mount, load the modules the host staged in /mod (in the order of
# /mod/order), then run /guest-tests.sh and power off. Output goes to the serial console,
# which the host parses (run-vm.sh).
/bin/busybox --install -s /bin
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
mkdir -p /dev/pts /tmp /out
mount -t devpts devpts /dev/pts
mount -t tmpfs tmpfs /tmp
echo "@@OA-BOOTED uptime=$(cut -d' ' -f1 /proc/uptime) kernel=$(uname -r)@@"
while read -r m; do
    insmod "/mod/$m" || echo "@@OA-INSMOD-FAILED $m@@"
done < /mod/order
mount -t configfs configfs /sys/kernel/config 2>/dev/null
ip link set lo up
sh /guest-tests.sh
echo "@@OA-DONE uptime=$(cut -d' ' -f1 /proc/uptime)@@"
poweroff -f
