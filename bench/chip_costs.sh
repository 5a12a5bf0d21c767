#!/usr/bin/env bash
# The laws' costs on the emulated chips (docs/embedded.md, "Cost"): every law, and the paper's in
# single precision, cross-built for the Cortex-M7 and the Cortex-M4F and run under QEMU on a
# 2 s trajectory of the paper's sampled study, with the paper's parameters (the test changes them). Prints, per law and chip, the rows equal to the
# host's, the instructions an update (QEMU -icount), .text, RAM and the painted stack.
#   bash bench/chip_costs.sh [EHSCTL]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
ehsctl="${1:-$root/build/release/ehsctl}"
CHIP_DEFAULTS=1 CHIP_SECONDS="${CHIP_SECONDS:-2}" bash "$root/tests/embedded/chip_test.sh" "$ehsctl" "$root"
