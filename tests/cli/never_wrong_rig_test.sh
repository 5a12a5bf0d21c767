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
# integrated in bounded time is refused; non-finite noise is refused.
for set in plant.mass_kg=0.005 plant.half_volume_m3=2e-7 plant.bulk_modulus_pa=1e11; do
  "$ehsctl" excite --set $set --out "u_$set.csv" --log "l_$set.csv" -q; rc=$?
  check "excite --set $set: exit 0 (got $rc)" test "$rc" -eq 0
  check "excite --set $set: every logged value is finite" python3 - "l_$set.csv" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 10001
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
