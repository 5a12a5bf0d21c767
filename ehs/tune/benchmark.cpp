#include "ehs/tune/benchmark.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "ehs/core/analysis/metrics.hpp"
#include "ehs/core/sim/run.hpp"
#include "ehs/core/sim/uncertainty.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/checkpoint.hpp"
#include "ehs/io/gnuplot.hpp"
#include "ehs/io/montecarlo.hpp"
#include "ehs/io/mpi_batch.hpp"
#include "ehs/io/output_dir.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/io/summary.hpp"
#include "ehs/tune/gain_space.hpp"
#include "ehs/tune/metric_expression.hpp"
#include "ehs/tune/tuner.hpp"

namespace ehs::tune {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<ControllerType> laws_of(const BenchmarkOptions& o) {
  if (!o.laws.empty()) return o.laws;
  const auto all = ControllerType::all();
  return {all.begin(), all.end()};
}

// The tuning of one cell: the law's own ranges, and the benchmark's budget, objective,
// constraints and plants. One thread: the cells are the batch's parallelism.
TuneOptions tune_options(const BenchmarkOptions& o, ControllerType law) {
  TuneOptions t;
  t.gains = default_gains(law);
  t.objective = o.objective;
  t.constraints = o.constraints;
  t.robust = o.robust;
  t.max_evals = o.max_evals;
  t.threads = 1;
  t.seed = o.seed;
  t.across_ranks = false;  // the cells are what the ranks share
  return t;
}

Scenario with_law(const Scenario& task, ControllerType law) {
  Scenario s = task;
  s.controller_type = law;
  return s;
}

double json_number(const json& j) { return j.is_number() ? j.get<double>() : kNaN; }
json number_json(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The held-out plants: plant k is the true plant of Monte Carlo run robust + k of the same
// seed, so that they are never the plants tuned on and `ehsctl montecarlo` draws them again.
HeldOutScore score_held_out(const Scenario& tuned, const BenchmarkOptions& o,
                            const std::vector<MetricConstraint>& constraints, bool& constraints_hold) {
  HeldOutScore h;
  h.plants = o.held_out;
  std::vector<Metrics> ran;
  std::vector<double> rms;
  for (std::size_t k = 0; k < o.held_out; ++k) {
    if (o.cancel != nullptr && o.cancel->load(std::memory_order_relaxed)) throw io::BatchCancelled();
    const std::size_t run = o.robust + k;
    Scenario s = tuned;
    RunStream stream(o.seed, run);
    s.nominal_plant = tuned.nominal();
    s.plant = draw_plant(tuned.plant, tuned.uncertainty, stream);
    struct Discard {
      void operator()(const Sample&) const noexcept {}
    } sink;
    const auto out = run_scenario(s, sink, run, o.seed);
    if (out.sim.status != SimStatus::ok) {
      if (h.failed++ == 0) h.first_failure = fmt::format("plant {}: {}", k, io::describe_stop(out.sim));
      continue;
    }
    ran.push_back(out.metrics);
    rms.push_back(out.metrics.rms_error_m);
    h.max_abs_error_m = std::max(h.max_abs_error_m, out.metrics.max_abs_error_m);
    h.chattering_mean += out.metrics.chattering_index;
    h.chattering_max = std::max(h.chattering_max, out.metrics.chattering_index);
    h.saturation_mean += out.metrics.saturation_time_fraction;
    h.saturation_max = std::max(h.saturation_max, out.metrics.saturation_time_fraction);
  }
  if (ran.empty()) {
    h.rms_mean_m = h.rms_p95_m = h.max_abs_error_m = kNaN;
    h.chattering_mean = h.chattering_max = h.saturation_mean = h.saturation_max = kNaN;
    constraints_hold = false;
    return h;
  }
  const auto n = static_cast<double>(ran.size());
  double sum = 0.0;
  for (const double r : rms) sum += r;
  h.rms_mean_m = sum / n;
  h.rms_p95_m = percentile(rms, 0.95);
  h.chattering_mean /= n;
  h.saturation_mean /= n;
  constraints_hold = true;
  for (const auto& c : constraints) constraints_hold = constraints_hold && c.violation(ran) <= 0.0;
  return h;
}

BenchmarkCell run_cell(const BenchmarkTask& task, ControllerType law, const BenchmarkOptions& o) {
  const Scenario base = with_law(task.scenario, law);
  TuneOptions to = tune_options(o, law);
  if (o.cancel != nullptr && o.cancel->load(std::memory_order_relaxed)) throw io::BatchCancelled();
  const TuneResult r = tune(base, to);
  BenchmarkCell c;
  c.task = task.name;
  c.law = std::string(to_string(law));
  c.tune_status = r.status;
  c.feasible = r.best.feasible;
  c.tuned_objective = r.best.objective;
  c.evaluations = r.history.size();
  for (const auto& g : to.gains) c.gain_keys.push_back(g.key);
  c.gains = r.best.gains;
  Scenario tuned = base;
  write_gains(to.gains, r.best.gains, tuned);
  std::vector<MetricConstraint> constraints;
  for (const auto& text : o.constraints) constraints.emplace_back(text, tuned.windows.size());
  bool hold = false;
  c.held_out = score_held_out(tuned, o, constraints, hold);
  c.status = !c.feasible                ? "infeasible"
             : c.held_out.failed > 0    ? "diverged"
             : !hold                    ? "held_out_constraints"
                                        : "ok";
  std::string head = fmt::format("# Tuned by ehsctl benchmark on task {} ({}): {} candidates, objective {}", task.name,
                                 c.tune_status, c.evaluations, o.objective);
  for (const auto& text : o.constraints) head += fmt::format("; subject to {}", text);
  head += fmt::format("\n# {} plants tuned on, seed {}.\n", o.robust, o.seed);
  c.tuned_toml = head + io::to_toml(tuned);
  return c;
}

std::string mm(double v_m) { return std::isfinite(v_m) ? fmt::format("{:.4g}", v_m * 1e3) : "-"; }
std::string frac(double v) { return std::isfinite(v) ? fmt::format("{:.3g}", v) : "-"; }
std::string pct(double v) { return std::isfinite(v) ? fmt::format("{:.1f}", v * 100.0) : "-"; }

// The law of a row with the lowest held-out mean RMS among the cells that are "ok".
const BenchmarkCell* best_of(const std::vector<const BenchmarkCell*>& cells) {
  const BenchmarkCell* best = nullptr;
  for (const auto* c : cells) {
    if (c->status != "ok") continue;
    if (best == nullptr || c->held_out.rms_mean_m < best->held_out.rms_mean_m) best = c;
  }
  return best;
}

std::string table_csv(const BenchmarkResult& r) {
  std::string out =
      "task,law,status,tune_status,evaluations,tuned_objective,held_out_plants,held_out_failed,rms_mean_m,rms_p95_m,"
      "max_abs_error_m,chattering_mean,chattering_max,saturation_mean,saturation_max\n";
  const auto num = [](double v) { return std::isfinite(v) ? fmt::format("{:.17g}", v) : std::string(); };
  for (const auto& c : r.cells) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", c.task, c.law, c.status, c.tune_status,
                       c.evaluations, num(c.tuned_objective), c.held_out.plants, c.held_out.failed,
                       num(c.held_out.rms_mean_m), num(c.held_out.rms_p95_m), num(c.held_out.max_abs_error_m),
                       num(c.held_out.chattering_mean), num(c.held_out.chattering_max),
                       num(c.held_out.saturation_mean), num(c.held_out.saturation_max));
  }
  return out;
}

// For each task, its cells in law order.
std::vector<std::vector<const BenchmarkCell*>> by_task(const BenchmarkResult& r) {
  std::vector<std::vector<const BenchmarkCell*>> rows(r.tasks.size());
  for (std::size_t t = 0; t < r.tasks.size(); ++t) {
    for (std::size_t l = 0; l < r.laws.size(); ++l) rows[t].push_back(&r.cells[t * r.laws.size() + l]);
  }
  return rows;
}

// The best other law's held-out RMS over PID's (the target: at most 0.5), and that law;
// NaN unless both cells are ok.
double over_pid(const std::vector<const BenchmarkCell*>& row, const BenchmarkCell*& best_model) {
  const BenchmarkCell* pid = nullptr;
  std::vector<const BenchmarkCell*> others;
  for (const auto* c : row) {
    if (c->law == "pid") {
      pid = c;
    } else {
      others.push_back(c);
    }
  }
  best_model = best_of(others);
  if (pid == nullptr || pid->status != "ok" || best_model == nullptr) return kNaN;
  return best_model->held_out.rms_mean_m / pid->held_out.rms_mean_m;
}

std::string table_markdown(const BenchmarkResult& r, const BenchmarkOptions& o) {
  std::string out = fmt::format(
      "# ehsctl benchmark\n\nEach law tuned on each task with {} candidates on {} plants (objective {}; {}), then "
      "run on {} held-out plants. A cell: held-out mean RMS error [mm] (p95), max |e| [mm], chattering (max), "
      "saturated [%] (max); its status when not ok. **Bold**: the task's best law.\n\n",
      o.max_evals, o.robust, o.objective, fmt::join(o.constraints, ", "), o.held_out);
  out += "| law |";
  for (const auto& t : r.tasks) out += fmt::format(" {} |", t);
  out += "\n|---|";
  for (std::size_t t = 0; t < r.tasks.size(); ++t) out += "---|";
  out += "\n";
  const auto rows = by_task(r);
  std::vector<const BenchmarkCell*> best(r.tasks.size());
  for (std::size_t t = 0; t < r.tasks.size(); ++t) best[t] = best_of(rows[t]);
  for (std::size_t l = 0; l < r.laws.size(); ++l) {
    out += fmt::format("| {} |", r.laws[l]);
    for (std::size_t t = 0; t < r.tasks.size(); ++t) {
      const BenchmarkCell& c = *rows[t][l];
      const HeldOutScore& h = c.held_out;
      std::string cell = fmt::format("{} ({}), {}, {}, {}", mm(h.rms_mean_m), mm(h.rms_p95_m), mm(h.max_abs_error_m),
                                     frac(h.chattering_max), pct(h.saturation_max));
      if (best[t] == &c) cell = "**" + cell + "**";
      if (c.status != "ok") cell += " " + c.status;
      out += " " + cell + " |";
    }
    out += "\n";
  }
  out += "| best other law / PID |";
  for (std::size_t t = 0; t < r.tasks.size(); ++t) {
    const BenchmarkCell* model = nullptr;
    const double ratio = over_pid(rows[t], model);
    out += std::isfinite(ratio) ? fmt::format(" {:.3g} ({}) |", ratio, model->law) : std::string(" - |");
  }
  out += "\n";
  return out;
}

json summary_json(const BenchmarkResult& r, const BenchmarkOptions& o) {
  json tasks = json::array();
  const auto rows = by_task(r);
  for (std::size_t t = 0; t < r.tasks.size(); ++t) {
    const BenchmarkCell* model = nullptr;
    const double ratio = over_pid(rows[t], model);
    const BenchmarkCell* best = best_of(rows[t]);
    tasks.push_back({{"task", r.tasks[t]},
                     {"source", o.tasks[t].source},
                     {"best_law", best != nullptr ? json(best->law) : json(nullptr)},
                     {"best_model_based_law", model != nullptr ? json(model->law) : json(nullptr)},
                     {"best_model_based_over_pid_rms", number_json(ratio)}});
  }
  json cells = json::array();
  for (const auto& c : r.cells) {
    json j = to_json(c);
    j.erase("tuned_toml");
    j["tuned_scenario"] = fmt::format("tuned/{}/{}.toml", c.task, c.law);
    cells.push_back(std::move(j));
  }
  return {{"ehsctl_version", EHS_VERSION},
          {"command", "benchmark"},
          {"laws", r.laws},
          {"max_evals", o.max_evals},
          {"robust", o.robust},
          {"held_out", o.held_out},
          {"objective", o.objective},
          {"constraints", o.constraints},
          {"seed", o.seed},
          {"tasks", tasks},
          {"cells", cells},
          {"wall_time_s", r.wall_time_s}};
}

// log10 of each cell's held-out RMS in mm, law × task: a box per cell (an infeasible one left blank).
void write_heatmap(const fs::path& dir, const BenchmarkResult& r) {
  std::string data;
  const auto rows = by_task(r);
  for (std::size_t l = 0; l < r.laws.size(); ++l) {
    for (std::size_t t = 0; t < r.tasks.size(); ++t) {
      const BenchmarkCell& c = *rows[t][l];
      const double v = c.status == "infeasible" || !std::isfinite(c.held_out.rms_mean_m)
                           ? kNaN
                           : std::log10(c.held_out.rms_mean_m * 1e3);
      data += fmt::format("{} {} {}\n", t, l, std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string("NaN"));
    }
    data += "\n";
  }
  io::write_file_atomically(dir / "heatmap.dat", data);
  std::string xtics;
  for (std::size_t t = 0; t < r.tasks.size(); ++t) {
    xtics += fmt::format("{}{} {}", t == 0 ? "" : ", ", io::gnuplot_quote(r.tasks[t]), t);
  }
  std::string ytics;
  for (std::size_t l = 0; l < r.laws.size(); ++l) {
    ytics += fmt::format("{}{} {}", l == 0 ? "" : ", ", io::gnuplot_quote(r.laws[l]), l);
  }
  std::string labels;
  for (std::size_t l = 0; l < r.laws.size(); ++l) {
    for (std::size_t t = 0; t < r.tasks.size(); ++t) {
      const BenchmarkCell& c = *rows[t][l];
      const std::string text = c.status == "infeasible" ? "infeasible"
                               : c.status == "ok"        ? mm(c.held_out.rms_mean_m)
                                                         : mm(c.held_out.rms_mean_m) + "*";
      labels += fmt::format("set label {} at {},{} center front font ',9'\n", io::gnuplot_quote(text), t, l);
    }
  }
  const std::string body = fmt::format(
      "set title 'held-out mean RMS error [mm], log colour scale (* : a constraint broken or a run failed)'\n"
      "set xtics ({}) rotate by 20 right\nset ytics ({})\nset xrange [-0.5:{}]\nset yrange [-0.5:{}]\n"
      "set cblabel 'log10 RMS [mm]'\nset palette defined (0 '#1a9850', 1 '#fee08b', 2 '#d73027')\n"
      "set datafile missing 'NaN'\nset termoption noenhanced\nunset key\n"
      "{}plot 'heatmap.dat' using 1:2:(0.5):(0.5):3 with boxxyerror fill solid noborder lc palette\n",
      xtics, ytics, static_cast<double>(r.tasks.size()) - 0.5, static_cast<double>(r.laws.size()) - 0.5, labels);
  const std::string script =
      fmt::format("set terminal pngcairo size 1200,700\nset output {}\n{}set terminal svg size 1200,700\nset output {}\n"
                  "replot\n",
                  io::gnuplot_quote(io::pending_name("heatmap.png")), body,
                  io::gnuplot_quote(io::pending_name("heatmap.svg")));
  io::run_gnuplot(dir, "heatmap.gp", script, {"heatmap.png", "heatmap.svg"});
}

}  // namespace

json to_json(const BenchmarkCell& c) {
  const HeldOutScore& h = c.held_out;
  return {{"task", c.task},
          {"law", c.law},
          {"status", c.status},
          {"tune_status", c.tune_status},
          {"feasible", c.feasible},
          {"tuned_objective", number_json(c.tuned_objective)},
          {"evaluations", c.evaluations},
          {"gains", [&] {
             json g = json::object();
             for (std::size_t i = 0; i < c.gain_keys.size(); ++i) g[c.gain_keys[i]] = c.gains[i];
             return g;
           }()},
          {"gain_order", c.gain_keys},
          {"held_out",
           {{"plants", h.plants},
            {"failed", h.failed},
            {"first_failure", h.first_failure},
            {"rms_mean_m", number_json(h.rms_mean_m)},
            {"rms_p95_m", number_json(h.rms_p95_m)},
            {"max_abs_error_m", number_json(h.max_abs_error_m)},
            {"chattering_mean", number_json(h.chattering_mean)},
            {"chattering_max", number_json(h.chattering_max)},
            {"saturation_time_fraction_mean", number_json(h.saturation_mean)},
            {"saturation_time_fraction_max", number_json(h.saturation_max)}}},
          {"tuned_toml", c.tuned_toml}};
}

BenchmarkCell cell_from_json(const json& j) {
  BenchmarkCell c;
  c.task = j.at("task").get<std::string>();
  c.law = j.at("law").get<std::string>();
  c.status = j.at("status").get<std::string>();
  c.tune_status = j.at("tune_status").get<std::string>();
  c.feasible = j.at("feasible").get<bool>();
  c.tuned_objective = json_number(j.at("tuned_objective"));
  c.evaluations = j.at("evaluations").get<std::size_t>();
  c.gain_keys = j.at("gain_order").get<std::vector<std::string>>();
  for (const auto& k : c.gain_keys) c.gains.push_back(j.at("gains").at(k).get<double>());
  const json& h = j.at("held_out");
  c.held_out.plants = h.at("plants").get<std::size_t>();
  c.held_out.failed = h.at("failed").get<std::size_t>();
  c.held_out.first_failure = h.at("first_failure").get<std::string>();
  c.held_out.rms_mean_m = json_number(h.at("rms_mean_m"));
  c.held_out.rms_p95_m = json_number(h.at("rms_p95_m"));
  c.held_out.max_abs_error_m = json_number(h.at("max_abs_error_m"));
  c.held_out.chattering_mean = json_number(h.at("chattering_mean"));
  c.held_out.chattering_max = json_number(h.at("chattering_max"));
  c.held_out.saturation_mean = json_number(h.at("saturation_time_fraction_mean"));
  c.held_out.saturation_max = json_number(h.at("saturation_time_fraction_max"));
  c.tuned_toml = j.at("tuned_toml").get<std::string>();
  return c;
}

void check_benchmark(const BenchmarkOptions& o) {
  if (o.tasks.empty()) throw ArgumentError(kTasksArgument, "(none)", "give at least one task scenario");
  std::set<std::string> names;
  for (const auto& t : o.tasks) {
    // The name is a folder of tuned/ and a column of the tables.
    if (t.name.empty() || t.name == "." || t.name == ".." || t.name.find_first_of("/\\,|\n") != std::string::npos) {
      throw ArgumentError(kTasksArgument, t.source,
                          fmt::format("its name \"{}\" cannot name a folder of tuned/ and a table's column: give the "
                                      "scenario a name without / \\ , | or a newline",
                                      t.name));
    }
    if (!names.insert(t.name).second) {
      throw ArgumentError(kTasksArgument, t.source, fmt::format("a second task named {}: each task's file stem names "
                                                                "its row and its tuned/ folder, so they must differ",
                                                                t.name));
    }
    if (!t.scenario.uncertainty.any()) {
      throw ArgumentError(kTasksArgument, t.source,
                          "its [uncertainty] section spreads no parameter, so there are no plants to tune on or to "
                          "hold out; spread one, e.g. uncertainty.mass_kg = \"uniform 20%\"");
    }
  }
  std::set<std::string> laws;
  for (const auto law : o.laws) {
    if (!laws.insert(std::string(to_string(law))).second) {
      throw ArgumentError(kLawsArgument, std::string(to_string(law)), "is named twice");
    }
  }
  if (o.robust < 1) throw ArgumentError(kRobustArgument, std::to_string(o.robust), "must be at least 1 plant");
  if (o.held_out < 1 || o.held_out > kMaxHeldOutPlants) {
    throw ArgumentError(kHeldOutArgument, std::to_string(o.held_out),
                        fmt::format("must be between 1 and {} plants", kMaxHeldOutPlants));
  }
  // Each cell's tuning, checked as tune checks it (budget, ranges, objective, constraints).
  for (const auto& t : o.tasks) {
    for (const auto law : laws_of(o)) check_options(with_law(t.scenario, law), tune_options(o, law));
  }
}

std::vector<fs::path> suite_files(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".toml") files.push_back(e.path());
  }
  if (ec) throw std::runtime_error(fmt::format("{}: cannot list the suite: {}", dir.string(), ec.message()));
  std::sort(files.begin(), files.end());
  return files;
}

BenchmarkResult run_benchmark(const BenchmarkOptions& o) {
  check_benchmark(o);
  for (const auto& t : o.tasks) t.scenario.validate();
  const std::vector<ControllerType> laws = laws_of(o);
  const std::size_t n = o.tasks.size() * laws.size();
  const unsigned threads = static_cast<unsigned>(
      std::min<std::size_t>(o.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : o.threads, n));
  const auto compute = [&](std::size_t i) {
    return to_json(run_cell(o.tasks[i / laws.size()], laws[i % laws.size()], o)).dump();
  };
  BenchmarkResult r;
  for (const auto& t : o.tasks) r.tasks.push_back(t.name);
  for (const auto law : laws) r.laws.emplace_back(to_string(law));
  if (io::mpi::active() && io::mpi::rank() != 0) {
    io::mpi::distribute(0, n, threads, compute, [](std::size_t, std::string&&) {});
    r.worker_rank = true;
    return r;
  }
  const auto t0 = std::chrono::steady_clock::now();
  io::BatchIdentity identity = {{"command", "benchmark"},
                                {"max_evals", std::to_string(o.max_evals)},
                                {"robust", std::to_string(o.robust)},
                                {"held_out", std::to_string(o.held_out)},
                                {"seed", std::to_string(o.seed)},
                                {"objective", o.objective},
                                {"constraints", fmt::format("{}", fmt::join(o.constraints, "; "))},
                                {"laws", fmt::format("{}", fmt::join(r.laws, ","))}};
  for (const auto& t : o.tasks) identity.emplace_back("task " + t.name, io::text_hash(io::to_toml(t.scenario)));
  io::RowCheckpoint rows(o.out_dir, "cells.jsonl", identity, "# ehsctl benchmark cells, one JSON document a line\n",
                         n, o.resume);
  io::OutputDir output(o.out_dir);
  const fs::path& dir = output.stage();
  const std::size_t first = rows.resumed_rows();
  std::map<std::size_t, std::string> pending;
  std::size_t next = first;
  std::size_t done = first;
  const auto consume = [&](std::size_t i, std::string&& text) {
    pending.emplace(i, std::move(text));
    while (!pending.empty() && pending.begin()->first == next) {
      rows.append(pending.begin()->second + "\n");
      pending.erase(pending.begin());
      ++next;
    }
    rows.checkpoint();
    ++done;
    if (o.progress) o.progress(done, n);
  };
  if (o.progress && first > 0) o.progress(first, n);
  io::mpi::distribute(first, n, threads, compute, consume);
  rows.checkpoint(true);
  r.resumed_cells = first;
  r.replaced_cells = rows.replaced_rows();
  {
    std::ifstream in(rows.rows_path(), std::ios::binary);
    std::string line;
    std::getline(in, line);  // the header
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::getline(in, line)) {
        throw std::runtime_error(fmt::format("{}: cut short at cell {}", rows.rows_path().string(), i));
      }
      r.cells.push_back(cell_from_json(json::parse(line)));
    }
  }
  for (const auto& c : r.cells) {
    fs::create_directories(dir / "tuned" / c.task);
    io::write_file_atomically(dir / "tuned" / c.task / (c.law + ".toml"), c.tuned_toml);
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.table_md = table_markdown(r, o);
  io::write_file_atomically(dir / "table.md", r.table_md);
  io::write_file_atomically(dir / "table.csv", table_csv(r));
  r.summary = summary_json(r, o);
  io::write_file_atomically(dir / "summary.json", r.summary.dump(2) + "\n");
  if (o.figures) write_heatmap(dir, r);
  output.commit();
  rows.discard();
  return r;
}

}  // namespace ehs::tune
