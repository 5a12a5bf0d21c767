// ehsctl identify: estimate the plant of a scenario from a log measured on the rig.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <fmt/core.h>

#include "commands.hpp"
#include "ehs/fit/fit_parameters.hpp"
#include "ehs/fit/identify.hpp"
#include "ehs/fit/identify_report.hpp"
#include "ehs/fit/identify_request.hpp"
#include "ehs/fit/measured_log.hpp"
#include "ehs/fit/model_selection.hpp"
#include "ehs/fit/validation.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/output_dir.hpp"
#include "scenario_options.hpp"

namespace ehsctl {

namespace {

struct IdentifyOptions {
  std::string log;
  std::string validate_log;  ///< a held-out log (--validate), or ""
  std::string models;        ///< structures to compare (--models), or ""
  ScenarioOptions scenario;
  ehs::fit::IdentifyRequest request;
  std::string out_dir = "results/identify";
  bool no_figures = false;
  bool quiet = false;
};

void print_estimates(const ehs::fit::IdentifyResult& r) {
  fmt::print("  {:<26}{:>14}{:>14}   {:<32}{}\n", "key", "prior", "estimate", "95 % interval", "unit");
  for (const auto& e : r.estimates) {
    const std::string interval = e.identifiable ? fmt::format("[{:.6g}, {:.6g}]", e.lower95, e.upper95)
                                                : std::string("not identifiable");
    fmt::print("  {:<26}{:>14.6g}{:>14.6g}   {:<32}{}\n", e.parameter.key, e.parameter.prior, e.value, interval,
               e.parameter.unit);
  }
  for (const auto& e : r.estimates) {
    if (!e.parameter.log_effect || e.parameter.index != ehs::fit::kInputDelay) continue;
    // In the log's own unit of time: a whole number of samples is a controller's or a drive's.
    fmt::print("  the input reaches the plant {:.4g} ms late: {:.3f} samples of the log ({:.3f} to {:.3f})\n",
               1e3 * e.value, e.value / e.parameter.scale, e.lower95 / e.parameter.scale,
               e.upper95 / e.parameter.scale);
  }
  for (const auto& c : r.channels) {
    fmt::print("  residual RMS in {:<4} {:.4g} {} ({:.3g} times the noise the log shows, {:.4g} {}; lag-1 "
               "autocorrelation {:.2f})\n",
               c.name, c.rms_residual, c.unit, c.rms_residual / c.measured_noise, c.measured_noise, c.unit,
               c.lag1_autocorrelation);
  }
}

void print_selection(const ehs::fit::ModelSelection& m) {
  std::string compared;
  for (const auto& c : m.compared) compared.append(compared.empty() ? "" : ", ").append(c);
  fmt::print("ehsctl identify: {} structures, compared on {} by BIC (k: the fit's unknowns, the segments' states "
             "included)\n",
             m.fits.size(), compared);
  const bool held_out = m.fits.front().validation.has_value();
  fmt::print("    {:<22}{:<14}{:>6}{:>15}{:>15}{:>12}{}\n", "structure", "status", "k", "AIC", "BIC", "ΔBIC",
             held_out ? "   held-out y" : "");
  for (std::size_t i = 0; i < m.fits.size(); ++i) {
    const auto& f = m.fits[i];
    std::string y_fit;
    if (f.validation && f.validation->diverged()) y_fit = "   diverged";
    if (f.validation && !f.validation->diverged()) {
      for (const auto& c : f.validation->channels) {
        if (c.name == "y") y_fit = fmt::format("{:>11.2f} %", c.fit_percent);
      }
    }
    const double delta = m.chosen ? f.bic - m.fits[*m.chosen].bic : 0.0;
    fmt::print("  {} {:<22}{:<14}{:>6}{:>15.6g}{:>15.6g}{:>12.4g}{}\n", m.chosen == i ? '*' : ' ', f.structure.name,
               ehs::fit::to_string(f.result.status), f.result.unknowns, f.aic, f.bic, delta, y_fit);
  }
  std::string supported, not_supported, undecided;
  for (const auto& e : m.effects) {
    using ehs::fit::EffectVerdict;
    const EffectVerdict v = e.verdict();
    std::string& to = v == EffectVerdict::supported ? supported : (v == EffectVerdict::not_supported ? not_supported : undecided);
    to.append(to.empty() ? "" : ", ")
        .append(v == EffectVerdict::undecided ? e.effect : fmt::format("{} (ΔBIC {:+.4g})", e.effect, e.delta_bic));
  }
  if (!supported.empty()) fmt::print("  the log supports: {}\n", supported);
  if (!not_supported.empty()) fmt::print("  the log does not support: {}\n", not_supported);
  if (!undecided.empty()) {
    fmt::print("  undecided (no fit with it, or none without it, converged): {}\n", undecided);
  }
  if (m.chosen) fmt::print("  chosen: {} (the least BIC of the fits that converged); its fit:\n", m.fits[*m.chosen].structure.name);
}

void print_validation(const ehs::fit::Validation& v) {
  std::string scores;
  for (const auto& c : v.channels) {
    scores += fmt::format("{}{} {:.2f} %", scores.empty() ? "" : ", ", c.name, c.fit_percent);
  }
  fmt::print("  held-out fit on {} ({} rows, {:.4g} s, open loop from an estimated initial state): {}\n", v.log_file, v.rows,
             v.duration_s, scores);
}

int identify(const IdentifyOptions& o) {
  namespace fs = std::filesystem;
  const std::string cmd = "identify";
  if (!check_output_dir(cmd, o.out_dir, !o.no_figures)) return kBadInput;
  // Everything is checked before anything is written: the prior, the request, the log.
  const auto prior = resolve_scenario(o.scenario, cmd);
  if (!prior) return kBadInput;
  ehs::fit::IdentifyPlan plan;
  std::optional<std::vector<ehs::fit::ModelStructure>> structures;
  try {
    plan = ehs::fit::plan_identify(*prior, o.request);  // before the log is read, however long it is
    if (!o.models.empty()) structures = ehs::fit::parse_models(o.models, *prior);
  } catch (const std::invalid_argument& e) {
    print_bad_input(cmd, e);
    return kBadInput;
  }
  ehs::fit::MeasuredLog log;
  std::optional<ehs::fit::MeasuredLog> held_out;
  try {
    log = ehs::fit::read_log(o.log, plan.columns, prior->plant.spool);
    ehs::fit::check_log_against_plant(log, prior->plant.stroke_m, prior->plant.supply_pressure_pa);
    if (!o.validate_log.empty()) {
      held_out = ehs::fit::read_log(o.validate_log, plan.columns, prior->plant.spool);
      ehs::fit::check_log_against_plant(*held_out, prior->plant.stroke_m, prior->plant.supply_pressure_pa);
    }
  } catch (const ehs::fit::LogError& e) {
    fmt::print(stderr, "ehsctl {}: {}\n", cmd, e.shown(ehs::FrontEnd::command_line));
    return kBadInput;
  }
  if (!o.quiet) {
    for (const auto& n : ehs::fit::identify_notes(log, *prior, plan)) {
      fmt::print(stderr, "ehsctl {}: {}: {}\n", cmd, n.warning ? "warning" : "note", n.text);
    }
  }
  std::vector<ehs::fit::FitParameter> params = plan.parameters;
  const double span_s = log.t_s.back() - log.t_s.front();

  ehs::fit::IdentifyRun run;
  run.log_file = o.log;
  run.prior_file = o.scenario.file;
  run.options = plan.options;
  const bool progress = !o.quiet && ::isatty(STDERR_FILENO) == 1;
  if (progress) {
    run.options.progress = [](const ehs::fit::IterationReport& it) {
      fmt::print(stderr, "\rehsctl identify: pass {}, iteration {:>3}, cost {:.6e}, step {:.3e}   ", it.pass,
                 it.iteration, it.cost, it.step_norm);
      std::fflush(stderr);
    };
  }
  const auto start = std::chrono::steady_clock::now();
  ehs::fit::IdentifyResult result;
  std::optional<ehs::fit::ModelSelection> selection;
  std::optional<ehs::fit::Validation> validation;
  try {
    if (structures) {
      const auto announce = [&](const ehs::fit::ModelStructure& s, std::size_t i) {
        if (o.quiet) return;
        if (progress) fmt::print(stderr, "\n");
        fmt::print(stderr, "ehsctl {}: fitting {} ({} of {})\n", cmd, s.name, i + 1, structures->size());
      };
      selection = ehs::fit::select_model(log, *prior, *structures, o.request, run.options,
                                         held_out ? &*held_out : nullptr, announce);
      // The chosen structure's fit is the result; with none eligible, the least BIC's, refused below.
      std::size_t shown = selection->chosen.value_or(0);
      if (!selection->chosen) {
        for (std::size_t i = 0; i < selection->fits.size(); ++i) {
          if (selection->fits[i].bic < selection->fits[shown].bic) shown = i;
        }
      }
      const auto& f = selection->fits[shown];
      result = f.result;
      params = f.parameters;
      validation = f.validation;
      run.model_selection = ehs::fit::model_selection_document(*selection);
    } else {
      result = ehs::fit::identify(log, *prior, params, run.options);
    }
  } catch (const std::invalid_argument& e) {
    if (progress) fmt::print(stderr, "\n");
    print_bad_input(cmd, e);
    return kBadInput;
  }
  if (progress) fmt::print(stderr, "\n");
  run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const fs::path dir(o.out_dir);
  std::optional<ehs::io::OutputDir> out;
  try {
    out.emplace(dir);
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "ehsctl {}: {}\n", cmd, e.what());
    return kBadInput;
  }
  if (held_out && !selection) {
    validation = ehs::fit::validate(*held_out, result.identified, run.options.hold, result.substep_s, result.log_effects);
  }
  ehs::fit::write_identify_outputs(out->stage(), log, result, run, !o.no_figures, held_out ? &*held_out : nullptr,
                                   validation ? &*validation : nullptr);
  if (selection) {
    // Each structure's identified scenario beside the chosen one's identified.toml.
    fs::create_directories(out->stage() / "models");
    for (const auto& f : selection->fits) {
      ehs::fit::IdentifyRun each = run;
      ehs::io::write_file_atomically(out->stage() / "models" / (f.structure.name + ".toml"),
                                     ehs::fit::identified_toml(f.result, each));
    }
  }
  out->commit();

  if (!o.quiet && selection) print_selection(*selection);
  if (!o.quiet) {
    std::string fitted;  // the channels the fit compared, "y, p_A, p_B and x_v"
    for (std::size_t c = 0; c < result.channels.size(); ++c) {
      fitted += (c == 0 ? "" : (c + 1 == result.channels.size() ? " and " : ", ")) + result.channels[c].name;
    }
    if (result.channels.size() == 1) fitted += " only";
    fmt::print("ehsctl identify: {} ({} rows, {:.4g} s, {}), {} parameters, {} segments: {} after {} iterations "
               "({:.2f} s)\n",
               o.log, log.rows(), span_s, fitted, params.size(), result.segments,
               ehs::fit::to_string(result.status), result.iterations, run.wall_time_s);
    print_estimates(result);
    if (validation && !validation->diverged()) print_validation(*validation);
    fmt::print("wrote {}/identified.toml, summary.json, fit.csv{}{}\n", dir.string(),
               validation && !validation->diverged() ? ", validation.csv" : "", o.no_figures ? "" : " and figures");
  }
  for (const auto& w : result.warnings) fmt::print(stderr, "ehsctl {}: warning: {}\n", cmd, w);
  if (validation) {
    for (const auto& c : validation->channels) {
      if (c.name == "y" && !(c.fit_percent >= ehs::fit::kPoorValidationPercent)) {
        fmt::print(stderr, "ehsctl {}: warning: the identified plant predicts y of the held-out log {} to {:.1f} % "
                           "only (below {:.0f} %): it does not generalise; see {}/{}\n",
                   cmd, validation->log_file, c.fit_percent, ehs::fit::kPoorValidationPercent, o.out_dir,
                   o.no_figures ? "validation.csv" : "validation_y.png");
      }
    }
  }
  if (selection && !selection->chosen) {
    fmt::print(stderr, "ehsctl {}: no structure's fit converged (or its held-out simulation diverged), so none is "
                       "chosen; the outputs hold the least BIC's fit and summary.json's \"model_selection\" every "
                       "one's\n",
               cmd);
    return kDiverged;
  }
  if (validation && validation->diverged()) {
    fmt::print(stderr, "ehsctl {}: {}. The estimates are not to be used; summary.json's \"validation\" says where\n",
               cmd, validation->diverged_text());
    return kDiverged;
  }
  if (result.status == ehs::fit::FitStatus::unexplained) {
    fmt::print(stderr, "ehsctl {}: the model does not explain the log: {}. The estimates are not to be used; the "
                       "outputs hold what the fit reached and summary.json says \"unexplained\"\n",
               cmd, result.message);
    return kDiverged;
  }
  if (result.status != ehs::fit::FitStatus::converged) {
    fmt::print(stderr, "ehsctl {}: the fit did not converge ({}); the outputs hold what it reached and "
                       "summary.json says \"not_converged\"\n",
               cmd, result.message);
    return kDiverged;
  }
  return kOk;
}

}  // namespace

Command add_identify_command(CLI::App& app) {
  auto o = std::make_shared<IdentifyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "identify",
      "Estimate the plant of a scenario from a log measured on the rig (docs/identification.md).\n"
      "LOG.csv: a header, then rows of t [s], u_sat [m] (the spool position the valve got; or x_v,\n"
      "a measured spool, or u, the command), y [m], and optionally p_L [Pa] (or p_A and p_B) and\n"
      "y_dot [m/s]; ehsctl run's timeseries.csv is one.\n"
      "Writes DIR/identified.toml (the prior with the fitted values and their 95 % intervals),\n"
      "summary.json, fit.csv, correlation.csv and figures. Exit 2 for a bad log (its line and column\n"
      "named, nothing written), 3 when the fit does not converge (the outputs say what it reached).");
  cmd->add_option("log", o->log, "The measured log (CSV)")->required();
  cmd->add_option("--scenario", o->scenario.file,
                  "The prior scenario (TOML): the known parameters and the starting values.\n"
                  "Without one, the paper's Section V scenario");
  cmd->add_option("--set", o->scenario.sets, "Override one key of the prior, e.g. --set plant.mass_kg=3.5")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  ehs::fit::IdentifyRequest& r = o->request;
  cmd->add_option("--estimate", r.estimate,
                  "The scenario keys to fit, comma-separated: the [plant], [valve] and [friction]\n"
                  "numbers the prior's plant reads (its components' too: valve.natural_frequency_hz,\n"
                  "friction.coulomb_force_n, plant.area_b_m2, ...; a bad key is answered with the\n"
                  "list), and initial_state.y_m, .v_m_s, .p_L_pa beside them; the log's own:\n"
                  "log.input_delay_s (the input reaches the valve that late; searched over -1 to 20\n"
                  "samples), log.y_offset_m, log.p_L_offset_pa, log.p_A_offset_pa, log.p_B_offset_pa,\n"
                  "log.x_v_offset_m (a sensor's zero: the log holds the plant's value plus it)")
      ->capture_default_str();
  cmd->add_option("--validate", o->validate_log,
                  "A held-out log (same columns) that the fit does not see: the identified plant is\n"
                  "simulated on its u_sat from an initial state estimated on its first tenth, and\n"
                  "each channel scored as MATLAB's\n"
                  "compare does, 100 (1 - |x - x_sim| / |x - mean x|) %; validation.csv, figures and\n"
                  "summary.json's \"validation\"")
      ->type_name("LOG.csv");
  cmd->add_option("--models", o->models,
                  "Compare structures and keep the best (docs/identification.md): paper, rig (every\n"
                  "component of the prior), or effects joined by '+': valve, friction, chambers, delay,\n"
                  "e.g. paper,valve,friction,rig,rig+delay. Each is fitted (--estimate's keys its plant\n"
                  "reads, and its components' numbers), scored by AIC and BIC on the channels all\n"
                  "compare (and --validate's log); the least BIC is identified.toml, every one in\n"
                  "DIR/models/, the table in summary.json's \"model_selection\"")
      ->type_name("LIST");
  cmd->add_option("--out", o->out_dir, "Output directory")->capture_default_str();
  cmd->add_option("--columns", r.columns,
                  "Header names and units of the log's signals when they differ from t, u_sat, y,\n"
                  "p_L, y_dot, u, p_A, p_B, x_v in SI: SIGNAL=NAME[:UNIT], e.g.\n"
                  "t=time:ms,y=pos:mm,p_L=dp:bar,u_sat=:% or u=cmd:%,p_A=pA:bar,p_B=pB:bar\n"
                  "(t: s ms us; u_sat, x_v, u: m mm um %, a percent of the spool limit; y: m mm um;\n"
                  "p_L, p_A, p_B: Pa kPa MPa bar psi; y_dot: m/s mm/s). The spool is x_v (measured),\n"
                  "else u_sat, else sat(u); p_L, else p_A - p_B");
  cmd->add_option("--input-hold", r.input_hold,
                  "u_sat between rows: zoh (held until the next row, as a sampled-data\n"
                  "controller applies it) or linear")
      ->capture_default_str();
  cmd->add_option("--segment", r.segment_s, "Multiple-shooting segment length [s]")->capture_default_str();
  cmd->add_option("--substep", r.max_substep_s,
                  "Largest RK4 sub-step of the simulation between rows [s]; 0: a tenth of the\n"
                  "prior plant's fastest time constant (at most 1e-4 s)")
      ->capture_default_str();
  cmd->add_option("--derivatives", r.derivatives,
                  "Jacobian: automatic (dual numbers through the plant) or numeric (central differences)")
      ->capture_default_str();
  cmd->add_option("--max-iterations", r.max_iterations, "Solver iterations per pass")->capture_default_str();
  cmd->add_option("--threads", r.threads, "Threads evaluating the segments")->capture_default_str();
  cmd->add_flag("--no-figures", o->no_figures, "Write no figures (no gnuplot needed)");
  cmd->add_flag("-q,--quiet", o->quiet, "Print nothing on success");
  return [o] { return identify(*o); };
}

}  // namespace ehsctl
