// ehsctl tune's cost: 400 candidates of the paper's 40 s scenario, the paper's law and its
// default gains, the two constraints of docs/tuning.md, on 1 and 2 threads. Measures; never
// asserts. Run: build/release/bench/ehs_bench_tune (about a minute and a half).
#include <benchmark/benchmark.h>

#include <string>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/tune/tuner.hpp"

namespace {

void BM_TunePaper400(benchmark::State& state) {
  const ehs::Scenario base = ehs::paper_scenario(true);
  ehs::tune::TuneOptions o;
  o.gains = ehs::tune::default_gains(base.controller_type);
  o.constraints = {"chattering <= 0.05", "saturation_time_fraction <= 0.2"};
  o.max_evals = 400;
  o.threads = static_cast<unsigned>(state.range(0));
  std::size_t evaluations = 0;
  double best = 0.0;
  for (auto _ : state) {
    const auto r = ehs::tune::tune(base, o);
    evaluations = r.history.size() - 1;
    best = r.best.objective;
    benchmark::DoNotOptimize(best);
  }
  state.counters["evaluations"] = static_cast<double>(evaluations);
  state.SetLabel("best RMS e " + std::to_string(best * 1e3) + " mm");
  state.counters["s_per_evaluation"] = benchmark::Counter(
      static_cast<double>(evaluations) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TunePaper400)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
