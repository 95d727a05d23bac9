#!/usr/bin/env bash
# tests/vm/run-vm.sh CACHE OUT BINARY... - boot Debian's 6.1 kernel in QEMU with an
# initramfs holding busybox, can-utils, iproute2, socat, the CAN/configfs modules, the
# out-of-tree gpio-sim module and the given binaries (with their shared libraries), run
# guest-tests.sh inside, and leave the serial console in OUT/console.log.
#
# Fails (never skips) if a tool is missing. Kernel and module are cached in CACHE.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cache=${1:?usage: run-vm.sh CACHE OUT BINARY...}
out=${2:?usage: run-vm.sh CACHE OUT BINARY...}
shift 2
KVER=${ONEAXIS_VM_KVER:-6.1.0-47-amd64}

missing=()
for t in qemu-system-x86_64 busybox candump cansend canplayer ip tc socat cpio gzip apt-get dpkg-deb make ldd timeout awk; do
    command -v "$t" >/dev/null 2>&1 || missing+=("$t")
done
[ -e /bin/busybox ] && file_static=$(ldd /bin/busybox 2>&1 || true) || file_static=""
if [ ${#missing[@]} -gt 0 ]; then
    echo "run-vm: FAIL: missing tools: ${missing[*]} (tools/deps.sh test installs them)" >&2
    exit 1
fi
case "$file_static" in *"not a dynamic"*|*"statically linked"*) ;; *)
    echo "run-vm: FAIL: /bin/busybox is not static (install busybox-static)" >&2; exit 1 ;;
esac

"$here/fetch.sh" "$cache"
"$here/build-gpio-sim.sh" "$cache"

kroot=$cache/root
mods=$kroot/lib/modules/$KVER/kernel
stage=$out/initramfs.d
rm -rf "$stage"
mkdir -p "$stage"/{bin,sbin,usr/bin,usr/sbin,proc,sys,dev,tmp,out,mod}

copy_bin() { # file [dest-dir]
    local f=$1 dest=${2:-}
    local real
    real=$(readlink -f "$f")
    if [ -n "$dest" ]; then
        cp "$real" "$stage/$dest/$(basename "$f")"
    else
        mkdir -p "$stage$(dirname "$f")"
        cp "$real" "$stage$f"
    fi
    ldd "$real" 2>/dev/null | awk '/=> \// {print $3} /^\t\/lib/ {print $1}' | while read -r lib; do
        [ -e "$stage$lib" ] && continue
        mkdir -p "$stage$(dirname "$lib")"
        cp -L "$lib" "$stage$lib"
    done
}
cp /bin/busybox "$stage/bin/busybox"
for t in candump cansend canplayer socat; do copy_bin "$(command -v $t)" usr/bin; done
copy_bin "$(command -v ip)" sbin
copy_bin "$(command -v tc)" usr/sbin
for b in "$@"; do copy_bin "$b" usr/bin; done
# The dynamic loader is where binaries look for it.
mkdir -p "$stage/lib64"
cp -L /lib64/ld-linux-x86-64.so.2 "$stage/lib64/"

order=(fs/configfs/configfs.ko net/sched/sch_tbf.ko net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko)
: > "$stage/mod/order"
for m in "${order[@]}"; do
    cp "$mods/$m" "$stage/mod/"
    basename "$m" >> "$stage/mod/order"
done
cp "$cache/gpio-sim/gpio-sim-oot.ko" "$stage/mod/"
echo gpio-sim-oot.ko >> "$stage/mod/order"

cp "$here/init.sh" "$stage/init"
chmod +x "$stage/init"
cp "$here/guest-tests.sh" "$here/guest-core.sh" "$stage/"
# Test inputs made on the host (ONEAXIS_VM_DATA, a directory) appear as /data.
if [ -n "${ONEAXIS_VM_DATA:-}" ]; then
    mkdir -p "$stage/data"
    cp -r "$ONEAXIS_VM_DATA"/. "$stage/data/"
fi
# A debugging hook: files of ONEAXIS_VM_EXTRA land in /, /guest-extra.sh runs last.
if [ -n "${ONEAXIS_VM_EXTRA:-}" ]; then cp -r "$ONEAXIS_VM_EXTRA"/. "$stage/"; fi

(cd "$stage" && find . -print0 | cpio --null -o -H newc --quiet) | gzip -1 > "$out/initramfs.cpio.gz"
echo "run-vm: initramfs $(du -h "$out/initramfs.cpio.gz" | cut -f1), kernel $KVER"

start=$(date +%s.%N)
rc=0
timeout 240 qemu-system-x86_64 -accel tcg -m 512 -smp 1 -nographic -no-reboot \
    -kernel "$kroot/boot/vmlinuz-$KVER" -initrd "$out/initramfs.cpio.gz" \
    -append "console=ttyS0 loglevel=1 panic=-1 quiet" </dev/null > "$out/console.log" 2>&1 || rc=$?
end=$(date +%s.%N)
tr -d '\r' < "$out/console.log" > "$out/console.txt"
wall=$(awk "BEGIN{printf \"%.1f\", $end-$start}")
booted=$(grep -o '@@OA-BOOTED uptime=[0-9.]*' "$out/console.txt" | cut -d= -f2 || true)
echo "run-vm: qemu rc=$rc, wall ${wall}s, guest uptime at /init ${booted:-?}s"
if ! grep -q '@@OA-DONE' "$out/console.txt"; then
    echo "run-vm: FAIL: the VM did not finish its tests; console tail:" >&2
    tail -40 "$out/console.txt" >&2
    exit 1
fi
grep -E '@@OA-(END|INSMOD-FAILED|DONE)' "$out/console.txt"
