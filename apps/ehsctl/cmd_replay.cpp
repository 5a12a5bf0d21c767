// ehsctl replay: the scenario's controller on a recorded sensor trajectory, one sampled update
// per row (ehs/io/replay.hpp).
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/core.h>

#include "commands.hpp"
#include "scenario_options.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/replay.hpp"

namespace ehsctl {
namespace {

struct ReplayOptions {
  ScenarioOptions scenario;
  std::string sensors;
  std::string out_file;
  std::string inputs_file;
  std::string precision = "double";
  bool quiet = false;
};

/// The folder a file goes to exists and is one: checked before any work (exit 2).
bool parent_exists(const std::string& option, const std::string& file) {
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  std::error_code ec;
  if (dir.empty() || std::filesystem::is_directory(dir, ec)) return true;
  print_bad_input("replay", option + " " + file + ": the folder " + dir.string() + " does not exist");
  return false;
}

int replay(const ReplayOptions& o) {
  if (!parent_exists("--out", o.out_file) || (!o.inputs_file.empty() && !parent_exists("--inputs", o.inputs_file))) {
    return kBadInput;
  }
  const auto resolved = resolve_scenario(o.scenario, "replay");
  if (!resolved || !check_sampled_law(*resolved, "replay")) return kBadInput;
  std::vector<ehs::io::ReplayRow> rows;
  try {
    rows = ehs::io::read_sensor_trajectory(o.sensors, *resolved);
  } catch (const std::invalid_argument& e) {
    print_bad_input("replay", e.what());
    return kBadInput;
  }
  const bool single = o.precision == "single";
  if (single && !check_single_precision(*resolved, "replay")) return kBadInput;
  const ehs::io::ReplayResult r = ehs::io::replay(*resolved, rows, single);
  for (const double u : r.u_m) {
    if (!std::isfinite(u)) {  // update() holds the last valid u: never expected
      fmt::print(stderr, "ehsctl replay: the law returned a non-finite u; nothing written\n");
      return kFailure;
    }
  }
  std::size_t faults = 0;
  for (const int f : r.fault) faults += static_cast<std::size_t>(f);
  ehs::io::write_file_atomically(o.out_file, ehs::io::replay_csv(rows, r));
  if (!o.inputs_file.empty()) ehs::io::write_file_atomically(o.inputs_file, ehs::io::replay_inputs_binary(rows));
  if (!o.quiet) {
    fmt::print("ehsctl replay: {} ({}{}), {} rows at T_s = {:g} s -> {}\n", resolved->name,
               resolved->controller_type.name(), single ? ", in single precision" : "", rows.size(),
               resolved->sim.sample_time_s, o.out_file);
    if (faults > 0) fmt::print("  {} updates held u (a non-finite input or result): column fault\n", faults);
  }
  return kOk;
}

}  // namespace

Command add_replay_command(CLI::App& app) {
  auto opts = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Run the scenario's controller on a recorded sensor trajectory, one sampled update per row with\n"
      "dt = simulation.sample_time_s, as it runs on a rig or a chip. SENSORS.csv has t, y, y_dot, p_L\n"
      "(a sampled run's timeseries.csv has them) and optionally y_d, dy_d, ddy_d, dddy_d (else the\n"
      "scenario's reference at t). Writes t, u, fault and the law's states, exactly (%.17g).");
  add_scenario_options(*cmd, opts->scenario);
  cmd->add_option("--sensors", opts->sensors, "The sensor trajectory (CSV)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", opts->out_file, "The CSV to write")->required();
  cmd->add_option("--inputs", opts->inputs_file,
                  "Also write the rows as the chip's test program reads them (7 little-endian doubles a row)");
  add_precision_option(*cmd, opts->precision,
                       "The law's arithmetic: double (default), or single (in float, as on a chip with a\n"
                       "single-precision FPU; the paper's law)");
  cmd->add_flag("-q,--quiet", opts->quiet, "Print nothing on success");
  return [opts] { return replay(*opts); };
}

}  // namespace ehsctl
