#!/usr/bin/env bash
# The program as a user runs it: `ehsctl run` writes its two files and a table; bad input
# exits 2 with a message naming the problem and writes nothing.
set -u
ehsctl=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/lib.sh"

"$ehsctl" --help >"$work/help" 2>&1
check "--help exits 0 and names run" grep -q "run" "$work/help"
"$ehsctl" run --help >"$work/runhelp" 2>&1
check "run --help documents --no-nn and --out" grep -q -- "--no-nn" "$work/runhelp"

"$ehsctl" run --out "$work/nn" >"$work/stdout" 2>"$work/stderr"; rc=$?
check "run exits 0" test "$rc" -eq 0
check "run writes timeseries.csv" test -s "$work/nn/timeseries.csv"
check "run writes summary.json" test -s "$work/nn/summary.json"
check "timeseries has 40001 rows + header" test "$(wc -l <"$work/nn/timeseries.csv")" -eq 40002
check "table shows the paper window" grep -q "max |e| over \[22, 23\] s" "$work/stdout"
check "no temporary files left" test "$(ls -A "$work/nn" | grep -vx .ehsctl-manifest | wc -l)" -eq 2

# The default integrator is "auto", and summary.json names the one that ran (ros34pw2 for the
# paper's law on the paper's plant; docs/performance.md).
check "the default run's case names the integrator that ran" python3 -c '
import json, sys
c = json.load(open(sys.argv[1]))["cases"][0]
sys.exit(not (c["integrator"] == "ros34pw2" and c["scenario"]["simulation"]["integrator"] == "auto"))' "$work/nn/summary.json"
check "the table's first line says so" grep -q "continuous mode, ros34pw2 (auto)" "$work/stdout"
# --columns: only those columns, in that order, each equal to the full file's; a bad list is
# refused with exit 2 before anything is written.
"$ehsctl" run -q --columns e,t,u_sat --out "$work/cols" >/dev/null 2>&1; rc=$?
check "run --columns exits 0" test "$rc" -eq 0
check "run --columns writes that header" test "$(head -1 "$work/cols/timeseries.csv")" = "e,t,u_sat"
check "run --columns writes the full file's values" cmp -s "$work/cols/timeseries.csv" \
  <(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; print "e,t,u_sat"; next }
             { print $c["e"] "," $c["t"] "," $c["u_sat"] }' "$work/nn/timeseries.csv")
for bad in "t,bogus" "t,,y" "y,y" "x_v"; do
  "$ehsctl" run -q --columns "$bad" --out "$work/badcols" >/dev/null 2>"$work/badcols.err"; rc=$?
  check "run --columns $bad exits 2" test "$rc" -eq 2
  check "run --columns $bad writes nothing" test ! -e "$work/badcols"
  check "run --columns $bad says what is allowed" grep -qF -- "--columns '$bad': " "$work/badcols.err"
done
"$ehsctl" run --no-nn -q --out "$work/nonn" >"$work/stdout" 2>&1; rc=$?
check "run --no-nn -q exits 0 and prints nothing" test "$rc" -eq 0 -a ! -s "$work/stdout"
check "run --no-nn records nn_enabled = false" grep -q '"nn_enabled": false' "$work/nonn/summary.json"

# Every integrator the schema offers (the registry's, with auto) is a choice of --integrator,
# whose refusal lists exactly those, and each runs the paper scenario briefly and is reported.
schema_integrators=$("$ehsctl" check --keys | python3 -c '
import re, sys
row = next(l for l in sys.stdin if l.startswith("| `simulation.integrator`"))
print(" ".join(re.findall(r"`\"([^\"]+)\"`", row.split("|")[4])))')
check "the schema offers auto and the methods" test "${schema_integrators%% *}" = auto
"$ehsctl" run --integrator nope -q --out "$work/nope" >/dev/null 2>"$work/nope.err"
cli_integrators=$(python3 -c '
import re, sys
text = open(sys.argv[1]).read()
print(" ".join(re.split(r"[, ]+", re.search(r"\{([^}]*)\}", text).group(1).strip())))' "$work/nope.err")
check "--integrator offers the schema's integrators ($schema_integrators)" test "$cli_integrators" = "$schema_integrators"
for i in $schema_integrators; do
  "$ehsctl" run --integrator "$i" --set simulation.duration_s=0.05 -q --out "$work/integ_$i" >/dev/null 2>&1; rc=$?
  check "run --integrator $i runs the paper scenario briefly" test "$rc" -eq 0
  check "run --integrator $i says what ran" python3 -c '
import json, sys
c = json.load(open(sys.argv[1]))["cases"][0]
sys.exit(not (c["scenario"]["simulation"]["integrator"] == sys.argv[2] and c["integrator"] in sys.argv[3].split()[1:]))' \
    "$work/integ_$i/summary.json" "$i" "$schema_integrators"
done
"$ehsctl" run --integrator dopri5 -q --out "$work/dp" >/dev/null 2>&1; rc=$?
check "run --integrator dopri5 exits 0" test "$rc" -eq 0
check "run --integrator dopri5 records the integrator" grep -q '"integrator": "dopri5"' "$work/dp/summary.json"
check "run --integrator dopri5 writes the same 40001 output rows" test "$(wc -l <"$work/dp/timeseries.csv")" -eq 40002
"$ehsctl" run --integrator bs3 -q --out "$work/bs3" >/dev/null 2>&1; rc=$?
check "run --integrator bs3 exits 0" test "$rc" -eq 0
check "run --integrator bs3 records the integrator" grep -q '"integrator": "bs3"' "$work/bs3/summary.json"
check "run --integrator bs3 writes the same output times" cmp -s <(cut -d, -f1 "$work/dp/timeseries.csv") <(cut -d, -f1 "$work/bs3/timeseries.csv")
"$ehsctl" run --integrator ros34pw2 -q --out "$work/ros" >/dev/null 2>&1; rc=$?
check "run --integrator ros34pw2 exits 0" test "$rc" -eq 0
check "run --integrator ros34pw2 records the integrator" grep -q '"integrator": "ros34pw2"' "$work/ros/summary.json"
check "run --integrator ros34pw2 writes the same output times" cmp -s <(cut -d, -f1 "$work/dp/timeseries.csv") <(cut -d, -f1 "$work/ros/timeseries.csv")
# --integrator belongs to every command that takes a scenario, not to run alone.
"$ehsctl" check --integrator dopri5 >"$work/check.out" 2>&1; rc=$?
check "check --integrator dopri5 exits 0" test "$rc" -eq 0
check "check --integrator dopri5 resolves it" grep -q 'integrator = "dopri5"' "$work/check.out"
"$ehsctl" montecarlo --runs 1 --integrator rk5 -q --out "$work/mc_bad" >/dev/null 2>"$work/mc.err"; rc=$?
check "montecarlo --integrator rk5: exit 2 (got $rc)" test "$rc" -eq 2
check "montecarlo --integrator rk5: message names it" grep -q -- "--integrator" "$work/mc.err"
check "montecarlo --integrator rk5: writes no output" test ! -e "$work/mc_bad/runs.csv"

expect_bad() {  # expect_bad DESCRIPTION PATTERN ARGS...
  local what=$1 pattern=$2; shift 2
  local out="$work/bad_$RANDOM"
  "$ehsctl" run --out "$out" "$@" >"$work/b.out" 2>"$work/b.err"; local rc=$?
  check "$what: exit 2 (got $rc)" test "$rc" -eq 2
  check "$what: message names '$pattern'" grep -q -- "$pattern" "$work/b.err"
  check "$what: writes no output" test ! -e "$out/timeseries.csv" -a ! -e "$out/summary.json"
}
expect_bad "negative dt" "--dt -1: simulation.dt_s = -1" --dt -1
expect_bad "dt longer than the output interval" "simulation.output_interval_s" --dt 1e-2
expect_bad "dt that does not divide the horizon" "simulation.duration_s" --dt 3e-5
expect_bad "non-numeric dt" "dt" --dt abc
expect_bad "T_s not a multiple of dt" "simulation.sample_time_s" --mode sampled --sample-time 2.5e-5
expect_bad "unknown mode" "mode" --mode discrete
expect_bad "unknown integrator" "integrator" --integrator euler
expect_bad "unknown option" "--frobnicate" --frobnicate

"$ehsctl" run --integrator rk4 --dt 1e-3 --out "$work/div" >/dev/null 2>"$work/div.err"; rc=$?
check "a diverging run (rk4, dt = 1 ms) exits 3 (got $rc)" test "$rc" -eq 3
check "a diverging run says when" grep -q "diverged at t = " "$work/div.err"
check "a diverging run is marked in summary.json" grep -q '"status": "diverged"' "$work/div/summary.json"

"$ehsctl" run --out "" >/dev/null 2>"$work/b.err"; rc=$?
check "empty --out: exit 2 (got $rc)" test "$rc" -eq 2
check "empty --out: message names --out" grep -q -- "--out must name a directory" "$work/b.err"

"$ehsctl" bogus >/dev/null 2>"$work/b.err"; rc=$?
check "unknown subcommand: exit 2 (got $rc)" test "$rc" -eq 2
check "unknown subcommand: message names it" grep -q "unknown subcommand 'bogus'" "$work/b.err"

touch "$work/not_a_dir"
"$ehsctl" run --out "$work/not_a_dir" >/dev/null 2>"$work/b.err"; rc=$?
check "output path that is a file: exit 2" test "$rc" -eq 2
check "output path that is a file: message names it" grep -q "not_a_dir" "$work/b.err"

# run --plot: the quick look beside the CSV; refused (exit 2, nothing written) when the CSV
# would lack a column it draws. reproduce on a short scenario still draws its seven figures.
if command -v gnuplot >/dev/null; then
  "$ehsctl" run --set simulation.duration_s=4 --plot --out "$work/plot" -q; rc=$?
  check "run --plot exits 0 (got $rc)" test "$rc" -eq 0
  check "run --plot: a complete run.png and run.svg" python3 - "$work/plot" <<'PY'
import sys
d = sys.argv[1]
png = open(d + "/run.png", "rb").read()
assert png[:8] == b"\x89PNG\r\n\x1a\n" and b"IEND" in png[-16:], "run.png cut short"
assert open(d + "/run.svg").read().rstrip().endswith("</svg>"), "run.svg cut short"
PY
  "$ehsctl" run --plot --columns t,y,e --out "$work/plot_bad" -q 2>"$work/b.err"; rc=$?
  check "run --plot --columns t,y,e: exit 2 (got $rc)" test "$rc" -eq 2
  check "and names the missing column" grep -q "has no 'y_d'" "$work/b.err"
  check "and writes nothing" test ! -e "$work/plot_bad"
  "$ehsctl" reproduce --set simulation.duration_s=6 --out "$work/short_reproduce" -q; rc=$?
  check "reproduce over 6 s: exit 0 (got $rc) and Figure 6" bash -c "test $rc -eq 0 && test -s '$work/short_reproduce/fig6.png'"
fi

# A valid scenario a rig cannot have is still named: a spool limit given in mm as metres (exit 0,
# a warning with the key and the plausible range), and a reference faster than the valve gives
# (the paper's own: 15.39 mm/s asked, 14.16 mm/s steadily given; Plausibility.* checks it).
"$ehsctl" check --set valve.spool_upper_m=7.9 >/dev/null 2>"$work/plaus.err"; rc=$?
check "check of a 7.9 m spool limit still exits 0 (got $rc)" test "$rc" -eq 0
check "and warns of it, naming the key and the range" grep -q "warning: valve.spool_upper_m = 7.9 m is outside \[1e-05, 0.02\] m" "$work/plaus.err"
"$ehsctl" run --set simulation.duration_s=3 --set 'metrics.windows_s=[[2,3]]' --out "$work/plaus_run" >/dev/null 2>"$work/plaus_run.err"
check "run says the paper's reference asks for more speed than its valve gives" \
  grep -q "warning: the reference asks for more speed than the valve gives.*0.01416 m/s" "$work/plaus_run.err"
"$ehsctl" run -q --set simulation.duration_s=3 --set 'metrics.windows_s=[[2,3]]' --out "$work/plaus_q" 2>"$work/plaus_q.err"
check "run -q prints no warning" test ! -s "$work/plaus_q.err"

finish cli
