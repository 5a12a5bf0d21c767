#!/usr/bin/env bash
# The property test over the scenario space at scale: N random scenarios (default 3000) through
# `ehsctl run` and ehsctl.run(), each of which must exit 0 with a complete run, 3 with its reason,
# or 2 with its problem named (tests/property/property_test.py says what is checked).
#   bash scripts/property.sh [N] [SEED]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
PYTHONPATH=build/release/python python3 tests/property/property_test.py build/release/ehsctl \
  --cases "${1:-3000}" --seed "${2:-1}"
