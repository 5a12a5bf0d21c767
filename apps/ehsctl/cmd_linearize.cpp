// ehsctl linearize: the plant's and the closed loop's Jacobians at an operating point, their
// eigenvalues and Bode, and the loop's margins (ehs/core/analysis/linearize.hpp,
// ehs/freq/state_space.hpp, ehs/freq/margins.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <fmt/core.h>

#include "commands.hpp"
#include "ehs/core/sim/operating_point.hpp"
#include "ehs/freq/report.hpp"
#include "ehs/io/output_dir.hpp"
#include "scenario_options.hpp"

namespace ehsctl {

namespace {

struct LinearizeOptions {
  ScenarioOptions scenario;
  std::string at;
  std::string out_dir;
  double f_min_hz = 0.01;
  double f_max_hz = 1e6;
  int per_decade = 20;
  bool no_figures = false;
  bool quiet = false;
};

int linearize(const LinearizeOptions& o) {
  const std::string cmd = "linearize";
  if (o.at.empty()) {
    print_bad_input(cmd, "--at is required: --at t=T (seconds into the scenario's run) or --at y=Y,v=0 (an "
                         "equilibrium at position Y [m])");
    return kBadInput;
  }
  const auto resolved = resolve_scenario(o.scenario, cmd);
  if (!resolved) return kBadInput;
  const ehs::Scenario& s = *resolved;
  if (!o.out_dir.empty() && !check_output_dir(cmd, o.out_dir, !o.no_figures)) return kBadInput;
  ehs::freq::LinearizationReport report;
  try {
    report = ehs::freq::run_linearize(
        s, {o.at, o.f_min_hz, o.f_max_hz, static_cast<std::size_t>(std::max(o.per_decade, 0))});
  } catch (const std::invalid_argument& e) {
    print_bad_input(cmd, e);
    return kBadInput;
  }
  if (!o.quiet) fmt::print("{}", ehs::freq::linearization_text(s, report));
  if (o.out_dir.empty()) return kOk;
  if (!write_staged(cmd, o.out_dir, [&](const std::filesystem::path& stage) {
        ehs::freq::write_linearization_outputs(stage, s, report, !o.no_figures);
      })) {
    return kBadInput;
  }
  if (!o.quiet) {
    fmt::print("wrote {}/linearization.json, linearization.mat, bode.csv, loop.csv{}\n", o.out_dir,
               o.no_figures ? "" : " and bode, loop_bode, nyquist .png/.svg");
  }
  return kOk;
}

}  // namespace

Command add_linearize_command(CLI::App& app) {
  auto o = std::make_shared<LinearizeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "linearize",
      "The plant's and the closed loop's linear models at an operating point (docs/analysis.md):\n"
      "A = df/dx, B = df/du by central differences refined by Richardson extrapolation; the\n"
      "eigenvalues with damping ratio and natural frequency; the Bode of y_d -> y and u -> y.\n"
      "--at t=T: the state the scenario's closed loop reaches at T; --at y=Y,v=0: the equilibrium\n"
      "at position Y. The loop broken at the spool command, L = C P: gain, phase and disk margins,\n"
      "the peaks of S and T, and whether the closed loop is stable. With --out: linearization.json,\n"
      "linearization.mat (ss(A,B,C,D)), bode.csv, loop.csv, and the Bode, loop and Nyquist figures.");
  add_scenario_options(*cmd, o->scenario);
  // Checked by the command, not by CLI11's required(): main reads a RequiredError as a missing
  // subcommand.
  cmd->add_option("--at", o->at, "t=T [s] or y=Y,v=0 [m] (required)");
  cmd->add_option("--out", o->out_dir, "Output directory (without it: the summary only)");
  cmd->add_option("--f-min", o->f_min_hz, "Lowest frequency of the Bode [Hz]")->capture_default_str();
  cmd->add_option("--f-max", o->f_max_hz, "Highest frequency of the Bode [Hz]")->capture_default_str();
  cmd->add_option("--per-decade", o->per_decade, "Bode points per decade")->capture_default_str();
  cmd->add_flag("--no-figures", o->no_figures, "Write no figures (no gnuplot needed)");
  cmd->add_flag("-q,--quiet", o->quiet, "Print nothing on success");
  return [o] { return linearize(*o); };
}

}  // namespace ehsctl
