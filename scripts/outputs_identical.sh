#!/usr/bin/env bash
# Byte-identity check for refactorings: run two ehsctl binaries over every shipped scenario,
# on every controller and integrator (continuous mode) and in sampled mode, plus reproduce,
# compare, sweep, montecarlo, excite, identify, linearize, frf, tune, fmu and check, and
# compare the outputs file by file with cmp.
# summary.json is compared without its wall-time field, which differs from run to run.
#
#   scripts/outputs_identical.sh record OLD_EHSCTL DIR     # record the outputs of OLD_EHSCTL
#   scripts/outputs_identical.sh check NEW_EHSCTL DIR      # run NEW_EHSCTL, compare with DIR
#
# It prints one line per differing file and exits 1 if any differs. About 10 minutes on
# 2 cores for the full matrix.
set -euo pipefail
cd "$(dirname "$0")/.."
action=${1:?record or check}
bin=$(realpath "${2:?ehsctl binary}")
dir=${3:?output directory}
root="$dir/$action"
rm -rf "$root"
mkdir -p "$root"

controllers=(robust_nn_backstepping robust_backstepping pid backstepping aux_backstepping)
integrators=(rk4 dopri5 bs3 ros34pw2)
scenarios=(scenarios/paper.toml scenarios/fast_sine.toml scenarios/scurve_load_step.toml)

jobs=()
for s in "${scenarios[@]}"; do
  name=$(basename "$s" .toml)
  for c in "${controllers[@]}"; do
    for i in "${integrators[@]}"; do
      jobs+=("run $s --set controller.type=$c --integrator $i --out $root/$name/$c/$i")
    done
    jobs+=("run $s --set controller.type=$c --mode sampled --out $root/$name/$c/sampled")
  done
  jobs+=("compare $s --out $root/$name/compare")
done
jobs+=("reproduce --integrator ros34pw2 --out $root/reproduce")
jobs+=("sweep --vary plant.mass_kg=2,3,4 --integrator ros34pw2 --out $root/sweep")
mc_set="--set 'uncertainty.mass_kg=\"uniform 20%\"' --set 'uncertainty.discharge_coeff=\"uniform 10%\"' --set 'uncertainty.bulk_modulus_pa=\"normal 5%\"'"
jobs+=("montecarlo --runs 16 --threads 1 --integrator ros34pw2 $mc_set --out $root/montecarlo")
jobs+=("montecarlo scenarios/scurve_load_step.toml --runs 8 --threads 2 --set controller.type=aux_backstepping $mc_set --out $root/montecarlo_scurve")
# The rig preset under every law, in both modes.
for c in "${controllers[@]}"; do
  jobs+=("run scenarios/rig_servo_valve.toml --set controller.type=$c --out $root/rig/$c/continuous")
  jobs+=("run scenarios/rig_servo_valve.toml --set controller.type=$c --mode sampled --out $root/rig/$c/sampled")
done
# The commands that face a rig and the analyses.
mkdir -p "$root/excite"
jobs+=("excite --out $root/excite/u.csv --log $root/excite/log.csv --duration 2 --f-max 300 --noise-y 1e-6 --set plant.mass_kg=3.9")
jobs+=("excite --signal prbs --out $root/excite/prbs.csv")
jobs+=("linearize --at y=0.028,v=0 --no-figures --out $root/linearize_y")
jobs+=("linearize scenarios/rig_servo_valve.toml --at y=0.03,v=0 --no-figures --out $root/linearize_rig")
jobs+=("frf scenarios/small_chirp.toml --no-figures --out $root/frf")
jobs+=("tune --max-evals 12 --threads 1 --no-figures --set simulation.duration_s=2 --set 'metrics.windows_s=[]' --out $root/tune")

printf '%s\n' "${jobs[@]}" |
  xargs -P "$(nproc)" -I{} sh -c "\"$bin\" {} -q > /dev/null 2>&1 || echo \"exit \$? from: {}\" >&2"
# identify on excite's log (after it), and what check prints of the schema.
"$bin" identify "$root/excite/log.csv" --segment 0.5 --no-figures -q --out "$root/identify" >/dev/null 2>&1 ||
  echo "exit $? from: identify" >&2
"$bin" check --keys >"$root/check_keys.md" 2>&1
"$bin" fmu scenarios/scurve_load_step.toml --variables >"$root/fmu_variables.txt" 2>&1
"$bin" fmu scenarios/rig_servo_valve.toml --variables >"$root/fmu_variables_rig.txt" 2>&1
"$bin" check scenarios/rig_servo_valve.toml >"$root/check_rig.txt" 2>&1

# wall_time_s and other timing fields are the only legitimate differences (and the paths
# identify records, which name the record or check folder).
find "$root" -name summary.json -exec sed -i -E '/"(wall_time_s|elapsed_s|wall_s)"/d' {} +
find "$root" -name summary.json -exec sed -i -E "s#$root#ROOT#g" {} +
find "$root/identify" -name identified.toml -exec sed -i -E "s#$root#ROOT#g" {} + 2>/dev/null || true

if [[ $action == check ]]; then
  status=0
  while IFS= read -r f; do
    rel=${f#"$dir/record/"}
    if [[ ! -f "$root/$rel" ]]; then
      echo "missing: $rel"; status=1
    elif [[ $f == *.mat ]] && cmp -s -i 128 "$f" "$root/$rel"; then
      :  # a MAT-file's 128-byte header holds the time it was written
    elif ! cmp -s "$f" "$root/$rel"; then
      echo "differs: $rel"; status=1
    fi
  done < <(find "$dir/record" -type f | sort)
  while IFS= read -r f; do
    rel=${f#"$root/"}
    [[ -f "$dir/record/$rel" ]] || { echo "extra: $rel"; status=1; }
  done < <(find "$root" -type f | sort)
  [[ $status == 0 ]] && echo "identical: $(find "$root" -type f | wc -l) files"
  exit $status
fi
echo "recorded: $(find "$root" -type f | wc -l) files in $root"
