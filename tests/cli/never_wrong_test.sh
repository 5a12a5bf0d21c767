#!/usr/bin/env bash
# Inputs that once gave a wrong answer with exit 0: each must now give the right answer or a
# clear refusal (exit 2 bad input, 3 fault or divergence, 1 a failed write).
set -u
ehsctl=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/lib.sh"
fast=(--integrator ros34pw2 --set simulation.duration_s=2 --set 'metrics.windows_s=[]')

# 1. Adaptive loops ran to t = 0 when the horizon was not a multiple of the output interval.
for integ in rk4 dopri5 bs3 ros34pw2; do
  "$ehsctl" run --set simulation.integrator=$integ --set simulation.duration_s=0.5 --set 'metrics.windows_s=[]' \
    --set simulation.output_interval_s=0.003 -q --out "$work/o3_$integ"; rc=$?
  check "$integ: output_interval_s = 0.003 exits 0 (got $rc)" test "$rc" -eq 0
  # 0, 3 ms … 498 ms (167 times), then 0.5 s: 168 rows and the header.
  check "$integ: 168 rows to t = 0.5 s" test "$(wc -l <"$work/o3_$integ/timeseries.csv")" -eq 169
  check "$integ: the last row is at the horizon" test "$(tail -1 "$work/o3_$integ/timeseries.csv" | cut -d, -f1)" = 0.5
done

# 2. Overflowing intermediates are a fault, exit 3, naming the signal, in run and montecarlo.
"$ehsctl" run "${fast[@]}" --set reference.frequency_hz=1e103 -q --out "$work/f1" 2>"$work/err"; rc=$?
check "a reference at 1e103 Hz is a fault: exit 3 (got $rc)" test "$rc" -eq 3
check "the fault names the signal and the time" grep -q "fault at t = 0 s: d3y_d/dt3 is not finite" "$work/err"
check "summary.json says fault" grep -q '"status": "fault"' "$work/f1/summary.json"
"$ehsctl" montecarlo "${fast[@]}" --set controller.k_r=1e300 --set 'uncertainty.mass_kg="uniform 20%"' --runs 3 \
  --no-figures --out "$work/mc_fault" >"$work/out" 2>"$work/err"; rc=$?
# 8. A batch in which no run finished exits 3 and prints no statistic.
check "montecarlo with every run faulted exits 3 (got $rc)" test "$rc" -eq 3
check "its statistics are '-', not 0.0000" grep -q "| max_abs_error_m \[mm\] | 0 | - | - |" "$work/out"
check "runs.csv marks each run fault" test "$(grep -c ',fault,' "$work/mc_fault/runs.csv")" -eq 3

# 3. Figures cut short by a full disk (gnuplot exits 0): exit 1, and the previous set stays.
"$ehsctl" run "${fast[@]}" -q --out "$work/fig" >/dev/null
mkdir -p "$work/bin"
cat >"$work/bin/gnuplot" <<'SH'
#!/bin/sh
for f in $(grep -o "'\.[^']*\.part'" "$1" | tr -d "'"); do printf '\211PNG\r\n\032\nabc' > "$f"; done
exit 0
SH
chmod +x "$work/bin/gnuplot"
"$ehsctl" compare "${fast[@]}" --controllers pid,backstepping -q --out "$work/cmp" >/dev/null; rc=$?
check "compare with the real gnuplot exits 0 (got $rc)" test "$rc" -eq 0
cp "$work/cmp/summary.json" "$work/cmp_summary_before"
PATH="$work/bin:$PATH" "$ehsctl" compare "${fast[@]}" --set controller.k_e=2 --controllers pid,backstepping -q \
  --out "$work/cmp" 2>"$work/err"; rc=$?
check "truncated figures: exit 1 (got $rc)" test "$rc" -eq 1
check "the message says why" grep -q "cut short\|not a PNG" "$work/err"
check "the previous set is untouched" cmp -s "$work/cmp/summary.json" "$work/cmp_summary_before"
check "no staging left behind" test -z "$(find "$work/cmp" -name '.ehsctl-stage*')"

# 4. A set replaces the previous one: old figures after --no-figures, old controller folders.
"$ehsctl" compare "${fast[@]}" --controllers pid --no-figures -q --out "$work/cmp"; rc=$?
check "a smaller compare exits 0" test "$rc" -eq 0
check "the old controller's folder is gone" test ! -e "$work/cmp/backstepping"
check "the old figures are gone" test ! -e "$work/cmp/compare_tracking.png"
check "the new set is there" test -s "$work/cmp/pid/timeseries.csv"

# 5. SIGINT/SIGTERM leave no temporary files and exit 130/143 with one line. rk4 takes about
# a second for the 40 s run, long enough to be interrupted (the default takes a tenth).
"$ehsctl" run --integrator rk4 --out "$work/sig" -q 2>"$work/err" & pid=$!
sleep 0.5; kill -INT $pid; wait $pid; rc=$?
check "SIGINT during run exits 130 (got $rc)" test "$rc" -eq 130
check "it says what was left" grep -q "interrupted by SIGINT; the unfinished outputs are removed" "$work/err"
check "nothing is left in --out" test -z "$(ls -A "$work/sig")"
"$ehsctl" montecarlo --integrator bs3 --set 'uncertainty.mass_kg="uniform 20%"' --runs 40 --no-figures -q \
  --out "$work/sig2" 2>"$work/err" & pid=$!
sleep 1; kill -TERM $pid; wait $pid; rc=$?
check "SIGTERM during montecarlo exits 143 (got $rc)" test "$rc" -eq 143
# A Monte Carlo batch keeps its checkpoint to be resumed (and nothing else): no runs.csv or
# summary.json that could pass for a finished batch's.
check "only the checkpoint is left in its --out" test "$(ls -A "$work/sig2")" = ".ehsctl-partial"
check "its message names the resume" grep -q -- "--resume $work/sig2" "$work/err"

# 6. One --set is one key and one value.
"$ehsctl" check --set $'plant.mass_kg=3\n[simulation]\ndt_s=-1' >/dev/null 2>"$work/err"; rc=$?
check "a --set with a line break exits 2 (got $rc)" test "$rc" -eq 2
check "and says so" grep -q "holds a line break" "$work/err"
"$ehsctl" check --set 'plant.mass_kg = 3.5' >"$work/out" 2>&1; rc=$?
check "spaces around = are allowed (got $rc)" test "$rc" -eq 0
check "and the value is taken" grep -q "^mass_kg = 3.5" "$work/out"
"$ehsctl" run --set --set plant.mass_kg=3 --out "$work/x" 2>"$work/err"; rc=$?
check "--set --set k=v exits 2 (got $rc)" test "$rc" -eq 2
check "and names the missing value" grep -q "\-\-set needs KEY=VALUE" "$work/err"
long=$(head -c 120000 /dev/zero | tr '\0' 9)
"$ehsctl" check --set "plant.mass_kg=$long" >/dev/null 2>"$work/err"; rc=$?
check "a 120 KB value exits 2 (got $rc)" test "$rc" -eq 2
check "and is not echoed back whole" test "$(wc -c <"$work/err")" -lt 1000

# 7. Ranges that wrap.
for seed in -1 18446744073709551616 1.5 0x10; do
  "$ehsctl" montecarlo "${fast[@]}" --set 'uncertainty.mass_kg="uniform 20%"' --runs 2 --seed "$seed" --no-figures \
    --out "$work/seed" 2>"$work/err"; rc=$?
  check "--seed $seed exits 2 (got $rc)" test "$rc" -eq 2
done
"$ehsctl" check --set sensor.seed=9007199254740993 >/dev/null 2>"$work/err"; rc=$?
check "sensor.seed above 2^53 exits 2 (got $rc)" test "$rc" -eq 2
"$ehsctl" montecarlo "${fast[@]}" --set 'uncertainty.load_force_n="uniform 20%"' --runs 2 --no-figures \
  --out "$work/zero" 2>"$work/err"; rc=$?
check "a relative spread on a nominal of 0 exits 2 (got $rc)" test "$rc" -eq 2
check "and says to give it absolute" grep -q "absolute spread" "$work/err"
"$ehsctl" compare "${fast[@]}" --controllers '' --no-figures --out "$work/none" 2>"$work/err"; rc=$?
check "compare --controllers '' exits 2 (got $rc)" test "$rc" -eq 2

# 9. The noise follows the Monte Carlo's seed unless sensor.seed is set.
noisy=(--set simulation.mode=sampled --set simulation.duration_s=0.3 --set 'metrics.windows_s=[]'
       --set sensor.noise_y_m=1e-5 --set 'uncertainty.mass_kg="uniform 1%"' --runs 2 --no-figures -q)
"$ehsctl" montecarlo "${noisy[@]}" --seed 1 --out "$work/n1"
"$ehsctl" montecarlo "${noisy[@]}" --seed 2 --out "$work/n2"
check "another --seed changes the noise" bash -c "! cmp -s <(cut -d, -f12- '$work/n1/runs.csv') <(cut -d, -f12- '$work/n2/runs.csv')"

# 11. bounds on a run that stopped early does not say "the run respects it".
"$ehsctl" bounds --set simulation.duration_s=2 --set 'metrics.windows_s=[]' --set plant.mass_kg=3000 \
  --set simulation.divergence_position_m=0.001 >"$work/out" 2>&1; rc=$?
check "bounds on a diverged run exits 3 (got $rc)" test "$rc" -eq 3
check "and does not claim the bound holds" bash -c "! grep -q 'the run respects' '$work/out'"

# 11. sweep runs the scenario's controller.type, not silently the paper's law; the paper's
# with/without-NN pair of another law is refused; and the table is over the scenario's own window.
"$ehsctl" sweep "${fast[@]}" --set controller.type=pid --vary plant.mass_kg=3,4 --cases paper -q 2>"$work/err"; rc=$?
check "sweep --cases paper with controller.type = pid exits 2 (got $rc)" test "$rc" -eq 2
check "and says why" grep -q "controller.type = \"pid\"" "$work/err"
"$ehsctl" sweep "${fast[@]}" --set controller.type=pid --vary plant.mass_kg=3 --out "$work/sweep_pid" -q; rc=$?
"$ehsctl" run "${fast[@]}" --set controller.type=pid --set plant.mass_kg=3 --out "$work/run_pid" -q
check "sweep with controller.type = pid runs pid (exit $rc)" python3 - "$work/sweep_pid/sweep.csv" "$work/run_pid/summary.json" <<'PY'
import csv, json, sys
row = next(csv.DictReader(open(sys.argv[1])))
case = json.load(open(sys.argv[2]))["cases"][0]
assert row["controller"] == "pid" == case["controller"], row
assert float(row["max_abs_error_m"]) == case["metrics"]["max_abs_error_m"], (row, case["metrics"])
PY
"$ehsctl" sweep --integrator ros34pw2 --set simulation.duration_s=2 --set 'metrics.windows_s=[[1, 2]]' \
  --vary plant.mass_kg=3 >"$work/out" 2>&1; rc=$?
check "sweep over the scenario's window exits 0 (got $rc)" test "$rc" -eq 0
check "its table is over [1, 2] s" grep -qF 'max \|e\| over [1, 2] s [mm]' "$work/out"

finish never_wrong
