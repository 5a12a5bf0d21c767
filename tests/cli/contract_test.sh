#!/usr/bin/env bash
# Runs both cases of `ehsctl run`, `ehsctl reproduce` and `ehsctl compare`, and holds their outputs against the project's output
# contract checker. Exit 77 (CTest: skipped) when the checker is not present.
set -u
ehsctl=$1
checker=$2
if [ ! -f "$checker" ]; then
  echo "skipped: the output-contract checker is not at $checker"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$ehsctl" run -q --out "$work/proposed" || exit 1
"$ehsctl" run -q --no-nn --out "$work/without_nn" || exit 1
"$ehsctl" reproduce -q --no-figures --out "$work/paper" || exit 1
"$ehsctl" compare -q --no-figures --set simulation.integrator=dopri5 --out "$work/compare" || exit 1
python3 "$checker" "$work/proposed" "$work/without_nn" "$work/paper" "$work/compare"
