// ehsctl frf: the closed loop's (y_d -> y) and the plant's (u_sat -> y) frequency responses
// estimated from a chirp or multisine run (ehs/freq/frf.hpp, Welch H1 with coherence).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <fmt/core.h>

#include "commands.hpp"
#include "ehs/freq/report.hpp"
#include "ehs/io/output_dir.hpp"
#include "ehs/io/summary.hpp"
#include "scenario_options.hpp"

namespace ehsctl {

namespace {

struct FrfCommandOptions {
  ScenarioOptions scenario;
  std::string out_dir;
  int segments = 8;
  std::string window = "hann";
  double at_frequency_hz = 0.0;  // 0: the valid band's geometric centre
  double skip_s = 0.0;
  double min_coherence = 0.99;
  bool no_figures = false;
  bool quiet = false;
};

int frf(const FrfCommandOptions& o) {
  const std::string cmd = "frf";
  if (o.segments < 1) {
    print_bad_input(cmd, fmt::format("--segments {}: allowed 2 to 10000", o.segments));
    return kBadInput;
  }
  const auto resolved = resolve_scenario(o.scenario, cmd);
  if (!resolved) return kBadInput;
  const ehs::Scenario& s = *resolved;
  if (!o.out_dir.empty() && !check_output_dir(cmd, o.out_dir, !o.no_figures)) return kBadInput;
  if (s.sim.mode != ehs::SimMode::continuous) {
    // Allowed: the sampled loop's y and u_sat are as real. Said, so that the model is not taken for it.
    fmt::print(stderr, "ehsctl {}: note: sampled mode: the estimate includes the zero-order hold\n", cmd);
  }
  const ehs::freq::FrfRequest request{static_cast<std::size_t>(o.segments), o.window, o.at_frequency_hz, o.skip_s,
                                      o.min_coherence};
  ehs::freq::FrfReport report;
  try {
    report = ehs::freq::run_frf(s, request,
                                o.scenario.file.empty() ? std::string("the built-in paper scenario") : o.scenario.file);
  } catch (const ehs::freq::FrfRunStopped& e) {
    fmt::print(stderr, "ehsctl {}: {}\n", cmd, e.what());
    return kDiverged;
  } catch (const std::invalid_argument& e) {
    print_bad_input(cmd, e);
    return kBadInput;
  }
  if (!o.quiet) fmt::print("{}", ehs::freq::frf_text(s, report));
  if (o.out_dir.empty()) return kOk;
  if (!write_staged(cmd, o.out_dir, [&](const std::filesystem::path& stage) {
        ehs::freq::write_frf_outputs(stage, s, report, !o.no_figures);
      })) {
    return kBadInput;
  }
  if (!o.quiet) fmt::print("wrote {}/frf.csv, summary.json{}\n", o.out_dir, o.no_figures ? "" : " and frf.png/.svg");
  return kOk;
}

}  // namespace

Command add_frf_command(CLI::App& app) {
  auto o = std::make_shared<FrfCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "frf",
      "Estimate the closed loop's (y_d -> y) and the plant's (u_sat -> y) frequency responses from\n"
      "a run of a scenario whose reference is a chirp or a multisine (docs/analysis.md): Welch's\n"
      "method (segments with 50 % overlap, Hann window), H1 = Pxy/Pxx and the coherence.\n"
      "With --out: frf.csv, summary.json (bandwidth, phase lag at --at-frequency, segments,\n"
      "resolution) and the Bode figure with coherence.");
  add_scenario_options(*cmd, o->scenario);
  cmd->add_option("--out", o->out_dir, "Output directory (without it: the summary only)");
  cmd->add_option("--segments", o->segments, "Welch segments (50 % overlap)")->capture_default_str();
  cmd->add_option("--window", o->window, "hann or rectangular")->capture_default_str();
  cmd->add_option("--at-frequency", o->at_frequency_hz,
                  "Frequency [Hz] of the reported phase lag; default: the valid band's geometric centre");
  cmd->add_option("--skip", o->skip_s, "Seconds at the start left out (a transient)")->capture_default_str();
  cmd->add_option("--min-coherence", o->min_coherence, "Coherence a bin needs to count")->capture_default_str();
  cmd->add_flag("--no-figures", o->no_figures, "Write no figures (no gnuplot needed)");
  cmd->add_flag("-q,--quiet", o->quiet, "Print nothing on success");
  return [o] { return frf(*o); };
}

}  // namespace ehsctl
