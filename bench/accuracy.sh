#!/usr/bin/env bash
# Accuracy of `ehsctl run` on the paper scenario: y(t) of each integrator against an RK4
# solution at dt = 1e-6 (4e7 steps, about 20 s), max |Δy| over the 40 001 output samples.
# It measures, never asserts.   bash bench/accuracy.sh [EHSCTL]
set -euo pipefail
ehsctl=${1:-build/release/ehsctl}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$ehsctl" run -q --dt 1e-6 --out "$out/ref"
"$ehsctl" run -q --out "$out/rk4"
"$ehsctl" run -q --set simulation.integrator=dopri5 --out "$out/dopri5"
"$ehsctl" run -q --set simulation.integrator=bs3 --out "$out/bs3"
"$ehsctl" run -q --set simulation.integrator=ros34pw2 --out "$out/ros34pw2"
"$ehsctl" run -q --dt 2e-5 --out "$out/rk4_2e-5"
python3 - "$out" <<'PY'
import csv, json, sys, os
d = sys.argv[1]
def y(name): return [float(r["y"]) for r in csv.DictReader(open(os.path.join(d, name, "timeseries.csv")))]
ref = y("ref")
print("| integrator | steps | max abs(y - y_ref) [um] | max abs(e) over [22, 23] s [mm] |")
print("|---|---|---|---|")
for name, label in [("rk4", "rk4, dt = 1e-5 s (default)"), ("rk4_2e-5", "rk4, dt = 2e-5 s"), ("dopri5", "dopri5, rel_tol = 1e-7"), ("bs3", "bs3, rel_tol = 1e-7"), ("ros34pw2", "ros34pw2, rel_tol = 1e-7")]:
    s = json.load(open(os.path.join(d, name, "summary.json")))["cases"][0]
    dy = max(abs(a - b) for a, b in zip(y(name), ref))
    print(f"| {label} | {s['steps']} | {dy * 1e6:.3f} | {s['metrics']['windows'][0]['max_abs_error_m'] * 1e3:.5f} |")
PY
