#!/usr/bin/env bash
# The main command's build (scripts/run.sh): EHS_BUILD_FULL=OFF, ehsctl alone (a unity
# build), configured from this source tree into a scratch directory with only the lean build's
# libraries. It builds warning-free, its reproduce writes byte for byte what the full build's
# ehsctl writes, and a command of ehsctl-full says what builds it.
#   bash tests/cli/lean_build_test.sh SOURCE_DIR FULL_EHSCTL
set -u
src=$1
ehsctl=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
. "$(dirname "$0")/lib.sh"

cmake -S "$src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DEHS_BUILD_FULL=OFF -DEHS_WARNINGS_AS_ERRORS=ON \
  >"$work/configure.log" 2>&1; rc=$?
check "the lean tree configures (got $rc)" test "$rc" -eq 0
check "it says what it leaves out" grep -q "EHS_BUILD_FULL=OFF: ehsctl and its own commands only" "$work/configure.log"
cmake --build "$work/build" -j 2 --target ehsctl >"$work/build.log" 2>&1; rc=$?
check "ehsctl builds in it, warnings as errors (got $rc)" test "$rc" -eq 0
[ "$rc" -eq 0 ] || tail -30 "$work/build.log"
check "as a unity build" bash -c "ls '$work/build/CMakeFiles/ehs_core.dir/Unity/' | grep -q unity_0_cxx.cxx"
check "and nothing of the full build" bash -c "test ! -e '$work/build/ehsctl-full' && ! ls '$work/build' | grep -q 'ehs_fit\|ehs_tune\|ehs_freq\|tests'"

lean="$work/build/ehsctl"
"$lean" reproduce --out "$work/lean" -q; rc=$?
check "its reproduce exits 0 (got $rc)" test "$rc" -eq 0
"$ehsctl" reproduce --out "$work/full" -q
for f in "$work/full/summary.json" "$work/lean/summary.json"; do sed -i -E '/"wall_time_s"/d' "$f"; done
check "and writes what the full build writes, file by file" bash -c "
  cd '$work/full' && find . -type f | sort > '$work/full.files' &&
  (cd '$work/lean' && find . -type f | sort) | cmp -s - '$work/full.files' &&
  while read -r f; do cmp -s \"\$f\" '$work/lean/'\"\$f\" || { echo \"differs: \$f\"; exit 1; }; done < '$work/full.files'"

"$lean" identify "$work/none.csv" -q 2>"$work/err"; rc=$?
check "a command of ehsctl-full fails (got $rc)" test "$rc" -eq 1
check "and says what builds it" grep -q "which is not built: bash scripts/build.sh builds it" "$work/err"
finish lean_build
