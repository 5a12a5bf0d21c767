#!/usr/bin/env bash
# `ehsctl tune` as a user runs it: every malformed request refused with exit 2, a message
# naming the offending part, and nothing written; a small tuning end to end (files, the same
# result on one and two threads, tuned.toml accepted by run and check, --validate, robust).
set -u
ehsctl=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/lib.sh"
short=(--set simulation.duration_s=3 --set "metrics.windows_s=[[2,3]]")

# refused NAME PATTERN ARGS...: exit 2, stderr matches PATTERN, no output directory.
refused() {
  local what=$1 pattern=$2; shift 2
  local out="$work/refused"
  rm -rf "$out"
  "$ehsctl" tune "$@" --out "$out" -q 2>"$work/err"; local rc=$?
  check "$what: exit 2 (got $rc)" test "$rc" -eq 2
  check "$what: says '$pattern'" grep -q -- "$pattern" "$work/err"
  check "$what: writes nothing" test ! -e "$out"
  [ "$rc" -eq 2 ] && grep -q -- "$pattern" "$work/err" || cat "$work/err"
}

refused "unknown gain key" "did you mean controller.k_e" "${short[@]}" --gains 'controller.k_ee=[1,2]'
refused "a key of another controller" "gain of another controller" "${short[@]}" --gains 'pid.k_p=[1,2]'
refused "a plant key" "not a controller gain" "${short[@]}" --gains 'plant.mass_kg=[1,2]'
refused "an inverted interval" "inverted" "${short[@]}" --gains 'controller.k_e=[5,1]'
refused "an empty interval" "empty interval" "${short[@]}" --gains 'controller.k_e=[1,1]'
refused "a bound the key does not allow" "controller.k_e = -1 is not allowed" "${short[@]}" --gains 'controller.k_e=[-1,5]'
refused "a gain named twice" "named twice" "${short[@]}" --gains 'controller.k_e=[1,5]' --gains 'controller.k_e=[2,3]'
refused "a malformed --gains" "KEY=\[LOWER,UPPER\]" "${short[@]}" --gains 'controller.k_e=1..5'
refused "an unknown metric" "column 1: 'rms_eror_m': unknown metric (did you mean rms_error_m?)" "${short[@]}" --objective rms_eror_m
refused "an objective that does not parse" "column 14" "${short[@]}" --objective 'rms_error_m +'
refused "a constraint without comparison" "no comparison" "${short[@]}" --constraint 'chattering'
refused "a constraint with a bad right side" "column 15: 'chatter': unknown metric" "${short[@]}" --constraint 'chattering <= chatter'
refused "a window the scenario lacks" "has 1 metrics window" "${short[@]}" --objective 'windows[1].max_abs_error_m'
refused "--robust without [uncertainty]" "spreads no parameter" "${short[@]}" --robust 4
refused "an unknown algorithm" "unknown global algorithm" "${short[@]}" --algorithm nelder+bobyqa
refused "an unknown local algorithm" "unknown local algorithm" "${short[@]}" --algorithm crs2+newton
refused "too few evaluations" "--max-evals 3: with" "${short[@]}" --max-evals 3
refused "an invalid scenario" "mass_kg" --set plant.mass_kg=-1
printf '[controller]\ntype = "pid"\n[simulation]\nduration_s = 3.0\n[metrics]\nwindows_s = [[2.0, 3.0]]\n' >"$work/pid.toml"
refused "--validate with another controller" "do not carry over" "${short[@]}" --validate "$work/pid.toml"
refused "--validate with a missing file" "nowhere.toml" "${short[@]}" --validate "$work/nowhere.toml"
refused "a step metric without moves" "needs a reference of moves" "${short[@]}" --objective settling_time_s
refused "a loop point that is not one" "--loop-at 'y=abc,v=0': is not an operating point" "${short[@]}" \
  --constraint 'phase_margin_deg >= 45' --loop-at 'y=abc,v=0'
# A step objective on a step scenario, validated on one without moves: refused before the
# search, naming the file, not after it.
printf '[reference]\ntype = "step"\nwaypoints_m = [0.01, 0.02]\ndwell_s = 1.0\n[initial_state]\ny_m = 0.01\n[simulation]\nduration_s = 2.0\n[metrics]\nwindows_s = [[1.0, 2.0]]\n' >"$work/step.toml"
printf '[simulation]\nduration_s = 3.0\n[metrics]\nwindows_s = [[2.0, 3.0]]\n' >"$work/sine.toml"
refused "--validate on a scenario without the objective's moves" "--validate $work/sine.toml: .*needs a reference of moves" \
  "$work/step.toml" --objective settling_time_s --validate "$work/sine.toml"

# The file's [tune] section: used when the command line says nothing, refused when malformed.
cat >"$work/tuned_request.toml" <<'EOF'
[simulation]
duration_s = 3.0
[metrics]
windows_s = [[2.0, 3.0]]
[tune]
objective = "windows[0].max_abs_error_m"
constraints = ["saturation_time_fraction <= 0.9"]
[tune.gains]
"controller.k_e" = [0.5, 20.0]
controller.k_z = [1e-5, 1e-3]
EOF
cat >"$work/bad_request.toml" <<'EOF'
[simulation]
duration_s = 3.0
[metrics]
windows_s = []
[tune]
objectiv = "rms_error_m"
[tune.gains]
"controller.k_e" = [0.5]
EOF
refused "a malformed [tune] section" "bad_request.toml:6:1: tune.objectiv: unknown key" "$work/bad_request.toml"
refused "a [tune] gain of one number" "bad_request.toml:8:20" "$work/bad_request.toml"
"$ehsctl" check "$work/tuned_request.toml" >/dev/null 2>"$work/err"; rc=$?
check "check accepts a scenario with a [tune] section (got $rc)" test "$rc" -eq 0

# A small tuning, on one and on two threads.
"$ehsctl" tune "$work/tuned_request.toml" --max-evals 24 --threads 1 --seed 3 -q --out "$work/t1"; rc=$?
check "tune exits 0 (got $rc)" test "$rc" -eq 0
for f in tuned.toml summary.json history.csv convergence.png convergence.svg overlay.png overlay.svg \
         timeseries_before.csv timeseries_after.csv; do
  check "writes $f" test -s "$work/t1/$f"
done
"$ehsctl" tune "$work/tuned_request.toml" --max-evals 24 --threads 2 --seed 3 -q --no-figures --out "$work/t2"
check "history.csv is byte-identical on 1 and 2 threads" cmp -s "$work/t1/history.csv" "$work/t2/history.csv"
check "tuned.toml is byte-identical on 1 and 2 threads" cmp -s "$work/t1/tuned.toml" "$work/t2/tuned.toml"
check "--no-figures writes no figure" test ! -e "$work/t2/overlay.png"
python3 - "$work/t1" <<'PY'
import csv, json, math, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
rows = list(csv.DictReader(open(d + "/history.csv")))
assert s["study"] == "tune" and s["controller"] == "robust_nn_backstepping", s
assert s["objective"] == "windows[0].max_abs_error_m", s["objective"]  # from [tune]
assert [g["key"] for g in s["gains"]] == ["controller.k_e", "controller.k_z"], s["gains"]
assert s["evaluations"] == len(rows) - 1 <= 24, (s["evaluations"], len(rows))
assert rows[0]["stage"] == "start"
# The summary's after is the best feasible row of the history, and its gains are tuned.toml's.
feasible = [r for r in rows if r["feasible"] == "1"]
best = min(feasible, key=lambda r: float(r["objective"]))
assert math.isclose(float(best["objective"]), s["after"]["objective"], rel_tol=0, abs_tol=0), (best, s["after"])
assert s["after"]["objective"] <= s["before"]["objective"]
tuned = open(d + "/tuned.toml").read()
for g in s["gains"]:
    assert g["lower"] <= g["after"] <= g["upper"], g
    key = g["key"].split(".")[1]
    assert f"{key} = " in tuned, key
print("ok   - summary.json agrees with history.csv and tuned.toml")
PY
check "summary.json agrees with history.csv" test $? -eq 0
"$ehsctl" run "$work/t1/tuned.toml" -q --out "$work/run_tuned"; rc=$?
check "ehsctl run takes tuned.toml (got $rc)" test "$rc" -eq 0
python3 - "$work/t1/summary.json" "$work/run_tuned/summary.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))
r = json.load(open(sys.argv[2]))
# The tuned scenario, run again, gives the objective the tuner recorded.
got = r["cases"][0]["metrics"]["windows"][0]["max_abs_error_m"]
assert got == t["after"]["objective"], (got, t["after"]["objective"])
print("ok   - running tuned.toml reproduces the tuned objective exactly")
PY
check "running tuned.toml reproduces the objective" test $? -eq 0

# --validate: the gains on a second scenario; a robust tuning over drawn plants.
cat >"$work/validate.toml" <<'EOF'
[simulation]
duration_s = 3.0
[metrics]
windows_s = [[2.0, 3.0]]
[plant]
mass_kg = 5.0
EOF
"$ehsctl" tune "${short[@]}" --gains 'controller.k_e=[0.5,20]' --max-evals 12 -q --no-figures \
  --validate "$work/validate.toml" --robust 3 --objective 'max(rms_error_m)' \
  --set 'uncertainty.mass_kg="uniform 20%"' --out "$work/robust"; rc=$?
check "a robust tuning with --validate exits 0 (got $rc)" test "$rc" -eq 0
python3 - "$work/robust/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["robust_plants"] == 3
v = s["validation"]
assert len(v) == 1 and v[0]["scenario"].endswith("validate.toml") and v[0]["before"]["ran"], v
print("ok   - the robust summary names its plants and its validation")
PY
check "robust summary" test $? -eq 0

# No feasible gains: exit 3, and the files say so.
"$ehsctl" tune "${short[@]}" --gains 'controller.k_e=[0.5,20]' --max-evals 8 -q --no-figures \
  --constraint 'rms_error_m <= 1e-9' --out "$work/infeasible"; rc=$?
check "no feasible gains: exit 3 (got $rc)" test "$rc" -eq 3
check "no feasible gains: status infeasible" grep -q '"status": "infeasible"' "$work/infeasible/summary.json"

# What got better, said plainly: the paper's gains break 'saturation_time_fraction <= 0.2' over
# 4 s (0.32), so the tuned ones are "made_feasible", and the RMS error they pay for it is
# called a price, not an improvement. A gain that ends on its interval's bound is named, with
# a wider interval to try; a continuous tuning says how to tune for the sampled targets.
four=(--set simulation.duration_s=4 --set "metrics.windows_s=[[3,4]]")
"$ehsctl" tune "${four[@]}" --constraint 'saturation_time_fraction <= 0.2' --max-evals 30 --no-figures \
  --out "$work/feasible" >"$work/feasible.txt" 2>&1
check "a start that breaks a constraint is made_feasible, not improved" grep -q "^made_feasible:" "$work/feasible.txt"
check "the rise of the objective is called the constraints' price" grep -q "rose from .* (the price of the constraints" "$work/feasible.txt"
check "summary.json says made_feasible" grep -q '"status": "made_feasible"' "$work/feasible/summary.json"
check "tuned.toml records the mode it was tuned in" grep -q '^# Tuned in simulation.mode = "continuous"' "$work/feasible/tuned.toml"
check "tune says how to tune for the sampled targets" grep -q 'add --set simulation.mode="sampled"' "$work/feasible.txt"
"$ehsctl" tune "${four[@]}" --gains 'controller.k_e=[1.5,2]' --max-evals 20 --no-figures --out "$work/bound" \
  >"$work/bound.txt" 2>&1
check "a gain on its bound is warned of, with a wider interval" \
  grep -q "controller.k_e = 2 ends on its upper bound 2: .* --gains 'controller.k_e=\[1.5,20\]'" "$work/bound.txt"
check "summary.json marks it" grep -q '"on_bound": "upper"' "$work/bound/summary.json"

finish cli.tune
