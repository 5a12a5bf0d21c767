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
# kill_at_checkpoint PID DIR ROWS SIGNAL: waits until DIR's batch checkpoint counts ROWS rows
# (or the process ends), sends SIGNAL, and echoes the process's exit status.
kill_at_checkpoint() {
  local pid=$1 dir=$2 want=$3 sig=$4 rows=0
  for _ in $(seq 600); do
    # checkpoint.json is replaced atomically, so a read sees a whole one; sed, not a Python
    # start-up per poll, so that the poll is quick beside a batch's checkpoints (0.5 s apart).
    rows=$(sed -n 's/^ *"rows": *\([0-9][0-9]*\).*/\1/p' "$dir/.ehsctl-partial/checkpoint.json" 2>/dev/null)
    [ "${rows:-0}" -ge "$want" ] && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.05
  done
  kill "-$sig" "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  echo $?
}
# tree_state DIR: every path under DIR with its type and each file's checksum, to compare a
# directory before and after a command that must leave it as it was.
tree_state() {
  (cd "$1" && find . -printf '%y %p\n' | LC_ALL=C sort && find . -type f -exec sha256sum {} + | LC_ALL=C sort -k2)
}
# hold_lock DIR: this shell takes DIR's batch lock as a running ehsctl batch holds it (flock on
# DIR/.ehsctl-lock, which names the holder's pid), until release_lock.
hold_lock() {
  mkdir -p "$1"
  exec {lock_fd}>>"$1/.ehsctl-lock"
  flock -n "$lock_fd" || return 1
  echo "$$ $(hostname)" >"$1/.ehsctl-lock"
}
release_lock() { exec {lock_fd}>&-; }
