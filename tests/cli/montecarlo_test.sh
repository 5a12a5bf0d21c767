#!/usr/bin/env bash
# `ehsctl montecarlo`: deterministic whatever the threads (byte-identical runs.csv), a row per
# run with its status, statistics that match the rows, and bad input refused with exit 2.
set -u
ehsctl=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/lib.sh"
short=(--set simulation.integrator=dopri5 --set simulation.duration_s=3 --set "metrics.windows_s=[[2,3]]"
       --set 'uncertainty.mass_kg="uniform 20%"' --set 'uncertainty.bulk_modulus_pa="normal 10%"'
       --set 'uncertainty.load_force_n="uniform 20"')

"$ehsctl" montecarlo "${short[@]}" --runs 12 --threads 1 --seed 5 -q --out "$work/k1"; rc=$?
check "montecarlo --threads 1 exits 0 (got $rc)" test "$rc" -eq 0
"$ehsctl" montecarlo "${short[@]}" --runs 12 --threads 2 --seed 5 -q --out "$work/k2"
check "runs.csv is byte-identical on 1 and 2 threads" cmp -s "$work/k1/runs.csv" "$work/k2/runs.csv"
"$ehsctl" montecarlo "${short[@]}" --runs 12 --threads 2 --seed 6 -q --no-figures --out "$work/s6"
check "another seed draws other plants" bash -c "! cmp -s '$work/k1/runs.csv' '$work/s6/runs.csv'"
check "a row per run" test "$(wc -l <"$work/k1/runs.csv")" -eq 13
for f in hist_max_abs_error.png hist_saturation_time.png hist_max_abs_error.svg summary.json; do
  check "writes $f" test -s "$work/k1/$f"
done
python3 - "$work/k1" <<'PY'
import csv, json, sys, statistics
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/runs.csv")))
s = json.load(open(d + "/summary.json"))
assert [int(r["run"]) for r in rows] == list(range(12))
ok = [float(r["max_abs_error_m"]) for r in rows if r["status"] == "ok"]
m = s["metrics"]["max_abs_error_m"]
assert s["failed_runs"] == 12 - len(ok)
assert abs(m["mean"] - statistics.fmean(ok)) < 1e-15 and m["max"] == max(ok), (m, ok)
assert abs(m["std"] - statistics.stdev(ok)) < 1e-12
masses = [float(r["mass_kg"]) for r in rows]
assert all(2.4 <= x <= 3.6 for x in masses) and len(set(masses)) == 12
assert all(float(r["damping_n_s_m"]) == 2200.0 for r in rows)
PY
check "statistics match the rows, parameters within their spreads" test $? -eq 0

# The histograms plot the columns they name: max |e| (the metrics window's: the scenario has
# one, and over the whole run max |e| is the start's error in every run), the saturation time
# and the status, by runs.csv's own header (a parameter added to runs.csv once shifted them
# onto other columns).
python3 - "$work/k1" <<'PY'
import re, sys
d = sys.argv[1]
header = open(d + "/runs.csv").readline().strip().split(",")
gp = open(d + "/histograms.gp").read()
plots = re.findall(r"plot 'runs.csv' skip 1 u \(bin\((1e3|100)\*\$(\d+), [^)]*\)\):\(strcol\((\d+)\)", gp)
assert len(plots) == 4, plots
for scale, col, status in plots:
    want = "window_max_abs_error_m" if scale == "1e3" else "saturation_time_fraction"
    assert header[int(col) - 1] == want, (col, header[int(col) - 1], want)
    assert header[int(status) - 1] == "status", status
for col in re.findall(r"stats 'runs.csv' skip 1 u (\d+)", gp):
    assert header[int(col) - 1] in ("window_max_abs_error_m", "saturation_time_fraction"), col
assert "max |e| in the metrics window [" in gp
print("ok   - the histograms plot window_max_abs_error_m, saturation_time_fraction and status")
PY
check "the histograms plot the columns they name" test $? -eq 0

# The rows of runs 0-5 do not depend on how many runs follow.
"$ehsctl" montecarlo "${short[@]}" --runs 6 --threads 2 --seed 5 -q --no-figures --out "$work/six"
check "run i is the same in a shorter batch" cmp -s <(head -7 "$work/k1/runs.csv") "$work/six/runs.csv"

"$ehsctl" montecarlo --runs 4 -q --out "$work/none" 2>"$work/err"; rc=$?
check "no [uncertainty]: exit 2 (got $rc)" test "$rc" -eq 2
check "no [uncertainty]: says so" grep -q "uncertainty" "$work/err"
"$ehsctl" montecarlo --runs 4 --set 'uncertainty.mass_kg="gauss 5%"' --out "$work/bad" 2>"$work/err"; rc=$?
check "a bad spread: exit 2 naming the key" bash -c "test $rc -eq 2 && grep -q 'uncertainty.mass_kg' '$work/err'"
check "a bad spread: writes nothing" test ! -e "$work/bad"
"$ehsctl" montecarlo --runs 0 --set 'uncertainty.mass_kg="uniform 5%"' --out "$work/zero" 2>"$work/err"; rc=$?
check "--runs 0: exit 2" test "$rc" -eq 2
# A batch killed part-way (SIGKILL, SIGINT) continues with --resume into the outputs of an
# uninterrupted batch; a different batch is refused, saying what differs.
# (long ends with --seed: each command names its seed next.) The batch must last well past the
# checkpoints' 0.5 s, or it may finish before the kill: 2000 runs, about 2.4 s on 2 threads
# (400 runs took 0.5 s at the default tolerance of 1e-6, and one CI run ended before its kill).
# Under the sanitizers this test took 140 s with 2000 runs (30 s in release), and 600 runs
# there last longer than 2000 in release.
runs=2000
if ldd "$ehsctl" 2>/dev/null | grep -q libasan; then runs=600; fi
long=(--set 'uncertainty.mass_kg="uniform 20%"' --set 'uncertainty.supply_pressure_pa="uniform 20%"'
      --set simulation.duration_s=10 --set "metrics.windows_s=[[5,6]]" --runs $runs --no-figures -q --seed)
"$ehsctl" montecarlo "${long[@]}" 9 --out "$work/whole"
# kill_partway SIGNAL DIR: the batch, killed by SIGNAL once 20 rows are checkpointed.
kill_partway() {
  "$ehsctl" montecarlo "${long[@]}" 9 --out "$2" 2>"$work/kill_err" &
  kill_at_checkpoint $! "$2" 20 "$1"
}
rc=$(kill_partway KILL "$work/killed")
check "SIGKILL part-way: killed (got $rc)" test "$rc" -eq 137
check "SIGKILL part-way: the checkpoint is there" test -s "$work/killed/.ehsctl-partial/checkpoint.json"
check "SIGKILL part-way: no runs.csv that looks complete" test ! -e "$work/killed/runs.csv"
"$ehsctl" montecarlo "${long[@]}" 10 --resume "$work/killed" 2>"$work/err"; rc=$?
check "--resume with another seed: exit 2 (got $rc)" test "$rc" -eq 2
check "--resume with another seed: says what differs" grep -q "seed: the checkpoint's batch has 9, this one 10" "$work/err"
"$ehsctl" montecarlo "${long[@]}" 9 --set plant.mass_kg=3.1 --resume "$work/killed" 2>"$work/err"; rc=$?
check "--resume with another scenario: exit 2 (got $rc)" bash -c "test $rc -eq 2 && grep -q 'scenario: the checkpoint' '$work/err'"
"$ehsctl" montecarlo "${long[@]}" 9 --resume "$work/killed"; rc=$?
check "--resume after SIGKILL: exit 0 (got $rc)" test "$rc" -eq 0
check "--resume after SIGKILL: runs.csv byte-identical to the uninterrupted batch" \
  cmp -s "$work/whole/runs.csv" "$work/killed/runs.csv"
check "--resume after SIGKILL: summary.json equal but for the wall time" \
  cmp -s <(grep -v wall_time_s "$work/whole/summary.json") <(grep -v wall_time_s "$work/killed/summary.json")
check "--resume after SIGKILL: the checkpoint is gone" test ! -e "$work/killed/.ehsctl-partial"
rc=$(kill_partway INT "$work/interrupted")
check "SIGINT part-way: exit 130 (got $rc)" test "$rc" -eq 130
check "SIGINT part-way: names the resume command" grep -q -- "--resume $work/interrupted" "$work/kill_err"
check "SIGINT part-way: its lock file goes with it" test ! -e "$work/interrupted/.ehsctl-lock"
"$ehsctl" montecarlo "${long[@]}" 9 --resume "$work/interrupted"
check "--resume after SIGINT: runs.csv byte-identical" cmp -s "$work/whole/runs.csv" "$work/interrupted/runs.csv"
# One batch at a time in a directory: while a resume runs, a second resume and a fresh start
# into it are refused, naming the first, and it ends as an uninterrupted batch does.
rc=$(kill_partway KILL "$work/twice")
check "SIGKILL part-way: the lock file stays, held by nobody" test -e "$work/twice/.ehsctl-lock"
"$ehsctl" montecarlo "${long[@]}" 9 --resume "$work/twice" & first=$!
for _ in $(seq 400); do grep -q "^$first " "$work/twice/.ehsctl-lock" 2>/dev/null && break; sleep 0.01; done
for opt in --resume --out; do
  "$ehsctl" montecarlo "${long[@]}" 9 $opt "$work/twice" 2>"$work/err"; rc=$?
  check "$opt while a resume runs: exit 2 (got $rc)" test "$rc" -eq 2
  check "$opt while a resume runs: names it" grep -q "another ehsctl (pid $first) is writing $work/twice" "$work/err"
done
wait $first; rc=$?
check "the first resume: exit 0 (got $rc)" test "$rc" -eq 0
check "the first resume: runs.csv byte-identical" cmp -s "$work/whole/runs.csv" "$work/twice/runs.csv"
check "the first resume: no lock file left" test ! -e "$work/twice/.ehsctl-lock"
# A checkpoint changed after ehsctl wrote it is refused with exit 2, naming the file and the
# field, and the directory is left as it was (its finished rows with it); the untouched copy
# then resumes to the uninterrupted batch's runs.csv. (One kill, a copy per change.)
rc=$(kill_partway KILL "$work/tampered")
partial=.ehsctl-partial
tamper() {  # tamper WHAT NEEDLE COMMAND...: COMMAND runs in a fresh copy's partial directory
  local what=$1 needle=$2; shift 2
  rm -rf "$work/t" && cp -a "$work/tampered" "$work/t" && (cd "$work/t/$partial" && "$@")
  local before; before=$(tree_state "$work/t")
  "$ehsctl" montecarlo "${long[@]}" 9 --resume "$work/t" 2>"$work/err"; rc=$?
  check "$what: exit 2 (got $rc)" test "$rc" -eq 2
  check "$what: says '$needle'" grep -qF -- "$needle" "$work/err"
  check "$what: leaves the directory as it was" test "$(tree_state "$work/t")" = "$before"
}
tamper "a finished row edited in place" "runs.csv: its first" \
  sed -i '3s/,ok,/,ko,/' runs.csv
check "a finished row edited in place: says the rows were changed" grep -q "the rows were changed after ehsctl wrote them" "$work/err"
tamper '"version": 3' '"version" is 3; expected 2' sed -i 's/"version": 2/"version": 3/' checkpoint.json
tamper "checkpoint.json a directory" "checkpoint.json is a directory, not the checkpoint ehsctl wrote" \
  bash -c 'rm checkpoint.json && mkdir checkpoint.json'
tamper "truncated checkpoint.json" "checkpoint.json is not a checkpoint ehsctl wrote: it does not read as JSON" \
  truncate -s 40 checkpoint.json
tamper "runs.csv shorter than it claims" "fewer than the" truncate -s 2000 runs.csv
tamper "runs.csv a symbolic link" "runs.csv is a symbolic link, not the rows file ehsctl wrote" \
  bash -c 'mv runs.csv ../../elsewhere.csv && ln -s ../../elsewhere.csv runs.csv'
tamper "runs.csv a directory" "runs.csv is a directory, not the rows file ehsctl wrote" \
  bash -c 'rm runs.csv && mkdir runs.csv'
# Permissions, as a user other than root (root may write anywhere): a directory that user
# cannot write is refused with exit 2 and left as it was, fresh or resumed; once it can, the
# resume goes on.
as_nobody=(setpriv --reuid=65534 --regid=65534 --clear-groups)
chmod a+rx "$work"
if "${as_nobody[@]}" "$ehsctl" --version >/dev/null 2>&1; then
  cp -a "$work/tampered" "$work/ro"
  perm() {  # perm WHAT NEEDLE ARGS...: the batch with ARGS, as nobody, on root's $work/ro
    local what=$1 needle=$2; shift 2
    local before; before=$(tree_state "$work/ro")
    "${as_nobody[@]}" "$ehsctl" montecarlo "${long[@]}" 9 "$@" 2>"$work/err"; rc=$?
    check "$what: exit 2 (got $rc)" test "$rc" -eq 2
    check "$what: says '$needle'" grep -qF -- "$needle" "$work/err"
    check "$what: leaves the directory as it was" test "$(tree_state "$work/ro")" = "$before"
  }
  perm "--out a directory nobody may write" "--out $work/ro: cannot write in it: Permission denied" --out "$work/ro"
  perm "--out below it" "--out $work/ro/sub: cannot create $work/ro/sub: Permission denied" --out "$work/ro/sub"
  perm "--resume of it" "--resume $work/ro: cannot write in it: Permission denied" --resume "$work/ro"
  chown 65534 "$work/ro"
  perm "--resume, the partial directory not writable" "cannot write in $work/ro/$partial: Permission denied" \
    --resume "$work/ro"
  chown 65534 "$work/ro/$partial"
  perm "--resume, runs.csv not writable" "cannot open $work/ro/$partial/runs.csv to go on writing it: Permission denied" \
    --resume "$work/ro"
  chown -R 65534 "$work/ro"
  "${as_nobody[@]}" "$ehsctl" montecarlo "${long[@]}" 9 --resume "$work/ro"; rc=$?
  check "--resume once nobody may write it: exit 0 (got $rc), runs.csv byte-identical" \
    bash -c "test $rc -eq 0 && cmp -s '$work/whole/runs.csv' '$work/ro/runs.csv'"
else
  echo "skip - permissions: setpriv cannot run $ehsctl as another user here"
fi
"$ehsctl" montecarlo "${long[@]}" 9 --resume "$work/tampered"; rc=$?
check "the untouched checkpoint resumes: exit 0 (got $rc)" test "$rc" -eq 0
check "the untouched checkpoint resumes: runs.csv byte-identical" cmp -s "$work/whole/runs.csv" "$work/tampered/runs.csv"
"$ehsctl" montecarlo "${long[@]}" 9 --resume "$work/nothing_here" 2>"$work/err"; rc=$?
check "--resume without a checkpoint: exit 2 (got $rc)" bash -c "test $rc -eq 2 && grep -q 'no checkpoint' '$work/err'"
"$ehsctl" montecarlo "${long[@]}" 9 --out "$work/a" --resume "$work/b" 2>"$work/err"; rc=$?
check "--out and --resume apart: exit 2 (got $rc)" test "$rc" -eq 2

# A refused batch leaves nothing behind: no directory created, no file changed.
# An empty --resume was taken for none: a fresh batch into results/montecarlo.
mkdir "$work/cwd"; ehsctl_abs=$(realpath "$(command -v "$ehsctl")")
for opt in --resume --out; do
  (cd "$work/cwd" && "$ehsctl_abs" montecarlo "${long[@]}" 9 $opt '' 2>"$work/err"); rc=$?
  check "$opt '': exit 2 (got $rc)" test "$rc" -eq 2
  check "$opt '': says so" grep -q -- "$opt: must name a directory, got an empty string" "$work/err"
  check "$opt '': writes nothing" test -z "$(ls -A "$work/cwd")"
done
"$ehsctl" montecarlo "${long[@]}" 9 --resume "$work/nx/deep/x" 2>"$work/err"; rc=$?
check "--resume of a missing directory: exit 2 (got $rc)" test "$rc" -eq 2
check "--resume of a missing directory: says so" grep -q "resume $work/nx/deep/x: no such directory" "$work/err"
check "--resume of a missing directory: creates nothing" test ! -e "$work/nx"
echo mine >"$work/file"
for opt in --out --resume; do
  "$ehsctl" montecarlo "${long[@]}" 9 $opt "$work/file" 2>"$work/err"; rc=$?
  check "$opt a file: exit 2 (got $rc)" test "$rc" -eq 2
  check "$opt a file: says so" grep -q -- "$opt $work/file: it is a file, not a directory" "$work/err"
  check "$opt a file: leaves it as it was" test "$(cat "$work/file")" = mine
done
"$ehsctl" montecarlo "${long[@]}" 9 --out "$work/file/sub" 2>"$work/err"; rc=$?
check "--out below a file: exit 2 naming it (got $rc)" \
  bash -c "test $rc -eq 2 && grep -q 'cannot create $work/file/sub' '$work/err' && test -f '$work/file'"
before=$(tree_state "$work/whole")
"$ehsctl" montecarlo "${long[@]}" 9 --resume "$work/whole" 2>"$work/err"; rc=$?
check "--resume of a finished batch: exit 2 (got $rc)" test "$rc" -eq 2
check "--resume of a finished batch: says so" grep -q "the batch in it has finished ($work/whole/runs.csv is its output)" "$work/err"
check "--resume of a finished batch: leaves its outputs as they were" test "$(tree_state "$work/whole")" = "$before"
# A batch that cannot write its first checkpoint (no file may grow, as on a full disk): exit 1,
# and the directories it created are removed. (The message goes through a pipe: the limit
# would stop it reaching a file too.)
(ulimit -f 0; trap '' XFSZ; exec "$ehsctl" montecarlo "${long[@]}" 9 --out "$work/full/deep" 2>&1) | cat >"$work/err"
rc=${PIPESTATUS[0]}
check "no room for the checkpoint: exit 1 (got $rc)" test "$rc" -eq 1
check "no room for the checkpoint: says which file" grep -q "cannot write $work/full/deep/.ehsctl-partial/runs.csv" "$work/err"
check "no room for the checkpoint: leaves no directory" test ! -e "$work/full"
finish montecarlo
