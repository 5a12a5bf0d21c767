#pragma once
/// \file Continuous mode with an error-controlled embedded method: the loop that every fast
/// path shares. The method (a policy: explicit_pairs.hpp, rosenbrock_step.hpp, and
/// floor_fallback.hpp for a fallback at the floor) attempts one step; the loop holds its
/// local error to the tolerance, sizes the next step with the PI rule (step_size_control.hpp),
/// takes steps at the floor dt when no step meets the tolerance, and reports every output time.
///
/// The local error of each step is held to rel_tol times each state's scale (its StateInfo:
/// y 0.01 m, ẏ 0.01 m/s, p_L 1e5 Pa, and each controller state's own) plus rel_tol times its
/// magnitude, in the max norm. Every output time k·Δ gets a sample, so the CSV rows are at the
/// same times as with rk4. For the explicit pairs, steps never cross an output time: each is
/// reached exactly and the FSAL stage there gives its sample. A method with kDenseOutput
/// (ros34pw2) steps across them, landing only on the last, and the output times inside a step
/// are filled from the step's cubic Hermite interpolant of (x, f) at its two ends, with the
/// signals evaluated there (report_inside). dt is the first and the smallest step. The
/// observer sees every accepted step and every output time, in time order (at_output marks the
/// output times). No allocation.
///
/// A method offers kErrorOrder and kPiBeta, attempt() (explicit_pairs.hpp describes it), the
/// loop's notices start(scale), accepted(forced), rejected(), and optionally kDenseOutput.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/sim/augmented_system.hpp"
#include "ehs/core/sim/loop_checks.hpp"
#include "ehs/core/sim/step_size_control.hpp"

namespace ehs::detail {

/// A method's kDenseOutput, false if absent: its steps cross output times, which the loop
/// fills from the step's cubic Hermite interpolant.
template <class Step>
constexpr bool dense_output() noexcept {
  if constexpr (requires { Step::kDenseOutput; }) {
    return Step::kDenseOutput;
  } else {
    return false;
  }
}

/// Reports the output times strictly inside (t, t + h) of an accepted step from (x, f) to
/// (xn, fn): the cubic Hermite interpolant of the two ends (third order, as the methods that
/// offer dense output), with the signals the system gives at the interpolated state. An
/// output time at t + h itself is the step's own sample. false when a sample stops the run.
/// Not noexcept: `report` hands the samples to the run's sink, which may throw (the CSV
/// writer's refusal of a value or a failed write, Ctrl-C in Python, a cancelled run), and the
/// exception must reach the caller, not std::terminate.
template <class Sys, class Report, class X>
bool report_inside(const Sys& sys, Report& report, const OutputTimes& outputs, std::size_t n, double t, double h,
                   const X& x, const X& f, const X& xn, const X& fn, std::size_t& out_index, Sample& smp,
                   bool lands) {
  const std::size_t n_out = outputs.count();
  const double t_new = t + h;
  // Keep the step's FSAL signals: the next step starts from them.
  const ControlSignals sig_end = smp.signals;
  const ReferenceSample ref_end = smp.ref;
  X xi{}, fi{};
  while (out_index < n_out) {
    const double t_out = outputs.time(out_index + 1);
    if (t_out >= t_new || (lands && out_index + 1 == n_out)) break;
    const double s = (t_out - t) / h, s2 = s * s, s3 = s2 * s;
    const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0, h10 = s3 - 2.0 * s2 + s, h01 = 3.0 * s2 - 2.0 * s3,
                 h11 = s3 - s2;
    for (std::size_t i = 0; i < xi.size(); ++i) xi[i] = h00 * x[i] + h10 * h * f[i] + h01 * xn[i] + h11 * h * fn[i];
    Sys::project(xi, *sys.controller);  // the interpolant may overshoot a projection's bound
    sys.eval(xi, fi, t_out, smp.signals, smp.ref);
    ++out_index;
    if (!report(n, t_out, xi, true)) return false;
  }
  smp.signals = sig_end;
  smp.ref = ref_end;
  return true;
}

template <template <std::size_t> class Method, template <class, class, class> class System = AugmentedSystem,
          class Plant, ContinuousController Controller, Trajectory Traj, class Observer>
SimResult simulate_continuous_embedded(const Plant& plant, const Controller& controller, const Traj& reference,
                                       const SimConfig& cfg, Observer&& observer) {
  using Sys = System<Plant, Controller, Traj>;
  using X = typename Sys::X;
  constexpr std::size_t kN = Sys::kN;
  using Step = Method<kN>;
  constexpr bool kDense = dense_output<Step>();
  Sys sys;
  sys.plant = &plant;
  sys.controller = &controller;
  sys.reference = &reference;

  constexpr X scale = Sys::scales();
  X atol{};
  for (std::size_t i = 0; i < kN; ++i) atol[i] = scale[i] * cfg.rel_tol;

  X x = Sys::initial(plant.initial(cfg.initial_state), controller);

  const OutputTimes outputs(cfg);
  const std::size_t n_out = outputs.count();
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
  res.floor_error_limit_y_m = kFloorErrorFactor * atol[0];
  // A run stopped by divergence after floor steps that cost y more than the tolerance allows:
  // the integrator failed there, not the loop.
  const auto stopped = [&res]() -> SimResult& {
    if (res.status == SimStatus::diverged && res.floor_limited()) res.status = SimStatus::unresolved;
    return res;
  };
  std::size_t out_index = 0;  // the last output time reported is out_index·Δ
  bool at_output = true;
  sys.eval(x, k1, t, smp.signals, smp.ref);
  // Reports a sample at t_s of state xs, whose signals and reference are in smp.
  const auto report = [&](std::size_t n, double t_s, const X& xs, bool output) {
    smp.step = n;
    smp.t_s = t_s;
    smp.x = plant.outputs(Sys::plant_state(xs));
    if (!sample_state_ok(smp, res, cfg)) return false;
    smp.at_output = output;
    if (!signals_ok(smp, res)) return false;
    finish_sample(smp, lim);
    plant_extras(smp, plant, Sys::plant_state(xs));
    observer(static_cast<const Sample&>(smp));
    return true;
  };
  for (std::size_t n = 0;; ++n) {
    // Report the state at t (its signals were computed as k1, or as the FSAL stage).
    if (!report(n, t, x, at_output)) return stopped();
    if (at_output && out_index == n_out) break;

    // One accepted step from t: landing on the next output time at the latest, or, with dense
    // output, on the last one.
    const double t_land = kDense ? outputs.time(n_out) : outputs.time(out_index + 1);
    for (;;) {
      bool lands = false;
      const double h_wanted = h;
      if (t + h >= t_land * (1.0 - 1e-13)) {
        h = t_land - t;
        lands = true;
      }
      const double t_new = lands ? t_land : t + h;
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
        if (err > 1.0) {
          ++res.floor_steps;
          res.floor_error_y_m += std::abs(err_vec[0]);
        }
        if constexpr (kDense) {
          // The output times inside (t, t_new), from the step's cubic Hermite interpolant.
          if (!report_inside(sys, report, outputs, n, t, h, x, k1, xn, k_new, out_index, smp, lands)) return stopped();
        }
        h = std::max(h_floor, h * pi.accepted(err));
        x = xn;
        k1 = k_new;
        t = t_new;
        if (!kDense && lands) {
          ++out_index;
          // A step shortened to land on the output time says little about the next one:
          // keep the step the control wanted before shortening it.
          h = std::max(h, h_wanted);
        }
        at_output = kDense ? (lands || (out_index < n_out && t == outputs.time(out_index + 1))) : lands;
        if (kDense && at_output) ++out_index;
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
