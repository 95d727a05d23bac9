#!/usr/bin/env bash
# tests/vm/build-gpio-sim.sh CACHE - build gpio-sim out of tree for the VM kernel.
#
# Debian builds neither gpio-sim nor gpio-mockup, and not irq_sim (which gpio-sim needs)
# either; both are taken from linux-source at the image's exact version (fetch.sh) and
# linked into one module, gpio-sim-oot.ko. One change: the kernel does not export
# irq_to_desc, so irq_sim's handle_simple_irq(irq_to_desc(n)) becomes generic_handle_irq(n),
# which does the same lookup and call through an exported symbol.
set -euo pipefail
cache=${1:?usage: build-gpio-sim.sh CACHE}
KVER=${ONEAXIS_VM_KVER:-6.1.0-47-amd64}
out=$cache/gpio-sim
[ -e "$out/gpio-sim-oot.ko" ] && { echo "gpio-sim: cached $out/gpio-sim-oot.ko"; exit 0; }
hdr=$cache/root/usr/src/linux-headers-$KVER
# The headers' Makefile includes the -common tree by absolute path; point it at ours.
printf 'include %s\n' "$cache/root/usr/src/linux-headers-${KVER%-amd64}-common/Makefile" > "$hdr/Makefile"
rm -rf "$out"
mkdir -p "$out"
cp "$cache/src/drivers/gpio/gpio-sim.c" "$cache/src/drivers/gpio/gpiolib.h" "$cache/src/kernel/irq/irq_sim.c" "$out/"
sed -i 's/handle_simple_irq(irq_to_desc(irqnum));/generic_handle_irq(irqnum);/' "$out/irq_sim.c"
grep -q 'generic_handle_irq(irqnum);' "$out/irq_sim.c" || { echo "gpio-sim: irq_sim.c patch did not apply" >&2; exit 1; }
cat > "$out/Kbuild" <<'KB'
obj-m := gpio-sim-oot.o
gpio-sim-oot-y := gpio-sim.o irq_sim.o
KB
make -s -C "$hdr" M="$out" modules >"$out/build.log" 2>&1 || { cat "$out/build.log" >&2; echo "gpio-sim: module build FAILED" >&2; exit 1; }
echo "gpio-sim: built $out/gpio-sim-oot.ko"
