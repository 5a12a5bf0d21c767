#include "ehs/tune/tune_report.hpp"

#include "ehs/core/analysis/metric_registry.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "ehs/core/sim/integrator_choice.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/gnuplot.hpp"
#include "ehs/io/output_dir.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/io/study.hpp"

namespace ehs::tune {

namespace {

using nlohmann::json;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json evaluation_json(const Evaluation& e, const TuneOptions& o, const std::string& loop_at) {
  json c = json::array();
  for (std::size_t i = 0; i < o.constraints.size(); ++i) {
    c.push_back({{"expression", o.constraints[i]},
                 {"g", number(e.constraints[i])},
                 {"holds", e.ran && e.constraints[i] <= 0.0}});
  }
  json out = {{"ran", e.ran}, {"feasible", e.feasible}, {"objective", number(e.objective)}, {"constraints", c}};
  if (!e.failure.empty()) out["failure"] = e.failure;
  if (e.nominal_loop) {
    const LoopFigures& f = *e.nominal_loop;
    out["loop"] = {{"at", loop_at},
                   {"gain_margin_db", number(f.gain_margin_db)},
                   {"phase_margin_deg", number(f.phase_margin_deg)},
                   {"disk_margin", number(f.disk_margin)},
                   {"peak_sensitivity", number(f.peak_sensitivity)},
                   {"peak_complementary", number(f.peak_complementary)},
                   {"bandwidth_hz", number(f.bandwidth_hz)}};
  }
  return out;
}

// Shortest round-trip text, empty for NaN (as runs.csv leaves a value that does not exist).
std::string csv_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string(); }

// The convergence figure's axis: the objective with its unit when it is one metric (the
// registry's, or the SI suffix of a step, loop or window metric's name).
std::string objective_axis_label(const std::string& objective) {
  const std::size_t i = run_metric_index(objective);
  if (i < kNumRunMetrics) {
    const std::string_view unit = kRunMetrics[i].unit;
    return unit.empty() ? objective : fmt::format("{} [{}]", objective, unit);
  }
  static constexpr std::pair<std::string_view, std::string_view> kSuffixes[] = {
      {"_m_s", "m·s"}, {"_m", "m"}, {"_s", "s"}, {"_db", "dB"}, {"_deg", "deg"}, {"_hz", "Hz"}, {"_percent", "%"}};
  const bool one_name = objective.find_first_of(" +-*/()") == std::string::npos;
  if (one_name) {
    for (const auto& [suffix, unit] : kSuffixes) {
      if (objective.size() > suffix.size() && objective.ends_with(suffix)) return fmt::format("{} [{}]", objective, unit);
    }
  }
  return "objective: " + objective;
}

std::string history_csv(const TuneReport& r) {
  const auto& o = r.options;
  std::string out = "evaluation,stage,search";
  for (const auto& g : o.gains) out.append(",").append(g.key);
  out += ",ran,feasible,objective";
  for (std::size_t i = 0; i < o.constraints.size(); ++i) out += fmt::format(",g{}", i + 1);
  out += ",merit,best_objective,rms_error_m,max_abs_error_m,saturation_time_fraction,chattering_index,"
         "control_energy_m2_s,failure\n";
  double best = std::nan("");
  for (std::size_t k = 0; k < r.result.history.size(); ++k) {
    const auto& e = r.result.history[k];
    if (e.feasible && (std::isnan(best) || e.objective < best)) best = e.objective;
    out += fmt::format("{},{},{}", k, e.stage, e.search);
    for (const double g : e.gains) out.append(",").append(csv_number(g));
    out += fmt::format(",{},{},{}", e.ran ? 1 : 0, e.feasible ? 1 : 0, csv_number(e.objective));
    for (const double g : e.constraints) out.append(",").append(csv_number(g));
    const auto& m = e.nominal;
    const bool has_metrics = e.ran || m.samples > 0;
    auto metric = [&](double v) { return has_metrics ? csv_number(v) : std::string(); };
    std::string failure = e.failure;
    for (auto& ch : failure) {
      if (ch == ',' || ch == '"' || ch == '\n') ch = ';';
    }
    out += fmt::format(",{},{},{},{},{},{},{},{}\n", csv_number(e.merit), csv_number(best), metric(m.rms_error_m),
                       metric(m.max_abs_error_m), metric(m.saturation_time_fraction), metric(m.chattering_index),
                       metric(m.control_energy_m2_s), failure);
  }
  return out;
}

std::string figures_script(const TuneReport& r) {
  const std::string& objective = r.options.objective;
  std::string s = "# Figures of ehsctl tune, drawn from history.csv and the two timeseries.\n";
  s += "set datafile separator ','\nset grid lw 0.5 lc rgb '#d0d0d0'\nset key top right\n";
  const char* terms[2][2] = {{"png", "set terminal pngcairo size 1000,700 enhanced font 'DejaVu Sans,11'"},
                             {"svg", "set terminal svg size 1000,700 enhanced font 'DejaVu Sans,11' background '#ffffff'"}};
  // history.csv: column 3 + n + 2 is feasible, + 3 the objective; best_objective follows merit.
  const std::size_t n = r.options.gains.size();
  const std::size_t feasible_col = 3 + n + 2;
  const std::size_t objective_col = feasible_col + 1;
  const std::size_t best_col = objective_col + r.options.constraints.size() + 2;
  const bool any_feasible =
      std::any_of(r.result.history.begin(), r.result.history.end(), [](const Evaluation& e) { return e.feasible; });
  // A log axis only for an objective that is positive wherever it was scored (a phase margin
  // to minimise may be negative; log of it would leave gnuplot nothing to draw).
  const bool positive = std::all_of(r.result.history.begin(), r.result.history.end(), [](const Evaluation& e) {
    return !e.ran || !(e.objective <= 0.0);
  });
  const std::string log_y = positive ? "set logscale y\n" : "unset logscale y\n";
  for (const auto& t : terms) {
    s += fmt::format("{}\nset output {}\n", t[1], io::gnuplot_quote(io::pending_name(fmt::format("convergence.{}", t[0]))));
    s += fmt::format("set title {} noenhanced\n", io::gnuplot_quote("ehsctl tune: objective " + objective));
    s += fmt::format("set xlabel 'evaluation (the starting gains, each global search in turn, then the local polish)'\n"
                     "set ylabel {} noenhanced\n{}set key top right\n",
                     io::gnuplot_quote(objective_axis_label(objective)), log_y);
    if (any_feasible) {
      s += fmt::format(
          "plot 'history.csv' skip 1 u 1:(${} == 1 ? ${} : NaN) w p pt 7 ps 0.5 lc rgb '#8fa8c8' t 'feasible candidate', "
          "'' skip 1 u 1:{} w l lw 2 lc rgb '#b22222' t 'best so far'\nset output\nunset logscale y\n",
          feasible_col, objective_col, best_col);
    } else {
      // No candidate met the constraints: what the search minimised, so the figure still
      // shows where it went.
      s += fmt::format(
          "set ylabel 'merit: objective + penalty (no candidate feasible)'\n"
          "plot 'history.csv' skip 1 u 1:{} w p pt 7 ps 0.5 lc rgb '#8fa8c8' t 'candidate (infeasible)'\n"
          "set output\nunset logscale y\n",
          best_col - 1);
    }
    s += fmt::format("{}\nset output {}\n", t[1], io::gnuplot_quote(io::pending_name(fmt::format("overlay.{}", t[0]))));
    s += "unset title\nset multiplot layout 3,1 title 'ehsctl tune: the scenario''s gains and the tuned gains'\n";
    s += "set xlabel ''\nset ylabel 'y [mm]'\n";
    s += "plot 'timeseries_before.csv' skip 1 u 1:(1e3*$3) w l lw 1 dt 2 lc rgb '#000000' t 'y_d', "
         "'' skip 1 u 1:(1e3*$2) w l lw 1 lc rgb '#8fa8c8' t 'y, before', "
         "'timeseries_after.csv' skip 1 u 1:(1e3*$2) w l lw 1 lc rgb '#b22222' t 'y, tuned'\n";
    s += "set ylabel 'e [mm]'\n";
    s += "plot 'timeseries_before.csv' skip 1 u 1:(1e3*$4) w l lw 1 lc rgb '#8fa8c8' t 'before', "
         "'timeseries_after.csv' skip 1 u 1:(1e3*$4) w l lw 1 lc rgb '#b22222' t 'tuned'\n";
    s += "set xlabel 't [s]'\nset ylabel 'sat(u) [mm]'\n";
    s += "plot 'timeseries_before.csv' skip 1 u 1:(1e3*$6) w l lw 1 lc rgb '#8fa8c8' t 'before', "
         "'timeseries_after.csv' skip 1 u 1:(1e3*$6) w l lw 1 lc rgb '#b22222' t 'tuned'\n";
    s += "unset multiplot\nset output\n";
  }
  return s;
}

}  // namespace

std::string tune_summary_json(const TuneReport& r) {
  const auto& o = r.options;
  const auto& res = r.result;
  json gains = json::array();
  const std::vector<GainOnBound> on_bounds = gains_on_bounds(o.gains, res.best.gains);
  for (std::size_t i = 0; i < o.gains.size(); ++i) {
    const auto& g = o.gains[i];
    json on = nullptr;
    for (const auto& b : on_bounds) {
      if (b.index == i) on = b.upper ? "upper" : "lower";
    }
    gains.push_back({{"key", g.key},
                     {"before", res.before.gains[i]},
                     {"after", res.best.gains[i]},
                     {"lower", g.lower},
                     {"upper", g.upper},
                     {"scale", g.log_scale ? "log" : "linear"},
                     {"on_bound", on}});
  }
  std::size_t feasible = 0;
  std::size_t ran = 0;
  for (std::size_t k = 1; k < res.history.size(); ++k) {  // the searches' candidates, not the start
    feasible += res.history[k].feasible ? 1U : 0U;
    ran += res.history[k].ran ? 1U : 0U;
  }
  json validations = json::array();
  for (const auto& v : r.validations) {
    validations.push_back({{"scenario", v.scenario},
                           {"plants", v.plants},
                           {"before", evaluation_json(v.before, o, res.loop_at)},
                           {"after", evaluation_json(v.after, o, res.loop_at)}});
  }
  const json out = {{"ehsctl_version", EHS_VERSION},
                    {"study", "tune"},
                    {"scenario", r.scenario_source},
                    {"scenario_name", r.base.name},
                    {"controller", std::string(to_string(r.base.controller_type))},
                    {"integrator", std::string(to_string(ran_integrator(r.base)))},
                    {"mode", std::string(to_string(r.base.sim.mode))},
                    {"status", res.status},
                    {"objective", o.objective},
                    {"constraints", o.constraints},
                    {"loop_at", res.loop_at.empty() ? json(nullptr) : json(res.loop_at)},
                    {"gains", gains},
                    {"before", evaluation_json(res.before, o, res.loop_at)},
                    {"after", evaluation_json(res.best, o, res.loop_at)},
                    {"algorithm",
                     {{"global", std::string(to_string(o.global))},
                      {"local", std::string(to_string(o.local))},
                      {"starts", o.starts},
                      {"library", "NLopt"}}},
                    {"robust_plants", o.robust},
                    {"max_evals", o.max_evals},
                    {"evaluations", res.history.size() - 1},
                    {"evaluations_ran", ran},
                    {"evaluations_feasible", feasible},
                    {"seed", o.seed},
                    {"threads", r.threads},
                    {"wall_time_s", res.wall_time_s},
                    {"validation", validations},
                    {"tuned_scenario", "tuned.toml"}};
  return out.dump(2) + "\n";
}

std::string tuned_toml(const TuneReport& r) {
  Scenario tuned = r.base;
  write_gains(r.options.gains, r.result.best.gains, tuned);
  std::string head = fmt::format("# Tuned by ehsctl tune from {} ({}).\n# Objective: {}", r.scenario_source,
                                 r.result.status, r.options.objective);
  for (const auto& c : r.options.constraints) head += fmt::format("; subject to {}", c);
  if (!r.result.loop_at.empty()) head += fmt::format(" (the loop metrics at {})", r.result.loop_at);
  head += fmt::format("\n# Tuned in simulation.mode = \"{}\"{}", to_string(r.base.sim.mode),
                      r.base.sim.mode == SimMode::sampled
                          ? fmt::format(" at T_s = {} s, as the FMUs, the C API and export-c run the law",
                                        r.base.sim.sample_time_s)
                          : std::string(": the FMUs, the C API and export-c run the law sampled, and these gains were "
                                        "not scored so (tune with --set simulation.mode=\"sampled\")"));
  head += fmt::format("\n# Tuned keys:");
  for (std::size_t i = 0; i < r.options.gains.size(); ++i) {
    head += fmt::format(" {} = {} (was {});", r.options.gains[i].key, r.result.best.gains[i], r.result.before.gains[i]);
  }
  head.back() = '\n';
  return head + io::to_toml(tuned);
}

void write_tune_report(const TuneReport& r, const std::filesystem::path& dir) {
  io::OutputDir out(dir);
  const auto& stage = out.stage();
  io::write_file_atomically(stage / "tuned.toml", tuned_toml(r));
  io::write_file_atomically(stage / "summary.json", tune_summary_json(r));
  io::write_file_atomically(stage / "history.csv", history_csv(r));
  if (r.figures) {
    // The overlay's two runs, at the scenario's output interval.
    Scenario after = r.base;
    write_gains(r.options.gains, r.result.best.gains, after);
    const std::pair<const char*, const Scenario*> cases[] = {{"timeseries_before.csv", &r.base},
                                                             {"timeseries_after.csv", &after}};
    for (const auto& [name, scenario] : cases) {
      io::CaseSpec spec{name, *scenario, stage / name, name, {}, {}};
      auto run = io::run_case(spec);
      run.csv->commit();
    }
    io::run_gnuplot(stage, "figures.gp", figures_script(r),
                    {"convergence.png", "convergence.svg", "overlay.png", "overlay.svg"});
  }
  out.commit();
}

}  // namespace ehs::tune
