#!/usr/bin/env bash
# Mutation testing: does the suite notice a plausible defect?
#
# Each mutation below is one small, deliberate defect in ehsctl (a dropped projection, a
# wrong coefficient, a wrong period...). One at a time, it is applied to a COPY of the source
# tree (build/mutate/src, synced from the working tree's tracked and untracked-but-not-ignored
# files; the working tree itself is never written), the release test binaries are rebuilt
# there (one build directory, build/mutate/build, so each rebuild is incremental), and the
# C++ tests are run by CTest. A mutation is
#   KILLED       when a test fails (or times out): the suite catches the defect;
#   SURVIVED     when every test passes: a gap in the suite, or an equivalent mutation;
#   NOT APPLIED  when its pattern is not found exactly as often as expected (the code moved:
#                fix the pattern), and nothing is built;
#   BUILD FAILED when the mutated copy does not compile (not a useful mutation).
# Before the mutations the unmutated copy is built and tested: it must pass.
# Time on 2 cores: the first build about 9 min; then 0.5 min for a mutation in one .cpp, about
# 5 min for one in a header the loop includes (every test and io file is rebuilt); the whole
# list about 80 min. --only picks a few.
#
# Usage: scripts/mutate.sh [--list] [--only ID[,ID...]] [--all-failures] [--jobs N]
#                          [--timeout S] [--dir DIR]
#   --list      print the mutations and exit
#   --only      run only these mutations (ids from --list)
#   --all-failures  run every test on each mutation and name up to 5 that failed (slower;
#               by default the first failure stops the run)
#   --jobs      parallel build and test jobs (default 2)
#   --timeout   per-test timeout in seconds (default 300)
#   --dir       work directory (default build/mutate in the repository)
# Exit status: 0 when every mutation was killed, 1 otherwise, 2 on a usage or setup error.
set -euo pipefail

repo=$(cd "$(dirname "$0")/.." && pwd)
jobs=2
timeout=300
only=""
list=false
stop=--stop-on-failure
shown=3
work="$repo/build/mutate"
while [ $# -gt 0 ]; do
  case "$1" in
    --list) list=true ;;
    --only) only="$2"; shift ;;
    --all-failures) stop=""; shown=5 ;;
    --jobs) jobs="$2"; shift ;;
    --timeout) timeout="$2"; shift ;;
    --dir) work="$2"; shift ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) echo "mutate.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

# ---- the mutations ------------------------------------------------------------------------
# `mutation ID "description"` starts one; each `edit FILE SEARCH REPLACE [COUNT]` after it
# replaces the exact text SEARCH (\n stands for a newline) by REPLACE in FILE, and requires
# SEARCH to occur exactly COUNT times (default 1). A mutation may edit several files.
ids=()
descs=()
edits=()  # one per edit: index, file, search, replace, count, separated by \x1f
sep=$'\x1f'  # not whitespace, so that an empty replacement is kept as a field
mutation() { ids+=("$1"); descs+=("$2"); }
edit() { edits+=("$(( ${#ids[@]} - 1 ))$sep$1$sep$2$sep$3$sep${4:-1}"); }

# The weight projection |ŵ| ≤ w̄, in each loop that applies it.
mutation proj-rk4 "rk4 loop: no projection of the controller states after a step"
edit ehs/core/sim/fixed_step_loop.hpp '    Sys::project(x, controller);\n' ''
mutation proj-dopri5 "dopri5 step: no projection of the new point"
edit ehs/core/sim/explicit_pairs.hpp 'Sys::project(xn, controller);\n    sys.eval_with(xn, k_new' 'sys.eval_with(xn, k_new'
mutation proj-bs3 "bs3 step: no projection of the new point"
edit ehs/core/sim/explicit_pairs.hpp 'Sys::project(xn, controller);\n    sys.eval(xn, k_new' 'sys.eval(xn, k_new'
mutation proj-ros34pw2 "ros34pw2 step: no projection of the new point"
edit ehs/core/sim/rosenbrock_step.hpp '    Sys::project(xn, controller);\n' ''
mutation proj-sampled "sampled update: no projection after the Euler step"
edit ehs/core/control/sampled_controller.hpp 'state_ = law.project(next);' 'state_ = next;'
# The sampled loop's period.
mutation sampled-dt "sampled loop: update() advances the states over dt instead of T_s"
edit ehs/core/sim/sampled_loop.hpp 'sensor->read(truth) : truth, smp.ref, ts);' 'sensor->read(truth) : truth, smp.ref, dt);'
# The tableaus.
mutation dopri5-c2 "dopri5: c2 = 0.2002 instead of 1/5"
edit ehs/core/sim/explicit_pairs.hpp 'c2 = 1.0 / 5, c3 = 3.0 / 10' 'c2 = 0.2002, c3 = 3.0 / 10'
mutation bs3-b3 "bs3: weight b3 = 4/9.01 instead of 4/9"
edit ehs/core/sim/explicit_pairs.hpp 'b3 = 4.0 / 9;' 'b3 = 4.0 / 9.01;'
mutation ros-g32 "ros34pw2: g32 off by 1e-4"
edit ehs/core/sim/rosenbrock_step.hpp 'g32 = 0.054180672388095326' 'g32 = 0.054280672388095326'
# Monte Carlo: the model-based controllers must keep the nominal plant.
mutation mc-nominal "montecarlo: the controller is designed on the drawn plant"
edit ehs/io/montecarlo.cpp '    s.nominal_plant = scenario.nominal();  // the model-based controllers keep the nominal plant\n' ''
mutation mc-stream "montecarlo: every run draws from the stream of run 0"
edit ehs/io/montecarlo.cpp 'RunStream stream(o.seed, i);' 'RunStream stream(o.seed, 0);'
# The plant.
mutation valve-sign "valve law: √(p_s + sgn(x_v) p_L) instead of √(p_s − sgn(x_v) p_L)"
edit ehs/core/model/valve.hpp 'return p_s_pa - (law == ValveLaw::signed_load_pressure' 'return p_s_pa + (law == ValveLaw::signed_load_pressure'
mutation leakage "pressure equation (2): the leakage term −C_tl p_L dropped"
edit ehs/core/model/actuator_rates.hpp 'c.leakage_m3_s_pa * p_L_pa + valve_load_flow(c, x_v_m, p_L_pa)' '0.0 + valve_load_flow(c, x_v_m, p_L_pa)'
# The rig's components.
mutation chamber-ratio "two chambers: p_L = p_A − p_B, without the area ratio A_B/A_A"
edit ehs/core/model/two_chamber.hpp 'return x[0] - area_ratio_ * x[1];' 'return x[0] - x[1];'
mutation spool-slot "rig plant: an unused spool place gets a rate"
edit ehs/core/model/rig_actuator.cpp 'dxdt[kSpoolAt + i] = 0.0;' 'dxdt[kSpoolAt + i] = 1.0;'
# The rig laws.
mutation adrc-observer "ADRC: the observer integrates -b0 u instead of +b0 u"
edit ehs/core/control/adrc.cpp 'dxc = {xc[1] + beta_[0] * eps + input,' 'dxc = {xc[1] + beta_[0] * eps - input,'
mutation adrc-beta2 "ADRC: beta_2 = 2 omega_o^2 instead of omega_o^2 (first order)"
edit ehs/core/control/adrc.cpp 'beta_ = {2.0 * wo, wo * wo, 0.0, 0.0};' 'beta_ = {2.0 * wo, 2.0 * wo * wo, 0.0, 0.0};'
mutation cf-xi "command-filtered backstepping: xi driven by v - theta x_c1 (a flipped compensation)"
edit ehs/core/control/cf_backstepping.cpp 'g_kq_ * (theta * x_c1 - v)' 'g_kq_ * (v - theta * x_c1)'
mutation arc-adaptation "ARC: the adaptation rate +Γ φ z_2 (a flipped gradient)"
edit ehs/core/control/arc.cpp 'const double rate = -gamma[i] * phi[i] * z2;' 'const double rate = gamma[i] * phi[i] * z2;'
mutation arc-chamber-edge "ARC, two chambers: chamber B's metering edge on the wrong side of the spool"
edit ehs/core/control/arc.cpp 'extend ? pc.p_B_pa - p_t : p_s - pc.p_B_pa' 'extend ? p_s - pc.p_B_pa : pc.p_B_pa - p_t'
mutation arc-xi "ARC through the spool: ξ driven by x_vd − x_c1 (a flipped compensation)"
edit ehs/core/control/arc.cpp 'gain * (th[4] - x_vd)' 'gain * (x_vd - th[4])'
mutation dob-rate "disturbance observer: dq/dt = −L (g − f̂), the estimate fed back with the wrong sign"
edit ehs/core/control/disturbance_observer.hpp 'enabled_ ? -l_ * (g + f_hat) : 0.0' 'enabled_ ? -l_ * (g - f_hat) : 0.0'
mutation dob-pressure-spool "cf_backstepping: the observer of f_z without the spool's flow θ_z0 x̂_v in g"
edit ehs/core/control/cf_backstepping.cpp 'r + paper_.theta_z0_for(x_v_hat, m.p_L_pa) * x_v_hat' 'r'
mutation simulink-saturation-mode "Simulink study: the Saturation clamps u within a step instead of holding its region"
edit bench/simulink_ode45.hpp 'us = md.sat > 0 ? hi : (md.sat < 0 ? lo : u);' 'us = std::clamp(u, lo, hi);'
mutation spool-stop "the sleeve's contact pushing a second-order spool outward past u_u instead of back"
edit ehs/core/model/valve_dynamics.hpp 'dxdt[1] - stop_stiffness_1_s2_ * (x[0] - sleeve_.upper_m)' 'dxdt[1] + stop_stiffness_1_s2_ * (x[0] - sleeve_.upper_m)'
mutation friction-slope "friction feed-forward: the Stribeck slope without its tanh' term"
edit ehs/core/model/friction.hpp '(coulomb_n_ + bump) * (1.0 - th * th) * inv_regularisation_velocity_;' '(coulomb_n_ + bump) * inv_regularisation_velocity_;'
# The paper's controller.
mutation eq27-kw "eq. (27): the σ-modification k_w γ_w |z| ŵ without γ_w"
edit ehs/core/control/robust_nn_backstepping.hpp '- c_.k_w * c_.gamma_w * std::abs(z_pa) * w_hat;' '- c_.k_w * std::abs(z_pa) * w_hat;'
mutation eq27-sign "eq. (27): +γ_w σ z instead of −γ_w σ z"
edit ehs/core/control/robust_nn_backstepping.hpp 'const double rate = -c_.gamma_w * sigma * z_pa' 'const double rate = c_.gamma_w * sigma * z_pa'
mutation ke-dropped "eq. (12): r = ė + e, k_e dropped"
edit ehs/core/control/robust_nn_backstepping.hpp 'const double r = e_dot + c_.k_e * e;' 'const double r = e_dot + e;'
mutation robust-z-sign "eq. (25): the robust term +ρ_z² z/(ρ_z|z| + ε_z) instead of −"
edit ehs/core/control/robust_nn_backstepping.hpp '- rho_z2_ * z_pa / (c_.rho_z' '+ rho_z2_ * z_pa / (c_.rho_z'
# The metrics.
mutation rms-count "metrics: RMS of e divided by the number of samples instead of the time span"
edit ehs/core/analysis/metrics.cpp 'm.rms_error_m = std::sqrt(int_e2_ / span);' 'm.rms_error_m = std::sqrt(int_e2_ / static_cast<double>(n_));'
mutation window-rms-count "metrics: a window's RMS divided by its sample count instead of its span"
edit ehs/core/analysis/metrics.cpp 'std::sqrt(w.int_e2 / ws)' 'std::sqrt(w.int_e2 / static_cast<double>(w.n))'
# The reference's sin and cos.
mutation sincos-quadrant "sin_cos: quadrant 1 returns +sin r for cos x"
edit ehs/core/math/sincos.hpp 'case 1: return {cos_r, -sin_r};' 'case 1: return {cos_r, sin_r};'

if $list; then
  for i in "${!ids[@]}"; do printf '%-18s %s\n' "${ids[$i]}" "${descs[$i]}"; done
  exit 0
fi

selected=()
for i in "${!ids[@]}"; do
  if [ -z "$only" ] || [[ ",$only," == *",${ids[$i]},"* ]]; then selected+=("$i"); fi
done
if [ -n "$only" ]; then
  for want in ${only//,/ }; do
    found=false
    for i in "${!ids[@]}"; do [ "${ids[$i]}" = "$want" ] && found=true; done
    $found || { echo "mutate.sh: no mutation '$want' (see --list)" >&2; exit 2; }
  done
fi

# ---- the copy ------------------------------------------------------------------------------
src="$work/src"
bld="$work/build"
saved="$work/saved"
logs="$work/logs"
mkdir -p "$src" "$bld" "$saved" "$logs"
case "$src" in "$repo"|"$repo/") echo "mutate.sh: the copy must not be the working tree" >&2; exit 2 ;; esac

# Copies every file git knows of (tracked, or untracked and not ignored) that differs from the
# copy's; cp without -p gives it a new mtime, so make rebuilds what depends on it. Files gone
# from the working tree are removed from the copy.
sync_copy() {
  local manifest="$work/manifest" f
  (cd "$repo" && git ls-files -co --exclude-standard -z) | tr '\0' '\n' | sort >"$manifest.new"
  while IFS= read -r f; do
    [ -f "$repo/$f" ] || continue
    if ! cmp -s "$repo/$f" "$src/$f"; then
      mkdir -p "$(dirname "$src/$f")"
      cp "$repo/$f" "$src/$f"
    fi
  done <"$manifest.new"
  if [ -f "$manifest" ]; then
    comm -23 "$manifest" "$manifest.new" | while IFS= read -r f; do rm -f "$src/$f"; done
  fi
  mv "$manifest.new" "$manifest"
}

# Applies the edits of mutation $1 to the copy, saving each file first. Prints what failed
# and returns 1 when a pattern is not found as often as expected (the copy is then restored).
apply_mutation() {
  local index=$1 e idx file search replace count rc=0
  : >"$work/edited"
  for e in "${edits[@]}"; do
    IFS=$sep read -r idx file search replace count <<<"$e"
    [ "$idx" = "$index" ] || continue
    if ! grep -qxF "$file" "$work/edited"; then
      cp "$src/$file" "$saved/$(echo "$file" | tr / _)"
      echo "$file" >>"$work/edited"
    fi
    python3 - "$src/$file" "$search" "$replace" "$count" <<'PY' || rc=1
import sys
path, search, replace, count = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
search, replace = search.replace("\\n", "\n"), replace.replace("\\n", "\n")
text = open(path, encoding="utf-8").read()
found = text.count(search)
if found != count:
    print(f"  pattern found {found} times, expected {count}, in {path}: {search!r}")
    sys.exit(1)
open(path, "w", encoding="utf-8").write(text.replace(search, replace))
PY
  done
  return $rc
}

# Puts back the files the last mutation edited (with a new mtime: they are rebuilt).
restore() {
  local file
  while IFS= read -r file; do
    cp "$saved/$(echo "$file" | tr / _)" "$src/$file"
  done <"$work/edited"
  : >"$work/edited"
}
trap '[ -f "$work/edited" ] && restore' EXIT

targets=(ehs_tests ehs_alloc_tests ehs_io_tests)
build() {
  cmake --build "$bld" -j "$jobs" --target "${targets[@]}" >"$1" 2>&1
}
# The C++ tests of the targets built: not the scripted tests (cli.*, c.*, python.*, ...: lower
# case before the dot), nor the placeholders of the test binaries not built here; the first
# failure stops the run unless --all-failures.
run_tests() {
  # shellcheck disable=SC2086  # $stop is one option or none
  ctest --test-dir "$bld" -j "$jobs" -E '^[a-z_]+\.|_NOT_BUILT$' --timeout "$timeout" $stop \
        --output-on-failure >"$1" 2>&1
}
failed_tests() {
  sed -n '/The following tests FAILED/,$p' "$1" | grep -E '^\s+[0-9]+ - ' | sed -E 's/^\s+[0-9]+ - //' |
    head -"$shown" | paste -sd ';' -
}

start=$(date +%s)
echo "mutate.sh: copying the working tree to $src"
sync_copy
# Ninja builds the three test targets side by side (a Makefile build takes them one after the
# other); ccache, where installed, makes putting a file back after a mutation a cache hit.
if [ ! -f "$bld/CMakeCache.txt" ]; then
  generator=()
  if command -v ninja >/dev/null; then generator=(-G Ninja); fi
  launcher=()
  if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  cmake -S "$src" -B "$bld" "${generator[@]}" "${launcher[@]}" -DCMAKE_BUILD_TYPE=Release \
        -DEHS_WARNINGS_AS_ERRORS=OFF -DEHS_BUILD_BENCH=OFF -DEHS_PYTHON=OFF >"$logs/configure.log" 2>&1 ||
    { echo "mutate.sh: configure failed, see $logs/configure.log" >&2; exit 2; }
fi
export CCACHE_DIR="$work/ccache"
# A file put back has a new mtime but its old content, which ccache hashes anyway.
export CCACHE_SLOPPINESS=include_file_mtime,include_file_ctime
echo "mutate.sh: building and testing the unmutated copy"
if ! build "$logs/baseline-build.log"; then
  echo "mutate.sh: the unmutated copy does not build, see $logs/baseline-build.log" >&2; exit 2
fi
if ! run_tests "$logs/baseline-test.log"; then
  echo "mutate.sh: the suite fails without any mutation, see $logs/baseline-test.log" >&2; exit 2
fi
echo "mutate.sh: baseline passes ($(( $(date +%s) - start )) s)"

killed=0 survived=0 not_applied=0 build_failed=0
results=()
for i in "${selected[@]}"; do
  id=${ids[$i]}
  t0=$(date +%s)
  if ! apply_mutation "$i" >"$logs/$id-apply.log"; then
    cat "$logs/$id-apply.log"
    status="NOT APPLIED"; note="pattern not found"
    not_applied=$((not_applied + 1))
  elif ! build "$logs/$id-build.log"; then
    status="BUILD FAILED"; note="see $logs/$id-build.log"
    build_failed=$((build_failed + 1))
  elif run_tests "$logs/$id-test.log"; then
    status="SURVIVED"; note="every test passed"
    survived=$((survived + 1))
  else
    status="KILLED"; note="by $(failed_tests "$logs/$id-test.log")"
    killed=$((killed + 1))
  fi
  restore
  line=$(printf '%-12s %-18s %s  [%s; %d s]' "$status" "$id" "${descs[$i]}" "$note" $(( $(date +%s) - t0 )))
  results+=("$line")
  echo "$line"
done

# Leave the build matching the unmutated copy, ready for the next run.
build "$logs/final-build.log" || true

echo
echo "mutate.sh: results"
printf '%s\n' "${results[@]}"
total=${#selected[@]}
echo "mutations: $total, killed: $killed, survived: $survived, not applied: $not_applied," \
     "build failed: $build_failed ($(( $(date +%s) - start )) s)"
[ "$killed" -eq "$total" ]
