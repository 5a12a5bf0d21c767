#!/usr/bin/env bash
# `mpirun -np N ehsctl montecarlo` (and sweep, tune): the outputs are the single process's, byte
# for byte, for 2 and 3 ranks (an uneven split) on 1 and 2 threads each; a command that runs in
# one process is refused under mpirun; a resumed batch goes on across ranks.
set -u
ehsctl=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/lib.sh"
# OpenMPI keeps allocations past MPI_Finalize that LeakSanitizer reports as leaks of the
# library's; ehsctl's own leaks are checked by every other test.
export ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=0"
mpirun=(mpirun --allow-run-as-root --oversubscribe)
batch=(--set 'uncertainty.mass_kg="uniform 20%"' --set 'uncertainty.supply_pressure_pa="uniform 20%"'
       --set simulation.duration_s=6 --set "metrics.windows_s=[[4,5]]" --runs 23 --seed 8 --no-figures -q)

"$ehsctl" montecarlo "${batch[@]}" --threads 1 --out "$work/one"
for np in 2 3; do
  for k in 1 2; do
    "${mpirun[@]}" -np $np "$ehsctl" montecarlo "${batch[@]}" --threads $k --out "$work/np${np}_k$k"; rc=$?
    check "np $np, $k threads: exit 0 (got $rc)" test "$rc" -eq 0
    check "np $np, $k threads: runs.csv byte-identical to one process" cmp -s "$work/one/runs.csv" "$work/np${np}_k$k/runs.csv"
    check "np $np, $k threads: summary.json equal but for wall time, threads and ranks" \
      cmp -s <(grep -v -e wall_time_s -e '"threads"' -e '"ranks"' "$work/one/summary.json") \
             <(grep -v -e wall_time_s -e '"threads"' -e '"ranks"' "$work/np${np}_k$k/summary.json")
  done
done
check "summary.json names the ranks" grep -q '"ranks": 3' "$work/np3_k2/summary.json"
check "the other ranks write nothing" test "$(ls -A "$work/np3_k1" | sort | tr '\n' ' ')" = ".ehsctl-manifest runs.csv summary.json "

# sweep across ranks: the single process's files.
sweep=(--set simulation.duration_s=6 --set "metrics.windows_s=[[4,5]]" --vary controller.xi=1e-8,1e-6,1e-4 --cases paper -q)
"$ehsctl" sweep "${sweep[@]}" --threads 1 --out "$work/sweep_one"
"${mpirun[@]}" -np 3 "$ehsctl" sweep "${sweep[@]}" --threads 1 --out "$work/sweep_np3"; rc=$?
check "sweep on 3 ranks: exit 0 (got $rc)" test "$rc" -eq 0
check "sweep on 3 ranks: sweep.csv and sweep.md byte-identical" \
  bash -c "cmp -s '$work/sweep_one/sweep.csv' '$work/sweep_np3/sweep.csv' && cmp -s '$work/sweep_one/sweep.md' '$work/sweep_np3/sweep.md'"

# tune across ranks: its searches on the ranks' threads, the single process's files.
tune=(--set simulation.duration_s=3 --set "metrics.windows_s=[[2,3]]" --max-evals 30 --starts 3 --seed 5
      --constraint 'saturation_time_fraction <= 0.5' --no-figures -q)
"$ehsctl" tune "${tune[@]}" --threads 1 --out "$work/tune_one"
for np in 2 3; do
  "${mpirun[@]}" -np $np "$ehsctl" tune "${tune[@]}" --threads 2 --out "$work/tune_np$np"; rc=$?
  check "tune on $np ranks: exit 0 (got $rc)" test "$rc" -eq 0
  check "tune on $np ranks: history.csv and tuned.toml byte-identical" \
    bash -c "cmp -s '$work/tune_one/history.csv' '$work/tune_np$np/history.csv' && cmp -s '$work/tune_one/tuned.toml' '$work/tune_np$np/tuned.toml'"
done
# benchmark across ranks: its cells on the ranks' threads (each cell's tuning on its own
# thread), the single process's table.
bench=("$(cd "$(dirname "$0")/../.." && pwd)/scenarios/benchmark/rig.toml" --laws pid,adrc,cf_backstepping --set simulation.duration_s=1 --max-evals 16
       --robust 2 --held-out 3 --no-figures -q)
"$ehsctl" benchmark "${bench[@]}" --threads 1 --out "$work/bench_one"
"${mpirun[@]}" -np 2 "$ehsctl" benchmark "${bench[@]}" --threads 2 --out "$work/bench_np2"; rc=$?
check "benchmark on 2 ranks: exit 0 (got $rc)" test "$rc" -eq 0
check "benchmark on 2 ranks: table.csv and the tuned scenarios byte-identical" \
  bash -c "cmp -s '$work/bench_one/table.csv' '$work/bench_np2/table.csv' && diff -r -q '$work/bench_one/tuned' '$work/bench_np2/tuned' >/dev/null"
robust=("${tune[@]}" --robust 3 --set 'uncertainty.mass_kg="uniform 20%"' --algorithm isres+sbplx)
"$ehsctl" tune "${robust[@]}" --threads 1 --out "$work/robust_one"
"${mpirun[@]}" -np 2 "$ehsctl" tune "${robust[@]}" --threads 1 --out "$work/robust_np2"
check "robust isres tune on 2 ranks: history.csv byte-identical" cmp -s "$work/robust_one/history.csv" "$work/robust_np2/history.csv"

"${mpirun[@]}" -np 2 "$ehsctl" run -q --out "$work/run" 2>"$work/err"; rc=$?
check "run under mpirun: refused (got $rc)" test "$rc" -ne 0
check "run under mpirun: says which commands run across ranks" grep -q "montecarlo, sweep, tune and benchmark run across MPI ranks" "$work/err"
check "run under mpirun: writes nothing" test ! -e "$work/run"

# Bad input on every rank: one message, exit 2.
"${mpirun[@]}" -np 2 "$ehsctl" montecarlo --runs 4 --out "$work/none" 2>"$work/err"; rc=$?
check "no [uncertainty] under mpirun: fails (got $rc)" test "$rc" -ne 0
check "no [uncertainty] under mpirun: said once" test "$(grep -c 'spreads no parameter' "$work/err")" -eq 1

# A batch started on one process and killed part-way, resumed across ranks. 1200 runs, about
# 3 s on one thread: well past the checkpoints' 0.5 s, so the kill comes before the end.
long=(--set 'uncertainty.mass_kg="uniform 20%"' --set simulation.duration_s=10 --set "metrics.windows_s=[[5,6]]"
      --runs 1200 --seed 3 --no-figures -q)
"$ehsctl" montecarlo "${long[@]}" --out "$work/whole"
"$ehsctl" montecarlo "${long[@]}" --threads 1 --out "$work/resumed" & pid=$!
kill_at_checkpoint $pid "$work/resumed" 10 KILL >/dev/null
check "the batch was killed part-way" test -s "$work/resumed/.ehsctl-partial/checkpoint.json"
"${mpirun[@]}" -np 2 "$ehsctl" montecarlo "${long[@]}" --threads 1 --resume "$work/resumed"; rc=$?
check "resumed across 2 ranks: exit 0 (got $rc)" test "$rc" -eq 0
check "resumed across 2 ranks: runs.csv byte-identical" cmp -s "$work/whole/runs.csv" "$work/resumed/runs.csv"
# Rank 0 takes the directory's lock as one process does: a directory another batch is writing
# is refused with exit 2, said once, and left as it was.
hold_lock "$work/busy"
before=$(tree_state "$work/busy")
"${mpirun[@]}" -np 2 "$ehsctl" montecarlo "${batch[@]}" --out "$work/busy" 2>"$work/err"; rc=$?
check "a locked directory across 2 ranks: exit 2 (got $rc)" test "$rc" -eq 2
check "a locked directory across 2 ranks: named once" test "$(grep -c "another ehsctl (pid $$) is writing $work/busy" "$work/err")" -eq 1
check "a locked directory across 2 ranks: left as it was" test "$(tree_state "$work/busy")" = "$before"
release_lock
finish cli.mpi
