#!/usr/bin/env bash
# `ehsctl controllers` and `ehsctl compare`: at least five controllers listed; compare writes a
# time series per controller, one summary.json case each, both tables and the overlay
# figures, with every metric finite; the harder shipped scenarios run; bad input exits 2.
set -u
ehsctl=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/lib.sh"
short=(--set simulation.integrator=dopri5 --set simulation.duration_s=6 --set "metrics.windows_s=[[4,5]]")

"$ehsctl" controllers >"$work/list"; rc=$?
check "controllers exits 0 (got $rc)" test "$rc" -eq 0
check "controllers lists at least five" test "$(grep -c . "$work/list")" -ge 5
"$ehsctl" controllers --details >"$work/details"; rc=$?
check "controllers --details exits 0 (got $rc)" test "$rc" -eq 0
check "controllers --details: aux_backstepping's gains are two sections" \
  grep -q "gains: \[backstepping\], \[aux_backstepping\]; states: lambda \[Pa\]" "$work/details"
check "controllers --details: the paper's law has the state w_hat and uses the nominal plant" \
  grep -q "gains: \[controller\]; states: w_hat .*nominal plant: yes" "$work/details"
for c in robust_nn_backstepping robust_backstepping pid backstepping aux_backstepping adrc; do
  check "controllers lists $c" grep -q "^$c " "$work/list"
done
# Every registered law, in the registry's order: what compare runs when it is not told.
laws=$(awk '{print $1}' "$work/list" | paste -sd, -)

"$ehsctl" compare "${short[@]}" --out "$work/all" >"$work/out" 2>"$work/err"; rc=$?
check "compare (all controllers) exits 0 (got $rc)" test "$rc" -eq 0
check "compare prints the table" grep -q "| pid |" "$work/out"
for c in ${laws//,/ }; do
  check "compare writes $c/timeseries.csv (6001 rows + header)" test "$(wc -l <"$work/all/$c/timeseries.csv" 2>/dev/null)" = 6002
done
for f in summary.json table.md table.csv figures.gp compare_tracking.png compare_error.png compare_control.png \
         compare_tracking.svg compare_error.svg compare_control.svg; do
  check "compare writes $f" test -s "$work/all/$f"
done
check "compare leaves no temporary files" test -z "$(find "$work/all" -name '*.tmp*' -o -name '*.pending*')"
python3 - "$work/all" "$laws" <<'PY'
import csv, json, math, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
names = [c["name"] for c in s["cases"]]
assert names == sys.argv[2].split(","), names
assert [c["controller"] for c in s["cases"]] == names
for c in s["cases"]:
    m = c["metrics"]
    for k in ["max_abs_error_m", "rms_error_m", "iae_m_s", "control_energy_m2_s", "chattering_index",
              "saturation_time_fraction"]:
        assert math.isfinite(m[k]), (c["name"], k)
    assert math.isfinite(m["final_cycle"]["max_abs_error_m"])
    assert c["scenario"]["controller"]["type"] == c["name"]
rows = list(csv.DictReader(open(d + "/table.csv")))
assert [r["controller"] for r in rows] == names
for r, c in zip(rows, s["cases"]):
    assert float(r["rms_error_m"]) == c["metrics"]["rms_error_m"]
    assert float(r["final_cycle_max_abs_error_m"]) == c["metrics"]["final_cycle"]["max_abs_error_m"]
# The same scenario through `run`: compare's case is that run, byte for byte (checked below).
PY
check "summary, table.csv and metrics agree, all finite" test $? -eq 0

"$ehsctl" run "${short[@]}" --set controller.type=pid -q --out "$work/pid_run"
check "compare's pid case equals ehsctl run --set controller.type=pid" \
  cmp -s "$work/pid_run/timeseries.csv" "$work/all/pid/timeseries.csv"

"$ehsctl" compare "${short[@]}" --controllers pid,robust_nn_backstepping --no-figures -q --out "$work/two"; rc=$?
check "compare --controllers a,b exits 0 (got $rc)" test "$rc" -eq 0
check "compare --controllers writes only those" test "$(ls -d "$work/two"/*/ | wc -l)" -eq 2

for f in fast_sine scurve_load_step; do
  "$ehsctl" compare "$root/scenarios/$f.toml" --set simulation.duration_s=4 --set "metrics.windows_s=[[2,3]]" \
    --set metrics.final_cycle_s=1 -q --no-figures --out "$work/$f"; rc=$?
  check "compare scenarios/$f.toml exits 0 (got $rc)" test "$rc" -eq 0
done

# Scenario files side by side, each its own law and gains: a PID file and a paper's-law file
# in two directories under one stem, labelled by their directories. Each case is what `run`
# of its file gives, byte for byte; a file with another duration is warned about.
mkdir -p "$work/tune_pid" "$work/tune_paper"
printf 'name = "pid_tuned"\n[controller]\ntype = "pid"\n[pid]\nk_p = 120.0\n' >"$work/tune_pid/tuned.toml"
printf 'name = "paper_tuned"\n[controller]\nk_e = 40.0\n' >"$work/tune_paper/tuned.toml"
"$ehsctl" compare "$work/tune_pid/tuned.toml" "$work/tune_paper/tuned.toml" "${short[@]}" --no-figures \
  --out "$work/files" >"$work/f.out" 2>"$work/f.err"; rc=$?
check "compare FILE FILE exits 0 (got $rc)" test "$rc" -eq 0
check "compare FILE FILE labels the cases by their directories" \
  test -d "$work/files/tune_pid_tuned" -a -d "$work/files/tune_paper_tuned"
check "compare FILE FILE's table names each case and its law" grep -q "| tune_pid_tuned (pid) |" "$work/f.out"
check "compare FILE FILE: the same experiment, no warning" test ! -s "$work/f.err"
"$ehsctl" run "$work/tune_pid/tuned.toml" "${short[@]}" -q --out "$work/pid_file_run"
check "compare's case of a file equals ehsctl run of that file" \
  cmp -s "$work/pid_file_run/timeseries.csv" "$work/files/tune_pid_tuned/timeseries.csv"
"$ehsctl" run "$work/tune_paper/tuned.toml" "${short[@]}" -q --out "$work/paper_file_run"
check "compare's other case equals ehsctl run of its file (k_e = 40)" \
  cmp -s "$work/paper_file_run/timeseries.csv" "$work/files/tune_paper_tuned/timeseries.csv"
python3 - "$work/files/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert [c["label"] for c in s["scenarios"]] == ["tune_pid_tuned", "tune_paper_tuned"], s["scenarios"]
assert [c["controller"] for c in s["cases"]] == ["pid", "robust_nn_backstepping"], [c["controller"] for c in s["cases"]]
PY
check "compare FILE FILE's summary.json lists the files' labels and laws" test $? -eq 0
printf '[simulation]\nduration_s = 5.0\n[controller]\ntype = "adrc"\n' >"$work/other.toml"
"$ehsctl" compare "$work/tune_pid/tuned.toml" "$work/other.toml" --set simulation.integrator=dopri5 --no-figures \
  --out "$work/files2" >/dev/null 2>"$work/f2.err"; rc=$?
check "compare of files that differ in more than their laws exits 0 (got $rc)" test "$rc" -eq 0
check "compare warns that the files are different experiments, naming the section" \
  grep -q "differ in \[simulation\]" "$work/f2.err"
"$ehsctl" compare "$work/tune_pid/tuned.toml" "$work/other.toml" --controllers pid --out "$work/bad" 2>"$work/b.err"; rc=$?
check "compare FILE FILE --controllers: exit 2 (got $rc)" test "$rc" -eq 2
check "compare FILE FILE --controllers: says why" grep -q "each runs its own law" "$work/b.err"
"$ehsctl" compare "$work/tune_pid/tuned.toml" "$work/missing.toml" --out "$work/bad" 2>"$work/b.err"; rc=$?
check "compare FILE MISSING: exit 2 (got $rc)" test "$rc" -eq 2
check "compare FILE MISSING: nothing written" test ! -e "$work/bad"

"$ehsctl" compare --controllers pid,lqr --out "$work/bad" >"$work/b.out" 2>"$work/b.err"; rc=$?
check "unknown controller: exit 2 (got $rc)" test "$rc" -eq 2
check "unknown controller: named, with the list" grep -q 'lqr.*must be one of' "$work/b.err"
check "unknown controller: nothing written" test ! -e "$work/bad"
"$ehsctl" compare --controllers pid,pid --out "$work/bad" 2>"$work/b.err"; rc=$?
check "repeated controller: exit 2 (got $rc)" test "$rc" -eq 2
"$ehsctl" compare --set pid.k_p=-1 --out "$work/bad" 2>"$work/b.err"; rc=$?
check "bad gain: exit 2 (got $rc)" test "$rc" -eq 2
check "bad gain: names pid.k_p" grep -q "pid.k_p" "$work/b.err"
check "bad gain: nothing written" test ! -e "$work/bad"

finish compare
