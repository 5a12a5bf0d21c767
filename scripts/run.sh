#!/usr/bin/env bash
# The main job: from a fresh clone, install, build, and reproduce the paper's numerical study
# (Section V): both cases, Figures 1-7 and the error table, in results/paper/.
# It installs and builds only what the study needs: the packages of install-deps.sh --main and
# the program ehsctl with its own commands (EHS_BUILD_FULL=OFF: no ehsctl-full, tests,
# benchmarks, FMUs or Python module). The test command (scripts/test.sh, or scripts/build.sh)
# installs and builds the rest into the same tree.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --main
cmake --preset release -DEHS_BUILD_FULL=OFF >/dev/null
cmake --build --preset release -j "$(nproc)" --target ehsctl
./build/release/ehsctl reproduce --out results/paper
echo
echo "Figures: results/paper/fig1.png ... fig7.png (and .svg); the table: results/paper/table.md"
echo "How close to the paper, and why not closer: docs/reproduction.md"
echo "identify, tune, linearize, frf, fmu, the Python module and the tests: bash scripts/build.sh"
