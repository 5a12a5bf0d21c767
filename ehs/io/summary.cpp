#include "ehs/io/summary.hpp"

#include <cmath>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "ehs/core/analysis/metric_registry.hpp"
#include "ehs/core/sim/integrator_choice.hpp"
#include "ehs/io/scenario_schema.hpp"

namespace ehs::io {

using nlohmann::json;

std::string_view to_string(SimStatus status) noexcept {
  switch (status) {
    case SimStatus::ok: return "ok";
    case SimStatus::diverged: return "diverged";
    case SimStatus::fault: return "fault";
    case SimStatus::unresolved: return "unresolved";
  }
  return "diverged";
}

std::string describe_stop(const SimResult& sim) {
  switch (sim.status) {
    case SimStatus::ok: return "";
    case SimStatus::diverged:
      return fmt::format("the simulation diverged at t = {:.6g} s (y = {:.6g} m, dy/dt = {:.6g} m/s, p_L = {:.6g} Pa)",
                         sim.t_end_s, sim.final_state.y_m, sim.final_state.v_m_s, sim.final_state.p_L_pa);
    case SimStatus::fault:
      return fmt::format("fault at t = {:.6g} s: {} is not finite (y = {:.6g} m, dy/dt = {:.6g} m/s, p_L = {:.6g} Pa)",
                         sim.t_end_s, sim.fault_signal != nullptr ? sim.fault_signal : "a signal", sim.final_state.y_m,
                         sim.final_state.v_m_s, sim.final_state.p_L_pa);
    case SimStatus::unresolved:
      return fmt::format("the integrator could not meet rel_tol at its smallest step simulation.dt_s and the run left "
                         "its bounds at t = {:.6g} s ({} steps taken at dt_s with their error above the tolerance, "
                         "{:.3g} m in y against the {:.3g} m allowed); lower simulation.dt_s (or run integrator = "
                         "\"rk4\" at that dt)",
                         sim.t_end_s, sim.floor_steps, sim.floor_error_y_m, sim.floor_error_limit_y_m);
  }
  return "";
}

std::string describe_floor(const SimResult& sim, const SimConfig& cfg) {
  if (sim.status != SimStatus::ok || !sim.floor_limited()) return "";
  return fmt::format("{} steps were taken at the smallest step simulation.dt_s = {:g} s with their error above "
                     "simulation.rel_tol = {:g}; their error estimates add up to {:.3g} m in y, more than the {:.3g} m "
                     "the tolerance allows, so the result is resolved only to dt_s: lower simulation.dt_s",
                     sim.floor_steps, cfg.dt_s, cfg.rel_tol, sim.floor_error_y_m, sim.floor_error_limit_y_m);
}

namespace {

// JSON has no infinity: an unbounded value (e.g. no projection) is written as null.
json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The resolved scenario under the scenario file's own sections and keys (scenario_schema.hpp),
// so that a summary can be read back as a scenario.
json to_json(const Scenario& s) {
  json out = json::object();
  for (const auto& f : scenario_fields()) {
    const FieldValue v = f.get(s);
    json value;
    if (const auto* d = std::get_if<double>(&v)) {
      value = number_or_null(*d);
    } else if (const auto* b = std::get_if<bool>(&v)) {
      value = *b;
    } else if (const auto* t = std::get_if<std::string>(&v)) {
      value = *t;
    } else if (const auto* n = std::get_if<std::vector<double>>(&v)) {
      value = json::array();
      for (const double x : *n) value.push_back(number_or_null(x));
    } else {
      value = json::array();
      for (const auto& w : std::get<std::vector<TimeWindow>>(v)) value.push_back({w.t0_s, w.t1_s});
    }
    if (f.section.empty()) {
      out[std::string(f.key)] = std::move(value);
    } else {
      out[std::string(f.section)][std::string(f.key)] = std::move(value);
    }
  }
  return out;
}

json to_json(const Metrics& m) {
  json windows = json::array();
  for (const auto& w : m.windows) {
    windows.push_back({{"t0", w.t0_s},
                       {"t1", w.t1_s},
                       {"max_abs_error_m", w.max_abs_error_m},
                       {"rms_error_m", w.rms_error_m},
                       {"samples", w.samples}});
  }
  json moves = json::array();
  for (const auto& v : m.moves) {
    moves.push_back({{"t_start_s", v.t_start_s},
                     {"from_m", v.from_m},
                     {"to_m", v.to_m},
                     {"t_end_s", v.t_end_s},
                     {"rise_time_s", number_or_null(v.rise_time_s)},
                     {"overshoot_percent", v.overshoot_percent},
                     {"peak_m", v.peak_m},
                     {"peak_time_s", v.peak_time_s},
                     {"settling_time_s", number_or_null(v.settling_time_s)},
                     {"steady_state_error_m", v.steady_state_error_m},
                     {"samples", v.samples}});
  }
  json out = {{"final_cycle",
               {{"t0", m.final_cycle.t0_s},
                {"t1", m.final_cycle.t1_s},
                {"max_abs_error_m", m.final_cycle.max_abs_error_m},
                {"rms_error_m", m.final_cycle.rms_error_m},
                {"samples", m.final_cycle.samples}}},
              {"windows", windows},
              {"moves", moves}};
  for (const RunMetric& r : kRunMetrics) {
    if (r.real != nullptr) {
      out[std::string(r.name)] = m.*r.real;
    } else {
      out[std::string(r.name)] = m.*r.count;  // an integer
    }
  }
  return out;
}

}  // namespace

std::string seconds_or_dash(double t_s) { return std::isfinite(t_s) ? fmt::format("{:.4f}", t_s) : "-"; }

std::string metrics_json(const Metrics& metrics) { return to_json(metrics).dump(); }

std::string summary_json(const std::vector<CaseSummary>& cases, const std::string& extra_json) {
  json out;
  if (!extra_json.empty()) {
    const json extra = json::parse(extra_json);  // named: items() of a temporary would dangle
    for (const auto& [k, v] : extra.items()) out[k] = v;
  }
  out["ehsctl_version"] = EHS_VERSION;
  bool all_ok = true;
  bool any_fault = false;
  json arr = json::array();
  for (const auto& c : cases) {
    const auto& sim = c.outcome.sim;
    all_ok = all_ok && sim.status == SimStatus::ok;
    any_fault = any_fault || sim.status == SimStatus::fault;
    json jc = {{"name", c.name},
               {"controller", c.controller},
               {"status", std::string(to_string(sim.status))},
               {"t_end_s", sim.t_end_s},
               {"integrator", std::string(to_string(ran_integrator(c.scenario)))},
               {"steps", sim.steps},
               {"rejected_steps", sim.rejected_steps},
               {"floor_steps", sim.floor_steps},
               {"floor_error_y_m", sim.floor_error_y_m},
               {"floor_limited", sim.floor_limited()},
               {"wall_time_s", c.wall_time_s},
               {"timeseries", c.timeseries},
               {"metrics", to_json(c.outcome.metrics)},
               {"scenario", to_json(c.scenario)}};
    if (sim.status == SimStatus::diverged || sim.status == SimStatus::unresolved) jc["diverged_at_s"] = sim.t_end_s;
    if (const std::string w = describe_floor(sim, c.scenario.sim); !w.empty()) jc["warnings"] = json::array({w});
    if (sim.status == SimStatus::fault) {
      jc["fault_at_s"] = sim.t_end_s;
      jc["fault_signal"] = sim.fault_signal;
    }
    arr.push_back(std::move(jc));
  }
  out["status"] = all_ok ? "ok" : any_fault ? "fault" : "diverged";
  out["cases"] = std::move(arr);
  return out.dump(2) + "\n";
}

}  // namespace ehs::io
