# Shared by the CLI test scripts: `check DESCRIPTION COMMAND...` prints ok/FAIL and records
# a failure in $fail; `finish NAME` reports and exits with it.
fail=0
check() {
  local what=$1; shift
  if "$@"; then echo "ok   - $what"; else echo "FAIL - $what"; fail=1; fi
}
finish() {
  [ "$fail" -eq 0 ] && echo "$1: all checks passed" || echo "$1: some checks failed"
  exit "$fail"
}
