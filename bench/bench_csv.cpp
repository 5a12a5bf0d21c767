// timeseries.csv's cost: the writer's rows per second, and the shortest round-trip formatting
// of one double by fmt (what csv_writer.cpp uses) against std::to_chars.
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <fmt/compile.h>
#include <fmt/format.h>

#include "ehs/io/csv_writer.hpp"

namespace {

namespace fs = std::filesystem;

// Samples with the digits of a paper run: t on the 1 ms grid, the rest full 17-digit values
// of the run's magnitudes (m, m/s, Pa).
std::vector<ehs::Sample> paper_like_samples(std::size_t n) {
  std::mt19937_64 g(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<ehs::Sample> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    ehs::Sample& s = out[i];
    s.t_s = 1e-3 * static_cast<double>(i);
    s.x = {0.01 * u(g), 0.05 * u(g), 5e6 * u(g)};
    s.ref.y_m = 0.01 * u(g);
    s.signals.e_m = 1e-3 * u(g);
    s.signals.u_m = 1e-3 * u(g);
    s.u_sat_m = 1e-3 * u(g);
    s.signals.p_Ld_pa = 5e6 * u(g);
    s.signals.z_pa = 1e5 * u(g);
    s.signals.r_m_s = 1e-2 * u(g);
    s.signals.w_hat = u(g);
    s.signals.sigma = 1e-2 * u(g);
    s.signals.delta_hat = 1e3 * u(g);
    s.signals.theta_z0 = u(g);
  }
  return out;
}

// The paper run's 40 001 rows × 15 columns into a staged file, committed: the writer thread
// formats while this one fills blocks, as in `ehsctl run`.
void BM_TimeseriesCsvWriter(benchmark::State& st) {
  const std::vector<ehs::Sample> samples = paper_like_samples(40001);
  const fs::path dir = fs::temp_directory_path() / ("ehs_bench_csv_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (auto _ : st) {
    ehs::io::TimeseriesCsvWriter w(dir / "timeseries.csv");
    for (const auto& s : samples) w(s);
    w.commit();
  }
  fs::remove_all(dir);
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(samples.size()));
  st.counters["rows/s"] = benchmark::Counter(static_cast<double>(samples.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_TimeseriesCsvWriter)->Unit(benchmark::kMillisecond)->UseRealTime();

std::vector<double> format_inputs(bool random_bits) {
  std::mt19937_64 g(2);
  std::vector<double> v;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  while (v.size() < 100000) {
    double d = 0.0;
    if (random_bits) {
      const std::uint64_t b = g();
      std::memcpy(&d, &b, sizeof d);
      if (!std::isfinite(d)) continue;
    } else {
      d = u(g) * std::pow(10.0, static_cast<int>(g() % 12) - 6);  // 1e-6 .. 1e5, as a run's columns
    }
    v.push_back(d);
  }
  return v;
}

void BM_FormatDoubleFmt(benchmark::State& st) {
  const std::vector<double> v = format_inputs(st.range(0) != 0);
  char buf[32];
  std::size_t i = 0;
  for (auto _ : st) {
    char* end = fmt::format_to(buf, FMT_COMPILE("{}"), v[i]);
    benchmark::DoNotOptimize(end);
    benchmark::ClobberMemory();
    if (++i == v.size()) i = 0;
  }
}
BENCHMARK(BM_FormatDoubleFmt)->ArgName("random_bits")->Arg(0)->Arg(1);

// std::to_chars's shortest form (Ryu in libstdc++): not the same text as fmt's for integral
// values of 2^53 and more (it prints every integer digit, fmt goes to an exponent at 1e16).
void BM_FormatDoubleToChars(benchmark::State& st) {
  const std::vector<double> v = format_inputs(st.range(0) != 0);
  char buf[32];
  std::size_t i = 0;
  for (auto _ : st) {
    char* end = std::to_chars(buf, buf + sizeof buf, v[i]).ptr;
    benchmark::DoNotOptimize(end);
    benchmark::ClobberMemory();
    if (++i == v.size()) i = 0;
  }
}
BENCHMARK(BM_FormatDoubleToChars)->ArgName("random_bits")->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
