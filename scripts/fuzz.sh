#!/usr/bin/env bash
# Fuzzes the scenario parser, one --set override, the CSV reference reader, identify's
# measured-log reader and the FMUs' saved states with libFuzzer (clang, ASan + UBSan).
#   bash scripts/fuzz.sh [SECONDS] [TARGET ...]     (default 600 s each; every target)
# TARGET: scenario, set, csv_reference, measured_log, fmu_state. Each builds build/fuzz/fuzz_TARGET
# from ehs/core and the scenario reader (measured_log: with ehs/fit/measured_log.cpp; fmu_state:
# with the C API and ehs/fmi/fmu.cpp once per FMU), seeds a working corpus
# (build/fuzz/corpus_TARGET) from fuzz/corpus_TARGET and the shipped files, and runs on one core.
# Crashes land in build/fuzz/artifacts/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(scenario set csv_reference measured_log fmu_state)
bash scripts/install-deps.sh
missing=""
for p in clang libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing
fi

out=build/fuzz
mkdir -p "$out/artifacts"
# Every source of ehs::core, and the scenario reader of ehs::io; toml++ header-only here, so
# that the parser itself is instrumented for coverage.
sources=($(find ehs/core -name '*.cpp' | sort) ehs/io/scenario_file.cpp ehs/io/scenario_schema.cpp)
flags=(-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -DTOML_HEADER_ONLY=1 -include fuzz/toml_assert.hpp -DEHS_VERSION='"fuzz"' -I.)
for t in "${targets[@]}"; do
  [ -f "fuzz/fuzz_$t.cpp" ] || { echo "fuzz.sh: no target '$t' (scenario, set, csv_reference, measured_log, fmu_state)" >&2; exit 2; }
  extra=()
  target_sources=("${sources[@]}")
  [ "$t" = measured_log ] && extra=(ehs/fit/measured_log.cpp)
  if [ "$t" = fmu_state ]; then
    # What the FMUs' binaries are built from (cmake/embed.cmake): the core without the scenario
    # runner, which they never call.
    target_sources=()
    for f in "${sources[@]}"; do
      case $f in ehs/core/sim/run.cpp|ehs/core/sim/theorem_run.cpp) ;; *) target_sources+=("$f") ;; esac
    done
    # The three FMUs' fmu.cpp, each with its fmi2 functions renamed k0_, k1_, k2_ (fuzz/fmi2_rename.hpp).
    for k in 0 1 2; do
      clang++ "${flags[@]}" -c -DEHS_FMU_KIND=$k -DEHS_FMI2_PREFIX=k${k}_ -include fuzz/fmi2_rename.hpp \
        ehs/fmi/fmu.cpp -o "$out/fmu_kind$k.o"
      extra+=("$out/fmu_kind$k.o")
    done
    extra+=(ehs/c/ehs_api.cpp ehs/c/handle_table.cpp ehs/fmi/fmu_model.cpp)
  fi
  clang++ "${flags[@]}" "fuzz/fuzz_$t.cpp" "${target_sources[@]}" "${extra[@]}" -lfmt -o "$out/fuzz_$t"
  corpus="$out/corpus_$t"
  mkdir -p "$corpus"
  case $t in
    scenario) cp -n fuzz/corpus/* scenarios/*.toml tests/data/bad_scenarios/* "$corpus/" 2>/dev/null || true ;;
    set) cp -n fuzz/corpus_set/* "$corpus/" 2>/dev/null || true ;;
    csv_reference) cp -n fuzz/corpus_csv_reference/* tests/data/reference/* "$corpus/" 2>/dev/null || true ;;
    measured_log) cp -n fuzz/corpus_measured_log/* "$corpus/" 2>/dev/null || true ;;
    fmu_state) cp -n fuzz/corpus_fmu_state/* "$corpus/" 2>/dev/null || true ;;
  esac
  dict=(); [ "$t" = scenario ] || [ "$t" = set ] && dict=(-dict=fuzz/toml.dict)
  "$out/fuzz_$t" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 "${dict[@]}" \
    -artifact_prefix="$out/artifacts/${t}-" -print_final_stats=1 "$corpus"
done
