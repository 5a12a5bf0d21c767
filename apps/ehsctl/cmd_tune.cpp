// ehsctl tune: the gains of a scenario's controller, searched by NLopt against an objective
// and constraints over its metrics, on the nominal plant or over N drawn plants.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include <fmt/core.h>

#include "commands.hpp"
#include "scenario_options.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/gnuplot.hpp"
#include "ehs/io/mpi_batch.hpp"
#include "ehs/tune/tune_report.hpp"
#include "ehs/tune/tune_section.hpp"
#include "ehs/tune/tuner.hpp"

namespace ehsctl {

namespace {

struct TuneCliOptions {
  ScenarioOptions scenario;
  std::string controller;
  std::vector<std::string> gains;
  std::string objective;
  std::vector<std::string> constraints;
  std::string loop_at;
  std::size_t robust = 0;
  std::string algorithm = "crs2+bobyqa";
  std::size_t max_evals = 400;
  std::size_t starts = 2;
  unsigned threads = 0;
  std::string seed = "1";
  std::string out_dir = "results/tune";
  std::vector<std::string> validate;
  bool no_figures = false;
  bool quiet = false;
};

std::string format_value(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string("-"); }

int tune(const TuneCliOptions& o) {
  const char* cmd = "tune";
  std::vector<ehs::io::Override> shorthand;
  if (!o.controller.empty()) shorthand.emplace_back("controller.type=\"" + o.controller + "\"", "--controller " + o.controller);
  const auto s = resolve_scenario(o.scenario, cmd, shorthand);
  if (!s) return kBadInput;

  // The request: the command line first, then the file's [tune], then the defaults.
  ehs::tune::TuneSection section;
  if (!o.scenario.file.empty()) {
    try {
      section = ehs::tune::read_tune_section(o.scenario.file);
    } catch (const ehs::io::ScenarioError& e) {
      for (const auto& d : e.diagnostics()) print_bad_input(cmd, d.message());
      return kBadInput;
    }
  }
  ehs::tune::TuneOptions to;
  try {
    if (!o.gains.empty()) {
      for (const auto& g : o.gains) to.gains.push_back(ehs::tune::parse_gain_range(g, *s));
    } else if (!section.gains.empty()) {
      for (const auto& g : section.gains) to.gains.push_back(ehs::tune::make_gain_range(g.key, g.lower, g.upper, *s, g.origin));
    } else {
      to.gains = ehs::tune::default_gains(s->controller_type);
    }
  } catch (const ehs::tune::GainError& e) {
    print_bad_input(cmd, e);
    return kBadInput;
  }
  to.objective = !o.objective.empty() ? o.objective : section.objective.value_or("rms_error_m");
  to.constraints = !o.constraints.empty() ? o.constraints : section.constraints;
  to.loop_at = !o.loop_at.empty() ? o.loop_at : section.loop_at.value_or("");
  to.robust = o.robust;
  try {
    ehs::tune::parse_algorithm(o.algorithm, to);
  } catch (const std::invalid_argument& e) {
    print_bad_input(cmd, e);
    return kBadInput;
  }
  to.max_evals = o.max_evals;
  to.starts = o.starts;
  to.threads = o.threads;
  const auto seed = parse_seed(o.seed);
  if (!seed) {
    print_bad_input(cmd, fmt::format("--seed {}: must be an integer in [0, 2^64 - 1]", shorten(o.seed)));
    return kBadInput;
  }
  to.seed = *seed;
  if (!check_output_dir(cmd, o.out_dir, !o.no_figures)) return kBadInput;
  try {
    ehs::tune::check_options(*s, to);
  } catch (const std::invalid_argument& e) {
    print_bad_input(cmd, e);
    return kBadInput;
  }
  // The validation scenarios: loaded, and the gains checked against them, before any run.
  std::vector<std::pair<std::string, ehs::Scenario>> validations;
  for (const auto& v : o.validate) {
    ScenarioOptions vo;
    vo.file = v;
    auto vs = resolve_scenario(vo, cmd, shorthand);  // --controller names the law there too
    if (!vs) return kBadInput;
    if (vs->controller_type != s->controller_type) {
      print_bad_input(cmd, fmt::format("--validate {}: its controller.type is \"{}\", the tuned one \"{}\"; the gains "
                                       "of one law do not carry over to another (--controller sets both)",
                                       v, ehs::to_string(vs->controller_type), ehs::to_string(s->controller_type)));
      return kBadInput;
    }
    // The objective and the constraints must read there too (a step metric needs moves), and
    // the loop metrics linearise at the tuning's own point.
    ehs::tune::TuneOptions vt = to;
    if (!vs->uncertainty.any()) vt.robust = 0;
    vt.loop_at = ehs::tune::loop_point(*s, to.loop_at);
    try {
      ehs::tune::check_options(*vs, vt);
    } catch (const ehs::SpelledError& e) {
      print_bad_input(cmd, fmt::format("--validate {}: {}", v, e.shown(ehs::FrontEnd::command_line)));
      return kBadInput;
    } catch (const std::invalid_argument& e) {
      print_bad_input(cmd, fmt::format("--validate {}: {}", v, e.what()));
      return kBadInput;
    }
    validations.emplace_back(v, *vs);
  }

  const bool tty = ::isatty(STDERR_FILENO) == 1 && !o.quiet;
  const auto start = std::chrono::steady_clock::now();
  if (tty) {
    to.progress = [start](std::size_t done, std::size_t total, double best) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double rate = el > 0 ? static_cast<double>(done) / el : 0.0;
      const double eta = rate > 0 && total > done ? static_cast<double>(total - done) / rate : 0.0;
      fmt::print(stderr, "\rehsctl tune: {}/{} evaluations, best {}, {:.1f}/s, ETA {:.0f} s   ", done, total,
                 format_value(best), rate, eta);
    };
  }
  if (!o.quiet) {
    std::string keys;
    for (const auto& g : to.gains) keys += (keys.empty() ? "" : ", ") + g.key;
    fmt::print(stderr, "ehsctl tune: {} on {} ({}), {} gains ({}), objective {}{}, {} evaluations, {} ...\n",
               ehs::to_string(s->controller_type), o.scenario.file.empty() ? "the paper scenario" : o.scenario.file,
               to.robust > 0 ? fmt::format("{} drawn plants", to.robust) : std::string("nominal plant"), to.gains.size(),
               keys, to.objective, to.constraints.empty() ? "" : fmt::format(", {} constraints", to.constraints.size()),
               to.max_evals, o.algorithm);
  }
  ehs::tune::TuneReport report;
  report.scenario_source = o.scenario.file.empty() ? "(built-in paper scenario)" : o.scenario.file;
  report.base = *s;
  report.figures = !o.no_figures;
  report.threads = o.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : o.threads;
  try {
    report.result = ehs::tune::tune(*s, to);
  } catch (const std::invalid_argument& e) {
    if (tty) fmt::print(stderr, "\n");
    print_bad_input(cmd, e);
    return kBadInput;
  }
  if (tty) fmt::print(stderr, "\n");
  // Across MPI ranks the others scored candidates for rank 0, which writes the outputs.
  if (ehs::io::mpi::active() && ehs::io::mpi::rank() != 0) return kOk;
  report.options = to;
  report.options.progress = nullptr;
  for (const auto& [name, vs] : validations) {
    ehs::tune::TuneOptions vo = to;
    vo.progress = nullptr;
    if (!vs.uncertainty.any()) vo.robust = 0;
    vo.loop_at = ehs::tune::loop_point(*s, to.loop_at);  // the tuning's point, not vs's y_d(0)
    const ehs::tune::CandidateScorer scorer(vs, vo);
    ehs::tune::Validation v;
    v.scenario = name;
    v.plants = std::max<std::size_t>(1, vo.robust);
    v.before = scorer.score(report.result.before.gains, 1.0);
    v.after = scorer.score(report.result.best.gains, 1.0);
    report.validations.push_back(std::move(v));
  }
  try {
    ehs::tune::write_tune_report(report, o.out_dir);
  } catch (const std::exception& e) {
    fmt::print(stderr, "ehsctl tune: {}\n", e.what());
    return kFailure;
  }
  if (!o.quiet) {
    const auto& r = report.result;
    fmt::print("{:<34} {:>14} {:>14}\n", "", "before", "tuned");
    for (std::size_t i = 0; i < to.gains.size(); ++i) {
      fmt::print("{:<34} {:>14} {:>14}\n", to.gains[i].key, format_value(r.before.gains[i]), format_value(r.best.gains[i]));
    }
    fmt::print("{:<34} {:>14} {:>14}\n", "objective " + to.objective, format_value(r.before.objective),
               format_value(r.best.objective));
    for (std::size_t c = 0; c < to.constraints.size(); ++c) {
      auto holds = [&](const ehs::tune::Evaluation& e) {
        return !e.ran ? std::string("-") : e.constraints[c] <= 0.0 ? std::string("holds") : std::string("violated");
      };
      fmt::print("{:<34} {:>14} {:>14}\n", to.constraints[c], holds(r.before), holds(r.best));
    }
    for (const auto& v : report.validations) {
      fmt::print("{:<34} {:>14} {:>14}{}\n", "on " + v.scenario, format_value(v.before.objective),
                 format_value(v.after.objective), v.after.ran ? "" : "  (" + v.after.failure + ")");
    }
    std::size_t feasible = 0;
    for (std::size_t k = 1; k < r.history.size(); ++k) feasible += r.history[k].feasible ? 1U : 0U;
    fmt::print("{}: {} evaluations ({} feasible) in {:.1f} s\n", r.status, r.history.size() - 1, feasible, r.wall_time_s);
    if (!r.before.ran) fmt::print("the scenario's own gains: {}\n", r.before.failure);
    if (r.status == "made_feasible" && !r.before.ran) {
      fmt::print("made feasible: the scenario's own gains did not run ({}); the tuned ones do and keep every "
                 "constraint, objective {} = {}\n",
                 r.before.failure, to.objective, format_value(r.best.objective));
    } else if (r.status == "made_feasible") {
      std::string broken;
      for (std::size_t c = 0; c < to.constraints.size(); ++c) {
        if (!(r.before.constraints[c] <= 0.0)) broken += (broken.empty() ? "" : ", ") + to.constraints[c];
      }
      const bool worse = r.best.objective > r.before.objective;
      fmt::print("made feasible: the scenario's own gains break {}; the tuned ones keep every constraint, and the "
                 "objective {} {} {} to {}{}\n",
                 broken.empty() ? "a constraint" : broken, to.objective, worse ? "rose from" : "went from",
                 format_value(r.before.objective), format_value(r.best.objective),
                 worse ? " (the price of the constraints, not an improvement)" : "");
    }
  }
  if (!o.quiet && report.result.status != "infeasible") {
    for (const auto& b : ehs::tune::gains_on_bounds(to.gains, report.result.best.gains)) {
      const auto& g = to.gains[b.index];
      if (!b.upper && !g.log_scale && g.lower == 0.0) {  // the least a gain of [0, ...] may be
        fmt::print(stderr, "ehsctl tune: note: {} ends on its lower bound 0: the search found none of it best\n",
                   g.key);
        continue;
      }
      const double lo = b.upper ? g.lower : (g.log_scale ? g.lower / 10.0 : g.lower - (g.upper - g.lower));
      const double hi = b.upper ? (g.log_scale ? g.upper * 10.0 : g.upper + (g.upper - g.lower)) : g.upper;
      fmt::print(stderr,
                 "ehsctl tune: warning: {} = {} ends on its {} bound {}: the best gains may lie beyond it; widen "
                 "the interval, e.g. --gains '{}=[{},{}]'\n",
                 g.key, format_value(report.result.best.gains[b.index]), b.upper ? "upper" : "lower",
                 format_value(b.upper ? g.upper : g.lower), g.key, format_value(lo), format_value(hi));
    }
    if (s->sim.mode != ehs::SimMode::sampled) {
      fmt::print(stderr,
                 "ehsctl tune: note: tuned in continuous mode; the FMUs, the C API and export-c run the law sampled, "
                 "where these gains were not scored: to tune for them, add --set simulation.mode=\"sampled\" (and "
                 "simulation.sample_time_s, the controller's period)\n");
    }
  }
  if (!o.quiet) {
    fmt::print("wrote {}/tuned.toml, summary.json, history.csv{}\n", o.out_dir,
               report.figures ? ", convergence.png, overlay.png" : "");
  }
  // No feasible gains: the files say what was found, and the exit code says it failed.
  return report.result.status == "infeasible" ? kDiverged : kOk;
}

}  // namespace

Command add_tune_command(CLI::App& app) {
  auto opts = std::make_shared<TuneCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "tune",
      "Tune the gains of the scenario's controller with NLopt: a global search (CRS2, ISRES or\n"
      "DIRECT) then a local polish (BOBYQA or Sbplx), minimising an objective over the run's\n"
      "metrics subject to constraints, on the nominal plant or over N plants drawn from the\n"
      "scenario's [uncertainty]. Writes DIR/tuned.toml (ehsctl run takes it), summary.json,\n"
      "history.csv and figures. See docs/tuning.md.");
  add_scenario_options(*cmd, opts->scenario);
  cmd->add_option("--controller", opts->controller, "The law to tune (same as --set controller.type=NAME)");
  cmd->add_option("--gains", opts->gains,
                  "KEY=[LOWER,UPPER]: a gain and its interval, searched on a log scale when LOWER > 0.\n"
                  "Repeatable. Default: the file's [tune.gains], else the law's own list")
      ->type_name("KEY=[A,B]");
  cmd->add_option("--objective", opts->objective,
                  "What to minimise, over summary.json's metrics, e.g. rms_error_m, p95(rms_error_m),\n"
                  "max(windows[0].max_abs_error_m), settling_time_s, peak_sensitivity\n"
                  "(default: [tune] objective, else rms_error_m)");
  cmd->add_option("--constraint", opts->constraints,
                  "A constraint, e.g. 'chattering <= 0.05', 'overshoot_percent <= 5',\n"
                  "'phase_margin_deg >= 45', 'gain_margin_db >= 6'. Repeatable. The step metrics\n"
                  "(rise_time_s, settling_time_s, overshoot_percent, steady_state_error_m) need a step or\n"
                  "scurve reference; the loop metrics (gain_margin_db, phase_margin_deg, disk_margin,\n"
                  "peak_sensitivity, peak_complementary, bandwidth_hz) linearise at --loop-at")
      ->type_name("EXPR");
  cmd->add_option("--loop-at", opts->loop_at,
                  "Where the loop metrics linearise each candidate: y=Y,v=0 or t=T, as linearize --at\n"
                  "(default: [tune] loop_at, else y = y_d(0) at rest)")
      ->type_name("POINT");
  cmd->add_option("--robust", opts->robust,
                  "Score each candidate over N plants drawn from [uncertainty] (the same N for every\n"
                  "candidate: plant j is Monte Carlo run j of the same seed); 0: the nominal plant")
      ->capture_default_str();
  cmd->add_option("--algorithm", opts->algorithm,
                  "GLOBAL+LOCAL: crs2, isres or direct (or none), then bobyqa or sbplx (or none)")
      ->capture_default_str();
  cmd->add_option("--max-evals", opts->max_evals, "Candidates scored, both stages together")->capture_default_str();
  cmd->add_option("--starts", opts->starts, "Independent global searches (they run in parallel)")->capture_default_str();
  cmd->add_option("--threads", opts->threads, "Threads (0: one per core); the result does not depend on it")
      ->capture_default_str();
  cmd->add_option("--seed", opts->seed, "Seed of the searches and of the drawn plants")->capture_default_str();
  cmd->add_option("--out", opts->out_dir, "Output directory")->capture_default_str();
  cmd->add_option("--validate", opts->validate,
                  "Also score the starting and the tuned gains on another scenario (same controller).\n"
                  "Repeatable")
      ->type_name("FILE");
  cmd->add_flag("--no-figures", opts->no_figures, "Write no figures (and no timeseries)");
  cmd->add_flag("-q,--quiet", opts->quiet, "Print nothing on success");
  cmd->footer(
      "Examples:\n"
      "  ehsctl tune scenarios/paper.toml --constraint 'chattering <= 0.05' \\\n"
      "              --constraint 'saturation_time_fraction <= 0.2'\n"
      "  ehsctl tune scenarios/paper.toml --gains 'controller.k_e=[0.1,100]' --gains 'controller.k_z=[1e-6,1e-2]'\n"
      "  ehsctl tune scenarios/paper.toml --robust 16 --objective 'p95(rms_error_m)' \\\n"
      "              --set 'uncertainty.mass_kg=\"uniform 20%\"' --set 'uncertainty.bulk_modulus_pa=\"uniform 20%\"'\n"
      "  ehsctl tune scenarios/paper.toml --controller pid --validate scenarios/fast_sine.toml\n"
      "Exit codes: 0 tuned (or no better gains found), 2 bad input, 3 no feasible gains found.");
  return [opts] { return tune(*opts); };
}

}  // namespace ehsctl
