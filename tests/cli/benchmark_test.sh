#!/usr/bin/env bash
# `ehsctl benchmark` as a user runs it: every malformed request refused with exit 2 and nothing
# written; a small benchmark end to end, whose table agrees with runs of its own tuned scenarios
# (the held-out plants are Monte Carlo runs robust..robust+held_out-1 of the same seed), the
# same on one and two threads, and resumed after a kill to the same table.
set -u
ehsctl=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/lib.sh"
cd "$root" || exit 1
task=scenarios/benchmark/rig.toml
small=(--set simulation.duration_s=1 --max-evals 12 --robust 2 --held-out 3 --no-figures -q)

# refused NAME PATTERN ARGS...: exit 2, stderr matches PATTERN, no output directory.
refused() {
  local what=$1 pattern=$2; shift 2
  local out="$work/refused"
  rm -rf "$out"
  "$ehsctl" benchmark "$@" --out "$out" -q 2>"$work/err"; local rc=$?
  check "$what: exit 2 (got $rc)" test "$rc" -eq 2
  check "$what: says '$pattern'" grep -q -- "$pattern" "$work/err"
  check "$what: writes nothing" test ! -e "$out"
  [ "$rc" -eq 2 ] && grep -q -- "$pattern" "$work/err" || cat "$work/err"
}
mkdir -p "$work/empty"
refused "an unknown law" '--laws pid,pdi: controller "pdi": must be one of' "$task" --laws pid,pdi
refused "a law named twice" "--laws pid: is named twice" "$task" --laws pid,pid
refused "a task without [uncertainty]" "spreads no parameter" scenarios/paper.toml --laws pid
refused "a task named twice" "a second task named rig" "$task" "$task" --laws pid
refused "a missing task file" "no/such.toml" no/such.toml --laws pid
refused "a directory without tasks" "holds no task" "$work/empty" --laws pid
refused "no held-out plants" "--held-out 0: must be between 1" "$task" --laws pid --held-out 0
refused "no tuning plants" "--robust 0: must be at least 1" "$task" --laws pid --robust 0
refused "too small a budget" "--max-evals 3: with" "$task" --laws pid --max-evals 3
refused "a bad key of every task" "plant.mass_kg = -1" "$task" --laws pid --set plant.mass_kg=-1
refused "a bad seed" "--seed -1" "$task" --laws pid --seed -1

# A small benchmark: two laws on one task.
"$ehsctl" benchmark "$task" --laws pid,adrc "${small[@]}" --threads 2 --out "$work/b2" 2>"$work/err"
rc=$?
check "small benchmark: exit 0 (got $rc)" test "$rc" -eq 0
[ "$rc" -eq 0 ] || cat "$work/err"
for f in table.md table.csv summary.json tuned/rig/pid.toml tuned/rig/adrc.toml; do
  check "small benchmark: wrote $f" test -s "$work/b2/$f"
done
check "small benchmark: no partial directory left" test ! -e "$work/b2/.ehsctl-partial"
check "small benchmark: table.csv has a row per cell" test "$(($(wc -l <"$work/b2/table.csv") - 1))" -eq 2

# The table read against runs of its tuned scenarios: the held-out plants of cell (rig, pid)
# are runs 2, 3, 4 of `ehsctl montecarlo --seed 1` on tuned/rig/pid.toml.
"$ehsctl" montecarlo "$work/b2/tuned/rig/pid.toml" --runs 5 --seed 1 --threads 1 --no-figures -q \
  --out "$work/mc" 2>"$work/err"
check "the tuned scenario runs under montecarlo" test -s "$work/mc/runs.csv"
python3 - "$work/b2/table.csv" "$work/mc/runs.csv" <<'EOF'
import csv, sys
cell = next(r for r in csv.DictReader(open(sys.argv[1])) if r["law"] == "pid")
runs = list(csv.DictReader(open(sys.argv[2])))
rms = [float(r["rms_error_m"]) for r in runs[2:5]]
mean = sum(rms) / 3
table = float(cell["rms_mean_m"])
ok = abs(mean - table) <= 1e-12 * abs(table)
print(("ok   - " if ok else "FAIL - ") + f"held-out mean RMS {table} = montecarlo runs 2-4's {mean}")
worst = max(float(r["max_abs_error_m"]) for r in runs[2:5])
ok2 = abs(worst - float(cell["max_abs_error_m"])) <= 1e-12 * worst
print(("ok   - " if ok2 else "FAIL - ") + f"held-out max |e| {cell['max_abs_error_m']} = montecarlo's {worst}")
sys.exit(0 if ok and ok2 else 1)
EOF
[ $? -eq 0 ] || fail=1

# The same cells on one thread.
"$ehsctl" benchmark "$task" --laws pid,adrc "${small[@]}" --threads 1 --out "$work/b1" 2>"$work/err"
check "one thread gives the same table.csv" cmp -s "$work/b1/table.csv" "$work/b2/table.csv"
check "one thread gives the same tuned scenarios" cmp -s "$work/b1/tuned/rig/adrc.toml" "$work/b2/tuned/rig/adrc.toml"

# Killed after its first cells, resumed: the same table as an uninterrupted benchmark.
four=(--laws pid,adrc,robust_nn_backstepping,cf_backstepping --set simulation.duration_s=2 --max-evals 16 --robust 2
      --held-out 3 --no-figures -q --threads 1)
"$ehsctl" benchmark "$task" "${four[@]}" --out "$work/full" 2>"$work/err"
rc=$("$ehsctl" benchmark "$task" "${four[@]}" --out "$work/killed" 2>"$work/err" &
     kill_at_checkpoint $! "$work/killed" 1 KILL)
check "the benchmark was killed part-way (got $rc)" test "$rc" -eq 137
check "a checkpoint was left" test -s "$work/killed/.ehsctl-partial/checkpoint.json"
"$ehsctl" benchmark "$task" "${four[@]}" --resume "$work/killed" 2>"$work/err"
rc=$?
check "the resumed benchmark ends (exit $rc)" test "$rc" -eq 0
check "the resumed table.csv equals the uninterrupted one" cmp -s "$work/killed/table.csv" "$work/full/table.csv"
"$ehsctl" benchmark "$task" --laws pid "${small[@]}" --resume "$work/killed" 2>"$work/err"
check "a resume of a finished benchmark is refused" grep -q "no checkpoint" "$work/err"

finish benchmark
