#!/usr/bin/env bash
# The test command: from a fresh clone, install what is missing, build, and run the whole suite
# twice with CTest: the release build, then an AddressSanitizer + UndefinedBehaviorSanitizer
# build of the same tests (any sanitizer report fails the test that raised it).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
bash scripts/build.sh
ctest --preset release -j "$jobs"

echo "ehsctl: the same suite under AddressSanitizer + UndefinedBehaviorSanitizer"
cmake --preset asan-ubsan >/dev/null
cmake --build --preset asan-ubsan -j "$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:halt_on_error=1 \
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --preset asan-ubsan -j "$jobs"
