// ehsctl reproduce: the paper's numerical study (Section V): both cases, Figures 1-7 and the
// table of max |e| over [22, 23] s beside the paper's.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "scenario_options.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/gnuplot.hpp"
#include "ehs/io/paper_figures.hpp"
#include "ehs/io/paper_study.hpp"
#include "ehs/io/study.hpp"

namespace ehsctl {

namespace {

namespace fs = std::filesystem;

struct ReproduceOptions {
  ScenarioOptions scenario;
  std::string out_dir = "results/paper";
  bool no_figures = false;
  unsigned threads = 2;
  bool quiet = false;
};

std::string mm(std::optional<double> v) { return v ? fmt::format("{:.4f} mm", *v * 1e3) : "not reached"; }

// The error table, as Markdown (printed, and written to table.md).
std::string error_table(const std::vector<ehs::io::CaseRun>& runs, const ehs::Scenario& base) {
  const auto ours_with = ehs::io::paper_window_error(runs[0].summary);
  const auto ours_without = ehs::io::paper_window_error(runs[1].summary);
  const bool paper = ehs::io::paper_window_error_m(base).has_value();
  auto rel = [](std::optional<double> ours, double theirs) {
    return ours ? fmt::format("{:+.1f} %", (*ours - theirs) / theirs * 100.0) : std::string("-");
  };
  std::string t;
  t += "| case | max \\|e\\| over [22, 23] s, ehsctl | paper | ehsctl vs paper |\n";
  t += "|---|---|---|---|\n";
  if (paper) {
    t += fmt::format("| proposed (with the NN term) | {} | {:.2f} mm | {} |\n", mm(ours_with),
                     ehs::io::kPaperWindowErrorProposedM * 1e3, rel(ours_with, ehs::io::kPaperWindowErrorProposedM));
    t += fmt::format("| without the NN term | {} | {:.2f} mm | {} |\n", mm(ours_without),
                     ehs::io::kPaperWindowErrorWithoutNnM * 1e3,
                     rel(ours_without, ehs::io::kPaperWindowErrorWithoutNnM));
  } else {
    t += fmt::format("| proposed (with the NN term) | {} | n/a | - |\n", mm(ours_with));
    t += fmt::format("| without the NN term | {} | n/a | - |\n", mm(ours_without));
  }
  const std::string ours_imp =
      ours_with && ours_without ? fmt::format("{:.2f} %", ehs::io::improvement(*ours_with, *ours_without) * 100.0)
                                : std::string("-");
  const std::string diff =
      ours_with && ours_without && paper
          ? fmt::format("{:+.2f} points",
                        (ehs::io::improvement(*ours_with, *ours_without) - ehs::io::kPaperImprovement) * 100.0)
          : std::string("-");
  t += fmt::format("| improvement from the NN term | {} | {} | {} |\n", ours_imp,
                   paper ? fmt::format("{:.2f} %", ehs::io::kPaperImprovement * 100.0) : "n/a", diff);
  if (!paper) t += "\nThe scenario's plant, valve, gains or reference differ from the paper's, so its numbers are not shown.\n";
  return t;
}

std::string comparison_json(const std::vector<ehs::io::CaseRun>& runs, const ehs::Scenario& base) {
  using nlohmann::json;
  json cases = json::array();
  const double paper_values[2] = {ehs::io::kPaperWindowErrorProposedM, ehs::io::kPaperWindowErrorWithoutNnM};
  const bool paper = ehs::io::paper_window_error_m(base).has_value();
  std::optional<double> ours[2];
  for (int i = 0; i < 2; ++i) {
    ours[i] = ehs::io::paper_window_error(runs[static_cast<std::size_t>(i)].summary);
    json c = {{"name", runs[static_cast<std::size_t>(i)].summary.name}};
    c["max_abs_error_m"] = ours[i] ? json(*ours[i]) : json(nullptr);
    c["paper_max_abs_error_m"] = paper ? json(paper_values[i]) : json(nullptr);
    c["relative_difference"] =
        ours[i] && paper ? json((*ours[i] - paper_values[i]) / paper_values[i]) : json(nullptr);
    cases.push_back(c);
  }
  json imp = {{"ours", ours[0] && ours[1] ? json(ehs::io::improvement(*ours[0], *ours[1])) : json(nullptr)},
              {"paper", paper ? json(ehs::io::kPaperImprovement) : json(nullptr)}};
  return json{{"paper_comparison",
               {{"window_s", {ehs::io::kPaperWindow.t0_s, ehs::io::kPaperWindow.t1_s}},
                {"comparable", paper},
                {"cases", cases},
                {"improvement", imp}}}}
      .dump();
}

int reproduce(const ReproduceOptions& o) {
  if (o.out_dir.empty()) {
    print_bad_input("reproduce", "--out must name a directory, got an empty string");
    return kBadInput;
  }
  const auto resolved = resolve_scenario(o.scenario, "reproduce");
  if (!resolved) return kBadInput;
  const ehs::Scenario& base = *resolved;
  const fs::path dir(o.out_dir);
  try {
    ehs::io::ensure_writable_directory(dir / "proposed");
    ehs::io::ensure_writable_directory(dir / "without_nn");
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "ehsctl reproduce: {}\n", e.what());
    return kBadInput;
  }
  if (!o.no_figures && !ehs::io::gnuplot_available()) {
    fmt::print(stderr, "ehsctl reproduce: gnuplot is not installed (Debian: gnuplot-nox; scripts/install-deps.sh "
                       "installs it); install it or pass --no-figures\n");
    return kBadInput;
  }

  std::vector<ehs::io::CaseSpec> specs;
  for (const auto& s : ehs::io::paper_cases(base)) {
    specs.push_back({s.name, s, dir / s.name / "timeseries.csv", s.name + "/timeseries.csv"});
  }
  if (!o.quiet) {
    fmt::print("ehsctl reproduce: Section V, both cases ({} mode, dt = {} s{}) ...\n", ehs::to_string(base.sim.mode),
               base.sim.dt_s,
               base.sim.mode == ehs::SimMode::sampled ? fmt::format(", T_s = {} s", base.sim.sample_time_s) : "");
    std::fflush(stdout);
  }
  auto runs = ehs::io::run_cases(specs, o.threads);
  ehs::io::commit_cases(runs, dir / "summary.json", comparison_json(runs, base));
  const std::string table = error_table(runs, base);
  ehs::io::write_file_atomically(dir / "table.md", table);

  int rc = kOk;
  for (const auto& r : runs) {
    if (r.summary.outcome.sim.status != ehs::SimStatus::ok) {
      print_divergence("reproduce", r.summary);
      rc = kDiverged;
    }
  }
  std::vector<std::string> figures;
  if (!o.no_figures) {
    ehs::io::PaperFigureInputs in;
    in.spool = base.plant.spool;
    in.duration_s = base.sim.duration_s;
    if (ehs::io::paper_window_error_m(base)) {
      in.paper_proposed_m = ehs::io::kPaperWindowErrorProposedM;
      in.paper_without_nn_m = ehs::io::kPaperWindowErrorWithoutNnM;
    }
    try {
      figures = ehs::io::render_paper_figures(dir, in);
    } catch (const std::runtime_error& e) {
      fmt::print(stderr, "ehsctl reproduce: the data are written, but not the figures: {}\n", e.what());
      return kFailure;
    }
  }
  if (!o.quiet) {
    fmt::print("\n{}\n", table);
    fmt::print("wrote {}/{{proposed,without_nn}}/timeseries.csv, summary.json, table.md", dir.string());
    if (!figures.empty()) fmt::print(", fig1-fig7 (.png, .svg) and figures.gp");
    fmt::print(" ({:.2f} s and {:.2f} s of simulation)\n", runs[0].summary.wall_time_s, runs[1].summary.wall_time_s);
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
