#!/usr/bin/env bash
# Identification speed (issue #17): a 20 s log at 1 kHz (20 001 rows), five parameters,
# identified by `ehsctl identify` with automatic and with numeric derivatives, each the
# median wall time of 3 runs. The log is the dry run of `ehsctl excite` on a plant 20-40 %
# off the prior, with 1 um and 0.05 bar of sensor noise. It measures, never asserts.
#   bash bench/identify.sh [EHSCTL]
set -euo pipefail
ehsctl=${1:-build/release/ehsctl}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
truth=(--set plant.mass_kg=3.9 --set plant.damping_n_s_m=1540 --set plant.bulk_modulus_pa=9.45e8
       --set plant.leakage_m3_s_pa=1.875e-11 --set valve.discharge_coeff=0.744)
"$ehsctl" excite -q --out "$out/u.csv" --log "$out/log.csv" --duration 20 --rate 1000 --f-max 300 \
  --noise-y 1e-6 --noise-p 5e3 "${truth[@]}"
for derivatives in automatic numeric; do
  times=()
  for i in 1 2 3; do
    s=$(date +%s%N)
    "$ehsctl" identify "$out/log.csv" --derivatives $derivatives --threads 2 --no-figures -q --out "$out/fit"
    e=$(date +%s%N)
    times+=("$(( (e - s) / 1000000 ))")
  done
  iterations=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["solver"]["iterations"])' "$out/fit/summary.json")
  printf '%s\n' "${times[@]}" | sort -n | awk -v d=$derivatives -v it="$iterations" '{a[NR]=$1} END {
    printf "ehsctl identify (20 s at 1 kHz, 5 parameters, %s derivatives, %s iterations): median wall %.2f s of %d runs\n",
           d, it, a[int((NR+1)/2)]/1000, NR}'
done
