#!/usr/bin/env bash
# The main job: from a fresh clone, install, build, and run the paper's Section V study,
# with the NN term (results/run) and without it (results/run-without-nn).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/release/ehsctl run --out results/run
echo
./build/release/ehsctl run --no-nn --out results/run-without-nn
