#!/usr/bin/env bash
# tools/deps.sh - install the Debian packages oneaxis needs that this machine lacks.
#
# Usage: tools/deps.sh [build|demo|test|all]   (default: all)
#        tools/deps.sh --list SET                (the set's packages, one per line; installs nothing)
# build: the host-release build (the oneaxis command, hal/linux) and the cortex-m3 image;
# demo: build + what tools/demo.sh runs (python3 for the plots); test: build + the suite.
# Each set covers what its presets' CMake configure finds (static.deps_lists checks it).
# Says what it installs; installs nothing that is already there. Needs root or sudo and
# Debian's package archive. Everything else the suite needs (the CAN test kernel, the
# gpio-sim source) is fetched from the same archive by the tests and cached in build/.
set -euo pipefail

list_only=0
if [ "${1:-}" = "--list" ]; then
  list_only=1
  shift
fi
want=${1:-all}
# libgpiod-dev: hal/linux's GPIO (PPS, LED) is part of every host build, so its configure needs it.
# libsystemd-dev: sd_notify in `oneaxis run` (optional at configure: without it the installed
# systemd unit is Type=simple with no watchdog, and CMake says so).
build_pkgs=(cmake gcc g++ make pkg-config git gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi
  libgpiod-dev libsystemd-dev)
test_pkgs=(libcmocka-dev libeigen3-dev can-utils busybox-static cpio socat kmod iproute2
  qemu-system-arm qemu-system-x86 python3 python3-numpy python3-matplotlib python3-canmatrix
  python3-can python3-nmea2 gpsd gpsd-clients clang libclang-rt-14-dev gcovr cppcheck clang-tidy valgrind time man-db)

case "$want" in
  build) pkgs=("${build_pkgs[@]}") ;;
  demo) pkgs=("${build_pkgs[@]}" python3 python3-numpy python3-matplotlib) ;;
  test|all) pkgs=("${build_pkgs[@]}" "${test_pkgs[@]}") ;;
  *) echo "usage: tools/deps.sh [--list] [build|demo|test|all]" >&2; exit 2 ;;
esac
if [ "$list_only" = 1 ]; then
  printf '%s\n' "${pkgs[@]}"
  exit 0
fi

missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#pkgs[@]} Debian packages present"
  exit 0
fi

echo "deps: installing ${#missing[@]} missing Debian package(s): ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "deps: not root and no sudo; install them by hand: apt-get install ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "deps: installed ${missing[*]}"
