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

finish scenario
