#!/usr/bin/env bash
# The test command: from a fresh clone, install, build, and run the whole suite with CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --preset release -j "$(nproc)"
