#!/usr/bin/env bash
# Installs what is missing, then configures and builds the release preset into build/release.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# Warnings are errors under CI (CI=true) and in the debug/asan-ubsan presets; a user's
# newer compiler with new warnings still builds the release.
werror=OFF
if [ "${CI:-}" = true ]; then werror=ON; fi
cmake --preset release -DEHS_WARNINGS_AS_ERRORS="$werror" >/dev/null
cmake --build --preset release -j "$(nproc)"
# `import ehsctl` in a fresh shell: ehsctl.pth in python3's site-packages (docs/python.md).
bash python/install_pth.sh build/release
