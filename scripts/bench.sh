#!/usr/bin/env bash
# Benchmarks (they measure, never assert): the hot-path micro-benchmarks, then the wall time
# of `ehsctl run` on the paper scenario (median of 5).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/release/bench/ehs_bench
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for integrator in rk4 dopri5 bs3 ros34pw2; do
  times=()
  for i in 1 2 3 4 5; do
    s=$(date +%s%N)
    ./build/release/ehsctl run -q --integrator $integrator --out "$out"
    e=$(date +%s%N)
    times+=("$(( (e - s) / 1000000 ))")
  done
  printf '%s\n' "${times[@]}" | sort -n | awk -v i=$integrator '{a[NR]=$1} END {printf "ehsctl run (paper scenario, 40 s, CSV at 1 ms, %s): median wall %.3f s of %d runs\n", i, a[int((NR+1)/2)]/1000, NR}'
done
/usr/bin/time -f "peak RSS of ehsctl run: %M KB" ./build/release/ehsctl run -q --out "$out"
bash bench/accuracy.sh
