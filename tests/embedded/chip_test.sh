#!/usr/bin/env bash
# Every law on both emulated chips against the host's (embedded/, docs/embedded.md): a sampled
# run of the paper's scenario gives a sensor trajectory; each law is exported (ehsctl export-c),
# replayed on the host (ehsctl replay), cross-built for the Cortex-M7 (double-precision FPU)
# and the Cortex-M4F (single-precision FPU, doubles in software), and run under QEMU.
#   M7:  u equals the host's to the bit on every row (no fused multiply-adds on either side,
#        IEEE operations round alike, newlib's exp/tanh agree with glibc's there).
#   M4F: u within 1e-12 of the host's, relative (newlib's software double libm may differ in the
#        last bit), and the same faults.
# The paper's law in single precision (export-c --precision single) against the host's law in
# float (replay --precision single): to the bit on the M7, within 1e-6 relative on the M4F.
# Usage: chip_test.sh EHSCTL SOURCE_DIR
set -euo pipefail
ehsctl="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for tool in arm-none-eabi-gcc qemu-system-arm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "chip_test: $tool is not installed (bash scripts/install-deps.sh installs it): skipped"
    exit 77
  fi
done
# CHIP_SECONDS: the trajectory's length (bench/chip_costs.sh runs a longer one).
"$ehsctl" run --set simulation.mode=sampled --set simulation.duration_s="${CHIP_SECONDS:-0.3}" \
  --set simulation.output_interval_s=1e-4 --out "$tmp/run" -q
laws=$("$ehsctl" controllers | awk '$1 ~ /^[a-z_]+$/ {print $1}')
[ -n "$laws" ] || { echo "chip_test: no laws listed by ehsctl controllers"; exit 1; }
# Each law in double; the laws that have one, in single precision too (NAME_single), against
# the host's law in float.
singles="robust_nn_backstepping robust_backstepping"
# Parameters that are not the defaults (which the chip's reader would also get by reading
# nothing): numbers of the plant and the valve, a friction model (a choice), and for the paper's
# law a gain, a flag, an override of the plant's p_s and of its valve law.
# CHIP_DEFAULTS=1 (bench/chip_costs.sh): the paper's own parameters, for the costs docs/embedded.md gives.
sets=(--set plant.mass_kg=3.3 --set plant.bulk_modulus_pa=8e8 --set valve.spool_upper_m=7.5e-3
      --set friction.model=stribeck --set controller.k_e=1.3 --set controller.friction_compensation=true
      --set controller.supply_pressure_pa=3.9e6 --set controller.valve_law=unsigned --set pid.k_p=600
      --set adrc.model=first_order)
if [ "${CHIP_DEFAULTS:-0}" = 1 ]; then sets=(); fi
builds=()
dirs=()
mkdir -p "$tmp/host"
for law in $laws; do builds+=("$law:double"); done
for law in $singles; do builds+=("$law:single"); done
for b in "${builds[@]}"; do
  law="${b%%:*}" precision="${b##*:}"
  name=$([ "$precision" = single ] && echo "${law}_single" || echo "$law")
  "$ehsctl" export-c --set controller.type="$law" "${sets[@]}" --precision "$precision" --out "$tmp/params/$name" -q
  "$ehsctl" replay --set controller.type="$law" "${sets[@]}" --precision "$precision" \
    --sensors "$tmp/run/timeseries.csv" --out "$tmp/host/$name.csv" --inputs "$tmp/host/$name.bin" -q
  dirs+=("$tmp/params/$name")
done
joined=$(IFS=';'; echo "${dirs[*]}")
status=0
for chip in m7 m4f; do
  machine=$([ "$chip" = m7 ] && echo mps2-an500 || echo mps2-an386)
  cmake -S "$src/embedded" -B "$tmp/build-$chip" --toolchain "$src/embedded/arm-none-eabi.cmake" \
    -DEHS_CHIP="$chip" "-DEHS_PARAMS_DIRS=$joined" >"$tmp/cfg-$chip.log" 2>&1 || { cat "$tmp/cfg-$chip.log"; exit 1; }
  cmake --build "$tmp/build-$chip" -j "$(nproc)" >"$tmp/build-$chip.log" 2>&1 || { tail -40 "$tmp/build-$chip.log"; exit 1; }
  for b in "${builds[@]}"; do
    law="${b%%:*}" precision="${b##*:}"
    name=$([ "$precision" = single ] && echo "${law}_single" || echo "$law")
    d="$tmp/$chip/$name"
    mkdir -p "$d"
    cp "$tmp/host/$name.csv" "$d/host.csv"
    cp "$tmp/host/$name.bin" "$d/inputs.bin"
    (cd "$d" && timeout 300 qemu-system-arm -machine "$machine" -nographic -monitor none -serial none \
      -semihosting-config enable=on,target=native -icount shift=0,align=off,sleep=off \
      -kernel "$tmp/build-$chip/ehs_replay_$name.elf") >"$d/qemu.log" 2>&1 || { echo "$chip $name: QEMU failed:"; cat "$d/qemu.log"; status=1; continue; }
    tol=$([ "$precision" = single ] && echo 1e-6 || echo 1e-12)
    python3 "$src/embedded/report.py" --chip "$chip" --dir "$d" --elf "$tmp/build-$chip/ehs_replay_$name.elf" \
      --map "$tmp/build-$chip/ehs_replay_$name.map" --tolerance "$tol" | sed "s/^/$name /" || status=1
    python3 - "$d/report.json" "$chip" "$name" <<'PY' || status=1
import json, sys
r = json.load(open(sys.argv[1])); chip, law = sys.argv[2], sys.argv[3]
bad = []
if r["rows"] < 3000: bad.append(f"only {r['rows']} rows")
if not r["faults_equal"]: bad.append("the faults differ from the host's")
if chip == "m7" and r["u_bit_equal_rows"] != r["rows"]:
    bad.append(f"u equals the host's to the bit on {r['u_bit_equal_rows']} of {r['rows']} rows")
if chip == "m7" and r["states_bit_equal_rows"] != r["rows"]:
    bad.append(f"the states equal the host's to the bit on {r['states_bit_equal_rows']} of {r['rows']} rows")
# In double within 1e-12; in float within 1e-6 (a few ulps of float: newlib's expf on the M4F).
tol = 1e-6 if law.endswith("_single") else 1e-12
if r["u_max_rel_diff"] > tol: bad.append(f"u differs from the host's by {r['u_max_rel_diff']:.3g} relative")
if not (0 < r["instructions_per_update_mean"] < 1e6): bad.append("no instruction count")
# The stack is 16 KiB: a paint that failed would read as nearly all of it.
if not (0 < r["stack_update_bytes"] < 4096): bad.append(f"stack of an update {r['stack_update_bytes']} B: not measured")
for b in bad: print(f"FAIL {chip} {law}: {b}")
sys.exit(1 if bad else 0)
PY
  done
done
exit $status
