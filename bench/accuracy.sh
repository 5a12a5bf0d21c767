#!/usr/bin/env bash
# Accuracy of `ehsctl run` on a scenario (the paper's by default): y(t) of each integrator
# against an RK4 solution at dt = 1e-6 (4e7 steps, about 20 s), max |Δy| over the 40 001
# output samples, with each run's wall time. It measures, never asserts.
#   bash bench/accuracy.sh [EHSCTL [SCENARIO [--set KEY=VALUE ...]]]
set -euo pipefail
ehsctl=${1:-build/release/ehsctl}
scenario=()
[ $# -ge 2 ] && scenario=("$2")
extra=("${@:3}")
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
run() {  # NAME ARGS...: one run, its wall time in NAME/wall
  local name=$1; shift
  local s e
  s=$(date +%s%N)
  "$ehsctl" run -q "${scenario[@]}" "${extra[@]}" "$@" --out "$out/$name"
  e=$(date +%s%N)
  echo "$(( (e - s) / 1000000 ))" >"$out/$name.wall"
}
run ref --set simulation.integrator=rk4 --dt 1e-6
run rk4 --set simulation.integrator=rk4
run dopri5 --set simulation.integrator=dopri5
run bs3 --set simulation.integrator=bs3
run ros34pw2 --set simulation.integrator=ros34pw2
run rk4_2e-5 --set simulation.integrator=rk4 --dt 2e-5
python3 - "$out" <<'PY'
import csv, json, sys, os
d = sys.argv[1]
def y(name): return [float(r["y"]) for r in csv.DictReader(open(os.path.join(d, name, "timeseries.csv")))]
ref = y("ref")
print("| integrator | steps | max abs(y - y_ref) [um] | max abs(e) over [22, 23] s [mm] | wall [s] |")
print("|---|---|---|---|---|")
for name, label in [("rk4", "rk4, dt = 1e-5 s (the reference)"), ("rk4_2e-5", "rk4, dt = 2e-5 s"), ("dopri5", "dopri5, rel_tol = 1e-6 (the default)"), ("bs3", "bs3, rel_tol = 1e-6"), ("ros34pw2", "ros34pw2, rel_tol = 1e-6")]:
    s = json.load(open(os.path.join(d, name, "summary.json")))["cases"][0]
    dy = max(abs(a - b) for a, b in zip(y(name), ref))
    wall = int(open(os.path.join(d, name + ".wall")).read()) / 1000
    print(f"| {label} | {s['steps']} | {dy * 1e6:.3f} | {s['metrics']['windows'][0]['max_abs_error_m'] * 1e3:.5f} | {wall:.2f} |")
PY
