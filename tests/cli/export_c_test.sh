#!/usr/bin/env bash
# ehsctl export-c and replay as a user meets them: what they write, and what they refuse (exit 2,
# with the file, the field or the column, and nothing written).
set -uo pipefail
ehsctl="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fails=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fails=$((fails + 1)); fi; }

# What it writes: one double per key, the period first, the scenario's values exactly.
"$ehsctl" export-c --set controller.k_e=2.5 --out "$tmp/p" -q
check "export-c writes both files" '[ -f "$tmp/p/ehs_params.h" ] && [ -f "$tmp/p/ehs_params.c" ]'
check "the law is the paper's" 'grep -q "#define EHS_PARAMS_LAW 0 " "$tmp/p/ehs_params.h"'
check "k_e is the field controller_k_e" 'grep -q "double controller_k_e; /\* controller.k_e: \[1/s\]" "$tmp/p/ehs_params.h"'
check "k_e = 2.5 is written" 'grep -q "^    2.5, /\* controller.k_e \*/" "$tmp/p/ehs_params.c"'
check "the period comes first" '[ "$(grep -m1 "^  double" "$tmp/p/ehs_params.h" | awk "{print \$2}")" = "simulation_sample_time_s;" ]'
n_fields=$(grep -c "^  double" "$tmp/p/ehs_params.h")
n_values=$(grep -c "^    .*, /\*" "$tmp/p/ehs_params.c")
check "as many values as fields ($n_values, $n_fields)" '[ "$n_fields" = "$n_values" ] && grep -q "#define EHS_PARAMS_COUNT $n_fields " "$tmp/p/ehs_params.h"'
check "the unset p_s override is NAN" 'grep -q "^    NAN, /\* controller.supply_pressure_pa \*/" "$tmp/p/ehs_params.c"'
check "the infinite weight bound is INFINITY" 'grep -q "^    INFINITY, /\* controller.weight_bound \*/" "$tmp/p/ehs_params.c"'
# The generated C compiles as C99 and its struct is its doubles.
cat > "$tmp/size.c" <<'C'
#include "ehs_params.h"
#include <stdio.h>
int main(void) { printf("%d %g %g\n", (int)(sizeof(ehs_params) == EHS_PARAMS_COUNT * sizeof(double)),
                        ehs_scenario_params.simulation_sample_time_s, ehs_scenario_params.controller_k_e); return 0; }
C
if cc -std=c99 -Wall -Werror -I"$tmp/p" "$tmp/size.c" "$tmp/p/ehs_params.c" -o "$tmp/size" 2>"$tmp/cc.log"; then
  check "the struct holds the scenario's values" '[ "$("$tmp/size")" = "1 0.0001 2.5" ]'
else
  echo "FAIL: the generated C does not compile:"; cat "$tmp/cc.log"; fails=$((fails + 1))
fi

# Refused: an invalid gain, exit 2, no directory left behind.
"$ehsctl" export-c --set controller.k_e=-1 --out "$tmp/bad" >"$tmp/o" 2>"$tmp/e"; rc=$?
check "an invalid gain exits 2 (got $rc)" '[ $rc -eq 2 ]'
check "it names the key" 'grep -q "controller.k_e" "$tmp/e"'
check "and writes nothing" '[ ! -e "$tmp/bad" ]'

# In single precision: the header says so; a law without a float version is refused.
"$ehsctl" export-c --precision single --out "$tmp/ps" -q
check "--precision single sets EHS_PARAMS_SINGLE 1" 'grep -q "#define EHS_PARAMS_SINGLE 1 " "$tmp/ps/ehs_params.h"'
check "double sets it 0" 'grep -q "#define EHS_PARAMS_SINGLE 0 " "$tmp/p/ehs_params.h"'
"$ehsctl" export-c --set controller.type=pid --precision single --out "$tmp/pid" >"$tmp/o" 2>"$tmp/e"; rc=$?
check "pid in single precision exits 2 (got $rc)" '[ $rc -eq 2 ] && grep -q "no single-precision law" "$tmp/e" && [ ! -e "$tmp/pid" ]'
"$ehsctl" run --precision single --out "$tmp/rs" >"$tmp/o" 2>"$tmp/e"; rc=$?
check "run --precision single in continuous mode exits 2 (got $rc)" '[ $rc -eq 2 ] && grep -q "mode sampled" "$tmp/e" && [ ! -e "$tmp/rs" ]'

# replay: the host's law on a sampled run's own trajectory gives that run's u.
"$ehsctl" run --set simulation.mode=sampled --set simulation.duration_s=0.05 --set simulation.output_interval_s=1e-4 \
  --out "$tmp/run" -q
"$ehsctl" replay --sensors "$tmp/run/timeseries.csv" --out "$tmp/u.csv" -q
check "replay writes t,u,fault,w_hat" '[ "$(head -1 "$tmp/u.csv")" = "t,u,fault,w_hat" ]'
# The run's u at row k is the law's update on the sensors of row k (a run without sensor delay or
# noise): the replay reproduces it to the run's printed digits.
python3 - "$tmp/run/timeseries.csv" "$tmp/u.csv" <<'PY' || { echo "FAIL: replay's u is not the run's"; fails=$((fails + 1)); }
import csv, sys
run = list(csv.DictReader(open(sys.argv[1]))); rep = list(csv.DictReader(open(sys.argv[2])))
assert len(run) == len(rep), (len(run), len(rep))
worst = max(abs(float(a["u"]) - float(b["u"])) / max(abs(float(a["u"])), 1e-9) for a, b in zip(run, rep))
assert worst < 1e-9, worst
PY
# Refused: a missing column, a cell that is no number, t that does not increase.
printf 't,y,p_L\n0,0,0\n' >"$tmp/nocol.csv"
"$ehsctl" replay --sensors "$tmp/nocol.csv" --out "$tmp/x.csv" 2>"$tmp/e"; rc=$?
check "a missing column exits 2 (got $rc)" '[ $rc -eq 2 ] && grep -q "no column .y_dot." "$tmp/e" && [ ! -e "$tmp/x.csv" ]'
printf 't,y,y_dot,p_L\n0,0,0,0\n1e-4,abc,0,0\n' >"$tmp/nan.csv"
"$ehsctl" replay --sensors "$tmp/nan.csv" --out "$tmp/x.csv" 2>"$tmp/e"; rc=$?
check "a cell that is no number exits 2 with its line (got $rc)" '[ $rc -eq 2 ] && grep -q "nan.csv:3: column .y.: .abc." "$tmp/e"'
printf 't,y,y_dot,p_L\n0,0,0,0\n0,0,0,0\n' >"$tmp/t.csv"
"$ehsctl" replay --sensors "$tmp/t.csv" --out "$tmp/x.csv" 2>"$tmp/e"; rc=$?
check "t that does not increase exits 2 (got $rc)" '[ $rc -eq 2 ] && grep -q "does not increase" "$tmp/e"'
"$ehsctl" replay --sensors "$tmp/t.csv" --out "$tmp/no/such/u.csv" 2>"$tmp/e"; rc=$?
check "an --out in a missing folder exits 2 (got $rc)" '[ $rc -eq 2 ] && grep -q "does not exist" "$tmp/e"'
# Rows at another rate than T_s: the law would integrate over the wrong period. Refused.
"$ehsctl" run --set simulation.mode=sampled --set simulation.duration_s=0.05 --out "$tmp/run1ms" -q
"$ehsctl" replay --sensors "$tmp/run1ms/timeseries.csv" --out "$tmp/x.csv" 2>"$tmp/e"; rc=$?
check "rows 1 ms apart at T_s = 0.1 ms exit 2 (got $rc)" '[ $rc -eq 2 ] && grep -q "0.001 s apart" "$tmp/e" && grep -q "sample_time_s=0.001" "$tmp/e"'
"$ehsctl" replay --set simulation.sample_time_s=1e-3 --set simulation.dt_s=1e-5 --sensors "$tmp/run1ms/timeseries.csv" \
  --out "$tmp/x.csv" -q; rc=$?
check "and replayed at the log's rate when told (got $rc)" '[ $rc -eq 0 ] && [ -f "$tmp/x.csv" ]'
# What the period asks of the gains, in continuous mode too: the chip runs the law sampled.
"$ehsctl" export-c --set controller.type=adrc --set adrc.observer_bandwidth_rad_s=2e4 --out "$tmp/adrc" 2>"$tmp/e"; rc=$?
check "an observer too fast for T_s exits 2 (got $rc)" '[ $rc -eq 2 ] && grep -q "observer_bandwidth_rad_s" "$tmp/e" && [ ! -e "$tmp/adrc" ]'
# A gain valid in double but not in float.
"$ehsctl" export-c --precision single --set controller.eps_z=1e-50 --out "$tmp/tiny" 2>"$tmp/e"; rc=$?
check "eps_z = 1e-50 in float exits 2 (got $rc)" '[ $rc -eq 2 ] && grep -q "controller.eps_z" "$tmp/e" && grep -q "range of float" "$tmp/e"'
"$ehsctl" export-c --set controller.eps_z=1e-50 --out "$tmp/tiny" -q; rc=$?
check "and is accepted in double (got $rc)" '[ $rc -eq 0 ]'
# A dropped row.
printf 't,y,y_dot,p_L\n0,0,0,0\n1e-4,0,0,0\n3e-4,0,0,0\n4e-4,0,0,0\n5e-4,0,0,0\n' >"$tmp/drop.csv"
"$ehsctl" replay --sensors "$tmp/drop.csv" --out "$tmp/x2.csv" 2>"$tmp/e"; rc=$?
check "a dropped row exits 2 with its row (got $rc)" '[ $rc -eq 2 ] && grep -q "row 3 " "$tmp/e" && [ ! -e "$tmp/x2.csv" ]'
[ $fails -eq 0 ] && echo "export-c and replay: all checks passed"
exit $((fails > 0))
