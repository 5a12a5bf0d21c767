#!/usr/bin/env bash
# ehsctl excite and identify as a user runs them.
#  - excite -> identify -> check end to end: a plant 20-40 % off the prior is recovered, the
#    identified scenario is valid and runs; a closed-loop run's timeseries.csv is a log too.
#  - Every malformed log (and every bad option) is refused: exit 2, the file, line and column
#    named, nothing written. A fit that does not converge exits 3 and says so.
set -u
ehsctl=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/lib.sh"
cd "$work" || exit 1

truth=(--set plant.mass_kg=3.9 --set plant.damping_n_s_m=1540 --set plant.bulk_modulus_pa=9.45e8
       --set plant.leakage_m3_s_pa=1.875e-11 --set valve.discharge_coeff=0.744)

# ---- excite -> identify -> check -> run
"$ehsctl" excite -q --out u.csv --log log.csv --duration 1.5 --f-max 300 "${truth[@]}"; rc=$?
check "excite writes the command and the dry-run log (exit $rc)" test "$rc" -eq 0 -a -s u.csv -a -s log.csv
check "u.csv is t,u" test "$(head -1 u.csv)" = "t,u"
"$ehsctl" identify log.csv --segment 0.5 --out fit >id.out 2>id.err; rc=$?
check "identify exits 0 (got $rc)" test "$rc" -eq 0
for f in identified.toml summary.json fit.csv correlation.csv fit_y.png fit_p_L.png residuals.png correlation.png; do
  check "identify wrote $f" test -s "fit/$f"
done
check "identify's table names the mass" grep -q "plant.mass_kg" id.out
check "the identified scenario is named after its log, not the prior" grep -q '^name = "log_identified"' fit/identified.toml
python3 - fit/summary.json <<'EOF'; rc=$?
import json, sys
d = json.load(open(sys.argv[1]))
truth = {"plant.mass_kg": 3.9, "plant.damping_n_s_m": 1540, "plant.bulk_modulus_pa": 9.45e8,
         "plant.leakage_m3_s_pa": 1.875e-11, "valve.discharge_coeff": 0.744}
ok = d["status"] == "converged"
for e in d["estimates"]:
    t = truth[e["key"]]
    ok &= abs(e["estimate"] / t - 1) < 5e-3
    ok &= e["std_error"] is not None and len(d["correlation"]["matrix"]) == 5
    if not ok:
        print("bad estimate", e)
sys.exit(0 if ok else 1)
EOF
check "summary.json: converged, every estimate within 0.5 % of the truth" test "$rc" -eq 0
check "identified.toml comments the interval" grep -q "^mass_kg = 3.9.*# identified: 95 % interval" fit/identified.toml
"$ehsctl" check fit/identified.toml >/dev/null 2>&1; rc=$?
check "ehsctl check accepts identified.toml (exit $rc)" test "$rc" -eq 0
"$ehsctl" run -q fit/identified.toml --set simulation.duration_s=23 --out run >/dev/null 2>&1; rc=$?
check "ehsctl run runs identified.toml (exit $rc)" test "$rc" -eq 0
check "fit.csv has the measured and simulated signals" test "$(head -1 fit/fit.csv)" = "t,u_sat,y,y_sim,y_residual,p_L,p_L_sim,p_L_residual,y_dot,y_dot_sim"

# The channels a rig logs, in its units: the command in % of the spool limit, y in mm, the two
# chamber pressures in bar and no p_L. The same plant comes out as from the SI log above.
python3 - <<'EOF'
import csv
rows = list(csv.DictReader(open("log.csv")))
with open("rig_units.csv", "w") as f:
    f.write("time,cmd,pos,pA,pB\n")
    for r in rows:
        u = float(r["u_sat"]) / 7.9e-3 * 100.0   # the prior's spool limits are ±7.9 mm
        p_L = float(r["p_L"])
        f.write(f"{r['t']},{u!r},{float(r['y']) * 1e3!r},{(20e5 + p_L / 2) / 1e5!r},{(20e5 - p_L / 2) / 1e5!r}\n")
EOF
"$ehsctl" identify rig_units.csv --segment 0.5 --no-figures \
  --columns t=time,u=cmd:%,y=pos:mm,p_A=pA:bar,p_B=pB:bar --out rigfit >rig.out 2>rig.err; rc=$?
check "identify a log of u in %, y in mm, p_A and p_B in bar (exit $rc)" test "$rc" -eq 0
check "it says the spool is the saturated command" grep -q "the spool is the log's command cmd (u) saturated" rig.err
check "it says p_L is p_A - p_B" grep -q "p_L is pA − pB" rig.err
python3 - fit/summary.json rigfit/summary.json <<'EOF'; rc=$?
import json, sys
a, b = (json.load(open(f))["estimates"] for f in sys.argv[1:])
sys.exit(0 if all(abs(x["estimate"] / y["estimate"] - 1) < 1e-6 for x, y in zip(a, b)) else 1)
EOF
check "the rig's channels give the SI log's estimates (to 1e-6)" test "$rc" -eq 0

# A closed-loop run of the perturbed plant (sampled, T_s = 1 ms) is a log as it stands.
"$ehsctl" run -q --mode sampled --sample-time 1e-3 --set simulation.duration_s=1 --set 'metrics.windows_s=[[0.5, 1.0]]' \
  "${truth[@]}" --out cl >/dev/null 2>&1
"$ehsctl" identify cl/timeseries.csv --segment 0.5 --no-figures -q --out clfit 2>/dev/null; rc=$?
check "identify reads ehsctl run's timeseries.csv (exit $rc)" test "$rc" -eq 0
python3 -c 'import json, sys; e = json.load(open(sys.argv[1]))["estimates"][0]; sys.exit(abs(e["estimate"] / 3.9 - 1) > 5e-3)' \
  clfit/summary.json; rc=$?
check "the closed-loop fit finds the mass within 0.5 %" test "$rc" -eq 0

# Held-out validation: the plant fitted to the open-loop log predicts the closed-loop run it
# never saw (MATLAB compare's NRMSE fit); a held-out log that cannot be read is refused with
# its name before the fit, nothing written.
"$ehsctl" identify log.csv --segment 0.5 --validate cl/timeseries.csv --out vfit >v.out 2>v.err; rc=$?
check "identify --validate exits 0 (got $rc)" test "$rc" -eq 0
for f in validation.csv validation_y.png validation_p_L.png; do check "--validate wrote $f" test -s "vfit/$f"; done
check "--validate prints the held-out fit" grep -q "held-out fit on cl/timeseries.csv (1001 rows" v.out
check "validation.csv: measured and simulated" \
  test "$(head -1 vfit/validation.csv)" = "t,u_sat,y,y_sim,p_L,p_L_sim,y_dot,y_dot_sim"
python3 - vfit/summary.json <<'EOF'; rc=$?
import json, sys
v = json.load(open(sys.argv[1]))["validation"]
fits = {c["signal"]: c["fit_percent"] for c in v["channels"]}
sys.exit(0 if v["rows"] == 1001 and fits["y"] > 99.0 and fits["p_L"] > 95.0 else 1)
EOF
check "summary.json: the held-out fit of y above 99 %, of p_L above 95 %" test "$rc" -eq 0
python3 -c 'import json, sys; sys.exit(json.load(open(sys.argv[1]))["validation"] is not None)' fit/summary.json
check "summary.json without --validate: validation is null" test $? -eq 0
"$ehsctl" identify log.csv --validate missing.csv --out vmiss 2>v.err; rc=$?
check "--validate missing.csv: exit 2 naming it (got $rc)" bash -c "test $rc -eq 2 && grep -q missing.csv v.err"
check "--validate missing.csv: nothing written" test ! -e vmiss
python3 - <<'EOF'
rows = open("log.csv").read().splitlines()
i = rows[0].split(",").index("y")
out = [rows[0]] + [",".join(str(float(c) * 1e3) if k == i else c for k, c in enumerate(r.split(","))) for r in rows[1:]]
open("log_mm.csv", "w").write("\n".join(out) + "\n")
EOF
"$ehsctl" identify log.csv --validate log_mm.csv --out vmm 2>v.err; rc=$?
check "--validate a log in mm: exit 2 naming it (got $rc)" bash -c "test $rc -eq 2 && grep -q 'log_mm.csv' v.err"
check "--validate a log in mm: nothing written" test ! -e vmm

# Not converged: exit 3, the outputs hold what it reached.
"$ehsctl" identify log.csv --segment 0.5 --max-iterations 1 --no-figures -q --out short 2>short.err; rc=$?
check "a fit stopped short exits 3 (got $rc)" test "$rc" -eq 3
check "summary.json says not_converged" grep -q '"status": "not_converged"' short/summary.json
check "and stderr says so" grep -q "did not converge" short.err

# ---- malformed logs: exit 2, file:line:column named, nothing written
head -1 log.csv >header.txt
mk() { # NAME LINE-NUMBER REPLACEMENT: log.csv with one line replaced
  awk -v n="$2" -v r="$3" 'NR == n { print r; next } { print }' log.csv >"$1"
}
tail -n +2 log.csv >no_header.csv
sed '1s/u_sat/spool/' log.csv >missing_column.csv
mk not_a_number.csv 7 "0.005,0.001,abc,0,0"
mk nan_cell.csv 7 "0.005,0.001,nan,0,0"
mk t_not_increasing.csv 7 "0.001,0.001,0,0,0"
mk beyond_spool.csv 7 "0.005,0.02,0,0,0"
mk short_row.csv 7 "0.005,0.001"
head -50 log.csv >too_short.csv
: >empty.csv
expect() { # FILE WHAT: the text stderr must hold
  local f=$1 what=$2
  rm -rf bad_out
  "$ehsctl" identify "$f" --out bad_out >bad.out 2>bad.err; rc=$?
  check "$f: exit 2 (got $rc)" test "$rc" -eq 2
  check "$f: names '$what'" grep -qF -- "$what" bad.err
  check "$f: writes nothing" test ! -e bad_out
  check "$f: prints nothing on stdout" test ! -s bad.out
}
expect no_header.csv "no_header.csv:1:1: the first line is data"
expect missing_column.csv "missing_column.csv:1:1: the header has no spool signal: no column \"u_sat\""
expect not_a_number.csv "not_a_number.csv:7:13: y = \"abc\" (column 3) is not a number"
expect nan_cell.csv "nan_cell.csv:7:13: y = nan (column 3) must be a finite number"
expect t_not_increasing.csv "t_not_increasing.csv:7:1: t = 0.001 is not after the previous row's t = 0.004 (line 6)"
expect beyond_spool.csv "beyond_spool.csv:7:7: u_sat = 0.02 m lies beyond the scenario's spool limits"
expect short_row.csv "short_row.csv:7:12: the row has 2 cells, the header 5"
expect too_short.csv "too_short.csv:50:1: holds 49 rows of data; identification needs at least 100"
expect empty.csv "empty.csv: holds no header and no rows"
expect missing_file.csv "missing_file.csv: cannot be read"

bad_option() { # WHAT ARGS...: identify log.csv ARGS must exit 2 naming WHAT and write nothing
  local what=$1; shift
  rm -rf bad_out
  "$ehsctl" identify log.csv --out bad_out "$@" >bad.out 2>bad.err; rc=$?
  check "identify $*: exit 2 (got $rc)" test "$rc" -eq 2
  check "identify $*: names '$what'" grep -qF -- "$what" bad.err
  check "identify $*: writes nothing" test ! -e bad_out
}
bad_option "--estimate \"\": names no key" --estimate ""
bad_option "controller.k_e: is not a plant parameter" --estimate controller.k_e
bad_option "plant.mass: is not a plant parameter" --estimate plant.mass
bad_option "the spool limits cannot be estimated" --estimate valve.spool_upper_m
bad_option "--columns \"q=pos\": \"q\" is not a signal" --columns q=pos
bad_option "plant.mass_kg = -1" --set plant.mass_kg=-1

# A PRBS holds ±amplitude and nothing else.
"$ehsctl" excite -q --signal prbs --amplitude 1e-3 --f-max 250 --duration 1 --out prbs.csv; rc=$?
check "excite --signal prbs (exit $rc)" test "$rc" -eq 0
check "the PRBS takes the values ±1e-3 only" test "$(tail -n +2 prbs.csv | cut -d, -f2 | sort -u | tr '\n' ' ')" = "-0.001 0.001 "

# excite refuses an amplitude beyond the spool and writes nothing.
"$ehsctl" excite --amplitude 0.01 --out big.csv >/dev/null 2>excite.err; rc=$?
check "excite --amplitude beyond the spool: exit 2 (got $rc)" test "$rc" -eq 2
check "excite names the spool limits" grep -q "within the spool limits" excite.err
check "excite writes nothing" test ! -e big.csv

# An --out that cannot be a directory is refused before the fit, with nothing written.
# (The words are the early check's: the output directory's own error would name another path.)
"$ehsctl" identify log.csv --out log.csv/fit >/dev/null 2>out.err; rc=$?
check "identify --out under a file: exit 2 (got $rc)" test "$rc" -eq 2
check "it is refused before the fit, naming the file that is not a directory" grep -q -- "--out log.csv/fit: .*log.csv is not a directory" out.err

# excite --log simulates the scenario's whole plant: a 5 ms spool lag or Stribeck friction
# changes the log (both were once dropped, and the log was eqs. (1)-(2)'s byte for byte).
lagged=(--set initial_state.y_m=0.029 --duration 0.5 --f-min 2 --f-max 100 -q)
"$ehsctl" excite "${lagged[@]}" --out u0.csv --log plain.csv
"$ehsctl" excite "${lagged[@]}" --out u1.csv --log lag.csv --set 'valve.dynamics="first_order"' \
  --set valve.time_constant_s=0.005
"$ehsctl" excite "${lagged[@]}" --out u2.csv --log friction.csv --set 'friction.model="stribeck"'
check "the command does not depend on the plant" cmp -s u0.csv u1.csv
check "a spool lag changes excite's log" bash -c '! cmp -s plain.csv lag.csv'
check "Stribeck friction changes excite's log" bash -c '! cmp -s plain.csv friction.csv'

# excite --closed-loop: the scenario's law tracks a multisine reference; the log of the loop
# identifies the plant (m and b 30 % off the prior, the rest on it), --out is the reference for
# the rig.
"$ehsctl" excite -q --closed-loop --duration 1 --f-min 1 --f-max 5 --rate 10000 --amplitude 1e-3 \
  --set initial_state.y_m=0.029 --set plant.mass_kg=3.9 --set plant.damping_n_s_m=1540 \
  --out cl_ref.csv --log cl_log.csv 2>cl.err; rc=$?
check "excite --closed-loop exits 0 (got $rc)" test "$rc" -eq 0
check "its --out is the reference with its derivatives" test "$(head -1 cl_ref.csv)" = "t,y_d,dy_d,ddy_d,dddy_d"
check "its --out and --log have a row a period" test "$(wc -l <cl_ref.csv)" -eq 10002 -a "$(wc -l <cl_log.csv)" -eq 10002
# (the log's own sub-step: noise-free, the automatic one's 0.02 Pa in p_L would be "unexplained")
"$ehsctl" identify cl_log.csv --segment 0.25 --substep 1e-5 --set initial_state.y_m=0.029 --out cl_fit >/dev/null 2>&1; rc=$?
check "identify fits the closed-loop log (exit $rc)" test "$rc" -eq 0
python3 - cl_fit/summary.json <<'EOF'; rc=$?
import json, sys
d = json.load(open(sys.argv[1]))
truth = {"plant.mass_kg": 3.9, "plant.damping_n_s_m": 1540, "plant.bulk_modulus_pa": 7e8,
         "plant.leakage_m3_s_pa": 2.5e-11, "valve.discharge_coeff": 0.62}
ok = d["status"] == "converged" and len(d["estimates"]) == 5
for e in d["estimates"]:
    ok &= abs(e["estimate"] / truth[e["key"]] - 1) < 1e-4
    if not ok:
        print("bad estimate", e)
sys.exit(0 if ok else 1)
EOF
check "the closed-loop log gives the five to 0.01 %" test "$rc" -eq 0
"$ehsctl" excite --closed-loop --signal prbs --out cl_prbs.csv --log cl_prbs_log.csv >/dev/null 2>cl.err; rc=$?
check "excite --closed-loop --signal prbs: exit 2 (got $rc)" test "$rc" -eq 2
check "it says why a PRBS cannot excite the loop" grep -q "cannot excite the loop" cl.err
check "and writes nothing" test ! -e cl_prbs.csv -a ! -e cl_prbs_log.csv
"$ehsctl" excite --closed-loop --amplitude 0.03 --out cl_big.csv >/dev/null 2>cl.err; rc=$?
check "excite --closed-loop beyond half the stroke: exit 2 (got $rc)" test "$rc" -eq 2
check "it names the stroke" grep -q "half the stroke plant.stroke_m" cl.err

# ---- --models: the log of the plant above, its u_sat moved a row early by awk (the plant got
# each command a sample late). paper+delay is chosen on it, paper on the log as it is; the
# table, each structure's scenario and summary.json's model_selection say so. Under the
# sanitizers these fits (the delay's profile above all) took most of this test's 400 s; the
# release build runs them, and ModelSelection.* runs the selection's code under the sanitizers.
full="$(dirname "$ehsctl")/ehsctl-full"
if grep -qa __asan_init "$ehsctl" || { [ -x "$full" ] && grep -qa __asan_init "$full"; }; then
  echo "identify --models: skipped in the sanitizer build (run in the release build)"
else
awk -F, -v OFS=, 'NR == 1 { print; next } { row[NR] = $0 } END {
  for (i = 2; i <= NR; ++i) { split(row[i < NR ? i + 1 : i], b, ","); $0 = row[i]; $2 = b[2]; print } }' \
  log.csv >late.csv
for case in late log; do
  "$ehsctl" identify $case.csv --segment 0.5 --no-figures --models paper,paper+delay --out models_$case \
    >models_$case.out 2>models_$case.err; rc=$?
  check "identify --models on $case.csv exits 0 (got $rc)" test "$rc" -eq 0
  check "it wrote each structure's scenario" test -s models_$case/models/paper.toml -a -s "models_$case/models/paper+delay.toml"
done
check "the delayed log: paper+delay chosen" grep -q '^  \* paper+delay ' models_late.out
check "the delay supported" grep -q 'the log supports: delay' models_late.out
check "the log as it is: paper chosen" grep -q '^  \* paper ' models_log.out
python3 - models_late/summary.json models_log/summary.json <<'EOF'; rc=$?
import json, sys
late, prompt = (json.load(open(f)) for f in sys.argv[1:3])
assert late["model_selection"]["chosen"] == "paper+delay", late["model_selection"]["chosen"]
assert abs(late["log_effects"]["input_delay_samples"] - 1) < 0.05, late["log_effects"]
assert [e["verdict"] for e in late["model_selection"]["effects"]] == ["supported"]
assert prompt["model_selection"]["chosen"] == "paper" and prompt["log_effects"] == {}, prompt["model_selection"]
assert [e["verdict"] for e in prompt["model_selection"]["effects"]] == ["not_supported"]
m = prompt["model_selection"]["models"]
# the delay, and the first segment's ẏ and p_L (searched to take up what the delayed input
# carries from before the log)
assert m[1]["unknowns"] == m[0]["unknowns"] + 3 and m[1]["bic"] > m[0]["bic"], m
EOF
check "summary.json: the structure chosen, the delay's verdict, k three more with the delay" test "$rc" -eq 0
fi
"$ehsctl" identify log.csv --models paper,valve --out models_bad >/dev/null 2>models_bad.err; rc=$?
check "--models valve on the paper's prior: exit 2 (got $rc)" test "$rc" -eq 2
check "names the --set that gives it a spool law" grep -q -- '--set valve.dynamics=second_order' models_bad.err
check "and writes nothing" test ! -e models_bad

finish identify
