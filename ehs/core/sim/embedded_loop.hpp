#pragma once
/// \file Continuous mode with an error-controlled embedded method: the loop that every fast
/// path shares. The method (a policy: explicit_pairs.hpp, rosenbrock_step.hpp, and
/// floor_fallback.hpp for a fallback at the floor) attempts one step; the loop holds its
/// local error to the tolerance, sizes the next step with the PI rule (step_size_control.hpp),
/// takes steps at the floor dt when no step meets the tolerance, and lands on every output time.
///
/// The local error of each step is held to rel_tol times each state's scale (its StateInfo:
/// y 0.01 m, ẏ 0.01 m/s, p_L 1e5 Pa, and each controller state's own) plus rel_tol times its
/// magnitude, in the max norm. Steps never cross an output time: each output time k·Δ is
/// reached exactly, and the FSAL stage there gives its sample (so the CSV rows are at the same
/// times as with rk4, with no interpolation). dt is the first and the smallest step. The
/// observer sees every accepted step (at_output marks the output times). No allocation.
///
/// A method offers kErrorOrder and kPiBeta, attempt() (explicit_pairs.hpp describes it) and
/// the loop's notices start(scale), accepted(forced), rejected().

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/sim/augmented_system.hpp"
#include "ehs/core/sim/loop_checks.hpp"
#include "ehs/core/sim/step_size_control.hpp"

namespace ehs::detail {

template <template <std::size_t> class Method, template <class, class, class> class System = AugmentedSystem,
          class Plant, ContinuousController Controller, Trajectory Traj, class Observer>
SimResult simulate_continuous_embedded(const Plant& plant, const Controller& controller, const Traj& reference,
                                       const SimConfig& cfg, Observer&& observer) {
  using Sys = System<Plant, Controller, Traj>;
  using X = typename Sys::X;
  constexpr std::size_t kN = Sys::kN;
  using Step = Method<kN>;
  Sys sys;
  sys.plant = &plant;
  sys.controller = &controller;
  sys.reference = &reference;

  constexpr X scale = Sys::scales();
  X atol{};
  for (std::size_t i = 0; i < kN; ++i) atol[i] = scale[i] * cfg.rel_tol;

  X x = Sys::initial(plant.initial(cfg.initial_state), controller);

  const std::size_t n_out = cfg.output_count();
  const auto& lim = plant.params().spool;
  SimResult res;
  Sample smp;
  Step method;
  method.start(scale);
  PiStepControl pi(Step::kErrorOrder, Step::kPiBeta);
  X k1{}, k_new{}, xn{}, err_vec{};
  double t = 0.0;
  const double h_floor = cfg.dt_s;
  double h = cfg.dt_s;
  std::size_t out_index = 0;  // the last output time reached is out_index·Δ
  bool at_output = true;
  sys.eval(x, k1, t, smp.signals, smp.ref);
  for (std::size_t n = 0;; ++n) {
    // Report the state at t (its signals were computed as k1, or as the FSAL stage).
    smp.step = n;
    smp.t_s = t;
    smp.x = plant.outputs(Sys::plant_state(x));
    if (!sample_state_ok(smp, res, cfg)) return res;
    smp.at_output = at_output;
    if (!signals_ok(smp, res)) return res;
    finish_sample(smp, lim);
    plant_extras(smp, plant, Sys::plant_state(x));
    observer(static_cast<const Sample&>(smp));
    if (at_output && out_index == n_out) break;

    // One accepted step from t, landing on the next output time at the latest.
    const double t_next_out = cfg.output_time(out_index + 1);
    for (;;) {
      bool lands = false;
      const double h_wanted = h;
      if (t + h >= t_next_out * (1.0 - 1e-13)) {
        h = t_next_out - t;
        lands = true;
      }
      const double t_new = lands ? t_next_out : t + h;
      method.attempt(sys, controller, x, k1, t, h, t_new, xn, k_new, smp.signals, smp.ref, err_vec);
      double err = 0.0;
      for (std::size_t i = 0; i < kN; ++i) {
        const double sc = atol[i] + cfg.rel_tol * std::max(std::abs(x[i]), std::abs(xn[i]));
        err = std::max(err, std::abs(err_vec[i]) / sc);
      }
      if (!std::isfinite(err)) err = 1e10;  // a non-finite stage: shrink the step
      // At the floor dt the step is taken whatever the estimate says: in the sliding phases
      // of the robust terms (z held at 0 by ρ_z z/(ρ_z|z| + ε_z), ε_z = 1e-6) no step meets
      // the tolerance, and the fixed-step path shows dt converged there.
      if (err <= 1.0 || h_wanted <= h_floor) {  // h_wanted: before landing shortened it
        method.accepted(err > 1.0);
        h = std::max(h_floor, h * pi.accepted(err));
        x = xn;
        k1 = k_new;
        t = t_new;
        if (lands) {
          ++out_index;
          // A step shortened to land on the output time says little about the next one:
          // keep the step the control wanted before shortening it.
          h = std::max(h, h_wanted);
        }
        at_output = lands;
        ++res.steps;
        break;
      }
      ++res.rejected_steps;
      method.rejected();
      h = std::max(h_floor, h * pi.rejected(err));
    }
  }
  return end_run(res, smp);
}

}  // namespace ehs::detail
