// ehsctl excite: a spool command to identify from, and (for a dry run) the log a scenario's
// plant would give back for it.
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/core.h>
#include <fmt/format.h>

#include "commands.hpp"
#include "ehs/fit/closed_loop_experiment.hpp"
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
  std::uint64_t noise_seed_value = 1;
  std::string seed = "1";
  bool closed_loop = false;
  bool quiet = false;
};

// Both files complete under temporary names before either appears.
int write_outputs(const std::string& cmd, const std::string& out, const std::string& out_text, const std::string& log,
                  const std::string& log_text) {
  try {
    ehs::io::AtomicFile out_file(out);
    out_file.write(out_text);
    std::unique_ptr<ehs::io::AtomicFile> log_file;
    if (!log.empty()) {
      log_file = std::make_unique<ehs::io::AtomicFile>(log);
      log_file->write(log_text);
    }
    out_file.commit();
    if (log_file) log_file->commit();
  } catch (const std::runtime_error& err) {
    fmt::print(stderr, "ehsctl {}: {}\n", cmd, err.what());
    return kFailure;  // the checks passed: a write that fails now is the disk's
  }
  return kOk;
}

// Simulates an experiment (`run` returns its warnings): what cannot be played is refused with
// exit 2 and a divergence exits 3, nothing written; the warnings are printed unless --quiet.
template <class Run>
int simulate(const ExciteOptions& o, Run&& run) {
  const std::string cmd = "excite";
  try {
    const std::vector<std::string> warnings = run();
    if (!o.quiet) {
      for (const auto& w : warnings) fmt::print(stderr, "ehsctl {}: warning: {}\n", cmd, w);
    }
  } catch (const std::invalid_argument& err) {
    print_bad_input(cmd, fmt::format("{}; nothing was written", err.what()));
    return kBadInput;
  } catch (const ehs::fit::DryRunDiverged& err) {
    fmt::print(stderr, "ehsctl {}: {}\n", cmd, err.what());
    return kDiverged;
  }
  return kOk;
}

// The log's text with the sensors' noise, or "" without --log.
std::string noisy_log(const ExciteOptions& o, const std::vector<double>& t_s, const std::vector<double>& u_sat_m,
                      ehs::fit::PlantResponse& response) {
  if (o.log.empty()) return {};
  ehs::fit::add_log_noise(response, o.noise_y_m, o.noise_p_pa, o.noise_seed_value);
  return ehs::fit::log_csv(t_s, u_sat_m, response);
}

// --closed-loop: the scenario's controller tracks a multisine reference; --out is that
// reference, --log what the loop did.
int excite_closed_loop(const ExciteOptions& o, const ehs::Scenario& s) {
  const std::string cmd = "excite";
  ehs::fit::ClosedLoopExperiment run;
  if (const int rc = simulate(o, [&] {
        run = ehs::fit::closed_loop_experiment(s, o.spec);
        return run.warnings;
      });
      rc != kOk) {
    return rc;
  }
  const std::string log_text = noisy_log(o, run.t_s, run.u_sat_m, run.response);
  if (const int rc = write_outputs(cmd, o.out, ehs::fit::reference_csv(run), o.log, log_text); rc != kOk) return rc;
  if (!o.quiet) {
    const auto& ref = s.controller_type;
    fmt::print("ehsctl excite: a closed-loop multisine reference of ±{} mm, {}-{} Hz, {} s at {} Hz ({} rows), "
               "through {}: wrote {}{}\n",
               o.spec.amplitude_m * 1e3, o.spec.f_min_hz, o.spec.f_max_hz, o.spec.duration_s, o.spec.sample_rate_hz,
               run.t_s.size(), ehs::to_string(ref), o.out, o.log.empty() ? "" : " and the simulated log " + o.log);
    fmt::print("  y_d from {:.4g} mm (the piston starts at {:.4g} mm), y over [{:.4g}, {:.4g}] mm of the {:.4g} mm "
               "stroke, max |y_d - y| {:.4g} mm, the spool saturated in {:.1f} % of the periods, |p_L| up to {:.3g} "
               "bar of p_s = {:.3g} bar\n",
               run.reference.front().y_m * 1e3, s.sim.initial_state.y_m * 1e3, run.y_min_m * 1e3,
               run.y_max_m * 1e3, s.plant.stroke_m * 1e3, run.max_abs_error_m * 1e3, 100.0 * run.saturated_fraction,
               run.p_L_abs_max_pa / 1e5, s.plant.supply_pressure_pa / 1e5);
  }
  return kOk;
}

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
  o.noise_seed_value = *noise_seed;
  try {
    o.spec.kind = ehs::fit::parse_excitation_kind(o.signal);
    if (o.closed_loop) {
      o.spec.validate_closed_loop(s->plant.stroke_m);
    } else {
      o.spec.validate(s->plant.spool);
    }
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
  if (o.closed_loop) return excite_closed_loop(o, *s);
  const ehs::fit::Excitation e = ehs::fit::make_excitation(o.spec);
  std::string u_csv = "t,u\n";
  for (std::size_t i = 0; i < e.t_s.size(); ++i) u_csv += fmt::format("{},{}\n", e.t_s[i], e.u_m[i]);
  // The dry run, with or without --log: an experiment that needs more than the stroke is
  // refused before the user plays it on the rig.
  ehs::fit::DryRun dry;
  if (const int rc = simulate(o, [&] {
        dry = ehs::fit::dry_run(*s, e);
        return dry.warnings;
      });
      rc != kOk) {
    return rc;
  }
  const std::string log_text = noisy_log(o, e.t_s, dry.u_sat_m, dry.response);
  if (const int rc = write_outputs(cmd, o.out, u_csv, o.log, log_text); rc != kOk) return rc;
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
      "ehsctl identify. --log also writes the log the scenario's plant gives for it (a dry run).\n"
      "--closed-loop excites through the scenario's controller instead (a rig that may not run\n"
      "open loop): a multisine reference of +-amplitude about the start, --out its rows\n"
      "(t,y_d,dy_d,ddy_d,dddy_d), --log what the sampled loop did at T_s = 1/rate.");
  add_scenario_options(*cmd, o->scenario);
  cmd->add_option("--signal", o->signal,
                  "multisine (Schroeder phases), prbs, steps (a square wave of +-amplitude, a step\n"
                  "every 1/(2 f_max): the valve's step response) or friction (8 spool openings from\n"
                  "amplitude/100 to amplitude, each held both ways: steady motion through the\n"
                  "Stribeck bump)")
      ->check(CLI::IsMember({"multisine", "prbs", "steps", "friction"}))
      ->capture_default_str();
  cmd->add_option("--amplitude", o->spec.amplitude_m,
                  "Peak spool position [m]; with --closed-loop, the reference's peak excursion [m]")
      ->capture_default_str();
  cmd->add_option("--f-min", o->spec.f_min_hz, "Lowest frequency [Hz] (multisine)")->capture_default_str();
  cmd->add_option("--f-max", o->spec.f_max_hz, "Highest frequency [Hz]")->capture_default_str();
  cmd->add_option("--duration", o->spec.duration_s, "Length [s]")->capture_default_str();
  cmd->add_option("--rate", o->spec.sample_rate_hz, "Rows per second [Hz]")->capture_default_str();
  cmd->add_option("--seed", o->seed, "PRBS register start")->capture_default_str();
  cmd->add_option("--out", o->out, "The command file (CSV: t,u)")->capture_default_str();
  cmd->add_option("--log", o->log,
                  "Also write the scenario's plant's response, open loop from its initial state,\n"
                  "as a log for identify (t,u_sat,y,p_L,y_dot, and p_A,p_B and x_v where the plant has them)");
  cmd->add_option("--noise-y", o->noise_y_m,
                  "--log: white noise on y, standard deviation [m] (the log's: with --closed-loop the\n"
                  "controller measures what the scenario's [sensor] says)")
      ->capture_default_str();
  cmd->add_option("--noise-p", o->noise_p_pa,
                  "--log: white noise on each logged pressure (p_L, p_A, p_B), standard deviation [Pa]")
      ->capture_default_str();
  cmd->add_option("--noise-seed", o->noise_seed, "--log: the noise's seed")->capture_default_str();
  cmd->add_flag("--closed-loop", o->closed_loop,
                "Excite through the scenario's controller (sampled at --rate): a multisine reference\n"
                "of +-amplitude from --f-min to --f-max (up to 16 harmonics), started where the piston is");
  cmd->add_flag("-q,--quiet", o->quiet, "Print nothing on success");
  return [o] { return excite(*o); };
}

}  // namespace ehsctl
