#pragma once
// Synthetic logs for the identification tests: a plant off the prior by given factors,
// driven open loop by an excitation (simulated with a finer sub-step than identification
// uses, so that the fit meets a discretisation other than its own) or closed loop by the
// paper's controller in sampled mode, with or without sensor noise.
#include <cstdint>
#include <vector>

#include "ehs/core/sim/run.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/validation.hpp"
#include "ehs/fit/excitation.hpp"
#include "ehs/fit/fit_parameters.hpp"
#include "ehs/fit/measured_log.hpp"
#include "ehs/fit/plant_response.hpp"

namespace ehs::fit::testing {

// The five default keys, and a true plant off the paper's by -40 % ... +35 %.
inline Scenario perturbed_plant(const Scenario& prior) {
  Scenario truth = prior;
  truth.plant.mass_kg *= 1.3;
  truth.plant.damping_n_s_m *= 0.7;
  truth.plant.bulk_modulus_pa *= 1.35;
  truth.plant.leakage_m3_s_pa *= 0.75;
  truth.plant.discharge_coeff *= 1.2;
  return truth;
}

inline double true_value(const Scenario& truth, const FitParameter& p) {
  return plant_quantity(truth.plant, p.index);
}

// The open-loop response of `truth` to a multisine, sampled at `rate_hz`.
inline MeasuredLog open_loop_log(const Scenario& truth, double duration_s, double rate_hz, double noise_y_m,
                                 double noise_p_pa, std::uint64_t seed, double substep_s = 2e-6,
                                 double amplitude_m = 2e-3) {
  ExcitationSpec spec;
  spec.amplitude_m = amplitude_m;
  spec.f_min_hz = 1.0 / duration_s;
  spec.f_max_hz = 0.4 * rate_hz;
  spec.duration_s = duration_s;
  spec.sample_rate_hz = rate_hz;
  const Excitation e = make_excitation(spec);
  PlantResponse r =
      simulate_response(truth.plant, truth.load, truth.sim.initial_state, e.t_s, e.u_m, InputHold::zero_order, substep_s);
  add_white_noise(r.y_m, noise_y_m, seed);
  add_white_noise(r.p_L_pa, noise_p_pa, seed + 7);
  MeasuredLog log;
  log.file = "synthetic.csv";
  log.t_s = e.t_s;
  log.u_sat_m = e.u_m;
  log.y_m = r.y_m;
  log.p_L_pa = r.p_L_pa;
  return log;
}

// A closed-loop log: the paper's controller in sampled mode at T_s = 1 ms on `truth`, one
// row per controller instant (u_sat as held until the next), as `ehsctl run --mode sampled`
// writes it.
inline MeasuredLog closed_loop_log(const Scenario& truth, double duration_s, double noise_y_m, double noise_p_pa,
                                   std::uint64_t seed) {
  Scenario s = truth;
  s.sim.mode = SimMode::sampled;
  s.sim.dt_s = 1e-5;
  s.sim.sample_time_s = 1e-3;
  s.sim.output_interval_s = 1e-3;
  s.sim.duration_s = duration_s;
  s.windows.clear();
  struct Sink {
    MeasuredLog* log;
    void operator()(const Sample& smp) {
      log->t_s.push_back(smp.t_s);
      log->u_sat_m.push_back(smp.u_sat_m);
      log->y_m.push_back(smp.x.y_m);
      log->p_L_pa.push_back(smp.x.p_L_pa);
    }
  };
  MeasuredLog log;
  log.file = "closed_loop.csv";
  Sink sink{&log};
  (void)run_scenario(s, sink);
  add_white_noise(log.y_m, noise_y_m, seed);
  add_white_noise(log.p_L_pa, noise_p_pa, seed + 7);
  return log;
}

// The rig of scenarios/rig_servo_valve.toml in its essentials: a 43.6 Hz spool, a single-rod
// cylinder (α = 0.61), 100/60 N of Stribeck friction, the end stops on.
inline Scenario rig_truth() {
  Scenario s;
  ActuatorParams& p = s.plant;
  p.valve_dynamics = parse_valve_dynamics("second_order");
  p.valve_natural_frequency_hz = 43.6;
  p.valve_damping_ratio = 0.7;
  p.cylinder = parse_cylinder_model("two_chamber");
  p.mass_kg = 3.0;
  p.damping_n_s_m = 700.0;
  p.area_a_m2 = 2.0106e-4;
  p.piston_area_m2 = p.area_a_m2;
  p.area_b_m2 = 1.2252e-4;
  p.stroke_m = 0.08;
  p.dead_volume_a_m3 = 6.6e-7;
  p.dead_volume_b_m3 = 6.6e-7;
  p.bulk_modulus_pa = 7e8;
  p.internal_leakage_m3_s_pa = 1.7e-13;
  p.friction = parse_friction_model("stribeck");
  p.static_friction_n = 100.0;
  p.coulomb_friction_n = 60.0;
  p.stribeck_velocity_m_s = 5e-3;
  p.friction_regularisation_m_s = 1e-3;
  p.end_stops = true;
  s.sim.initial_state = State{0.04, 0.0, 0.0};
  return s;
}

// The rig's log for the command `e`: what a rig with a spool-position output and both chamber
// sensors records, simulated by RK4 at `substep_s`.
inline MeasuredLog rig_log(const Scenario& truth, const Excitation& e, double substep_s) {
  std::vector<double> command = e.u_m;
  for (double& u : command) u = sat(u, truth.plant.spool);
  const PlantResponse r = simulate_response(truth.plant, truth.load, truth.sim.initial_state, e.t_s, command,
                                            InputHold::zero_order, substep_s);
  MeasuredLog log;
  log.file = "rig.csv";
  log.t_s = e.t_s;
  log.command_m = command;
  log.u_sat_m = r.x_v_m;  // the precedence of a logged x_v (measured_log.hpp)
  log.spool_from = kXv;
  log.x_v_m = r.x_v_m;
  log.y_m = r.y_m;
  log.p_A_pa = r.p_A_pa;
  log.p_B_pa = r.p_B_pa;
  log.p_L_pa = r.p_L_pa;
  for (std::size_t i = 0; i < log.rows(); ++i) log.lines.push_back(i + 2);
  return log;
}

inline Excitation multisine(double duration_s, double amplitude_m, double f_max_hz) {
  ExcitationSpec spec;
  spec.amplitude_m = amplitude_m;
  spec.f_min_hz = 1.0 / duration_s;
  spec.f_max_hz = f_max_hz;
  spec.duration_s = duration_s;
  spec.sample_rate_hz = 1000.0;
  return make_excitation(spec);
}

}  // namespace ehs::fit::testing
