#!/usr/bin/env bash
# The rig's physics from the command line: the preset runs, timeseries.csv gains the rig's
# columns only when the plant has them (the paper's file is unchanged), Monte Carlo spreads
# the new parameters, and identify fits the rig's physics and refuses what its prior cannot see.
set -u
ehsctl=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/lib.sh"
short=(--set simulation.duration_s=2 --set metrics.windows_s=[[1.0,2.0]])

"$ehsctl" run -q "$root/scenarios/rig_servo_valve.toml" "${short[@]}" --out "$work/rig"; rc=$?
check "the rig preset runs (exit $rc)" test "$rc" -eq 0
check "its timeseries.csv ends in x_v,p_A,p_B" grep -q '^t,y,y_d,e,u,u_sat,p_L,p_Ld,z,r,w_hat,.*,theta_z0,x_v,p_A,p_B$' "$work/rig/timeseries.csv"
# p_L = p_A − (A_B/A_A) p_B in every row (the controller's reading of two chambers).
check "p_L = p_A - (A_B/A_A) p_B in every row" awk -F, 'NR > 1 { d = $7 - ($17 - (1.2252e-4 / 2.0106e-4) * $18); if (d < 0) d = -d; if (d > 1e-6 * ($17 > 0 ? $17 : -$17) + 1e-6) bad = 1 } END { exit bad }' "$work/rig/timeseries.csv"
# The end stops hold the piston in [0, L] (within the stops' few µm).
check "y stays in [-1e-5, 0.08 + 1e-5]" awk -F, 'NR > 1 && ($2 < -1e-5 || $2 > 0.08001) { bad = 1 } END { exit bad }' "$work/rig/timeseries.csv"

"$ehsctl" run -q "${short[@]}" --set valve.dynamics=first_order --out "$work/first"
check "first-order valve: the header ends in x_v" grep -q ',theta_z0,x_v$' "$work/first/timeseries.csv"
"$ehsctl" run -q "${short[@]}" --out "$work/paper"
check "the paper's plant: no rig columns" grep -q ',theta_z0$' "$work/paper/timeseries.csv"

"$ehsctl" montecarlo -q "$root/scenarios/rig_servo_valve.toml" "${short[@]}" --set 'uncertainty.natural_frequency_hz="uniform 30%"' \
  --runs 4 --threads 2 --seed 3 --no-figures --out "$work/mc"; rc=$?
check "montecarlo over the valve's f_n (exit $rc)" test "$rc" -eq 0
col=$(head -1 "$work/mc/runs.csv" | tr , '\n' | grep -nx natural_frequency_hz | cut -d: -f1)
check "runs.csv has natural_frequency_hz" test -n "$col"
[ -n "$col" ] && check "f_n is drawn within 43.6 ± 30 %, not all equal" awk -F, -v c="$col" \
  'NR > 1 { v[NR] = $c; if ($c < 30.52 || $c > 56.68) bad = 1 } END { if (v[2] == v[3] && v[3] == v[4]) bad = 1; exit bad }' "$work/mc/runs.csv"

# identify fits the rig's own physics: excite's log of the preset (its sampled loop's RK4,
# the piston mid-stroke) carries p_A, p_B and x_v, and the spool's f_n and ζ, the friction's
# F_C and the mass come back from a prior 20-30 % off.
rig=(--set initial_state.y_m=0.04 --set pressure_limits.enabled=false)
"$ehsctl" excite "$root/scenarios/rig_servo_valve.toml" "${rig[@]}" --duration 1 --f-max 30 --amplitude 5e-3 --out "$work/u.csv" --log "$work/rig_log.csv" \
  >/dev/null 2>&1; rc=$?
check "excite writes the rig's log (exit $rc)" test "$rc" -eq 0
check "with its chambers and spool" grep -q '^t,u_sat,y,p_L,y_dot,p_A,p_B,x_v$' "$work/rig_log.csv"
"$ehsctl" identify "$work/rig_log.csv" --scenario "$root/scenarios/rig_servo_valve.toml" "${rig[@]}" --set plant.mass_kg=3.6 --set valve.natural_frequency_hz=34.9 \
  --set valve.damping_ratio=0.875 --set friction.coulomb_force_n=51 --substep 1e-5 --segment 0.5 --no-figures \
  --estimate plant.mass_kg,valve.natural_frequency_hz,valve.damping_ratio,friction.coulomb_force_n \
  --out "$work/id" >"$work/id.out" 2>"$work/id.err"; rc=$?
check "identify fits the rig (exit $rc)" test "$rc" -eq 0
python3 - "$work/id/summary.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
truth = {"plant.mass_kg": 3.0, "valve.natural_frequency_hz": 43.6, "valve.damping_ratio": 0.7, "friction.coulomb_force_n": 60.0}
est = {e["key"]: e for e in d["estimates"]}
for k, v in truth.items():
    assert abs(est[k]["estimate"] / v - 1) < 1e-3, (k, est[k]["estimate"], v)
assert [c["signal"] for c in d["channels"]] == ["y", "p_A", "p_B", "x_v"], d["channels"]
PY
check "the rig's numbers to 0.1 %, from y, p_A, p_B and x_v" test $? -eq 0
check "it says it drives the spool with the command" grep -q 'drives the spool with the command (u_sat' "$work/id.err"
check "identified.toml holds f_n" grep -q '^natural_frequency_hz = 43.6' "$work/id/identified.toml"
check "fit.csv ends in the chambers' and the spool's columns" \
  grep -q ',y_dot,y_dot_sim,p_A,p_A_sim,p_A_residual,p_B,p_B_sim,p_B_residual,x_v,x_v_sim,x_v_residual$' "$work/id/fit.csv"
# The log's own sensors: the same log with y read 0.5 mm high and p_A 1 bar high, by awk here,
# not by ehsctl. The offsets and the mass come back, and --validate on a second log with the
# same offsets scores the identified plant with them applied. (The delay is fitted on the
# paper's plant in identify_test.sh: its profile of refits costs a minute of the rig under the
# sanitizers.)
offset_effects() {
  awk -F, -v OFS=, 'NR == 1 { print; next } { $3 = sprintf("%.17g", $3 + 5e-4); $6 = sprintf("%.17g", $6 + 1e5); print }' "$1"
}
offset_effects "$work/rig_log.csv" >"$work/offset_log.csv"
"$ehsctl" excite "$root/scenarios/rig_servo_valve.toml" "${rig[@]}" --duration 1 --f-max 30 --amplitude 5e-3 --seed 9 --out "$work/u2.csv" \
  --log "$work/rig_log2.csv" >/dev/null 2>&1
offset_effects "$work/rig_log2.csv" >"$work/offset_log2.csv"
"$ehsctl" identify "$work/offset_log.csv" --scenario "$root/scenarios/rig_servo_valve.toml" "${rig[@]}" --set plant.mass_kg=3.6 \
  --substep 1e-5 --segment 0.5 --no-figures --estimate plant.mass_kg,log.y_offset_m,log.p_A_offset_pa \
  --validate "$work/offset_log2.csv" --out "$work/id_offset" >"$work/id_offset.out" 2>"$work/id_offset.err"; rc=$?
check "identify fits the offsets (exit $rc)" test "$rc" -eq 0
python3 - "$work/id_offset/summary.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
e = d["log_effects"]
assert abs(e["y_offset_m"] - 5e-4) < 1e-7 and abs(e["p_A_offset_pa"] - 1e5) < 100, e
m = [x for x in d["estimates"] if x["key"] == "plant.mass_kg"][0]
assert abs(m["estimate"] / 3 - 1) < 1e-3, m
assert [c["fit_percent"] > 99 for c in d["validation"]["channels"] if c["signal"] == "y"] == [True], d["validation"]
PY
check "0.5 mm and 1 bar of offset, the mass; held out with them: y > 99 %" test $? -eq 0
check "identified.toml names the offsets in comments" grep -q '^# log.y_offset_m = 0.0005 m: not a plant key' "$work/id_offset/identified.toml"
# What the prior's plant cannot see is refused before the log is read (exit 2, nothing written).
"$ehsctl" identify "$work/no_such_log.csv" --estimate plant.mass_kg,valve.time_constant_s --out "$work/id2" \
  >/dev/null 2>"$work/id2.err"; rc=$?
check "a number of a component the prior lacks: exit 2 (got $rc)" test "$rc" -eq 2
check "names the component and the --set that adds it" grep -q 'valve.dynamics = "first_order".*--set valve.dynamics=first_order' "$work/id2.err"
check "and writes nothing" test ! -e "$work/id2"
"$ehsctl" identify "$work/no_such_log.csv" --scenario "$root/scenarios/rig_servo_valve.toml" --estimate plant.mass_kg,plant.half_volume_m3 --out "$work/id2" \
  >/dev/null 2>"$work/id2.err"; rc=$?
check "V_t with two chambers: exit 2 (got $rc)" test "$rc" -eq 2
check "says two chambers read the dead volumes" grep -q 'does not enter the prior.s plant.*dead_volume_a_m3' "$work/id2.err"
cut -d, -f1-3,8 "$work/rig_log.csv" | sed 's/^t,u_sat,y,x_v$/t,x_v_only,y,x_v/' >"$work/xv_log.csv"
"$ehsctl" identify "$work/xv_log.csv" --scenario "$root/scenarios/rig_servo_valve.toml" "${rig[@]}" --estimate valve.natural_frequency_hz --out "$work/id3" \
  >/dev/null 2>"$work/id3.err"; rc=$?
check "a spool with dynamics and only x_v logged: exit 2 (got $rc)" test "$rc" -eq 2
check "says to log the command" grep -q 'log the command too' "$work/id3.err"
check "and writes nothing" test ! -e "$work/id3"
# ADRC on the rig preset: its observer takes the friction and the chambers' force for one
# disturbance and cancels it, so over the last cycle of the 40 s run its error is a twentieth
# of the PID's (0.0098 against 0.209 mm, docs/comparison.md) with the spool almost never at its
# limits. The bounds here (a fifth, 2 %) leave room for integrator changes, not for a wrong
# sign or a dropped observer term (either makes it worse than the PID).
for law in pid adrc; do
  "$ehsctl" run -q "$root/scenarios/rig_servo_valve.toml" --set controller.type=$law --out "$work/law_$law"; rc=$?
  check "the rig preset with $law runs (exit $rc)" test "$rc" -eq 0
done
python3 - "$work/law_pid/summary.json" "$work/law_adrc/summary.json" <<'PY'
import json, sys
pid, adrc = (json.load(open(f))["cases"][0]["metrics"] for f in sys.argv[1:3])
assert adrc["final_cycle"]["max_abs_error_m"] < 0.2 * pid["final_cycle"]["max_abs_error_m"], (adrc["final_cycle"], pid["final_cycle"])
assert adrc["saturation_time_fraction"] < 0.02, adrc["saturation_time_fraction"]
assert adrc["chattering_index"] < 0.05, adrc["chattering_index"]
PY
check "adrc on the rig: a fifth of the PID's final-cycle error, spool free, no chattering" test $? -eq 0

finish rig
