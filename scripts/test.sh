#!/usr/bin/env bash
# The test command: from a fresh clone, install what is missing, build, and run the whole suite
# twice with CTest: the release build, then an AddressSanitizer + UndefinedBehaviorSanitizer
# build of the same tests (any sanitizer report fails the test that raised it).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
bash scripts/build.sh
if ! command -v arm-none-eabi-gcc >/dev/null 2>&1 || ! command -v qemu-system-arm >/dev/null 2>&1; then
  echo "ehsctl: no Cortex-M toolchain or QEMU here (scripts/install-deps.sh installs gcc-arm-none-eabi," \
       "libnewlib-arm-none-eabi and qemu-system-arm): the chip test embedded.chips is skipped"
fi
ctest --preset release -j "$jobs"

echo "ehsctl: the same suite under AddressSanitizer + UndefinedBehaviorSanitizer"
cmake --preset asan-ubsan >/dev/null
cmake --build --preset asan-ubsan -j "$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:halt_on_error=1 \
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --preset asan-ubsan -j "$jobs"
