#!/usr/bin/env bash
# The study of docs/tuning.md: each of the five controllers tuned on the paper's task under the
# same budget and the same constraints (chattering index ≤ 0.05, time saturated ≤ S for S =
# 0.2 and 0.4), validated on fast_sine and scurve_load_step and by a ±20 % Monte Carlo; then
# the paper's law tuned robustly. Prints the tables as Markdown.
#   bash scripts/tuning_study.sh [build/release/ehsctl] [results/tuning]
# EVALS (default 400) sets the budget of each tuning. About 15 minutes on 2 cores.
set -euo pipefail
ehsctl=${1:-build/release/ehsctl}
out=${2:-results/tuning}
evals=${EVALS:-400}
mkdir -p "$out"
controllers=(robust_nn_backstepping robust_backstepping pid backstepping aux_backstepping)
# docs/robustness.md's study: ±20 % on the seven parameters of the paper's model.
uncertainty=()
for p in mass_kg damping_n_s_m bulk_modulus_pa leakage_m3_s_pa discharge_coeff half_volume_m3 supply_pressure_pa; do
  uncertainty+=(--set "uncertainty.$p=\"uniform 20%\"")
done
montecarlo() {  # SCENARIO... OUT
  local dest=${*: -1}
  "$ehsctl" montecarlo "${@:1:$#-1}" "${uncertainty[@]}" --runs 100 --seed 2026 --no-figures -q --out "$dest" || true
}
for c in "${controllers[@]}"; do
  montecarlo scenarios/paper.toml --set "controller.type=\"$c\"" "$out/published/$c/mc"
done
for sat in 0.2 0.4; do
  for c in "${controllers[@]}"; do
    d="$out/sat_$sat/$c"
    "$ehsctl" tune scenarios/paper.toml --controller "$c" --constraint 'chattering <= 0.05' \
      --constraint "saturation_time_fraction <= $sat" --max-evals "$evals" --seed 1 \
      --validate scenarios/fast_sine.toml --validate scenarios/scurve_load_step.toml -q --out "$d" || true
    [ -f "$d/tuned.toml" ] && montecarlo "$d/tuned.toml" "$d/mc"
  done
done
# The paper's law tuned robustly: the 95th percentile of the RMS error over 8 drawn plants.
d="$out/robust/robust_nn_backstepping"
"$ehsctl" tune scenarios/paper.toml --constraint 'chattering <= 0.05' --constraint 'saturation_time_fraction <= 0.2' \
  "${uncertainty[@]}" --robust 8 --objective 'p95(rms_error_m)' --max-evals "$evals" --seed 1 \
  --validate scenarios/fast_sine.toml --validate scenarios/scurve_load_step.toml -q --out "$d" || true
[ -f "$d/tuned.toml" ] && montecarlo "$d/tuned.toml" "$d/mc"
python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
def mm(x): return "-" if x is None else f"{x*1e3:.3f}"
def load(*p):
    try:
        return json.load(open(os.path.join(out, *p)))
    except FileNotFoundError:
        return None
def mc(*p):
    m = load(*p, "mc", "summary.json")
    if m is None: return "-"
    r = m["metrics"]["rms_error_m"]
    return f"{mm(r['p95'])}" + (f" ({m['failed_runs']} failed)" if m["failed_runs"] else "")
def val(s, name, which):
    for x in s["validation"]:
        if os.path.basename(x["scenario"]) == name:
            e = x[which]
            return mm(e["objective"]) if e["ran"] else "diverged"
    return "-"
print("Published gains:\n")
print("| controller | RMS e [mm] | time saturated | chattering | fast_sine RMS [mm] | scurve_load_step RMS [mm] | ±20 % MC, p95 of RMS e [mm] |")
print("|---|---|---|---|---|---|---|")
for c in ["robust_nn_backstepping", "robust_backstepping", "pid", "backstepping", "aux_backstepping"]:
    s = load("sat_0.2", c, "summary.json")
    if s is None: continue
    h = open(os.path.join(out, "sat_0.2", c, "history.csv")).readline().strip().split(",")
    row = open(os.path.join(out, "sat_0.2", c, "history.csv")).readlines()[1].strip().split(",")
    r = dict(zip(h, row))
    print(f"| {c} | {mm(s['before']['objective'])} | {float(r['saturation_time_fraction'])*100:.1f} % | {float(r['chattering_index']):.4f} | {val(s, 'fast_sine.toml', 'before')} | {val(s, 'scurve_load_step.toml', 'before')} | {mc('published', c)} |")
for sat in ["0.2", "0.4"]:
    print(f"\nTuned, chattering ≤ 0.05 and time saturated ≤ {sat}:\n")
    print("| controller | status | RMS e [mm] | time saturated | tuned gains | fast_sine RMS [mm] | scurve_load_step RMS [mm] | ±20 % MC, p95 of RMS e [mm] | evaluations (feasible), wall |")
    print("|---|---|---|---|---|---|---|---|---|")
    for c in ["robust_nn_backstepping", "robust_backstepping", "pid", "backstepping", "aux_backstepping"]:
        s = load(f"sat_{sat}", c, "summary.json")
        if s is None: continue
        gains = ", ".join(f"{g['key'].split('.')[1]} = {g['after']:.4g}" for g in s["gains"])
        hist = open(os.path.join(out, f"sat_{sat}", c, "history.csv")).readlines()
        h = hist[0].strip().split(",")
        best = None
        for line in hist[1:]:
            r = dict(zip(h, line.strip().split(",")))
            if r["feasible"] == "1" and (best is None or float(r["objective"]) < float(best["objective"])): best = r
        satf = f"{float(best['saturation_time_fraction'])*100:.1f} %" if best else "-"
        print(f"| {c} | {s['status']} | {mm(s['after']['objective'])} | {satf} | {gains} | {val(s, 'fast_sine.toml', 'after')} | {val(s, 'scurve_load_step.toml', 'after')} | {mc(f'sat_{sat}', c)} | {s['evaluations']} ({s['evaluations_feasible']}), {s['wall_time_s']:.0f} s |")
s = load("robust", "robust_nn_backstepping", "summary.json")
if s is not None:
    print("\nThe paper's law tuned robustly (p95 of RMS e over 8 plants), chattering ≤ 0.05, time saturated ≤ 0.2:\n")
    gains = ", ".join(f"{g['key'].split('.')[1]} = {g['after']:.4g}" for g in s["gains"])
    print("| tuning | objective before → after [mm] | tuned gains | fast_sine RMS [mm] | scurve_load_step RMS [mm] | ±20 % MC, p95 of RMS e [mm] | evaluations, wall |")
    print("|---|---|---|---|---|---|---|")
    n = load("sat_0.2", "robust_nn_backstepping", "summary.json")
    if n is not None:
        gn = ", ".join(f"{g['key'].split('.')[1]} = {g['after']:.4g}" for g in n["gains"])
        print(f"| nominal (rms_error_m) | {mm(n['before']['objective'])} → {mm(n['after']['objective'])} | {gn} | {val(n, 'fast_sine.toml', 'after')} | {val(n, 'scurve_load_step.toml', 'after')} | {mc('sat_0.2', 'robust_nn_backstepping')} | {n['evaluations']}, {n['wall_time_s']:.0f} s |")
    print(f"| robust (p95(rms_error_m), 8 plants) | {mm(s['before']['objective'])} → {mm(s['after']['objective'])} | {gains} | {val(s, 'fast_sine.toml', 'after')} | {val(s, 'scurve_load_step.toml', 'after')} | {mc('robust', 'robust_nn_backstepping')} | {s['evaluations']}, {s['wall_time_s']:.0f} s |")
PY
