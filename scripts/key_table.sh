#!/usr/bin/env bash
# Rewrites the key table at the end of docs/scenarios.md from `ehsctl check --keys`, the one
# source of the keys (the scenario schema). cli.scenario_files fails when the two differ.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/release/ehsctl}
n=$(grep -n '^| key | unit' docs/scenarios.md | cut -d: -f1)
head -n $((n - 1)) docs/scenarios.md > docs/scenarios.md.new
"$bin" check --keys >> docs/scenarios.md.new
mv docs/scenarios.md.new docs/scenarios.md
