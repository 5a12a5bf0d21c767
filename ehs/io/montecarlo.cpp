#include "ehs/io/montecarlo.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <stdexcept>
#include <string_view>
#include <thread>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "ehs/core/sim/run.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/checkpoint.hpp"
#include "ehs/io/mpi_batch.hpp"
#include "ehs/io/gnuplot.hpp"
#include "ehs/io/output_dir.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/io/streaming_stats.hpp"
#include "ehs/io/study.hpp"
#include "ehs/io/table.hpp"

namespace ehs::io {

namespace {

namespace fs = std::filesystem;

// The metrics summarised, in summary.json's order.
constexpr const char* kMetricNames[] = {"max_abs_error_m", "rms_error_m", "iae_m_s",
                                        "saturation_time_fraction", "window_max_abs_error_m", "t_end_s"};
constexpr std::size_t kNumMetrics = 6;
// runs.csv's columns (montecarlo_columns()): run, the drawn parameters, status, t_end_s, four
// metrics, saturation_entries, window_max_abs_error_m.
constexpr std::size_t kNumColumns = 1 + kNumUncertainParameters + 8;
constexpr std::size_t kStatusColumn = 1 + kNumUncertainParameters;
constexpr std::size_t kEntriesColumn = kNumColumns - 2;
constexpr std::size_t kWindowColumn = kNumColumns - 1;
// Where each of kMetricNames is in a row.
constexpr std::array<std::size_t, kNumMetrics> kMetricColumns = {kStatusColumn + 2, kStatusColumn + 3,
                                                                 kStatusColumn + 4, kStatusColumn + 5,
                                                                 kWindowColumn,     kStatusColumn + 1};

struct RunRow {
  std::size_t index = 0;
  ActuatorParams plant;
  Metrics metrics;
  SimResult sim;
  std::array<double, kNumMetrics> values{};
};

// A run's row of runs.csv: run, the drawn parameters, then status, t_end_s, the metrics,
// saturation_entries and the first window's max |e| (empty without a window).
TableRow row_cells(const RunRow& r) {
  const auto& m = r.metrics;
  TableRow row;
  row.reserve(kNumColumns);
  row.emplace_back(std::uint64_t{r.index});
  for (const auto& q : kUncertainParameters) row.emplace_back(r.plant.*q.parameter);
  row.emplace_back(std::string(to_string(r.sim.status)));
  for (const double v : {r.sim.t_end_s, m.max_abs_error_m, m.rms_error_m, m.iae_m_s, m.saturation_time_fraction}) {
    row.emplace_back(v);
  }
  row.emplace_back(std::uint64_t{m.saturation_entries});
  if (m.windows.empty() || m.windows.front().samples == 0 || std::isnan(m.windows.front().max_abs_error_m)) {
    row.emplace_back(std::monostate{});
  } else {
    row.emplace_back(m.windows.front().max_abs_error_m);
  }
  return row;
}

// A row of runs.csv as csv_line(row_cells(...)) wrote it, as its cells again; the shortest
// round-trip text gives back the same doubles. Throws for a row that does not read so.
TableRow parse_row(const std::string& line, std::size_t index) {
  std::vector<std::string_view> f;
  std::string_view rest(line);
  for (;;) {
    const auto comma = rest.find(',');
    f.push_back(rest.substr(0, comma));
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  if (f.size() != kNumColumns || f[0] != std::to_string(index)) {
    throw std::runtime_error(fmt::format("runs.csv of the resumed batch: row {} does not read as ehsctl wrote it", index));
  }
  const auto bad = [&](std::size_t col) {
    return std::runtime_error(
        fmt::format("runs.csv of the resumed batch: row {}, column {}: '{}' is not a number", index, col + 1, f[col]));
  };
  TableRow row(kNumColumns);
  for (std::size_t col = 0; col < kNumColumns; ++col) {
    const std::string_view text = f[col];
    const char* end = text.data() + text.size();
    if (col == kStatusColumn) {
      row[col] = std::string(text);
    } else if (col == 0 || col == kEntriesColumn) {
      std::uint64_t n = 0;
      const auto res = std::from_chars(text.data(), end, n);
      if (res.ec != std::errc() || res.ptr != end) throw bad(col);
      row[col] = n;
    } else if (!text.empty() || col != kWindowColumn) {
      double x = 0.0;
      const auto res = std::from_chars(text.data(), end, x);
      if (res.ec != std::errc() || res.ptr != end) throw bad(col);
      row[col] = x;
    }
  }
  return row;
}

}  // namespace

std::vector<std::string> montecarlo_columns() {
  std::vector<std::string> h{"run"};
  for (const auto& q : kUncertainParameters) h.emplace_back(q.key);
  for (const char* n : {"status", "t_end_s", "max_abs_error_m", "rms_error_m", "iae_m_s", "saturation_time_fraction",
                        "saturation_entries", "window_max_abs_error_m"}) {
    h.emplace_back(n);
  }
  return h;
}

namespace {

// The histograms' gnuplot script. Its columns (1-based) follow runs.csv's header: run, the
// drawn parameters, then status, t_end_s, max_abs_error_m, ..., saturation_time_fraction.
// max |e| is the first metrics window's when the scenario has one: over the whole run it is
// the start's error (3.5 mm on the paper's task, y(0) = 0 against y_d(0)) in every run.
std::string histogram_script(const std::vector<TimeWindow>& windows) {
  const std::size_t status = kStatusColumn + 1;  // gnuplot counts from 1
  const bool window = !windows.empty();
  const std::size_t max_abs = (window ? kMetricColumns[4] : kMetricColumns[0]) + 1;
  const std::string what =
      window ? fmt::format("max |e| in the metrics window [{}, {}] s", windows.front().t0_s, windows.front().t1_s)
             : std::string("max |e| over the run, its start included");
  const std::size_t saturation = kMetricColumns[3] + 1;
  std::string s;
  s += "# Histograms of a Monte Carlo study, drawn by ehsctl montecarlo from runs.csv.\n";
  s += fmt::format("# Columns: {} status, {} {}, {} saturation_time_fraction.\n", status, max_abs,
                   window ? "window_max_abs_error_m" : "max_abs_error_m", saturation);
  s += "set datafile separator ','\nset key off\nset grid lw 0.5 lc rgb '#d0d0d0'\n";
  s += "set style fill solid 0.8 border lc rgb '#1f3f6f'\nset ylabel 'runs'\n";
  s += fmt::format("stats 'runs.csv' skip 1 u {} nooutput\nbw1 = (STATS_max - STATS_min) / 30.0; if (bw1 <= 0) bw1 = 1e-6\n",
                   max_abs);
  s += fmt::format("stats 'runs.csv' skip 1 u {} nooutput\nbw2 = (STATS_max - STATS_min) / 30.0; if (bw2 <= 0) bw2 = 1e-4\n",
                   saturation);
  s += "bin(x, w) = w * floor(x / w) + w / 2\n";
  const char* terms[2][2] = {{"png", "set terminal pngcairo size 1000,600 enhanced font 'DejaVu Sans,12'"},
                             {"svg", "set terminal svg size 1000,600 enhanced font 'DejaVu Sans,12' background '#ffffff'"}};
  for (const auto& t : terms) {
    s += fmt::format("{}\nset output {}\n", t[1], gnuplot_quote(pending_name(fmt::format("hist_max_abs_error.{}", t[0]))));
    s += fmt::format("set title {} noenhanced\nset xlabel 'max |e| [mm]'\n",
                     gnuplot_quote("Monte Carlo: " + what + " (runs that finished)"));
    s += fmt::format("plot 'runs.csv' skip 1 u (bin(1e3*${}, 1e3*bw1)):(strcol({}) eq 'ok' ? 1 : 0) smooth freq w boxes\n"
                     "set output\n",
                     max_abs, status);
    s += fmt::format("{}\nset output {}\n", t[1], gnuplot_quote(pending_name(fmt::format("hist_saturation_time.{}", t[0]))));
    s += "set title 'Monte Carlo: time with the spool saturated'\nset xlabel 'saturation time [% of the run]'\n";
    s += fmt::format("plot 'runs.csv' skip 1 u (bin(100*${}, 100*bw2)):(strcol({}) eq 'ok' ? 1 : 0) smooth freq w boxes\n"
                     "set output\n",
                     saturation, status);
  }
  return s;
}

}  // namespace

void check_montecarlo_scenario(const Scenario& scenario) {
  if (scenario.uncertainty.any()) return;
  throw SpelledError(SpelledText("the scenario's [uncertainty] section spreads no parameter; give e.g. ")
                         .append(ArgumentValue{kOverridesArgument, "'uncertainty.mass_kg=\"uniform 20%\"'",
                                               "{'uncertainty.mass_kg': 'uniform 20%'}"})
                         .append(" (docs/scenarios.md)"));
}

MonteCarloResult run_montecarlo(const Scenario& scenario, const MonteCarloOptions& o) {
  scenario.validate();
  check_montecarlo_scenario(scenario);
  if (o.runs == 0 || o.runs > kMaxMonteCarloRuns) {
    throw ArgumentError(kRunsArgument, std::to_string(o.runs), fmt::format("must be between 1 and {}", kMaxMonteCarloRuns));
  }
  const unsigned threads = static_cast<unsigned>(std::min<std::size_t>(
      o.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : o.threads, o.runs));
  // One run, as the bytes that travel between ranks: its row of runs.csv.
  const auto compute = [&](std::size_t i) {
    Scenario s = scenario;
    RunStream stream(o.seed, i);
    s.nominal_plant = scenario.nominal();  // the model-based controllers keep the nominal plant
    s.plant = draw_plant(scenario.plant, scenario.uncertainty, stream);
    RunRow row;
    row.index = i;
    row.plant = s.plant;
    // Discards the samples; with a cancel flag, looks at it every 256 of them.
    struct CancellableSink {
      const std::atomic<bool>* cancel;
      std::size_t n = 0;
      void operator()(const Sample&) {
        if (cancel != nullptr && (++n & 255U) == 0 && cancel->load(std::memory_order_relaxed)) throw BatchCancelled();
      }
    } sink{o.cancel};
    if (o.cancel != nullptr && o.cancel->load(std::memory_order_relaxed)) throw BatchCancelled();
    const auto out = run_scenario(s, sink, i, o.seed);
    row.sim = out.sim;
    row.metrics = out.metrics;
    return csv_line(row_cells(row));
  };
  if (mpi::active() && mpi::rank() != 0) {
    // Another rank computes what rank 0 hands it, and writes nothing.
    mpi::distribute(0, o.runs, threads, compute, [](std::size_t, std::string&&) {});
    MonteCarloResult r;
    r.runs = o.runs;
    r.worker_rank = true;
    return r;
  }
  const auto t0 = std::chrono::steady_clock::now();

  // runs.csv grows in DIR's partial directory with a checkpoint, so that a killed batch can
  // be resumed; it is copied into the stage when every row is in. The checkpoint comes
  // first: a batch it refuses (a resume with nothing to resume) leaves DIR as it was.
  const BatchIdentity identity = {{"command", "montecarlo"},
                                  {"scenario", text_hash(to_toml(scenario))},
                                  {"scenario_name", scenario.name},
                                  {"seed", std::to_string(o.seed)},
                                  {"runs", std::to_string(o.runs)}};
  RowCheckpoint csv(o.out_dir, "runs.csv", identity, csv_header(montecarlo_columns()), o.runs, o.resume);
  OutputDir output(o.out_dir);
  const fs::path& dir = output.stage();  // everything is written here, then moved in as one set
  const std::size_t first = csv.resumed_rows();
  std::map<std::size_t, std::string> pending;  // finished rows waiting for earlier ones
  std::size_t next_to_write = first;
  std::size_t done = first;
  // Called for each run, one at a time, in any order, with the run's row from any rank.
  const auto consume = [&](std::size_t i, std::string&& text) {
    // Rows leave in index order: a finished row waits until every earlier one is written.
    pending.emplace(i, std::move(text));
    while (!pending.empty() && pending.begin()->first == next_to_write) {
      csv.append(pending.begin()->second);
      pending.erase(pending.begin());
      ++next_to_write;
    }
    csv.checkpoint();
    ++done;
    if (o.progress) o.progress(done, o.runs);
  };
  mpi::distribute(first, o.runs, threads, compute, consume);
  csv.checkpoint(true);

  MonteCarloResult r;
  r.runs = o.runs;
  r.resumed_runs = first;
  r.replaced_runs = csv.replaced_rows();
  // The statistics come from the rows themselves, in memory that does not grow with the runs:
  // runs.csv is read back once into a column file of the finished runs' values (48 bytes a
  // run, on disk beside it), and each metric's exact statistics stream over that file
  // (streaming_stats.hpp). A resumed batch is summarised exactly as an uninterrupted one.
  const fs::path columns = dir / "metric_values.bin";
  {
    std::ifstream in(csv.rows_path(), std::ios::binary);
    std::ofstream bin(columns, std::ios::binary);
    std::string line;
    std::getline(in, line);  // header
    std::array<double, kNumMetrics> v{};
    for (std::size_t i = 0; i < o.runs; ++i) {
      if (!std::getline(in, line)) throw std::runtime_error(fmt::format("{}: cut short at run {}", csv.rows_path().string(), i));
      const TableRow row = parse_row(line, i);
      if (std::get<std::string>(row[kStatusColumn]) == "ok") {
        for (std::size_t k = 0; k < kNumMetrics; ++k) {
          const auto* x = std::get_if<double>(&row[kMetricColumns[k]]);
          v[k] = x != nullptr ? *x : std::nan("");
        }
        bin.write(reinterpret_cast<const char*>(v.data()), sizeof v);
      } else {
        ++r.failed;
      }
      if (o.row) o.row(row);
    }
    if (!bin) throw std::runtime_error(fmt::format("cannot write {}", columns.string()));
  }
  nlohmann::json stats = nlohmann::json::object();
  const double qs[] = {0.05, 0.50, 0.95};
  for (std::size_t k = 0; k < kNumMetrics; ++k) {
    const auto read = [&](const std::function<void(double)>& visit) {
      std::ifstream bin(columns, std::ios::binary);
      std::array<double, kNumMetrics> v{};
      while (bin.read(reinterpret_cast<char*>(v.data()), sizeof v)) visit(v[k]);
    };
    const StreamStats ss = stream_stats(read, qs);
    MetricStats st;
    st.name = kMetricNames[k];
    st.count = ss.count;
    if (ss.count > 0) {
      st.mean = ss.mean;
      st.std = ss.std;
      st.p5 = ss.percentiles[0];
      st.p50 = ss.percentiles[1];
      st.p95 = ss.percentiles[2];
      st.max = ss.max;
      stats[st.name] = {{"mean", st.mean}, {"std", st.std}, {"p5", st.p5}, {"p50", st.p50},
                        {"p95", st.p95}, {"max", st.max}, {"runs", ss.count}};
    } else {
      stats[st.name] = nullptr;
    }
    r.stats.push_back(st);
  }
  fs::remove(columns);
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json uncertainty = nlohmann::json::object();
  for (std::size_t i = 0; i < kNumUncertainParameters; ++i) {
    uncertainty[std::string(kUncertainParameters[i].key)] = scenario.uncertainty.spreads[i].to_string();
  }
  r.summary = {{"ehsctl_version", EHS_VERSION},
                                  {"study", "montecarlo"},
                                  {"scenario", scenario.name},
                                  {"controller", std::string(to_string(scenario.controller_type))},
                                  {"nn_enabled", scenario.config<RobustNnConfig>().nn_enabled},
                                  {"runs", o.runs},
                                  {"failed_runs", r.failed},
                                  {"seed", o.seed},
                                  {"threads", threads},
                                  {"ranks", mpi::size()},
                                  {"wall_time_s", r.wall_time_s},
                                  {"uncertainty", uncertainty},
                                  {"metrics", stats}};
  AtomicFile js(dir / "summary.json");
  js.write(r.summary.dump(2) + "\n");
  js.commit();
  {
    std::error_code ec;
    fs::copy_file(csv.rows_path(), dir / "runs.csv", fs::copy_options::overwrite_existing, ec);
    if (ec) throw std::runtime_error(fmt::format("cannot copy {} into {}: {}", csv.rows_path().string(), dir.string(), ec.message()));
  }
  // Histograms of runs that finished: with none, there is nothing to draw.
  if (o.figures && r.failed < r.runs) {
    const std::vector<std::string> files = {"hist_max_abs_error.png", "hist_saturation_time.png",
                                            "hist_max_abs_error.svg", "hist_saturation_time.svg"};
    try {
      run_gnuplot(dir, "histograms.gp", histogram_script(scenario.windows), files);
      r.figures = files;
    } catch (const std::runtime_error& e) {
      r.figure_error = e.what();  // all or nothing: the directory keeps what it had
      return r;
    }
  }
  output.commit();
  csv.discard();  // the batch is complete: nothing left to resume
  r.written = true;
  return r;
}

}  // namespace ehs::io
