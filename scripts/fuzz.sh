#!/usr/bin/env bash
# Fuzzes scenario parsing and validation with libFuzzer (clang, ASan + UBSan).
#   bash scripts/fuzz.sh [SECONDS]      (default 600)
# Builds build/fuzz/fuzz_scenario, seeds a working corpus from fuzz/corpus, scenarios/ and
# tests/data/bad_scenarios/, and runs on one core. Crashes land in build/fuzz/artifacts/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
bash scripts/install-deps.sh
for p in clang libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="${missing:-} $p"
done
if [ -n "${missing:-}" ]; then
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing
fi

out=build/fuzz
mkdir -p "$out/corpus" "$out/artifacts"
# toml++ header-only here, so that the parser itself is instrumented for coverage.
clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -DTOML_HEADER_ONLY=1 -include fuzz/toml_assert.hpp -DEHS_VERSION='"fuzz"' -I. \
  fuzz/fuzz_scenario.cpp ehs/io/scenario_file.cpp ehs/io/scenario_schema.cpp \
  ehs/core/validation.cpp ehs/core/model/actuator.cpp ehs/core/model/valve.cpp \
  ehs/core/control/robust_nn_backstepping.cpp ehs/core/reference/sinusoid.cpp \
  ehs/core/sim/sim_config.cpp ehs/core/sim/scenario.cpp ehs/core/analysis/metrics.cpp \
  -lfmt -o "$out/fuzz_scenario"

cp -n fuzz/corpus/* scenarios/*.toml tests/data/bad_scenarios/* "$out/corpus/" 2>/dev/null || true
"$out/fuzz_scenario" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
  -dict=fuzz/toml.dict -artifact_prefix="$out/artifacts/" -print_final_stats=1 "$out/corpus"
