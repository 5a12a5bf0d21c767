// ehsctl compare: several controllers on the same scenario, with a table and overlay figures.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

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
  std::vector<std::string> more_files;  ///< scenario files after the first: a comparison of files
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
  if (!o.more_files.empty()) {
    // Scenario files side by side, each with its own law and gains.
    if (o.controllers_given) {
      print_bad_input("compare", "--controllers: with several scenario files each runs its own law "
                                 "(controller.type of the file); give one file to compare laws on it");
      return kBadInput;
    }
    std::vector<std::filesystem::path> files{o.scenario.file};
    for (const auto& f : o.more_files) files.emplace_back(f);
    const auto labels = ehs::io::scenario_labels(files);
    opts.scenarios.push_back({labels[0], base});
    for (std::size_t i = 1; i < files.size(); ++i) {
      ScenarioOptions one = o.scenario;
      one.file = files[i].string();
      const auto s = resolve_scenario(one, "compare");
      if (!s) return kBadInput;
      opts.scenarios.push_back({labels[i], *s});
    }
    if (opts.scenarios.size() > 8) {
      print_bad_input("compare", fmt::format("{} scenario files: compare at most 8 side by side", opts.scenarios.size()));
      return kBadInput;
    }
  }
  opts.out_dir = o.out_dir;
  opts.figures = !o.no_figures;
  opts.threads = o.threads;
  opts.format = ehs::io::parse_table_format(o.format);
  if (!check_output_dir("compare", opts.out_dir.string(), opts.figures)) return kBadInput;
  if (!o.quiet) {
    if (opts.scenarios.empty()) {
      fmt::print("ehsctl compare: {}, {} controllers ({} mode, reference {}) ...\n", base.name,
                 opts.controllers.size(), ehs::to_string(base.sim.mode), ehs::to_string(base.reference.type));
    } else {
      std::string list;
      for (const auto& c : opts.scenarios) {
        list += fmt::format("{}{} ({})", list.empty() ? "" : ", ", c.label, ehs::to_string(c.scenario.controller_type));
      }
      fmt::print("ehsctl compare: {} scenario files side by side: {} ...\n", opts.scenarios.size(), list);
    }
    std::fflush(stdout);
  }
  if (!o.quiet) {
    for (std::size_t i = 1; i < opts.scenarios.size(); ++i) {
      const auto differ = ehs::io::experiment_differences(opts.scenarios[0].scenario, opts.scenarios[i].scenario);
      if (differ.empty()) continue;
      std::string list;
      for (const auto& d : differ) list += (list.empty() ? "[" : ", [") + d + "]";
      fmt::print(stderr,
                 "ehsctl compare: warning: {} and {} differ in {}, not only in their laws: the table compares "
                 "different experiments\n",
                 opts.scenarios[0].label, opts.scenarios[i].label, list);
    }
  }
  // Every controller must accept the scenario (its gains and mode) before anything runs.
  for (const auto t : o.more_files.empty() ? opts.controllers : std::vector<ehs::ControllerType>{}) {
    ehs::Scenario s = base;
    s.controller_type = t;
    try {
      s.validate();
    } catch (const std::invalid_argument& e) {
      print_bad_input("compare", fmt::format("controller {}: {}", ehs::to_string(t), e.what()));
      return kBadInput;
    }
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
    fmt::print("wrote {}/<{}>/{}, summary.json, table.md, {}{}\n", o.out_dir,
               opts.scenarios.empty() ? "controller" : "case",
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
      "simulation; each with its own gains from the scenario), or several scenario files side by\n"
      "side (each its own law and gains: the tuned.toml of several tunings), and write each time series,\n"
      "summary.json (one case per controller), table.md and table.csv (max |e|, RMS e, IAE,\n"
      "e_F over the final cycle, control energy, saturation time, chattering index) and overlay\n"
      "figures of y_d and y, of e and of u.");
  add_scenario_options(*cmd, opts->scenario);
  cmd->add_option("more", opts->more_files,
                  "More scenario files: compare the files side by side, each running its own law and gains\n"
                  "(--set applies to every one)")
      ->type_name("SCENARIO ...");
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
      "  ehsctl compare results/tune_pid/tuned.toml results/tune_paper/tuned.toml --out results/tuned\n"
      "docs/comparison.md gives the results on the paper scenario and two harder ones.");
  return [opts] { return compare(*opts); };
}

}  // namespace ehsctl
