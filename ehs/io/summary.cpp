#include "ehs/io/summary.hpp"

#include <cmath>

#include <nlohmann/json.hpp>


namespace ehs::io {

using nlohmann::json;

std::string_view to_string(SimStatus status) noexcept {
  return status == SimStatus::ok ? "ok" : "diverged";
}

namespace {

// JSON has no infinity: an unbounded value (e.g. no projection) is written as null.
json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json to_json(const ActuatorParams& p) {
  return {{"mass_kg", p.mass_kg},
          {"damping_n_s_m", p.damping_n_s_m},
          {"stiffness_n_m", p.stiffness_n_m},
          {"piston_area_m2", p.piston_area_m2},
          {"load_force_n", p.load_force_n},
          {"bulk_modulus_pa", p.bulk_modulus_pa},
          {"half_volume_m3", p.half_volume_m3},
          {"leakage_m3_s_pa", p.leakage_m3_s_pa},
          {"discharge_coeff", p.discharge_coeff},
          {"area_gradient_m", p.area_gradient_m},
          {"oil_density_kg_m3", p.oil_density_kg_m3},
          {"supply_pressure_pa", p.supply_pressure_pa},
          {"spool_lower_m", p.spool.lower_m},
          {"spool_upper_m", p.spool.upper_m},
          {"valve_law", std::string(to_string(p.valve_law))}};
}

json to_json(const RobustNnConfig& c) {
  return {{"k_e", c.k_e},
          {"k_r", c.k_r},
          {"k_z", c.k_z},
          {"gamma_w", c.gamma_w},
          {"k_w", c.k_w},
          {"rho_r", c.rho_r},
          {"rho_z", c.rho_z},
          {"eps_r", c.eps_r},
          {"eps_z", c.eps_z},
          {"xi", c.xi},
          {"nn_enabled", c.nn_enabled},
          {"sigma_input_scale_per_pa", c.sigma_input_scale_per_pa},
          {"weight_bound", number_or_null(c.weight_bound)},
          {"w_hat_initial", c.w_hat_initial},
          {"theta_floor_pa", c.theta_floor_pa},
          {"supply_pressure_pa", c.supply_pressure_pa},
          {"valve_law", std::string(to_string(c.valve_law))}};
}

json to_json(const Scenario& s) {
  json windows = json::array();
  for (const auto& w : s.windows) windows.push_back({{"t0", w.t0_s}, {"t1", w.t1_s}});
  return {{"name", s.name},
          {"plant", to_json(s.plant)},
          {"controller", to_json(s.controller)},
          {"reference",
           {{"type", "sinusoid"},
            {"offset_m", s.reference.offset_m},
            {"amplitude_m", s.reference.amplitude_m},
            {"frequency_hz", s.reference.frequency_hz},
            {"phase_rad", s.reference.phase_rad}}},
          {"sim",
           {{"mode", std::string(to_string(s.sim.mode))},
            {"integrator", "rk4"},
            {"dt_s", s.sim.dt_s},
            {"sample_time_s", s.sim.sample_time_s},
            {"duration_s", s.sim.duration_s},
            {"output_interval_s", s.sim.output_interval_s},
            {"initial_state",
             {{"y_m", s.sim.initial_state.y_m},
              {"v_m_s", s.sim.initial_state.v_m_s},
              {"p_L_pa", s.sim.initial_state.p_L_pa}}}}},
          {"metrics", {{"windows", windows}}}};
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
  return {{"max_abs_error_m", m.max_abs_error_m},
          {"rms_error_m", m.rms_error_m},
          {"iae_m_s", m.iae_m_s},
          {"itae_m_s2", m.itae_m_s2},
          {"saturation_time_fraction", m.saturation_time_fraction},
          {"saturation_entries", m.saturation_entries},
          {"duration_s", m.duration_s},
          {"samples", m.samples},
          {"windows", windows}};
}

}  // namespace

std::string summary_json(const std::vector<CaseSummary>& cases) {
  json out;
  out["ehsctl_version"] = EHS_VERSION;
  bool all_ok = true;
  json arr = json::array();
  for (const auto& c : cases) {
    const auto& sim = c.outcome.sim;
    all_ok = all_ok && sim.status == SimStatus::ok;
    json jc = {{"name", c.name},
               {"controller", c.controller},
               {"status", std::string(to_string(sim.status))},
               {"t_end_s", sim.t_end_s},
               {"steps", sim.steps},
               {"wall_time_s", c.wall_time_s},
               {"timeseries", c.timeseries},
               {"metrics", to_json(c.outcome.metrics)},
               {"scenario", to_json(c.scenario)}};
    if (sim.status != SimStatus::ok) jc["diverged_at_s"] = sim.t_end_s;
    arr.push_back(std::move(jc));
  }
  out["status"] = all_ok ? "ok" : "diverged";
  out["cases"] = std::move(arr);
  return out.dump(2) + "\n";
}

}  // namespace ehs::io
