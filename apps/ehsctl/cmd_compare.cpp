// ehsctl compare: several controllers on the same scenario, with a table and overlay figures.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/core.h>

#include "commands.hpp"
#include "ehs/io/mat_file.hpp"
#include "scenario_options.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/compare.hpp"
#include "ehs/io/gnuplot.hpp"

namespace ehsctl {

namespace {

struct CompareCliOptions {
  ScenarioOptions scenario;
  std::string controllers;
  bool controllers_given = false;
  std::string out_dir = "results/compare";
  bool no_figures = false;
  unsigned threads = 2;
  std::string format = "csv";
  bool quiet = false;
};

int compare(const CompareCliOptions& o) {
  ehs::io::CompareOptions opts;
  if (o.out_dir.empty()) {
    print_bad_input("compare", "--out must name a directory, got an empty string");
    return kBadInput;
  }
  if (o.controllers_given && o.controllers.find_first_not_of(" ,") == std::string::npos) {
    print_bad_input("compare", fmt::format("--controllers '{}': name at least one controller, e.g. "
                                           "--controllers robust_nn_backstepping,pid (ehsctl controllers lists them)",
                                           o.controllers));
    return kBadInput;
  }
  if (!o.controllers.empty()) {
    try {
      opts.controllers = ehs::io::parse_controller_list(o.controllers);
    } catch (const std::invalid_argument& e) {
      print_bad_input("compare", std::string("--controllers ") + o.controllers + ": " + e.what() +
                                     " (ehsctl controllers lists them)");
      return kBadInput;
    }
  }
  const auto resolved = resolve_scenario(o.scenario, "compare");
  if (!resolved) return kBadInput;
  const ehs::Scenario& base = *resolved;
  // Every controller must accept the scenario (its gains and mode) before anything runs.
  for (const auto t : opts.controllers) {
    ehs::Scenario s = base;
    s.controller_type = t;
    try {
      s.validate();
    } catch (const std::invalid_argument& e) {
      print_bad_input("compare", fmt::format("controller {}: {}", ehs::to_string(t), e.what()));
      return kBadInput;
    }
  }
  opts.out_dir = o.out_dir;
  opts.figures = !o.no_figures;
  opts.threads = o.threads;
  opts.format = ehs::io::parse_table_format(o.format);
  if (!check_output_dir("compare", opts.out_dir.string(), opts.figures)) return kBadInput;
  if (!o.quiet) {
    fmt::print("ehsctl compare: {}, {} controllers ({} mode, reference {}) ...\n", base.name, opts.controllers.size(),
               ehs::to_string(base.sim.mode), ehs::to_string(base.reference.type));
    std::fflush(stdout);
  }
  ehs::io::Comparison r;
  try {
    r = ehs::io::compare(base, opts);
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "ehsctl compare: {}\n", e.what());
    return kFailure;
  }
  int rc = kOk;
  for (const auto& c : r.cases) {
    if (!report_case("compare", c)) rc = kDiverged;
  }
  if (!r.figure_error.empty()) {
    fmt::print(stderr, "ehsctl compare: nothing is written ({} keeps what it had): the figures failed: {}\n",
               o.out_dir, r.figure_error);
    return kFailure;
  }
  if (!o.quiet) {
    fmt::print("\n{}\n", r.table_markdown);
    fmt::print("wrote {}/<controller>/{}, summary.json, table.md, {}{}\n", o.out_dir,
               ehs::io::table_files_text("timeseries", opts.format), ehs::io::table_files_text("table", opts.format),
               r.figures.empty() ? "" : ", compare_{tracking,error,control} (.png, .svg) and figures.gp");
  }
  return rc;
}

}  // namespace

Command add_compare_command(CLI::App& app) {
  auto opts = std::make_shared<CompareCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Run several controllers on the same scenario (same plant, reference, load, sensor and\n"
      "simulation; each with its own gains from the scenario) and write each time series,\n"
      "summary.json (one case per controller), table.md and table.csv (max |e|, RMS e, IAE,\n"
      "e_F over the final cycle, control energy, saturation time, chattering index) and overlay\n"
      "figures of y_d and y, of e and of u.");
  add_scenario_options(*cmd, opts->scenario);
  cmd->add_option_function<std::string>(
      "--controllers",
      [o = opts.get()](const std::string& v) {
        o->controllers = v;
        o->controllers_given = true;
      },
      "Comma-separated names (ehsctl controllers); default: all of them");
  cmd->add_option("--out", opts->out_dir, "Output directory")->capture_default_str();
  cmd->add_flag("--no-figures", opts->no_figures, "Write the data and the tables only (no gnuplot)");
  cmd->add_option("--format", opts->format,
                  "Tables as csv (default), mat (MAT-file v5 for MATLAB, one variable per column, instead of\n"
                  "the CSV) or both")
      ->check(CLI::IsMember({"csv", "mat", "both"}))
      ->capture_default_str();
  cmd->add_option("--threads", opts->threads, "Threads")->check(CLI::Range(1u, 64u))->capture_default_str();
  cmd->add_flag("-q,--quiet", opts->quiet, "Print nothing on success");
  cmd->footer(
      "Examples:\n"
      "  ehsctl compare --controllers robust_nn_backstepping,pid,backstepping\n"
      "  ehsctl compare scenarios/fast_sine.toml --out results/fast_sine\n"
      "docs/comparison.md gives the results on the paper scenario and two harder ones.");
  return [opts] { return compare(*opts); };
}

}  // namespace ehsctl
