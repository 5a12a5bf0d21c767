// ehsctl sweep: a grid over any scenario keys (ehs/io/sweep.hpp), each point's cases run in
// parallel or across MPI ranks, resumable when killed.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "interrupts.hpp"
#include "scenario_options.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/checkpoint.hpp"
#include "ehs/io/mpi_batch.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/io/output_dir.hpp"
#include "ehs/io/paper_study.hpp"
#include "ehs/io/study.hpp"
#include "ehs/io/gnuplot.hpp"
#include "ehs/io/sweep.hpp"

namespace ehsctl {

namespace {

namespace fs = std::filesystem;

struct SweepOptions {
  ScenarioOptions scenario;
  std::vector<std::string> vary;  // KEY=LIST, one axis each
  std::string cases = "scenario";
  std::string metric;  // a sweep.csv column; empty: the first window's max |e|
  std::string out_dir;
  std::string resume;
  unsigned threads = 0;
  bool quiet = false;
  bool no_figures = false;
};

int sweep(const SweepOptions& o) {
  std::vector<ehs::io::SweepAxis> axes;
  ehs::io::SweepCases cases{};
  try {
    cases = ehs::io::parse_sweep_cases(o.cases);
    for (const auto& v : o.vary) {
      axes.push_back(ehs::io::parse_sweep_axis(v));
      for (std::size_t k = 0; k + 1 < axes.size(); ++k) {
        if (axes[k].key == axes.back().key) throw std::invalid_argument("--vary " + axes.back().key + " is given twice");
      }
    }
    // A key both set and varied would take the --set value at every point (--set comes last):
    // a sweep that silently varies nothing. Refused.
    for (const auto& a : axes) {
      for (const auto& set : o.scenario.sets) {
        std::string k = set.substr(0, set.find('='));
        k.erase(0, k.find_first_not_of(' '));
        k.erase(k.find_last_not_of(' ') + 1);
        if (k == a.key) {
          throw std::invalid_argument(fmt::format("--vary {0} and --set {1}: the key is both varied and set; drop "
                                                  "the --set", a.key, set));
        }
      }
      if (a.key == "simulation.integrator" && !o.scenario.integrator.empty()) {
        throw std::invalid_argument("--vary simulation.integrator and --integrator: drop --integrator");
      }
    }
  } catch (const std::invalid_argument& e) {
    print_bad_input("sweep", e);
    return kBadInput;
  }
  const auto override_of = [](const ehs::io::SweepAxis& a, const std::string& v) {
    return ehs::io::Override(a.key + "=" + v, "--vary " + a.key + "=" + v);
  };
  // Each value alone first, so that a bad one is named once; then every point, whose values
  // together must make a valid scenario (a window and a duration, say).
  for (const auto& a : axes) {
    for (const auto& v : a.values) {
      if (!resolve_scenario(o.scenario, "sweep", {override_of(a, v)})) return kBadInput;
    }
  }
  // Every point's scenario, its values together (a window and a duration, say), before
  // anything runs; resolve_scenario prints what is wrong with one.
  struct PointRefused {};
  ehs::io::SweepPlan plan;
  try {
    plan = ehs::io::plan_sweep(axes, cases,
                               [&](const std::vector<ehs::io::Override>& set) {
                                 auto s = resolve_scenario(o.scenario, "sweep", set);
                                 if (!s) throw PointRefused{};
                                 return *s;
                               },
                               "--vary");
  } catch (const PointRefused&) {
    return kBadInput;
  } catch (const std::invalid_argument& e) {
    print_bad_input("sweep", e);
    return kBadInput;
  }
  // The metric names a column of this plan's sweep.csv (its windows, its moves).
  ehs::io::SweepMetric metric;
  try {
    metric = ehs::io::sweep_metric(plan.columns, o.metric);
  } catch (const std::invalid_argument& e) {
    print_bad_input("sweep", e);
    return kBadInput;
  }
  const std::size_t per_point = plan.cases_per_point;
  const auto& columns = plan.columns;
  const auto& scenarios = plan.scenarios;

  const std::string out_dir = o.resume.empty() ? o.out_dir : o.resume;
  if (!o.resume.empty() && !o.out_dir.empty() && o.out_dir != o.resume) {
    print_bad_input("sweep", fmt::format("--out {} and --resume {}: a resumed sweep writes where it started; give "
                                         "--resume DIR alone", o.out_dir, o.resume));
    return kBadInput;
  }
  if (!out_dir.empty() && !check_output_dir("sweep", out_dir, !o.no_figures)) return kBadInput;
  const bool tty = !o.quiet && ::isatty(STDERR_FILENO) == 1 && !(ehs::io::mpi::active() && ehs::io::mpi::rank() != 0);
  if (!o.quiet) {
    std::string what;
    for (const auto& a : axes) what += fmt::format("{}{} values of {}", what.empty() ? "" : " x ", a.values.size(), a.key);
    fmt::print(stderr, "ehsctl sweep: {} ({} points), {} case{} each ...\n", what, plan.point_values.size(), per_point,
               per_point == 1 ? "" : "s");
  }
  // One case, as it travels between ranks: its row of sweep.csv.
  const auto compute = [&](std::size_t i) {
    ehs::NullSink sink;
    return plan.row(i, ehs::run_scenario(scenarios[i], sink));
  };
  const std::string header = columns.header();
  if (ehs::io::mpi::active() && ehs::io::mpi::rank() != 0) {
    ehs::io::mpi::distribute(0, scenarios.size(), o.threads, compute, [](std::size_t, std::string&&) {});
    return kOk;
  }
  // With --out the rows grow in a checkpoint (--resume continues a killed sweep); rows leave in
  // case order whatever finishes first.
  std::vector<std::string> rows(scenarios.size());
  std::unique_ptr<ehs::io::RowCheckpoint> checkpoint;
  std::size_t first = 0;
  try {
    if (!out_dir.empty()) {
      std::string vary;
      for (const auto& v : o.vary) vary += v + "\n";
      const ehs::io::BatchIdentity identity = {{"command", "sweep"},
                                               {"scenario", ehs::io::text_hash(ehs::io::to_toml(scenarios.front()))},
                                               {"vary", vary},
                                               {"cases", o.cases}};
      checkpoint = std::make_unique<ehs::io::RowCheckpoint>(out_dir, "sweep.csv", identity, header, scenarios.size(),
                                                          !o.resume.empty());
      first = checkpoint->resumed_rows();
    }
  } catch (const std::invalid_argument& e) {
    print_bad_input("sweep", e);
    ehs::io::mpi::abort(kBadInput);
    return kBadInput;
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "ehsctl sweep: {}\n", e.what());
    ehs::io::mpi::abort(kFailure);
    return kFailure;
  }
  if (checkpoint && first > 0) {
    std::ifstream in(checkpoint->rows_path());
    std::string line;
    std::getline(in, line);
    for (std::size_t i = 0; i < first && std::getline(in, line); ++i) rows[i] = line + "\n";
  }
  std::size_t next_to_write = first;
  std::size_t done = first;
  const auto started = std::chrono::steady_clock::now();
  const auto consume = [&](std::size_t i, std::string&& row) {
    rows[i] = std::move(row);
    ++done;
    if (tty) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      const double rate = el > 0 ? static_cast<double>(done - first) / el : 0.0;
      const double eta = rate > 0 ? static_cast<double>(scenarios.size() - done) / rate : 0.0;
      const auto fill = static_cast<std::size_t>(30.0 * static_cast<double>(done) / static_cast<double>(scenarios.size()));
      fmt::print(stderr, "\r[{:<30}] {}/{} cases, ETA {:.0f} s   {}", std::string(fill, '#'), done, scenarios.size(), eta,
                 done == scenarios.size() ? "\n" : "");
    }
    if (!checkpoint) return;
    while (next_to_write < rows.size() && !rows[next_to_write].empty()) checkpoint->append(rows[next_to_write++]);
    checkpoint->checkpoint();
  };
  if (checkpoint) {
    set_interrupt_hint(fmt::format("ehsctl sweep: the finished cases are kept in {}/{}; continue with the same command "
                                   "and --resume {}{}",
                                   out_dir, ehs::io::kPartialDirName, out_dir,
                                   o.resume.empty() ? " in place of --out" : ""));
  }
  try {
    ehs::io::mpi::distribute(first, scenarios.size(), o.threads, compute, consume);
  } catch (const std::exception& e) {
    fmt::print(stderr, "ehsctl sweep: {}\n", e.what());
    ehs::io::mpi::abort(kFailure);
    return kFailure;
  }
  if (checkpoint) checkpoint->checkpoint(true);

  std::vector<ehs::io::SweepRow> parsed;
  std::string csv = header;
  for (const auto& r : rows) {
    parsed.push_back(ehs::io::parse_sweep_row(columns, r));
    csv += r;
  }
  const std::string md = ehs::io::sweep_markdown(columns, metric, parsed, cases);
  std::vector<std::string> figures;
  std::string figure_error;
  if (!out_dir.empty()) {
    ehs::io::OutputDir out(out_dir);
    ehs::io::write_file_atomically(out.stage() / "sweep.csv", csv);
    ehs::io::write_file_atomically(out.stage() / "sweep.md", md);
    ehs::io::write_file_atomically(out.stage() / "summary.json", ehs::io::sweep_summary_json(columns, metric, axes, parsed, cases));
    if (!o.no_figures && ehs::io::gnuplot_available()) {
      try {
        figures = ehs::io::write_sweep_figures(out.stage(), metric, axes, parsed);
      } catch (const std::runtime_error& e) {
        figure_error = e.what();  // the tables stand without them
      }
    }
    out.commit();
    checkpoint->discard();
  }
  if (!figure_error.empty()) fmt::print(stderr, "ehsctl sweep: no figures: {}\n", figure_error);
  if (!o.quiet) {
    fmt::print("{}", md);
    for (const auto* best : ehs::io::best_rows(metric, parsed)) {
      std::string at;
      for (std::size_t k = 0; k < columns.keys.size(); ++k) at += fmt::format("{}{}={}", k ? ", " : "", columns.keys[k], best->values[k]);
      fmt::print("best {}: {} ({} {}{}{})\n", best->case_name, at, metric.label, metric.shown(best->value(metric)),
                 metric.unit.empty() ? "" : " ", metric.unit);
    }
    if (cases == ehs::io::SweepCases::paper && ehs::io::paper_window_error_m(scenarios.front())) {
      fmt::print("paper: {:.2f} mm with NN, {:.2f} mm without, improvement {:.2f} %\n",
                 ehs::io::kPaperWindowErrorProposedM * 1e3, ehs::io::kPaperWindowErrorWithoutNnM * 1e3,
                 ehs::io::kPaperImprovement * 100.0);
    }
    if (!out_dir.empty()) {
      std::string extra;
      for (const auto& f : figures) extra += ", " + f;
      fmt::print("wrote {}/sweep.csv, sweep.md, summary.json{}\n", out_dir, extra);
    }
  }
  return kOk;
}

}  // namespace

Command add_sweep_command(CLI::App& app) {
  auto opts = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run the scenario over a grid of values of any of its keys (each --vary is one axis; the\n"
      "points are every combination), in parallel, and print the metrics of each case: max |e|\n"
      "over the scenario's first metrics window (the whole run without one), RMS e, the time\n"
      "saturated and, for step and S-curve references, the step response, and the best point of\n"
      "each case (--metric chooses the column it minimises). --cases paper runs the paper's law\n"
      "with and without its NN term at each point, with the improvement.\n"
      "A run that diverges is reported as such; the sweep goes on.");
  add_scenario_options(*cmd, opts->scenario);
  cmd->add_option("--vary", opts->vary,
                  "KEY=V1,V2,... | KEY=linspace(A,B,N) | KEY=logspace(A,B,N); repeat for a grid over several keys")
      ->required()
      ->type_name("KEY=LIST");
  cmd->add_option("--cases", opts->cases, "scenario (one case per point) or paper (with and without the NN term)")
      ->capture_default_str();
  cmd->add_option("--metric", opts->metric,
                  "The sweep.csv column that the table leads with, the figures show and the best point\n"
                  "minimises: max_abs_error_m, rms_error_m, window_K_rms_error_m, settling_time_s, ...\n"
                  "(default: window_0_max_abs_error_m, or max_abs_error_m without a metrics window)")
      ->type_name("COLUMN");
  cmd->add_option("--out", opts->out_dir,
                  "Also write DIR/sweep.csv (one row per case), sweep.md, summary.json and the figures")
      ->type_name("DIR")
      ->check(non_empty_directory());
  cmd->add_option("--resume", opts->resume,
                  "Continue the sweep killed part-way in DIR (same scenario, overrides, --vary and --cases)")
      ->type_name("DIR")
      ->check(non_empty_directory());
  cmd->add_option("--threads", opts->threads, "Threads (0: one per core)")->capture_default_str();
  cmd->add_flag("--no-figures", opts->no_figures, "Write no figures");
  cmd->add_flag("-q,--quiet", opts->quiet, "Print nothing on success (no progress bar)");
  cmd->footer(
      "Examples:\n"
      "  ehsctl sweep --cases paper --vary controller.xi=1e-10,1e-8,1e-6,1e-4,1e-3\n"
      "  ehsctl sweep --cases paper --vary 'controller.sigma_input_scale_per_pa=logspace(1e-6,1e-3,4)'\n"
      "  ehsctl sweep --set controller.type=pid --vary pid.k_p=25,50,75,100 --vary pid.k_i=1000,2000,3000 --out results/pid\n"
      "  ehsctl sweep --set controller.type=pid --vary pid.k_p=25,50,100 --metric rms_error_m\n"
      "  ehsctl sweep scenarios/scurve_load_step.toml --vary 'plant.mass_kg=linspace(2,8,4)' --out results/mass\n"
      "  ehsctl sweep --vary valve.law=signed,unsigned");
  return [opts] { return sweep(*opts); };
}

}  // namespace ehsctl
