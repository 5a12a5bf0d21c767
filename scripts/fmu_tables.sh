#!/usr/bin/env bash
# Rewrites the variable tables at the end of docs/embedding.md from `ehsctl fmu --variables`,
# the one source of the FMUs' interfaces. The test fmi.docs_tables fails when the two differ.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/release/ehsctl}
n=$(grep -n '^#### ehs_controller.fmu' docs/embedding.md | cut -d: -f1)
head -n $((n - 1)) docs/embedding.md > docs/embedding.md.new
"$bin" fmu scenarios/paper.toml --variables >> docs/embedding.md.new
mv docs/embedding.md.new docs/embedding.md
