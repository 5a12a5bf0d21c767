#!/usr/bin/env bash
# `ehsctl sweep` as a user runs it: grids over several keys, ranges, any controller, the
# scenario's own windows and step metrics, each row equal to `ehsctl run` of its point, the
# figures, and every malformed --vary refused with exit 2 and nothing written.
set -u
ehsctl=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
. "$(dirname "$0")/lib.sh"
fast=(--integrator ros34pw2 --set simulation.duration_s=3 --set 'metrics.windows_s=[[2, 3]]')

# A 3 x 2 grid over two keys of another controller: six rows, the first axis outermost, and
# the point (k_p = 50, mass = 6) equal to `ehsctl run` of it.
"$ehsctl" sweep "${fast[@]}" --set controller.type=pid --vary 'pid.k_p=linspace(25,75,3)' --vary plant.mass_kg=4,6 \
  --out "$work/grid" -q; rc=$?
check "2-D sweep exits 0 (got $rc)" test "$rc" -eq 0
"$ehsctl" run "${fast[@]}" --set controller.type=pid --set pid.k_p=50 --set plant.mass_kg=6 --out "$work/point" -q
check "2-D sweep: rows in grid order, each equal to run of its point" python3 - "$work/grid" "$work/point/summary.json" <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/sweep.csv")))
assert [(r["pid.k_p"], r["plant.mass_kg"]) for r in rows] == [
    ("25", "4"), ("25", "6"), ("50", "4"), ("50", "6"), ("75", "4"), ("75", "6")], rows
assert all(r["controller"] == "pid" and r["status"] == "ok" for r in rows)
m = json.load(open(sys.argv[2]))["cases"][0]["metrics"]
r = rows[3]
assert float(r["max_abs_error_m"]) == m["max_abs_error_m"]
assert float(r["rms_error_m"]) == m["rms_error_m"]
assert float(r["window_0_max_abs_error_m"]) == m["windows"][0]["max_abs_error_m"]
assert float(r["chattering_index"]) == m["chattering_index"]
s = json.load(open(sys.argv[1] + "/summary.json"))
assert s["rows"] == 6 and s["status"] == {"ok": 6}, s
assert [a["key"] for a in s["axes"]] == ["pid.k_p", "plant.mass_kg"]
best = min(rows, key=lambda r: float(r["window_0_max_abs_error_m"]))
assert s["metric"] == "window_0_max_abs_error_m", s["metric"]
assert s["best"]["pid"]["value"] == float(best["window_0_max_abs_error_m"])
assert s["best"]["pid"]["values"] == {"pid.k_p": best["pid.k_p"], "plant.mass_kg": best["plant.mass_kg"]}
PY

# --metric: the same grid judged by another column. The best point is the row of the smallest
# RMS e (found here from sweep.csv, not from ehsctl), the table leads with it, the heat map and
# its colour bar show it in mm, and stdout names the best point.
"$ehsctl" sweep "${fast[@]}" --set controller.type=pid --vary 'pid.k_p=linspace(25,75,3)' --vary plant.mass_kg=4,6 \
  --metric rms_error_m --out "$work/rms" >"$work/rms.out"; rc=$?
check "--metric rms_error_m exits 0 (got $rc)" test "$rc" -eq 0
check "--metric rms_error_m: best is the smallest RMS e, everywhere it is reported" python3 - "$work/rms" "$work/rms.out" <<'PY'
import csv, json, re, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/sweep.csv")))
best = min(rows, key=lambda r: float(r["rms_error_m"]))
s = json.load(open(sys.argv[1] + "/summary.json"))
assert s["metric"] == "rms_error_m" and s["metric_label"] == "RMS e", s
assert s["best"]["pid"]["value"] == float(best["rms_error_m"]), (s["best"], best)
assert s["best"]["pid"]["values"] == {"pid.k_p": best["pid.k_p"], "plant.mass_kg": best["plant.mass_kg"]}
md = open(sys.argv[1] + "/sweep.md").read().splitlines()
assert md[0].startswith("| pid.k_p | plant.mass_kg | case | RMS e [mm] | max \\|e\\| [mm] |"), md[0]
# Each row's first metric cell is its RMS e in mm, to the 4 decimals shown.
for line, r in zip(md[2:], rows):
    assert line.split("|")[4].strip() == f"{float(r['rms_error_m']) * 1e3:.4f}", (line, r)
out = open(sys.argv[2]).read()
want = f"best pid: pid.k_p={best['pid.k_p']}, plant.mass_kg={best['plant.mass_kg']} (RMS e {float(best['rms_error_m']) * 1e3:.4f} mm)"
assert want in out, (want, out)
gp = open(sys.argv[1] + "/figures.gp").read()
assert "set cblabel 'RMS e [mm]'" in gp, gp[:400]
PY
check "--metric rms_error_m: a heat map" test -s "$work/rms/sweep_heatmap_pid.png"
# A metric that is not in mm: the time saturated, shown in % and plotted as such.
"$ehsctl" sweep "${fast[@]}" --cases paper --vary 'controller.xi=logspace(1e-8,1e-4,3)' \
  --metric saturation_time_fraction --out "$work/sat" -q; rc=$?
check "--metric saturation_time_fraction, paper cases: exit 0 (got $rc)" test "$rc" -eq 0
check "--metric saturation_time_fraction: the table, the improvement and the curve in %" python3 - "$work/sat" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/sweep.csv")))
md = open(sys.argv[1] + "/sweep.md").read().splitlines()
assert md[0].startswith("| controller.xi | time saturated [%], with NN | without NN | improvement |"), md[0]
for line, (a, b) in zip(md[2:], zip(rows[0::2], rows[1::2])):
    cells = [c.strip() for c in line.split("|")[1:-1]]
    fa, fb = float(a["saturation_time_fraction"]), float(b["saturation_time_fraction"])
    assert cells[1] == f"{fa * 100:.4g}" and cells[2] == f"{fb * 100:.4g}", (cells, fa, fb)
    assert cells[3] == f"{(fb - fa) / fb * 100:.2f} %", cells
gp = open(sys.argv[1] + "/figures.gp").read()
assert "set ylabel 'time saturated [%]'" in gp
data = gp.split("$case0 << EOD\n")[1].split("EOD")[0].split()
assert [float(v) for v in data[1::2]] == [float(r["saturation_time_fraction"]) * 100 for r in rows[0::2]], data
PY

check "2-D sweep: a heat map (PNG and SVG)" bash -c "test -s '$work/grid/sweep_heatmap_pid.png' && test -s '$work/grid/sweep_heatmap_pid.svg'"

# A metric that does not vary over the grid (plant.stroke_m moves no end stop here, and
# controller.gamma_w is not read without the NN): its heat map says so, and its colours span
# ±5 % of it instead of the noise.
"$ehsctl" sweep "${fast[@]}" --cases paper --vary controller.gamma_w=1e-4,2e-4 --vary plant.stroke_m=0.058,0.06 \
  --out "$work/flat" -q; rc=$?
check "2-D sweep of a flat metric exits 0 (got $rc)" test "$rc" -eq 0
check "the without-NN heat map says its metric is flat" \
  bash -c "grep -q \"without_nn: .*(flat: .* 0 % of it; the colours span +-5 %)\" '$work/flat/figures.gp'"
# The PID grid above is flat too (the spool saturates through the window: 1.0183541 to
# 1.0183553 mm, 0.00011 %), which is the case this is for.
check "the saturated PID grid's heat map says its metric is flat" \
  bash -c "grep -q 'pid: .*(flat: 1.018 to 1.018 mm' '$work/grid/figures.gp'"
"$ehsctl" sweep "${fast[@]}" --cases paper --vary controller.xi=1e-8,1e-4 --vary plant.mass_kg=2,4 \
  --out "$work/varies" -q
check "a heat map of a metric that varies keeps its own colour range" \
  bash -c "grep -q 'proposed: max' '$work/varies/figures.gp' && ! grep -q '(flat' '$work/varies/figures.gp'"
check "the flat heat maps are drawn" test -s "$work/flat/sweep_heatmap_without_nn.png"

# logspace: the end values exactly, evenly spaced in log10; one axis draws sweep.png.
"$ehsctl" sweep "${fast[@]}" --cases paper --vary 'controller.xi=logspace(1e-8,1e-4,3)' --out "$work/log" -q; rc=$?
check "logspace sweep with --cases paper exits 0 (got $rc)" test "$rc" -eq 0
check "logspace gives 1e-08, 1e-06, 0.0001, two cases each" python3 - "$work/log/sweep.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["controller.xi"] for r in rows] == ["1e-08", "1e-08", "1e-06", "1e-06", "0.0001", "0.0001"], rows
assert [r["case"] for r in rows[:2]] == ["proposed", "without_nn"]
PY
check "one axis: sweep.png and sweep.svg" bash -c "test -s '$work/log/sweep.png' && test -s '$work/log/sweep.svg'"
check "paper cases: the table has the improvement column" grep -q "improvement" "$work/log/sweep.md"

# An S-curve scenario: the step-response columns, the worst over its moves as run gives them.
"$ehsctl" sweep "$src/scenarios/scurve_load_step.toml" --vary plant.mass_kg=4 --out "$work/moves" -q --no-figures
"$ehsctl" run "$src/scenarios/scurve_load_step.toml" --set plant.mass_kg=4 --out "$work/moves_run" -q
check "S-curve sweep: worst rise time and overshoot over the moves" python3 - "$work/moves/sweep.csv" "$work/moves_run/summary.json" <<'PY'
import csv, json, sys
r = next(csv.DictReader(open(sys.argv[1])))
moves = json.load(open(sys.argv[2]))["cases"][0]["metrics"]["moves"]
assert len(moves) == 3, moves
assert float(r["rise_time_s"]) == max(m["rise_time_s"] for m in moves)
assert float(r["overshoot_percent"]) == max(m["overshoot_percent"] for m in moves)
assert float(r["abs_steady_state_error_m"]) == max(abs(m["steady_state_error_m"]) for m in moves)
assert r["settling_time_s"] == ""  # a move that never settles: none, not a number
PY
check "--no-figures: no figure" bash -c "! ls '$work/moves' | grep -q png"

# Refusals: exit 2, the text named, nothing written.
refuse() {
  local what=$1 needle=$2; shift 2
  "$ehsctl" sweep "${fast[@]}" "$@" --out "$work/refused" -q 2>"$work/err"; rc=$?
  check "$what: exit 2 (got $rc)" test "$rc" -eq 2
  check "$what: says '$needle'" grep -qF -- "$needle" "$work/err"
  check "$what: nothing written" test ! -e "$work/refused"
}
refuse "logspace through 0" "A and B must be > 0" --vary 'controller.xi=logspace(0,1e-4,3)'
refuse "linspace of 0 values" "N must be a whole number from 1 to 1000" --vary 'plant.mass_kg=linspace(1,2,0)'
refuse "linspace with 2 arguments" "takes 3 arguments" --vary 'plant.mass_kg=linspace(1,2)'
refuse "a key twice" "is given twice" --vary plant.mass_kg=3 --vary plant.mass_kg=4
refuse "an unknown key" "plant.mass" --vary plant.mass=3,4
refuse "an empty value" "a value is empty" --vary plant.mass_kg=3,,4
refuse "a bad value" "--vary plant.mass_kg=-1" --vary plant.mass_kg=3,-1
refuse "unknown --cases" "--cases both" --cases both --vary plant.mass_kg=3
refuse "a key both set and varied" "both varied and set" --vary simulation.duration_s=1,3
refuse "--metric of no column" "--metric rms: is not a metric column of this sweep's sweep.csv; it has max_abs_error_m, rms_error_m" \
  --vary plant.mass_kg=3 --metric rms
refuse "--metric t_end_s (how long, not how well)" "--metric t_end_s: is not a metric column" --vary plant.mass_kg=3 --metric t_end_s
refuse "--metric of a window the scenario lacks" "(the scenario has 1 metrics window: metrics.windows_s)" \
  --vary plant.mass_kg=3 --metric window_1_rms_error_m
refuse "--metric of a step response without moves" "come with a reference made of moves" \
  --vary plant.mass_kg=3 --metric settling_time_s
"$ehsctl" sweep --integrator ros34pw2 --vary simulation.duration_s=2.5,3 --vary 'metrics.windows_s=[[1,2]],[[2,3]]' \
  --out "$work/refused" -q 2>"$work/err"; rc=$?
check "a point whose values clash (duration 2.5, window [2, 3]): exit 2 (got $rc)" test "$rc" -eq 2
check "and names the window" grep -q "metrics.windows_s" "$work/err"
check "and writes nothing" test ! -e "$work/refused"

# A refused sweep leaves nothing behind: a resume of a missing directory creates none, and an
# output path that is a file is left as it was.
"$ehsctl" sweep "${fast[@]}" --vary plant.mass_kg=3 --resume "$work/nx/deep" -q 2>"$work/err"; rc=$?
check "--resume of a missing directory: exit 2 (got $rc)" test "$rc" -eq 2
check "--resume of a missing directory: says so" grep -q "resume $work/nx/deep: no such directory" "$work/err"
check "--resume of a missing directory: creates nothing" test ! -e "$work/nx"
mkdir "$work/cwd"; ehsctl_abs=$(realpath "$(command -v "$ehsctl")")
for opt in --resume --out; do  # an empty DIR was taken for none: a sweep that writes nothing
  (cd "$work/cwd" && "$ehsctl_abs" sweep "${fast[@]}" --vary plant.mass_kg=3 $opt '' -q 2>"$work/err"); rc=$?
  check "$opt '': exit 2 (got $rc)" test "$rc" -eq 2
  check "$opt '': says so" grep -q -- "$opt: must name a directory, got an empty string" "$work/err"
  check "$opt '': writes nothing" test -z "$(ls -A "$work/cwd")"
done
echo mine >"$work/file"
"$ehsctl" sweep "${fast[@]}" --vary plant.mass_kg=3 --out "$work/file" -q 2>"$work/err"; rc=$?
check "--out a file: exit 2 (got $rc)" test "$rc" -eq 2
check "--out a file: says so" grep -q -- "--out $work/file: .*not a directory" "$work/err"
check "--out a file: leaves it as it was" test "$(cat "$work/file")" = mine

# A sweep killed part-way continues with --resume into the uninterrupted sweep's files, and a
# checkpoint changed after ehsctl wrote it is refused, the directory left as it was. 600
# points of 10 s, about 2 s on 2 threads: well past the checkpoints' 0.5 s.
long=(--set simulation.duration_s=10 --set 'metrics.windows_s=[[5,6]]' --vary 'plant.mass_kg=linspace(2,8,600)'
      --no-figures -q)
"$ehsctl" sweep "${long[@]}" --out "$work/whole" >/dev/null
rc=$("$ehsctl" sweep "${long[@]}" --out "$work/killed" >/dev/null & kill_at_checkpoint $! "$work/killed" 20 KILL)
check "SIGKILL part-way: killed (got $rc), its checkpoint there and no sweep.csv" \
  bash -c "test $rc -eq 137 && test -s '$work/killed/.ehsctl-partial/checkpoint.json' && test ! -e '$work/killed/sweep.csv'"
cp -a "$work/killed" "$work/edited"
sed -i '3s/,ok,/,ko,/' "$work/edited/.ehsctl-partial/sweep.csv"
before=$(tree_state "$work/edited")
"$ehsctl" sweep "${long[@]}" --resume "$work/edited" 2>"$work/err"; rc=$?
check "a finished row edited in place: exit 2 (got $rc)" test "$rc" -eq 2
check "a finished row edited in place: says so" grep -q "sweep.csv: its first .* the rows were changed after ehsctl wrote them" "$work/err"
check "a finished row edited in place: leaves the directory as it was" test "$(tree_state "$work/edited")" = "$before"
"$ehsctl" sweep "${long[@]}" --resume "$work/killed" >/dev/null; rc=$?
check "--resume after SIGKILL: exit 0 (got $rc)" test "$rc" -eq 0
check "--resume after SIGKILL: sweep.csv, sweep.md and summary.json byte-identical" \
  bash -c "for f in sweep.csv sweep.md summary.json; do cmp -s '$work/whole/'\$f '$work/killed/'\$f || exit 1; done"
check "--resume after SIGKILL: the checkpoint and the lock are gone" \
  bash -c "test ! -e '$work/killed/.ehsctl-partial' && test ! -e '$work/killed/.ehsctl-lock'"

# A directory another batch is writing (it holds the lock) is refused, fresh or resumed,
# naming that batch, and left as it was.
hold_lock "$work/busy"
before=$(tree_state "$work/busy")
for opt in --out --resume; do
  "$ehsctl" sweep "${fast[@]}" --vary plant.mass_kg=3 $opt "$work/busy" -q 2>"$work/err"; rc=$?
  check "$opt while another batch writes it: exit 2 (got $rc)" test "$rc" -eq 2
  check "$opt while another batch writes it: names it" grep -q "another ehsctl (pid $$) is writing $work/busy" "$work/err"
  check "$opt while another batch writes it: leaves it as it was" test "$(tree_state "$work/busy")" = "$before"
done
release_lock
"$ehsctl" sweep "${fast[@]}" --vary plant.mass_kg=3 --out "$work/busy" -q; rc=$?
check "once it is released: exit 0 (got $rc), and no lock file is left" \
  bash -c "test $rc -eq 0 && test -s '$work/busy/sweep.csv' && test ! -e '$work/busy/.ehsctl-lock'"

finish sweep
