#!/usr/bin/env bash
# The main job: from a fresh clone, install, build, and reproduce the paper's numerical study
# (Section V): both cases, Figures 1-7 and the error table, in results/paper/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/release/ehsctl reproduce --out results/paper
echo
echo "Figures: results/paper/fig1.png ... fig7.png (and .svg); the table: results/paper/table.md"
echo "How close to the paper, and why not closer: docs/reproduction.md"
