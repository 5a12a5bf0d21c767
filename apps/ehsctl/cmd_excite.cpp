// ehsctl excite: a spool command to identify from, and (for a dry run) the log a scenario's
// plant would give back for it.
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/core.h>
#include <fmt/format.h>

#include "commands.hpp"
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
    print_bad_input(cmd, e.what());
    return kBadInput;
  }
  if (!(o.noise_y_m >= 0.0) || !(o.noise_p_pa >= 0.0)) {
    print_bad_input(cmd, "--noise-y and --noise-p must be >= 0");
    return kBadInput;
  }
  if (o.out.empty()) {
    print_bad_input(cmd, "--out must name a file, got an empty string");
    return kBadInput;
  }
  const ehs::fit::Excitation e = ehs::fit::make_excitation(o.spec);
  std::string u_csv = "t,u\n";
  for (std::size_t i = 0; i < e.t_s.size(); ++i) u_csv += fmt::format("{},{}\n", e.t_s[i], e.u_m[i]);
  std::string log_text;
  if (!o.log.empty()) {
    // The dry run: the scenario's plant, open loop, from its initial state, the command held
    // from row to row as a sampled-data controller holds it.
    std::vector<double> u_sat(e.u_m.size());
    for (std::size_t i = 0; i < u_sat.size(); ++i) u_sat[i] = ehs::sat(e.u_m[i], s->plant.spool);
    ehs::fit::PlantResponse r = ehs::fit::simulate_response(s->plant, s->load, s->sim.initial_state, e.t_s, u_sat,
                                                            ehs::fit::InputHold::zero_order);
    ehs::fit::add_white_noise(r.y_m, o.noise_y_m, *noise_seed);
    ehs::fit::add_white_noise(r.p_L_pa, o.noise_p_pa, *noise_seed + 1);
    log_text = ehs::fit::log_csv(e.t_s, u_sat, r);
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
    return kFailure;
  }
  if (!o.quiet) {
    fmt::print("ehsctl excite: {} of ±{} m, {}{} Hz, {} s at {} Hz ({} rows): wrote {}{}\n", o.signal,
               o.spec.amplitude_m,
               o.spec.kind == ehs::fit::ExcitationKind::multisine ? fmt::format("{}-", o.spec.f_min_hz) : "up to ",
               o.spec.f_max_hz, o.spec.duration_s, o.spec.sample_rate_hz, e.t_s.size(), o.out,
               o.log.empty() ? "" : " and the simulated log " + o.log);
  }
  return kOk;
}

}  // namespace

Command add_excite_command(CLI::App& app) {
  auto o = std::make_shared<ExciteOptions>();
  CLI::App* cmd = app.add_subcommand(
      "excite",
      "Write a spool command to identify from (a multisine or a PRBS within the spool limits) as\n"
      "t [s], u [m] rows, for the user to play on the rig; feed the log that comes back to\n"
      "ehsctl identify. --log also writes the log the scenario's plant gives for it (a dry run).");
  add_scenario_options(*cmd, o->scenario);
  cmd->add_option("--signal", o->signal, "multisine (Schroeder phases) or prbs")
      ->check(CLI::IsMember({"multisine", "prbs"}))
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
                  "as a log for identify (t,u_sat,y,p_L,y_dot)");
  cmd->add_option("--noise-y", o->noise_y_m, "--log: white noise on y, standard deviation [m]")->capture_default_str();
  cmd->add_option("--noise-p", o->noise_p_pa, "--log: white noise on p_L, standard deviation [Pa]")
      ->capture_default_str();
  cmd->add_option("--noise-seed", o->noise_seed, "--log: the noise's seed")->capture_default_str();
  cmd->add_flag("-q,--quiet", o->quiet, "Print nothing on success");
  return [o] { return excite(*o); };
}

}  // namespace ehsctl
