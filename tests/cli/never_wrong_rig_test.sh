#!/usr/bin/env bash
# The second round of inputs that once gave a wrong answer with exit 0, on the commands that
# face a rig (excite, identify, frf, linearize, figures, outputs): each must now give the right
# answer or a clear refusal (exit 2 bad input, 3 a diverged or unexplained result), and a
# refusal writes nothing and leaves no directory behind.
set -u
ehsctl=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/lib.sh"
cd "$work"
# `refused RC DESCRIPTION COMMAND...`: the command exits RC and leaves $work as it was.
refused() {
  local want=$1 what=$2; shift 2
  local before after rc
  before=$(find "$work" | sort)
  "$@" >out.txt 2>err.txt; rc=$?
  after=$(find "$work" | grep -v -e '/out.txt$' -e '/err.txt$' | sort)
  before=$(echo "$before" | grep -v -e '/out.txt$' -e '/err.txt$')
  check "$what: exit $want (got $rc)" test "$rc" -eq "$want"
  check "$what: nothing written" test "$before" = "$after"
}

# --- excite -------------------------------------------------------------------------------
# 1. The PRBS is a maximum-length sequence: balanced, and its dry run stays within the stroke
# at the defaults (the old one drifted to y = -26.7 mm with 8668 rows at -2 mm, 1333 at +2 mm).
"$ehsctl" excite --signal prbs --out u.csv --log log.csv >out.txt 2>err.txt; rc=$?
check "excite --signal prbs --log exits 0 (got $rc)" test "$rc" -eq 0
minus=$(tail -n +2 u.csv | grep -c ',-0.002$')
plus=$(tail -n +2 u.csv | grep -c ',0.002$')
check "the PRBS is balanced: $plus rows at +2 mm, $minus at -2 mm" test $((plus - minus)) -le 300 -a $((minus - plus)) -le 300
check "excite says the travel the experiment needs" grep -q "travel .* mm of the 58 mm stroke" out.txt
check "the PRBS dry run stays within a millimetre" python3 - log.csv <<'PY'
import csv, sys
y = [float(r["y"]) for r in csv.DictReader(open(sys.argv[1]))]
assert max(y) - min(y) < 1e-3, (min(y), max(y))
PY
refused 2 "an experiment that needs more travel than the stroke" \
  "$ehsctl" excite --signal prbs --amplitude 7e-3 --f-max 0.05 --duration 200 --rate 10 --out big.csv
check "and it says the travel against the stroke" grep -q "travel.*stroke" err.txt
# 2. A dry run that leaves the finite numbers writes nothing, exit 3; a plant too stiff to be
# integrated in bounded time is refused; non-finite noise is refused. One second of each stiff
# plant shows it (ten took most of this test's time under the sanitizers).
for set in plant.mass_kg=0.005 plant.half_volume_m3=2e-7 plant.bulk_modulus_pa=1e11; do
  "$ehsctl" excite --set $set --duration 1 --out "u_$set.csv" --log "l_$set.csv" -q; rc=$?
  check "excite --set $set: exit 0 (got $rc)" test "$rc" -eq 0
  check "excite --set $set: every logged value is finite" python3 - "l_$set.csv" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 1001
assert all(math.isfinite(float(v)) for r in rows for v in r.values())
PY
done
rm -f u_*.csv l_*.csv
refused 2 "a plant whose fastest mode needs 1e14 sub-steps" \
  "$ehsctl" excite --set plant.mass_kg=1e-9 --out u9.csv --log l9.csv
for v in inf nan -1; do
  refused 2 "--noise-p $v" "$ehsctl" excite --noise-p "$v" --out un.csv --log ln.csv
done
# 3, 23. The two files are two, and where they go is checked before anything is written.
refused 2 "--out a.csv --log a.csv" "$ehsctl" excite --out a.csv --log a.csv
refused 2 "--out a.csv --log ./a.csv" "$ehsctl" excite --out a.csv --log ./a.csv
mkdir -p adir
refused 2 "--out DIRECTORY" "$ehsctl" excite --out adir
refused 2 "--out in a missing folder" "$ehsctl" excite --out missing/u.csv
refused 2 "--log in a missing folder" "$ehsctl" excite --out u2.csv --log missing/l.csv
check "and it names the folder" grep -q "missing.*does not exist" err.txt
rmdir adir

# --- identify -----------------------------------------------------------------------------
# 4-7. Logs the model cannot explain, in the wrong units, or that the plant cannot have made:
# refused with the line and the likely slip (exit 2), or judged against the noise the log
# itself shows (exit 3), never "converged".
"$ehsctl" excite -q --out u_id.csv --log s.csv --duration 1.5 --f-max 300 --set plant.mass_kg=3.9 --noise-y 1e-6 \
  --noise-p 5e3
python3 - s.csv <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
cols = list(rows[0].keys())
def write(name, f, header=None):
    with open(name, "w") as out:
        out.write((header or ",".join(cols)) + "\n")
        for i, r in enumerate(rows):
            r = dict(r)
            f(i, r)
            out.write(",".join(str(r[c]) for c in cols) + "\n")
write("y_mm.csv", lambda i, r: r.update(y=float(r["y"]) * 1e3))
write("p_bar.csv", lambda i, r: r.update(p_L=float(r["p_L"]) / 1e5))
write("y_const.csv", lambda i, r: r.update(y=0.01))
write("y_offset.csv", lambda i, r: r.update(y=float(r["y"]) + 5.0))
write("u_zero.csv", lambda i, r: r.update(u_sat=0.0))
write("t_nano.csv", lambda i, r: r.update(t=float(r["t"]) * 1e-9))
write("t_ms.csv", lambda i, r: r.update(t=float(r["t"]) * 1e3))
write("p_huge.csv", lambda i, r: r.update(p_L=1e300 if i == 500 else r["p_L"]))
write("ripple.csv", lambda i, r: r.update(y=float(r["y"]) + 20e-6 * math.sin(2 * math.pi * 7 * float(r["t"]))))
open("bom.csv", "wb").write(b"\xef\xbb\xbf" + open(sys.argv[1], "rb").read())
PY
# 10 iterations: the clean log converges in them (and in 30), so a verdict below is the log's,
# not the cap's; under the sanitizers a fit of 30 took over a minute.
id=(--segment 0.5 --no-figures --max-iterations 10)
refused 2 "identify a log with y in mm" "$ehsctl" identify y_mm.csv "${id[@]}" --out fit
check "it names the line and the slip" grep -q "y_mm.csv:[0-9]*:1: y = .* lies outside the stroke.*y looks like millimetres: --columns y=y:mm" err.txt
"$ehsctl" identify s.csv "${id[@]}" -q --out fit_clean; rc=$?
check "the undamaged log converges within the same cap (exit $rc)" test "$rc" -eq 0
rm -rf fit_clean
"$ehsctl" identify y_mm.csv "${id[@]}" --columns y=:mm -q --out fit_mm; rc=$?
check "with --columns y=:mm it converges (exit $rc)" test "$rc" -eq 0
check "and finds the mass" python3 -c 'import json,sys; e=json.load(open("fit_mm/summary.json"))["estimates"][0]; sys.exit(abs(e["estimate"]/3.9-1) > 0.02)'
"$ehsctl" identify p_bar.csv "${id[@]}" -q --out fit_bar 2>err.txt; rc=$?
check "a log with p_L in bar is not converged or unexplained: exit 3 (got $rc)" test "$rc" -eq 3
check "its summary.json does not say converged" bash -c "! grep -q '\"status\": \"converged\"' fit_bar/summary.json"
"$ehsctl" identify ripple.csv "${id[@]}" -q --out fit_ripple 2>err.txt; rc=$?
check "a 20 um ripple on y against 1 um of noise is not explained: exit 3 (got $rc)" test "$rc" -eq 3
check "summary.json does not say converged" bash -c "! grep -q '\"status\": \"converged\"' fit_ripple/summary.json"
check "and says why: the residual against the log's own noise" grep -q "does not explain the log.*the residual in y" err.txt
rm -rf fit_mm fit_bar fit_ripple
refused 2 "identify a log with y constant" "$ehsctl" identify y_const.csv "${id[@]}" --out fit
refused 2 "identify a log with y 5 m off the stroke" "$ehsctl" identify y_offset.csv "${id[@]}" --out fit
check "it names the line" grep -q "y_offset.csv:2:1: y = 5" err.txt
refused 2 "identify a log with u_sat = 0 while y moves" "$ehsctl" identify u_zero.csv "${id[@]}" --out fit
refused 2 "identify a log with t scaled by 1e-9" "$ehsctl" identify t_nano.csv "${id[@]}" --out fit
refused 2 "identify a log with t in ms" "$ehsctl" identify t_ms.csv "${id[@]}" --out fit
check "it says t looks like milliseconds" grep -q "t looks like milliseconds: --columns t=t:ms" err.txt
refused 2 "identify a log with p_L = 1e300 in one cell" "$ehsctl" identify p_huge.csv "${id[@]}" --out fit
check "it names the line" grep -q "p_huge.csv:502:1: p_L = 1e+300 Pa is beyond the supply pressure" err.txt
check "and third-party logging stays off the terminal" test "$(wc -c <err.txt)" -lt 1000
"$ehsctl" identify bom.csv "${id[@]}" -q --out fit_bom; rc=$?
check "a header with a UTF-8 byte-order mark is read (exit $rc)" test "$rc" -eq 0
rm -rf fit_bom
refused 2 "identify --estimate initial_state.y_m alone (once a Ceres CHECK, exit 134)" \
  "$ehsctl" identify s.csv "${id[@]}" --estimate initial_state.y_m --out fit
refused 2 "identify --substep 1e-12" "$ehsctl" identify s.csv "${id[@]}" --substep 1e-12 --out fit
refused 2 "identify --estimate plant.stroke_m" "$ehsctl" identify s.csv "${id[@]}" --estimate plant.stroke_m --out fit
check "it does not blame the spool limits" bash -c "! grep -q 'spool limits' err.txt"
rm -f y_mm.csv p_bar.csv y_const.csv y_offset.csv u_zero.csv t_nano.csv t_ms.csv p_huge.csv ripple.csv bom.csv

# --- analyses -----------------------------------------------------------------------------
# 8. One Welch segment has a coherence of 1 everywhere: refused, saying why.
refused 2 "frf --segments 1" "$ehsctl" frf "$2/scenarios/small_chirp.toml" --segments 1 --out frf1
check "and it says why" grep -q "coherence" err.txt
# 9. Bode grids that overflow are refused, and no NaN row is ever written.
refused 2 "linearize --f-min 1e-200 --f-max 1e200" \
  "$ehsctl" linearize --at y=0.028,v=0 --f-min 1e-200 --f-max 1e200 --out lin
refused 2 "linearize --f-max 1e300" "$ehsctl" linearize --at y=0.028,v=0 --f-max 1e300 --out lin
"$ehsctl" linearize --at y=0.028,v=0 --f-min 1e-9 --f-max 1e15 --per-decade 2 --no-figures --out lin -q; rc=$?
check "linearize over the widest grid allowed exits 0 (got $rc)" test "$rc" -eq 0
check "and every Bode value is a number" bash -c "! grep -qi 'nan\|inf' lin/bode.csv"

# 10. Adaptive integrators that take steps at a coarse floor dt say so; a divergence they cause
# is their own failure, not the loop's ("diverged" while rk4 at the same dt runs).
"$ehsctl" run --set simulation.dt_s=5e-5 --out floor5 -q 2>err.txt; rc=$?
check "run at dt_s = 5e-5 finishes (exit $rc)" test "$rc" -eq 0
check "and warns that it is resolved only to dt_s" grep -q "resolved only to dt_s: lower simulation.dt_s" err.txt
check "summary.json counts the floor steps" python3 -c '
import json, sys; c = json.load(open("floor5/summary.json"))["cases"][0]
sys.exit(not (c["floor_limited"] and c["floor_steps"] > 0 and c["floor_error_y_m"] > 1e-7 and c["warnings"]))'
"$ehsctl" run --set simulation.dt_s=1e-4 --out floor10 -q 2>err.txt; rc=$?
check "run at dt_s = 1e-4 exits 3 (got $rc)" test "$rc" -eq 3
check "naming the integrator, not a divergence of the loop" grep -q "integrator could not meet rel_tol at its smallest step" err.txt
check "summary.json says unresolved" grep -q '"status": "unresolved"' floor10/summary.json
"$ehsctl" run --set simulation.dt_s=1e-5 --out floor1 -q 2>err.txt; rc=$?
check "at the default dt_s nothing is said (exit $rc)" test "$rc" -eq 0 -a ! -s err.txt
rm -rf floor5 floor10 floor1

# 20. The "did you mean" search of an unknown key is bounded, and the key is not echoed whole.
python3 -c "open('big_key.toml', 'w').write('[plant]\n' + 'x' * ((1 << 20) - 200) + ' = 1\n')"
start=$(date +%s%N)
refused 2 "check of a 1 MB unknown key" "$ehsctl" check big_key.toml
check "it takes under 2 s (took $(( ($(date +%s%N) - start) / 1000000 )) ms)" test $(( ($(date +%s%N) - start) / 1000000 )) -lt 2000
check "and its message is short ($(wc -c <err.txt) bytes)" test "$(wc -c <err.txt)" -lt 2000
rm -f big_key.toml
# 21. A file a scenario names may be any the user can read: its text is never quoted.
printf 'root:$6$s3cr3thash:19000:0:99999:7:::\ndaemon:*:19000:0:99999:7:::\n' >secret_like
printf 't,y_d\n0,0\n1,s3cr3tvalue\n' >secret_cell.csv
for f in secret_like secret_cell.csv; do
  for kind in reference load; do
    refused 2 "$kind.file = $f" "$ehsctl" check --set $kind.type=csv --set "$kind.file=$work/$f"
    check "$kind.file = $f: the message quotes none of the file" bash -c "! grep -q 's3cr3t\|daemon' err.txt"
  done
done
rm -f secret_like secret_cell.csv

# --- figures and output directories -------------------------------------------------------
# 18. Without gnuplot every command that draws refuses up front (exit 2), before any work,
# and leaves no directory; with --no-figures it runs.
mkdir -p nobin
nog=(env PATH="$work/nobin")
log_args=(log.csv --estimate plant.mass_kg --max-iterations 3)
refused 2 "identify without gnuplot" "${nog[@]}" "$ehsctl" identify "${log_args[@]}" --out deep/id
check "and it says how to go on" grep -q "no-figures" err.txt
refused 2 "linearize without gnuplot" "${nog[@]}" "$ehsctl" linearize --at y=0.028,v=0 --out deep/lin
refused 2 "frf without gnuplot" "${nog[@]}" "$ehsctl" frf "$2/scenarios/small_chirp.toml" --out deep/frf
refused 2 "compare without gnuplot" "${nog[@]}" "$ehsctl" compare --controllers pid --set simulation.duration_s=1 \
  --set 'metrics.windows_s=[]' --out deep/cmp
refused 2 "sweep without gnuplot" "${nog[@]}" "$ehsctl" sweep --vary plant.mass_kg=3,4 --set simulation.duration_s=1 \
  --set 'metrics.windows_s=[]' --out deep/sweep
refused 2 "tune without gnuplot" "${nog[@]}" "$ehsctl" tune --max-evals 2 --out deep/tune
refused 2 "reproduce without gnuplot" "${nog[@]}" "$ehsctl" reproduce --out deep/paper
"${nog[@]}" "$ehsctl" linearize --at y=0.028,v=0 --no-figures --out deep/lin -q; rc=$?
check "linearize --no-figures without gnuplot exits 0 (got $rc)" test "$rc" -eq 0 -a -s deep/lin/bode.csv
rm -rf deep
# 22. --plot draws from timeseries.csv: a format that does not write it is refused.
for f in mat npy; do
  refused 2 "run --plot --format $f" "$ehsctl" run --plot --format $f --out plot_$f
done
# A command whose work fails after its output directory was made removes the folders it made.
mkdir -p fakebin
printf '#!/bin/sh\nexit 1\n' >fakebin/gnuplot
chmod +x fakebin/gnuplot
PATH="$work/fakebin:$PATH" "$ehsctl" linearize --at y=0.028,v=0 --out made/a/b -q 2>err.txt; rc=$?
check "a failed gnuplot is a failure, exit 1 (got $rc)" test "$rc" -eq 1
check "and the folders it made are gone" test ! -e made
rm -rf fakebin nobin

finish never_wrong_rig
