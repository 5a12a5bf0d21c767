#!/usr/bin/env bash
# Identification speed: a 20 s log at 1 kHz (20 001 rows), five parameters, identified by
# `ehsctl identify` with automatic and with numeric derivatives, each the median wall time of
# 3 runs. The log is the dry run of `ehsctl excite` on a plant 20-40 % off the prior, with 1 um
# and 0.05 bar of sensor noise; then the same plant in the paper's closed loop (`ehsctl run
# --mode sampled`, T_s = 1 ms, noise-free), automatic derivatives. It measures, never asserts.
#   bash bench/identify.sh [EHSCTL]
set -euo pipefail
ehsctl=${1:-build/release/ehsctl}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
truth=(--set plant.mass_kg=3.9 --set plant.damping_n_s_m=1540 --set plant.bulk_modulus_pa=9.45e8
       --set plant.leakage_m3_s_pa=1.875e-11 --set valve.discharge_coeff=0.744)
"$ehsctl" excite -q --out "$out/u.csv" --log "$out/log.csv" --duration 20 --rate 1000 --f-max 300 \
  --noise-y 1e-6 --noise-p 5e3 "${truth[@]}"
"$ehsctl" run -q --mode sampled --sample-time 1e-3 --set simulation.duration_s=20 \
  --set 'metrics.windows_s=[[10, 20]]' "${truth[@]}" --out "$out/loop" >/dev/null
# time_fit WHAT LOG DERIVATIVES
time_fit() {
  local times=() s e
  for i in 1 2 3; do
    s=$(date +%s%N)
    "$ehsctl" identify "$2" --derivatives "$3" --threads 2 --no-figures -q --out "$out/fit" 2>/dev/null
    e=$(date +%s%N)
    times+=("$(( (e - s) / 1000000 ))")
  done
  iterations=$(python3 -c 'import json, sys; s = json.load(open(sys.argv[1])); print(s["solver"]["iterations"], s["status"])' "$out/fit/summary.json")
  printf '%s\n' "${times[@]}" | sort -n | awk -v w="$1" -v d="$3" -v it="$iterations" '{a[NR]=$1} END {
    printf "ehsctl identify (%s, 5 parameters, %s derivatives, iterations and status: %s): median wall %.2f s of %d runs\n",
           w, d, it, a[int((NR+1)/2)]/1000, NR}'
}
for derivatives in automatic numeric; do
  time_fit "20 s open loop at 1 kHz" "$out/log.csv" $derivatives
done
time_fit "20 s closed loop at 1 kHz" "$out/loop/timeseries.csv" automatic
