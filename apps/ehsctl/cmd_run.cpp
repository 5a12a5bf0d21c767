// ehsctl run: one scenario (a file, or the paper's Section V) with one controller.
#include <unistd.h>

#include <cstdio>
#include <optional>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "ehs/io/csv_writer.hpp"
#include "ehs/io/mat_file.hpp"
#include "ehs/io/paper_study.hpp"
#include "scenario_options.hpp"
#include "ehs/core/sim/integrator_choice.hpp"
#include "ehs/core/sim/run.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/gnuplot.hpp"
#include "ehs/io/run_figure.hpp"
#include "ehs/io/output_dir.hpp"
#include "progress.hpp"
#include "ehs/io/csv_writer.hpp"
#include "ehs/io/study.hpp"
#include "ehs/io/summary.hpp"

namespace ehsctl {

namespace {

struct RunOptions {
  ScenarioOptions scenario;
  std::string out_dir = "results/run";
  bool no_nn = false;
  std::string mode;
  std::string dt_s;
  std::string sample_time_s;
  bool quiet = false;
  std::string format = "csv";
  std::string columns;
  bool plot = false;
  std::string precision = "double";
};

void print_table(const ehs::Scenario& s, const ehs::io::CaseSummary& c, bool single) {
  const auto& m = c.outcome.metrics;
  const std::optional<double> paper = ehs::io::paper_window_error_m(s);
  fmt::print("ehsctl run: {} ({}{}{}), {}\n", c.name, c.controller,
             s.controller_type.is<ehs::RobustNnBackstepping>() && !s.config<ehs::RobustNnConfig>().nn_enabled
                 ? ", without NN"
                 : "",
             single ? ", in single precision" : "", ehs::describe_integration(s));
  fmt::print("  {:<26}{:>10.4f} mm\n", "max |e|", m.max_abs_error_m * 1e3);
  for (const auto& w : m.windows) {
    const std::string label = fmt::format("max |e| over [{}, {}] s", w.t0_s, w.t1_s);
    if (w.samples == 0) {
      fmt::print("  {:<26}{:>13}\n", label, "not reached");
      continue;
    }
    const bool paper_window = paper && w.t0_s == ehs::io::kPaperWindow.t0_s && w.t1_s == ehs::io::kPaperWindow.t1_s;
    fmt::print("  {:<26}{:>10.4f} mm{}\n", label, w.max_abs_error_m * 1e3,
               paper_window ? fmt::format("   (paper: {:.2f} mm)", *paper * 1e3) : std::string());
  }
  fmt::print("  {:<26}{:>10.4f} mm\n", "RMS e", m.rms_error_m * 1e3);
  fmt::print("  {:<26}{:>10.2f} %   ({} entries)\n", "saturation time",
             m.saturation_time_fraction * 100.0, m.saturation_entries);
  if (!m.moves.empty()) {
    fmt::print("  moves (settling band {} %):\n", s.settling_band * 100.0);
    fmt::print("    {:>9} {:>16} {:>10} {:>10} {:>10} {:>12}\n", "t0 [s]", "from -> to [mm]", "rise [s]", "overshoot",
               "settle [s]", "e_ss [mm]");
    for (const auto& mv : m.moves) {
      fmt::print("    {:>9.3f} {:>16} {:>10} {:>9.2f}% {:>10} {:>12.4f}\n", mv.t_start_s,
                 fmt::format("{:.1f} -> {:.1f}", mv.from_m * 1e3, mv.to_m * 1e3), ehs::io::seconds_or_dash(mv.rise_time_s),
                 mv.overshoot_percent, ehs::io::seconds_or_dash(mv.settling_time_s), mv.steady_state_error_m * 1e3);
    }
  }
}

int run(const RunOptions& o) {
  namespace fs = std::filesystem;
  if (o.out_dir.empty()) {
    print_bad_input("run", "--out must name a directory, got an empty string");
    return kBadInput;
  }
  // The shorthand flags are overrides like --set, validated the same way.
  std::vector<ehs::io::Override> shorthand;
  if (o.no_nn) shorthand.emplace_back("controller.nn_enabled=false", "--no-nn");
  if (!o.mode.empty()) shorthand.emplace_back("simulation.mode=" + o.mode, "--mode " + o.mode);
  if (!o.dt_s.empty()) shorthand.emplace_back("simulation.dt_s=" + o.dt_s, "--dt " + o.dt_s);
  if (!o.sample_time_s.empty()) {
    shorthand.emplace_back("simulation.sample_time_s=" + o.sample_time_s, "--sample-time " + o.sample_time_s);
  }
  const auto resolved = resolve_scenario(o.scenario, "run", shorthand);
  if (!resolved) return kBadInput;
  const ehs::Scenario& s = *resolved;
  if (!o.quiet) print_plausibility_warnings(s, "run");
  const bool single = o.precision == "single";
  if (single && s.sim.mode != ehs::SimMode::sampled) {
    print_bad_input("run", "--precision single runs the law in float as a chip does, every simulation.sample_time_s; "
                           "give --mode sampled; nothing was run");
    return kBadInput;
  }
  if (single && !check_single_precision(s, "run", "; nothing was run")) return kBadInput;

  std::vector<std::size_t> columns;
  if (!o.columns.empty()) {
    try {
      columns = ehs::io::select_columns(o.columns, ehs::io::RigColumns::of(s.plant, s.controller_type));
    } catch (const std::invalid_argument& e) {
      print_bad_input("run", e);
      return kBadInput;
    }
  }

  if (o.plot) {
    if (o.format != "csv" && o.format != "both") {
      print_bad_input("run", fmt::format("--plot draws from timeseries.csv, which --format {} does not write; give "
                                         "--format csv or both, or plot the {} file yourself; nothing was run",
                                         o.format, o.format));
      return kBadInput;
    }
    if (!ehs::io::gnuplot_available()) {
      print_bad_input("run", "--plot needs gnuplot on PATH (Debian: gnuplot-nox); nothing was run");
      return kBadInput;
    }
    if (!o.columns.empty()) {
      const std::string list = "," + o.columns + ",";
      for (const auto name : ehs::io::kRunFigureColumns) {
        if (list.find("," + std::string(name) + ",") == std::string::npos) {
          print_bad_input("run", fmt::format("--plot draws t, y, y_d, e, u_sat and p_L, but --columns {} has no '{}'",
                                             o.columns, name));
          return kBadInput;
        }
      }
    }
  }

  const fs::path dir(o.out_dir);
  std::optional<ehs::io::OutputDir> out;
  try {
    out.emplace(dir);
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "ehsctl run: {}\n", e.what());
    return kBadInput;
  }

  const ehs::io::TableFormat format = ehs::io::parse_table_format(o.format);
  const std::string series = ehs::io::table_file("timeseries", format);
  ehs::io::CaseSpec spec{s.name, s, out->stage() / (format == ehs::io::TableFormat::npy ? series : "timeseries.csv"),
                         series, {}, {}};
  spec.columns = std::move(columns);
  spec.single_precision = single;
  if (format == ehs::io::TableFormat::npy) spec.encoding = ehs::io::TimeseriesEncoding::npy;
  if (!o.quiet && ::isatty(STDERR_FILENO) == 1) spec.progress = ProgressLine("run");
  std::vector<ehs::io::CaseRun> runs;
  runs.push_back(ehs::io::run_case(spec));
  // Both files are complete in the stage before either is moved in, and they move in as one
  // set: a failure leaves the previous pair (or nothing), never a new CSV beside an old summary.
  ehs::io::commit_cases(runs, out->stage() / "summary.json");
  if (o.plot) {
    try {
      ehs::io::write_run_figure(out->stage(), s);
    } catch (const std::exception& e) {
      // All or nothing: the directory keeps what it had.
      fmt::print(stderr, "ehsctl run: --plot: {}; nothing was written\n", e.what());
      return kFailure;
    }
  }
  ehs::io::apply_table_format(out->stage(), format);
  out->commit();
  const ehs::io::CaseSummary& c = runs.front().summary;

  if (!o.quiet) {
    print_table(s, c, single);
    fmt::print("wrote {}{} {} ({:.2f} s)\n", (dir / ehs::io::table_files_text("timeseries", format)).string(),
               o.plot ? ", run.png, run.svg and" : " and", (dir / "summary.json").string(), c.wall_time_s);
  }
  return report_case("run", c) ? kOk : kDiverged;
}

}  // namespace

bool report_case(const std::string& command, const ehs::io::CaseSummary& c) {
  const auto& sim = c.outcome.sim;
  if (sim.status == ehs::SimStatus::ok) {
    if (const std::string w = ehs::io::describe_floor(sim, c.scenario.sim); !w.empty()) {
      fmt::print(stderr, "ehsctl {}: warning: case {}: {}\n", command, c.name, w);
    }
    return true;
  }
  fmt::print(stderr, "ehsctl {}: case {}: {}; its outputs stop there and summary.json says \"{}\"\n", command,
             c.name, ehs::io::describe_stop(sim), ehs::io::to_string(sim.status));
  return false;
}

Command add_run_command(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run one scenario and write DIR/timeseries.csv (SI units) and DIR/summary.json.\n"
      "Without a scenario file: the paper's Section V (40 s sinusoid, spool limit +-7.9 mm).");
  add_scenario_options(*cmd, opts->scenario);
  cmd->add_option("--out", opts->out_dir, "Output directory")->capture_default_str();
  cmd->add_flag("--no-nn", opts->no_nn,
                "Drop the NN compensation term (the paper's comparison case);\n"
                "same as --set controller.nn_enabled=false");
  cmd->add_option("--mode", opts->mode,
                  "continuous: the paper's (controller at every RK4 stage);\n"
                  "sampled: controller every T_s with a zero-order hold.\n"
                  "Same as --set simulation.mode=MODE")
      ->check(CLI::IsMember({"continuous", "sampled"}));
  cmd->add_option("--dt", opts->dt_s, "Integration step [s]; same as --set simulation.dt_s=DT")
      ->check(CLI::Number);
  cmd->add_option("--sample-time", opts->sample_time_s,
                  "Controller period T_s in sampled mode [s], a multiple of --dt.\n"
                  "The paper's gains need T_s <= 1e-4 s: at 1e-3 s the spool chatters\n"
                  "between its limits. Same as --set simulation.sample_time_s=TS")
      ->check(CLI::Number);
  cmd->add_option("--format", opts->format,
                  "The time series as csv (default), mat (MAT-file v5 for MATLAB, one variable per column, instead of\n"
                  "the CSV), both, or npy (NumPy's binary timeseries.npy, written as the run goes: the same\n"
                  "columns and values, unformatted, for large studies)")
      ->check(CLI::IsMember({"csv", "mat", "both", "npy"}))
      ->capture_default_str();
  cmd->add_option("--columns", opts->columns,
                  "Write only these columns of timeseries.csv, in this order (e.g. t,y,e,u_sat): a\n"
                  "smaller, faster file for large studies. Default: every column (the output contract)");
  add_precision_option(*cmd, opts->precision,
                       "The law's arithmetic: double (default), or single: in float, as on a chip whose FPU has\n"
                       "single precision only (sampled mode; the paper's law; docs/embedded.md)");
  cmd->add_flag("--plot", opts->plot,
                "Also draw run.png and run.svg: y and y_d, e, sat(u) with its limits, p_L (needs gnuplot)");
  cmd->add_flag("-q,--quiet", opts->quiet, "Print nothing on success");
  cmd->footer(
      "Columns of timeseries.csv (SI): t [s], y, y_d, e [m], u, u_sat [m], p_L, p_Ld, z [Pa],\n"
      "r [m/s], w_hat [-], then y_dot [m/s], sigma [-], delta_hat, theta_z0 [sqrt(Pa)].\n"
      "summary.json holds the metrics (max |e|, RMS, IAE, ITAE, saturation time, windows)\n"
      "and the resolved scenario. Files are written atomically.");
  return [opts] { return run(*opts); };
}

}  // namespace ehsctl
