#!/usr/bin/env bash
# Byte-identity check for refactorings: run two ehsctl binaries over every shipped scenario,
# on every controller and integrator (continuous mode) and in sampled mode, plus reproduce,
# compare, sweep and montecarlo, and compare the outputs file by file with cmp.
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

printf '%s\n' "${jobs[@]}" |
  xargs -P "$(nproc)" -I{} sh -c "\"$bin\" {} -q > /dev/null 2>&1 || echo \"exit \$? from: {}\" >&2"

# wall_time_s and other timing fields are the only legitimate differences.
find "$root" -name summary.json -exec sed -i -E '/"(wall_time_s|elapsed_s|wall_s)"/d' {} +

if [[ $action == check ]]; then
  status=0
  while IFS= read -r f; do
    rel=${f#"$dir/record/"}
    if [[ ! -f "$root/$rel" ]]; then
      echo "missing: $rel"; status=1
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
