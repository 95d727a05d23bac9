#!/usr/bin/env bash
# tools/test.sh - the whole test suite, as the README's quick start and CI run it.
#
# Installs missing Debian packages (tools/deps.sh), configures and builds the host debug
# tree with tests, and runs every test through ctest: unit tests, the fixed-vs-reference
# comparison, conformance on real logs, cross builds for Cortex-M3/M0 and their symbol
# checks, the QEMU image tests, the VM tests, static checks, fuzz smoke and coverage.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/deps.sh test
jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset host
cmake --build --preset host -j "$jobs"
ctest --preset host "$@"
