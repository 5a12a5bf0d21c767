#!/usr/bin/env bash
# A scenario's controller on an emulated chip, against the host's: exports the parameters
# (ehsctl export-c), replays the sensor trajectory on the host (ehsctl replay), cross-builds the
# chip's test program for the law, runs it under QEMU, and compares the two u sequences
# (embedded/report.py). docs/embedded.md.
#
#   embedded/run.sh --chip m7|m4f --sensors SENSORS.csv --out DIR [--ehsctl PATH] [SCENARIO.toml] [--set K=V ...]
#
# DIR gets params/ (ehs_params.h, .c), host.csv, inputs.bin, build-CHIP/ (the image, its map),
# outputs.bin, chip.csv and report.json. Exit 0 when the chip ran; report.json says how close.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
chip="" sensors="" out="" ehsctl="${EHSCTL:-$root/build/release/ehsctl}"
scenario_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --chip) chip="$2"; shift 2 ;;
    --sensors) sensors="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --ehsctl) ehsctl="$2"; shift 2 ;;
    --set) scenario_args+=(--set "$2"); shift 2 ;;
    -h|--help) sed -n 2,12p "$0"; exit 0 ;;
    *) scenario_args+=("$1"); shift ;;
  esac
done
fail() { echo "embedded/run.sh: $*" >&2; exit 2; }
case "$chip" in
  m7) machine=mps2-an500 ;;
  m4f) machine=mps2-an386 ;;
  *) fail "--chip must be m7 (Cortex-M7, mps2-an500) or m4f (Cortex-M4F, mps2-an386), got '$chip'" ;;
esac
[ -n "$sensors" ] && [ -f "$sensors" ] || fail "--sensors must name a CSV of t, y, y_dot, p_L (got '$sensors')"
[ -n "$out" ] || fail "--out must name a directory"
[ -x "$ehsctl" ] || fail "no ehsctl at $ehsctl (build it, or name it with --ehsctl)"
for tool in arm-none-eabi-gcc qemu-system-arm cmake python3; do
  command -v "$tool" >/dev/null 2>&1 || fail "$tool is not installed: bash scripts/install-deps.sh installs it"
done
mkdir -p "$out"
out="$(cd "$out" && pwd)"
"$ehsctl" export-c "${scenario_args[@]}" --out "$out/params" -q
"$ehsctl" replay "${scenario_args[@]}" --sensors "$sensors" --out "$out/host.csv" --inputs "$out/inputs.bin" -q
build="$out/build-$chip"
cmake -S "$here" -B "$build" --toolchain "$here/arm-none-eabi.cmake" -DEHS_CHIP="$chip" \
  -DEHS_PARAMS_DIRS="$out/params" -DCMAKE_BUILD_TYPE= >"$out/build-$chip.log" 2>&1 ||
  { cat "$out/build-$chip.log" >&2; exit 1; }
cmake --build "$build" >>"$out/build-$chip.log" 2>&1 || { tail -40 "$out/build-$chip.log" >&2; exit 1; }
rm -f "$out/outputs.bin"
# -icount shift=0: QEMU's clock advances one nanosecond per instruction, which the program's
# timer counts; semihosting gives it inputs.bin and outputs.bin in this directory.
(cd "$out" && timeout 600 qemu-system-arm -machine "$machine" -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native -icount shift=0,align=off,sleep=off \
  -kernel "$build/ehs_replay_params.elf") >"$out/qemu.log" 2>&1 || { cat "$out/qemu.log" >&2; exit 1; }
python3 "$here/report.py" --chip "$chip" --dir "$out" --elf "$build/ehs_replay_params.elf" --map "$build/ehs_replay_params.map"
