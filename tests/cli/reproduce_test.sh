#!/usr/bin/env bash
# `ehsctl reproduce`, `sweep` and `bounds` as a user runs them: the files of the paper's
# study, its numbers within 20 % of the paper's, figures that are real PNG and SVG files,
# and bad input refused with exit 2 and nothing written.
set -u
ehsctl=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/lib.sh"

"$ehsctl" reproduce --out "$work/paper" >"$work/out" 2>"$work/err"; rc=$?
check "reproduce exits 0 (got $rc)" test "$rc" -eq 0
for f in proposed/timeseries.csv without_nn/timeseries.csv summary.json table.md figures.gp; do
  check "reproduce writes $f" test -s "$work/paper/$f"
done
for i in 1 2 3 4 5 6 7; do
  check "fig$i.png is a PNG" bash -c "head -c 8 '$work/paper/fig$i.png' | od -An -tx1 | grep -q '89 50 4e 47 0d 0a 1a 0a'"
  check "fig$i.svg is an SVG" grep -q "<svg" "$work/paper/fig$i.svg"
done
check "no temporary file is left" test -z "$(find "$work/paper" -name '.*' ! -name .ehsctl-manifest)"
check "the table compares with the paper's 19.78 %" grep -q "19.78 %" "$work/out"
check "the table names both cases" grep -q "without the NN term" "$work/out"

# The numbers: both windows within 20 % of the paper's, and the NN term helps.
python3 - "$work/paper/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
cases = {c["name"]: c for c in s["cases"]}
assert set(cases) == {"proposed", "without_nn"}, cases.keys()
w = {n: [x for x in c["metrics"]["windows"] if x["t0"] == 22 and x["t1"] == 23][0]["max_abs_error_m"] for n, c in cases.items()}
assert abs(w["proposed"] - 2.27e-3) <= 0.2 * 2.27e-3, w
assert abs(w["without_nn"] - 2.83e-3) <= 0.2 * 2.83e-3, w
assert w["proposed"] < w["without_nn"], w
pc = s["paper_comparison"]
assert pc["comparable"] is True and abs(pc["improvement"]["paper"] - 0.1978) < 1e-12
assert abs(pc["improvement"]["ours"] - (w["without_nn"] - w["proposed"]) / w["without_nn"]) < 1e-12
PY
check "windows within 20 % of the paper and the NN term helps" test $? -eq 0

"$ehsctl" reproduce --no-figures -q --out "$work/nofig" >"$work/out" 2>&1; rc=$?
check "reproduce --no-figures exits 0 and is quiet" test "$rc" -eq 0 -a ! -s "$work/out"
check "reproduce --no-figures draws nothing" test ! -e "$work/nofig/fig1.png"
check "reproduce --no-figures gives the same data" cmp -s "$work/nofig/proposed/timeseries.csv" "$work/paper/proposed/timeseries.csv"
"$ehsctl" run -q --out "$work/run" && "$ehsctl" run -q --no-nn --out "$work/run_nonn"
check "reproduce's proposed case is ehsctl run" cmp -s "$work/run/timeseries.csv" "$work/paper/proposed/timeseries.csv"
check "reproduce's without_nn case is ehsctl run --no-nn" cmp -s "$work/run_nonn/timeseries.csv" "$work/paper/without_nn/timeseries.csv"

"$ehsctl" reproduce --set controller.k_z=-1 --out "$work/bad" >/dev/null 2>"$work/err"; rc=$?
check "reproduce with a bad --set: exit 2 (got $rc)" test "$rc" -eq 2
check "reproduce with a bad --set: names the key" grep -q "controller.k_z = -1" "$work/err"
check "reproduce with a bad --set: writes nothing" test ! -e "$work/bad"

# A changed plant: the paper's numbers are not shown beside it.
"$ehsctl" reproduce --no-figures --set plant.mass_kg=6 --out "$work/heavy" >"$work/out" 2>&1
check "a changed plant is not compared with the paper" grep -q "n/a" "$work/out"

# sweep: one value gives the same window errors as reproduce.
"$ehsctl" sweep --cases paper --vary controller.xi=1e-6 --out "$work/sweep" -q; rc=$?
check "sweep exits 0 (got $rc)" test "$rc" -eq 0
check "sweep.csv has a row per case" test "$(wc -l <"$work/sweep/sweep.csv")" -eq 3
python3 - "$work/sweep/sweep.csv" "$work/paper/summary.json" <<'PY'
import csv, json, sys
rows = {r["case"]: float(r["window_0_max_abs_error_m"]) for r in csv.DictReader(open(sys.argv[1]))}
s = json.load(open(sys.argv[2]))
for c in s["cases"]:
    w = [x for x in c["metrics"]["windows"] if x["t0"] == 22][0]["max_abs_error_m"]
    assert rows[c["name"]] == w, (c["name"], rows[c["name"]], w)
PY
check "sweep agrees with reproduce" test $? -eq 0
# sweep killed part-way and resumed: the files of an uninterrupted sweep. rk4 makes each case
# take a while (about a quarter second for these 10 s).
long=(--integrator rk4 --set simulation.duration_s=10 --set 'metrics.windows_s=[[5,6]]'
      --vary controller.xi=1e-9,1e-8,1e-7,1e-6,1e-5 --cases paper --threads 1 -q)
"$ehsctl" sweep "${long[@]}" --out "$work/sweep_whole"
"$ehsctl" sweep "${long[@]}" --out "$work/sweep_killed" & pid=$!
kill_at_checkpoint $pid "$work/sweep_killed" 2 KILL >/dev/null
check "sweep killed part-way leaves its checkpoint" test -s "$work/sweep_killed/.ehsctl-partial/checkpoint.json"
"$ehsctl" sweep "${long[@]/1e-5/1e-4}" --resume "$work/sweep_killed" 2>"$work/err"; rc=$?
check "sweep --resume with another --vary: exit 2 naming it (got $rc)" \
  bash -c "test $rc -eq 2 && grep -q 'vary: the checkpoint' '$work/err'"
"$ehsctl" sweep "${long[@]}" --resume "$work/sweep_killed"; rc=$?
check "sweep --resume: exit 0 (got $rc)" test "$rc" -eq 0
check "sweep --resume: sweep.csv byte-identical" cmp -s "$work/sweep_whole/sweep.csv" "$work/sweep_killed/sweep.csv"
check "sweep --resume: sweep.md byte-identical" cmp -s "$work/sweep_whole/sweep.md" "$work/sweep_killed/sweep.md"
"$ehsctl" sweep --vary controller.xi=1e-6,-1 >/dev/null 2>"$work/err"; rc=$?
check "sweep with a bad value: exit 2 (got $rc)" test "$rc" -eq 2
check "sweep with a bad value: names it" grep -q -- "--vary controller.xi=-1" "$work/err"
"$ehsctl" sweep --vary nonsense >/dev/null 2>"$work/err"; rc=$?
check "sweep --vary without '=': exit 2" test "$rc" -eq 2

# bounds
"$ehsctl" bounds --no-run >"$work/out" 2>&1; rc=$?
check "bounds --no-run exits 0" test "$rc" -eq 0
check "bounds states condition (29) and that it is met" grep -q "configured k_z = 0.00015: met" "$work/out"
"$ehsctl" bounds --w-bar 20 --no-run >"$work/out" 2>&1
check "a larger w_bar violates (29)" grep -q "NOT met" "$work/out"
"$ehsctl" bounds --w-bar -1 >/dev/null 2>"$work/err"; rc=$?
check "bounds --w-bar -1: exit 2 naming --w-bar" bash -c "test $rc -eq 2 && grep -q -- '--w-bar -1: must be finite and > 0' '$work/err'"
"$ehsctl" bounds >"$work/out" 2>&1; rc=$?
check "bounds with a run exits 0" test "$rc" -eq 0
check "bounds shows (15) failing along the paper run" grep -q "(15) FAILS" "$work/out"

finish reproduce
