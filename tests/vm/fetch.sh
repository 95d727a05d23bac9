#!/usr/bin/env bash
# tests/vm/fetch.sh CACHE - fetch (once) and unpack the Debian kernel, its headers and the
# gpio-sim sources the VM tests need, from Debian's archive, into CACHE.
#
# This machine's kernel has no CAN; Debian's 6.1 image has can, can-raw, can-dev and vcan
# as modules. gpio-sim is not built by Debian, so we build it out of tree from the
# linux-source package of the very same version as the image (see build-gpio-sim.sh).
# Every step is skipped when its output exists, so a second run fetches nothing.
set -euo pipefail
cache=${1:?usage: fetch.sh CACHE}
KVER=${ONEAXIS_VM_KVER:-6.1.0-47-amd64}
KPKG=${ONEAXIS_VM_KPKG:-6.1.170-3}
mkdir -p "$cache/debs"
cd "$cache/debs"

fetch() { # package version
    local f
    f=$(ls "${1}_"*.deb 2>/dev/null | head -1 || true)
    if [ -z "$f" ]; then
        echo "fetch: apt-get download $1=$2"
        apt-get download -q "$1=$2" >/dev/null || { echo "fetch: FAILED to download $1=$2" >&2; exit 1; }
    fi
}
# A fresh machine may never have run apt-get update: its lists then lack the kernel.
if ! apt-cache show "linux-image-$KVER-unsigned=$KPKG" >/dev/null 2>&1; then
    if [ -z "$(ls "${cache}/debs/linux-image-"*.deb 2>/dev/null)" ]; then
        echo "fetch: linux-image-$KVER-unsigned=$KPKG not in the package lists; apt-get update"
        if [ "$(id -u)" -eq 0 ]; then apt-get update -qq; else sudo apt-get update -qq; fi
    fi
fi
kbuild_ver=cached
if [ -z "$(ls linux-kbuild-6.1_*.deb 2>/dev/null)" ]; then
    # The headers want linux-kbuild-6.1 >= their version; take the oldest such in the archive.
    kbuild_ver=$(apt-cache madison linux-kbuild-6.1 | awk '{print $3}' | sort -V | \
        awk -v want="$KPKG" '{ if (system("dpkg --compare-versions " $1 " ge " want) == 0) { print; exit } }')
    [ -n "$kbuild_ver" ] || { echo "fetch: no linux-kbuild-6.1 >= $KPKG in the archive" >&2; exit 1; }
fi

fetch "linux-image-$KVER-unsigned" "$KPKG"
fetch "linux-headers-$KVER" "$KPKG"
fetch "linux-headers-${KVER%-amd64}-common" "$KPKG"
fetch linux-kbuild-6.1 "$kbuild_ver"
fetch linux-source-6.1 "$KPKG"

cd "$cache"
if [ ! -e root/.unpacked ]; then
    rm -rf root
    mkdir -p root
    for d in debs/linux-image-*.deb debs/linux-headers-*.deb debs/linux-kbuild-*.deb; do
        dpkg-deb -x "$d" root
    done
    touch root/.unpacked
fi
if [ ! -e src/.unpacked ]; then
    rm -rf src srcdeb
    mkdir -p src srcdeb
    dpkg-deb -x debs/linux-source-6.1_*.deb srcdeb
    tarball=$(ls srcdeb/usr/src/linux-source-6.1*.tar.xz)
    top=$(basename "$tarball" .tar.xz)
    tar -xJf "$tarball" -C src --strip-components=1 \
        "$top/drivers/gpio/gpio-sim.c" "$top/drivers/gpio/gpiolib.h" "$top/kernel/irq/irq_sim.c"
    rm -rf srcdeb
    touch src/.unpacked
fi
echo "fetch: kernel $KVER ($KPKG) ready in $cache"
