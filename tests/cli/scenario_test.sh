#!/usr/bin/env bash
# Scenario files as a user writes them.
#  - scenarios/*.toml pass `ehsctl check`, and scenarios/paper.toml gives exactly the built-in
#    run (byte-identical timeseries.csv).
#  - Every file in tests/data/bad_scenarios/ is refused by `check` and by `run`: exit 2, a
#    message naming the file and the key of its "# expect: KEY" line, no crash, no hang, and
#    no output file left behind.
set -u
ehsctl=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/lib.sh"

for f in "$root"/scenarios/*.toml; do
  timeout 20 "$ehsctl" check "$f" >"$work/check.out" 2>&1; rc=$?
  check "check $(basename "$f"): exit 0 (got $rc)" test "$rc" -eq 0
done

"$ehsctl" run -q --out "$work/builtin" && "$ehsctl" run -q "$root/scenarios/paper.toml" --out "$work/file"
check "paper.toml gives the built-in run, byte for byte" cmp -s "$work/builtin/timeseries.csv" "$work/file/timeseries.csv"

"$ehsctl" check "$root/scenarios/paper.toml" --set plant.mass_kg=4.5 >"$work/resolved.toml"; rc=$?
check "check --set prints the override" grep -q "^mass_kg = 4.5 " "$work/resolved.toml"
"$ehsctl" check "$work/resolved.toml" >/dev/null 2>&1; rc=$?
check "check's output is itself a valid scenario (exit $rc)" test "$rc" -eq 0

for f in "$root"/tests/data/bad_scenarios/*; do
  name=$(basename "$f")
  expect=$(sed -n '1s/^# expect: //p' "$f" 2>/dev/null | tr -d '\r')
  for cmd in check run; do
    out="$work/out_${name}_$cmd"
    if [ "$cmd" = run ]; then
      timeout 20 "$ehsctl" run "$f" --out "$out" >"$work/b.out" 2>"$work/b.err"; rc=$?
    else
      timeout 20 "$ehsctl" check "$f" >"$work/b.out" 2>"$work/b.err"; rc=$?
    fi
    check "$cmd $name: exit 2 (got $rc)" test "$rc" -eq 2
    check "$cmd $name: names the file" grep -qF -- "$name" "$work/b.err"
    [ -n "$expect" ] && check "$cmd $name: names '$expect'" grep -qF -- "$expect" "$work/b.err"
    check "$cmd $name: prints nothing on stdout" test ! -s "$work/b.out"
    check "$cmd $name: leaves no output" test ! -e "$out"
  done
done

"$ehsctl" check --keys >"$work/keys.md"
sed -n '/^| key | unit/,$p' "$root/docs/scenarios.md" >"$work/doc_keys.md"
check "docs/scenarios.md lists every key as ehsctl check --keys does" cmp -s "$work/keys.md" "$work/doc_keys.md"

# Several problems in one file are all reported, in file order.
printf '[plant]\nmass_kg = -1\n[controller]\nk_e = 0\n[simulation]\nmode = "discrete"\n' >"$work/three.toml"
"$ehsctl" check "$work/three.toml" 2>"$work/b.err" >/dev/null
check "three problems are reported at once" test "$(grep -c 'three.toml:' "$work/b.err")" -eq 3

# Defaults that fit any scenario: the [22, 23] s window is the paper's reference's only. A step
# reference over 6 s, written with no [metrics], runs (exit 0) with no window, and its
# step-response metrics agree with an independent computation from timeseries.csv.
printf '[controller]\ntype = "pid"\n[reference]\ntype = "step"\nwaypoints_m = [0.01, 0.03, 0.02]\ndwell_s = 2.0\n[initial_state]\ny_m = 0.01\n[simulation]\nduration_s = 6.0\n' \
  >"$work/steps.toml"
"$ehsctl" run "$work/steps.toml" --out "$work/steps" -q; rc=$?
check "a 6 s step scenario without [metrics] runs (exit $rc)" test "$rc" -eq 0
check "its step metrics agree with the CSV's, computed here" python3 - "$work/steps" <<'PY'
import csv, json, math, sys
d = sys.argv[1]
case = json.load(open(d + "/summary.json"))["cases"][0]
m = case["metrics"]
assert m["windows"] == [], m["windows"]
t, y = [], []
for r in csv.DictReader(open(d + "/timeseries.csv")):
    t.append(float(r["t"])); y.append(float(r["y"]))
# Moves: 10 -> 30 mm at 2 s, 30 -> 20 mm at 4 s (the steps, before their prefilter).
moves = [(2.0, 0.01, 0.03, 4.0), (4.0, 0.03, 0.02, math.inf)]
assert len(m["moves"]) == 2
for (t0, a, b, t1), got in zip(moves, m["moves"]):
    idx = [i for i in range(len(t)) if t0 <= t[i] < t1]
    p = lambda i: (y[i] - a) / (b - a)
    def first(level):  # first sample at or past the level, interpolated from the one before
        for i in idx:
            if p(i) >= level:
                return t[i - 1] + (level - p(i - 1)) / (p(i) - p(i - 1)) * (t[i] - t[i - 1])
    rise = first(0.9) - first(0.1)
    over = 100 * max(0.0, max(p(i) for i in idx) - 1)
    outside = [i for i in idx if abs(p(i) - 1) > 0.02]
    last = outside[-1]  # the band is entered between it and the next sample
    g0, g1 = abs(p(last) - 1) - 0.02, abs(p(last + 1) - 1) - 0.02
    settle = t[last] + g0 / (g0 - g1) * (t[last + 1] - t[last]) - t0
    ess = b - y[idx[-1]]
    for k, want in [("rise_time_s", rise), ("overshoot_percent", over), ("settling_time_s", settle),
                    ("steady_state_error_m", ess)]:
        assert abs(got[k] - want) <= 1e-9 * max(1.0, abs(want)), (k, got[k], want)
    assert got["t_start_s"] == t0 and got["from_m"] == a and got["to_m"] == b
PY
# The paper's scenario cut to 6 s ends before its window: no window instead of an exit 2.
"$ehsctl" run --set simulation.duration_s=6 --out "$work/short" -q; rc=$?
check "the paper's scenario over 6 s runs (exit $rc), with no window" bash -c \
  "test $rc -eq 0 && python3 -c \"import json; assert json.load(open('$work/short/summary.json'))['cases'][0]['metrics']['windows'] == []\""
# A window written by the user is theirs: outside the horizon, it is refused, naming it.
"$ehsctl" run --set simulation.duration_s=6 --set 'metrics.windows_s=[[22, 23]]' --out "$work/short2" -q 2>"$work/b.err"; rc=$?
check "a window the user set past the horizon: exit 2 naming it (got $rc)" \
  bash -c "test $rc -eq 2 && grep -q 'metrics.windows_s' '$work/b.err' && ! grep -q 'the default value' '$work/b.err'"

finish scenario
