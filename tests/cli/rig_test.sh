#!/usr/bin/env bash
# The rig's physics from the command line: the preset runs, timeseries.csv gains the rig's
# columns only when the plant has them (the paper's file is unchanged), Monte Carlo spreads
# the new parameters, and identify refuses a prior it cannot fit.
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

awk 'BEGIN { print "t,u_sat,y"; for (i = 0; i < 200; ++i) printf "%g,0,0\n", i * 1e-3 }' >"$work/log.csv"
"$ehsctl" identify "$work/log.csv" --scenario "$root/scenarios/rig_servo_valve.toml" --out "$work/id" >"$work/id.out" 2>"$work/id.err"; rc=$?
check "identify refuses a rig prior: exit 2 (got $rc)" test "$rc" -eq 2
check "and says why" grep -q "paper's plant" "$work/id.err"
check "and writes nothing" test ! -e "$work/id"
# The prior is refused before the log is read: a log that does not exist gets the same answer.
"$ehsctl" identify "$work/no_such_log.csv" --scenario "$root/scenarios/rig_servo_valve.toml" --out "$work/id" \
  >/dev/null 2>"$work/id2.err"; rc=$?
check "identify refuses a rig prior before reading the log: exit 2 (got $rc)" test "$rc" -eq 2
check "and says why, not that the log is missing" grep -q "paper's plant" "$work/id2.err"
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
