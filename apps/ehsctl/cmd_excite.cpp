// ehsctl excite: a spool command to identify from, and (for a dry run) the log a scenario's
// plant would give back for it.
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include <fmt/core.h>
#include <fmt/format.h>

#include "commands.hpp"
#include "ehs/fit/dry_run.hpp"
#include "ehs/fit/excitation.hpp"
#include "ehs/fit/identify_report.hpp"
#include "ehs/fit/plant_response.hpp"
#include "ehs/io/atomic_file.hpp"
#include "scenario_options.hpp"

namespace ehsctl {

namespace {

struct ExciteOptions {
  ScenarioOptions scenario;
  std::string signal = "multisine";
  ehs::fit::ExcitationSpec spec;
  std::string out = "u.csv";
  std::string log;
  double noise_y_m = 0.0;
  double noise_p_pa = 0.0;
  std::string noise_seed = "1";
  std::string seed = "1";
  bool quiet = false;
};

int excite(ExciteOptions o) {
  const std::string cmd = "excite";
  const auto s = resolve_scenario(o.scenario, cmd);
  if (!s) return kBadInput;
  const auto seed = parse_seed(o.seed);
  const auto noise_seed = parse_seed(o.noise_seed);
  if (!seed || !noise_seed) {
    print_bad_input(cmd, "--seed and --noise-seed must be integers in [0, 2^64 - 1]");
    return kBadInput;
  }
  o.spec.seed = *seed;
  try {
    o.spec.kind = ehs::fit::parse_excitation_kind(o.signal);
    o.spec.validate(s->plant.spool);
  } catch (const std::invalid_argument& e) {
    print_bad_input(cmd, e);
    return kBadInput;
  }
  if (!(o.noise_y_m >= 0.0 && std::isfinite(o.noise_y_m)) || !(o.noise_p_pa >= 0.0 && std::isfinite(o.noise_p_pa))) {
    print_bad_input(cmd, fmt::format("--noise-y {} and --noise-p {} must be finite and >= 0", o.noise_y_m,
                                     o.noise_p_pa));
    return kBadInput;
  }
  if ((o.noise_y_m > 0.0 || o.noise_p_pa > 0.0) && o.log.empty()) {
    print_bad_input(cmd, "--noise-y and --noise-p are noise on the dry run's log: give --log FILE too");
    return kBadInput;
  }
  // Where the files go, before any work: nothing is written unless both can be.
  for (const auto& [flag, file] : {std::pair{"--out", &o.out}, std::pair{"--log", &o.log}}) {
    if (file->empty() && std::string_view(flag) == "--log") continue;
    if (const std::string why = ehs::io::why_unwritable_file(*file); !why.empty()) {
      print_bad_input(cmd, fmt::format("{} {}: {}", flag, *file, why));
      return kBadInput;
    }
  }
  if (!o.log.empty() && ehs::io::same_file(o.out, o.log)) {
    print_bad_input(cmd, fmt::format("--out {} and --log {} name the same file: the command and the log need two",
                                     o.out, o.log));
    return kBadInput;
  }
  const ehs::fit::Excitation e = ehs::fit::make_excitation(o.spec);
  std::string u_csv = "t,u\n";
  for (std::size_t i = 0; i < e.t_s.size(); ++i) u_csv += fmt::format("{},{}\n", e.t_s[i], e.u_m[i]);
  // The dry run, with or without --log: an experiment that needs more than the stroke is
  // refused before the user plays it on the rig.
  ehs::fit::DryRun dry;
  try {
    dry = ehs::fit::dry_run(*s, e);
  } catch (const std::invalid_argument& err) {
    print_bad_input(cmd, fmt::format("{}; nothing was written", err.what()));
    return kBadInput;
  } catch (const ehs::fit::DryRunDiverged& err) {
    fmt::print(stderr, "ehsctl {}: {}\n", cmd, err.what());
    return kDiverged;
  }
  if (!o.quiet) {
    for (const auto& w : dry.warnings) fmt::print(stderr, "ehsctl {}: warning: {}\n", cmd, w);
  }
  std::string log_text;
  if (!o.log.empty()) {
    ehs::fit::add_white_noise(dry.response.y_m, o.noise_y_m, *noise_seed);
    ehs::fit::add_white_noise(dry.response.p_L_pa, o.noise_p_pa, *noise_seed + 1);
    log_text = ehs::fit::log_csv(e.t_s, dry.u_sat_m, dry.response);
  }
  try {
    // Both files complete under temporary names before either appears.
    ehs::io::AtomicFile u_file(o.out);
    u_file.write(u_csv);
    std::unique_ptr<ehs::io::AtomicFile> log_file;
    if (!o.log.empty()) {
      log_file = std::make_unique<ehs::io::AtomicFile>(o.log);
      log_file->write(log_text);
    }
    u_file.commit();
    if (log_file) log_file->commit();
  } catch (const std::runtime_error& err) {
    fmt::print(stderr, "ehsctl {}: {}\n", cmd, err.what());
    return kFailure;  // the checks above passed: a write that fails now is the disk's
  }
  if (!o.quiet) {
    using K = ehs::fit::ExcitationKind;
    const std::string band =
        o.spec.kind == K::multisine  ? fmt::format("{}-{} Hz", o.spec.f_min_hz, o.spec.f_max_hz)
        : o.spec.kind == K::prbs     ? fmt::format("up to {} Hz", o.spec.f_max_hz)
        : o.spec.kind == K::steps    ? fmt::format("a step every {:.4g} s", 0.5 / o.spec.f_max_hz)
                                     : fmt::format("{} openings from {:.3g} m, each {:.4g} s both ways",
                                                   ehs::fit::kFrictionLevels, o.spec.amplitude_m / 100.0,
                                                   o.spec.duration_s / (2.0 * ehs::fit::kFrictionLevels));
    fmt::print("ehsctl excite: {} of ±{} m, {}, {} s at {} Hz ({} rows): wrote {}{}\n", o.signal, o.spec.amplitude_m,
               band, o.spec.duration_s, o.spec.sample_rate_hz, e.t_s.size(), o.out,
               o.log.empty() ? "" : " and the simulated log " + o.log);
    // What the rig needs for it, from the dry run of the scenario's plant.
    fmt::print("  travel {:.4g} mm of the {:.4g} mm stroke (start the piston near y = {:.4g} mm), |p_L| up to {:.3g} "
               "bar of p_s = {:.3g} bar\n",
               (dry.y_max_m - dry.y_min_m) * 1e3, s->plant.stroke_m * 1e3,
               dry.centred_start_m(s->plant.stroke_m, s->sim.initial_state.y_m) * 1e3, dry.p_L_abs_max_pa / 1e5,
               s->plant.supply_pressure_pa / 1e5);
  }
  return kOk;
}

}  // namespace

Command add_excite_command(CLI::App& app) {
  auto o = std::make_shared<ExciteOptions>();
  CLI::App* cmd = app.add_subcommand(
      "excite",
      "Write a spool command to identify from (a multisine, a PRBS, a valve's steps or a\n"
      "friction staircase, within the spool limits) as\n"
      "t [s], u [m] rows, for the user to play on the rig; feed the log that comes back to\n"
      "ehsctl identify. --log also writes the log the scenario's plant gives for it (a dry run).");
  add_scenario_options(*cmd, o->scenario);
  cmd->add_option("--signal", o->signal,
                  "multisine (Schroeder phases), prbs, steps (a square wave of +-amplitude, a step\n"
                  "every 1/(2 f_max): the valve's step response) or friction (8 spool openings from\n"
                  "amplitude/100 to amplitude, each held both ways: steady motion through the\n"
                  "Stribeck bump)")
      ->check(CLI::IsMember({"multisine", "prbs", "steps", "friction"}))
      ->capture_default_str();
  cmd->add_option("--amplitude", o->spec.amplitude_m, "Peak spool position [m]")->capture_default_str();
  cmd->add_option("--f-min", o->spec.f_min_hz, "Lowest frequency [Hz] (multisine)")->capture_default_str();
  cmd->add_option("--f-max", o->spec.f_max_hz, "Highest frequency [Hz]")->capture_default_str();
  cmd->add_option("--duration", o->spec.duration_s, "Length [s]")->capture_default_str();
  cmd->add_option("--rate", o->spec.sample_rate_hz, "Rows per second [Hz]")->capture_default_str();
  cmd->add_option("--seed", o->seed, "PRBS register start")->capture_default_str();
  cmd->add_option("--out", o->out, "The command file (CSV: t,u)")->capture_default_str();
  cmd->add_option("--log", o->log,
                  "Also write the scenario's plant's response, open loop from its initial state,\n"
                  "as a log for identify (t,u_sat,y,p_L,y_dot, and p_A,p_B and x_v where the plant has them)");
  cmd->add_option("--noise-y", o->noise_y_m, "--log: white noise on y, standard deviation [m]")->capture_default_str();
  cmd->add_option("--noise-p", o->noise_p_pa, "--log: white noise on p_L, standard deviation [Pa]")
      ->capture_default_str();
  cmd->add_option("--noise-seed", o->noise_seed, "--log: the noise's seed")->capture_default_str();
  cmd->add_flag("-q,--quiet", o->quiet, "Print nothing on success");
  return [o] { return excite(*o); };
}

}  // namespace ehsctl
