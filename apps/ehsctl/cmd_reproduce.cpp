// ehsctl reproduce: the paper's numerical study (Section V): both cases, Figures 1-7 and the
// table of max |e| over [22, 23] s beside the paper's.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <fmt/core.h>

#include "commands.hpp"
#include "ehs/core/sim/integrator_choice.hpp"
#include "ehs/io/mat_file.hpp"
#include "scenario_options.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/gnuplot.hpp"
#include "ehs/io/reproduce.hpp"

namespace ehsctl {

namespace {

namespace fs = std::filesystem;

struct ReproduceOptions {
  ScenarioOptions scenario;
  std::string out_dir = "results/paper";
  bool no_figures = false;
  unsigned threads = 2;
  std::string format = "csv";
  bool quiet = false;
};

int reproduce(const ReproduceOptions& o) {
  const auto resolved = resolve_scenario(o.scenario, "reproduce");
  if (!resolved) return kBadInput;
  const ehs::Scenario& base = *resolved;
  const fs::path dir(o.out_dir);
  if (!check_output_dir("reproduce", o.out_dir, !o.no_figures)) return kBadInput;
  if (!o.quiet) {
    fmt::print("ehsctl reproduce: Section V, both cases ({}) ...\n", ehs::describe_integration(base));
    std::fflush(stdout);
  }
  const auto r = ehs::io::reproduce(base, {dir, !o.no_figures, o.threads, ehs::io::parse_table_format(o.format)});
  int rc = kOk;
  for (const auto& c : r.cases) {
    if (!report_case("reproduce", c)) rc = kDiverged;
  }
  if (!r.figure_error.empty()) {
    fmt::print(stderr, "ehsctl reproduce: nothing is written ({} keeps what it had): the figures failed: {}\n",
               dir.string(), r.figure_error);
    return kFailure;
  }
  if (!o.quiet) {
    fmt::print("\n{}\n", r.table_markdown);
    fmt::print("wrote {}/{{proposed,without_nn}}/{}, summary.json, table.md", dir.string(),
               ehs::io::table_files_text("timeseries", ehs::io::parse_table_format(o.format)));
    if (!r.figures.empty()) fmt::print(", fig1-fig7 (.png, .svg) and figures.gp");
    fmt::print(" ({:.2f} s and {:.2f} s of simulation)\n", r.cases[0].wall_time_s, r.cases[1].wall_time_s);
  }
  return rc;
}
}  // namespace

Command add_reproduce_command(CLI::App& app) {
  auto opts = std::make_shared<ReproduceOptions>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Reproduce the paper's numerical study (Section V): run the proposed controller and the\n"
      "one without the NN term, write both time series, summary.json, table.md and Figures 1-7\n"
      "(PNG and SVG), and print max |e| over [22, 23] s beside the paper's.");
  add_scenario_options(*cmd, opts->scenario);
  cmd->add_option("--out", opts->out_dir, "Output directory")->capture_default_str();
  cmd->add_flag("--no-figures", opts->no_figures, "Write the data and the table only (no gnuplot)");
  cmd->add_option("--format", opts->format,
                  "Tables as csv (default), mat (MAT-file v5 for MATLAB, one variable per column, instead of\n"
                  "the CSV) or both")
      ->check(CLI::IsMember({"csv", "mat", "both"}))
      ->capture_default_str();
  cmd->add_option("--threads", opts->threads, "Threads for the two cases (1 or 2)")
      ->check(CLI::Range(1u, 2u))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", opts->quiet, "Print nothing on success");
  cmd->footer(
      "Figures: 1 y vs y_d (proposed), 2 u and sat(u) (proposed), 3 the NN weight, 4 y vs y_d\n"
      "(without NN), 5 u and sat(u) (without NN), 6 both errors with a zoom on [22, 23] s,\n"
      "7 both control signals. docs/reproduction.md discusses the results.");
  return [opts] { return reproduce(*opts); };
}

}  // namespace ehsctl
