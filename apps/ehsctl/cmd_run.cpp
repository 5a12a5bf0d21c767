// ehsctl run: the paper's Section V scenario, with or without the NN term.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/core.h>

#include "commands.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/sim/run.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/csv_writer.hpp"
#include "ehs/io/summary.hpp"

namespace ehsctl {

namespace {

struct RunOptions {
  std::string out_dir = "results/run";
  bool no_nn = false;
  std::string mode = "continuous";
  double dt_s = 1e-5;
  double sample_time_s = 1e-4;
  bool quiet = false;
};

// The paper's reported maximum |e| over [22, 23] s (Section V) [m].
constexpr double kPaperWindowErrorProposedM = 2.27e-3;
constexpr double kPaperWindowErrorWithoutNnM = 2.83e-3;

void print_table(const ehs::Scenario& s, const ehs::io::CaseSummary& c) {
  const auto& m = c.outcome.metrics;
  const bool nn = s.controller.nn_enabled;
  fmt::print("ehsctl run: paper scenario, {} ({}), {} mode, dt = {} s{}\n", c.name, c.controller,
             ehs::to_string(s.sim.mode), s.sim.dt_s,
             s.sim.mode == ehs::SimMode::sampled ? fmt::format(", T_s = {} s", s.sim.sample_time_s)
                                                 : std::string());
  fmt::print("  {:<26}{:>10.4f} mm\n", "max |e|", m.max_abs_error_m * 1e3);
  for (const auto& w : m.windows) {
    const bool paper_window = w.t0_s == 22.0 && w.t1_s == 23.0;
    const std::string label = fmt::format("max |e| over [{}, {}] s", w.t0_s, w.t1_s);
    if (w.samples == 0) {
      fmt::print("  {:<26}{:>13}\n", label, "not reached");
      continue;
    }
    fmt::print("  {:<26}{:>10.4f} mm{}\n", label, w.max_abs_error_m * 1e3,
               paper_window ? fmt::format("   (paper: {:.2f} mm)",
                                          (nn ? kPaperWindowErrorProposedM
                                              : kPaperWindowErrorWithoutNnM) * 1e3)
                            : std::string());
  }
  fmt::print("  {:<26}{:>10.4f} mm\n", "RMS e", m.rms_error_m * 1e3);
  fmt::print("  {:<26}{:>10.2f} %   ({} entries)\n", "saturation time",
             m.saturation_time_fraction * 100.0, m.saturation_entries);
}

int run(const RunOptions& o) {
  namespace fs = std::filesystem;
  ehs::Scenario s = ehs::paper_scenario(!o.no_nn);
  // The options first, in the user's words; then the scenario's own validation.
  if (o.out_dir.empty()) {
    fmt::print(stderr, "ehsctl run: invalid input: --out must name a directory, got an empty string\n");
    return kBadInput;
  }
  if (!(o.dt_s > 0.0) || ehs::integer_ratio(s.sim.output_interval_s, o.dt_s) == 0) {
    fmt::print(stderr,
               "ehsctl run: invalid input: --dt = {}: must be > 0 and divide the {} s output "
               "interval (e.g. 1e-5, 5e-6)\n",
               o.dt_s, s.sim.output_interval_s);
    return kBadInput;
  }
  try {
    s.sim.mode = ehs::parse_sim_mode(o.mode);
    s.sim.dt_s = o.dt_s;
    s.sim.sample_time_s = o.sample_time_s;
    s.validate();
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "ehsctl run: invalid input: {}\n", e.what());
    return kBadInput;
  }
  const fs::path dir(o.out_dir);
  try {
    ehs::io::ensure_writable_directory(dir);
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "ehsctl run: {}\n", e.what());
    return kBadInput;
  }

  ehs::io::CaseSummary c;
  c.name = s.name;
  c.controller = std::string(ehs::RobustNnBackstepping::kName);
  c.scenario = s;
  c.timeseries = "timeseries.csv";
  const auto t0 = std::chrono::steady_clock::now();
  {
    // Both files are complete under temporary names before either is renamed, so a failure
    // leaves the previous pair (or nothing), never a new CSV beside an old summary.
    ehs::io::TimeseriesCsvWriter csv(dir / "timeseries.csv");
    c.outcome = ehs::run_scenario(s, csv);
    c.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ehs::io::AtomicFile summary(dir / "summary.json");
    summary.write(ehs::io::summary_json({c}));
    csv.commit();
    summary.commit();
  }

  if (!o.quiet) {
    print_table(s, c);
    fmt::print("wrote {} and {} ({:.2f} s)\n", (dir / "timeseries.csv").string(),
               (dir / "summary.json").string(), c.wall_time_s);
  }
  if (c.outcome.sim.status != ehs::SimStatus::ok) {
    fmt::print(stderr,
               "ehsctl run: the simulation diverged at t = {:.6g} s (y = {:.6g} m, dy/dt = {:.6g} m/s, "
               "p_L = {:.6g} Pa); the outputs stop there and summary.json says \"diverged\"\n",
               c.outcome.sim.t_end_s, c.outcome.sim.final_state.y_m, c.outcome.sim.final_state.v_m_s,
               c.outcome.sim.final_state.p_L_pa);
    return kDiverged;
  }
  return kOk;
}

}  // namespace

Command add_run_command(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run the paper's Section V scenario (40 s sinusoid, spool limit +-7.9 mm) and write\n"
      "DIR/timeseries.csv (SI units) and DIR/summary.json.");
  cmd->add_option("--out", opts->out_dir, "Output directory")->capture_default_str();
  cmd->add_flag("--no-nn", opts->no_nn, "Drop the NN compensation term (the paper's comparison case)");
  cmd->add_option("--mode", opts->mode,
                  "continuous: the paper's (controller at every RK4 stage);\n"
                  "sampled: controller every T_s with a zero-order hold")
      ->check(CLI::IsMember({"continuous", "sampled"}))
      ->capture_default_str();
  cmd->add_option("--dt", opts->dt_s, "Integration step [s]")->capture_default_str();
  cmd->add_option("--sample-time", opts->sample_time_s,
                  "Controller period T_s in sampled mode [s], a multiple of --dt.\n"
                  "The paper's gains need T_s <= 1e-4 s: at 1e-3 s the spool chatters\n"
                  "between its limits")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", opts->quiet, "Print nothing on success");
  cmd->footer(
      "Columns of timeseries.csv (SI): t [s], y, y_d, e [m], u, u_sat [m], p_L, p_Ld, z [Pa],\n"
      "r [m/s], w_hat [-], then y_dot [m/s], sigma [-], delta_hat, theta_z0 [sqrt(Pa)].\n"
      "summary.json holds the metrics (max |e|, RMS, IAE, ITAE, saturation time, window\n"
      "[22, 23] s) and the resolved scenario. Files are written atomically.");
  return [opts] { return run(*opts); };
}

}  // namespace ehsctl
