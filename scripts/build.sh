#!/usr/bin/env bash
# Installs what is missing, then configures and builds the release preset into build/release.
#   bash scripts/build.sh [--pth=auto|venv|user|system|off]   (default: $EHS_PTH, else auto)
set -euo pipefail
cd "$(dirname "$0")/.."
for arg in "$@"; do
  case "$arg" in
    --pth=*) export EHS_PTH=${arg#--pth=} ;;
    *) echo "usage: bash scripts/build.sh [--pth=auto|venv|user|system|off]" >&2; exit 2 ;;
  esac
done
bash scripts/install-deps.sh
# Warnings are errors under CI (CI=true) and in the debug/asan-ubsan presets; a user's
# newer compiler with new warnings still builds the release.
werror=OFF
if [ "${CI:-}" = true ]; then werror=ON; fi
# EHS_BUILD_FULL=ON, and -U on the options whose default is what the first configure found (the
# Python module, MPI): a tree the main command configured lean, before the rest was installed,
# becomes the full one.
cmake --preset release -DEHS_BUILD_FULL=ON -U EHS_PYTHON -U EHS_MPI -DEHS_WARNINGS_AS_ERRORS="$werror" >/dev/null
cmake --build --preset release -j "$(nproc)"
# `import ehsctl`: ehsctl.pth into the active virtual environment, if any; elsewhere only when
# asked (--pth=user or EHS_PTH=user, ...: python/install_pth.sh); otherwise it prints how to
# import (PYTHONPATH=build/release/python, or pip install into a venv: pyproject.toml).
bash python/install_pth.sh build/release
