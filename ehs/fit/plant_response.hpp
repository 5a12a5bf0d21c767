#pragma once
/// \file The plant's response to a logged spool signal: the rig's equations (rig_model.hpp, the
/// law `ehsctl run` simulates; eqs. (1)-(2) with the paper's components) integrated from one
/// log row to the next by classical RK4 with sub-steps of at most a given length, the spool
/// input held (or interpolated) between rows.
/// Templated on the scalar, so that identification can carry derivatives through it.
///
/// The sub-step matters: the plant is stiff in p_L (the hydraulic capacitance V_t/4β_e
/// against the leakage and the valve: eigenvalues of some 10³ 1/s for Table I), and a
/// simulation coarser than the one that made the log biases what is fitted to it. The
/// default bound, 1e-5 s, is the loops' own dt (docs/design.md §6).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "ehs/core/model/actuator.hpp"
#include "ehs/core/model/actuator_rates.hpp"
#include "ehs/core/model/load.hpp"
#include "ehs/core/model/rig_actuator.hpp"
#include "ehs/core/model/rig_model.hpp"
#include "ehs/fit/log_effects.hpp"
#include "ehs/fit/plant_quantities.hpp"

namespace ehs::fit {

/// How u_sat runs between two rows.
enum class InputHold {
  zero_order,  ///< a row's u_sat is held until the next row (a sampled-data controller's hold)
  linear,      ///< straight lines between the rows
};

/// The default bound of the RK4 sub-step [s].
inline constexpr double kDefaultMaxSubstep_s = 1e-5;

/// The sub-step for which RK4 resolves the plant's fastest mode: 0.1/|λ|max, with λ the
/// eigenvalues of eqs. (1)-(2) linearised at rest, p_L = 0, for a spool of up to
/// `max_abs_spool_m` (the valve's flow-pressure slope adds to the leakage); for a rig's plant,
/// of its equations' Jacobian (by differences) at rest mid-stroke, the chambers at rest for
/// p_L = 0 and the spool open to `max_abs_spool_m`. RK4's error in a mode of hλ = 0.1 is some
/// 1e-6 of it, far below what a fit can see; at most 1e-4 s.
[[nodiscard]] double resolving_substep(const ActuatorParams& plant, double max_abs_spool_m);

/// The logged input, with the sub-steps of each interval.
struct LoggedInput {
  const std::vector<double>* t_s = nullptr;
  const std::vector<double>* u_sat_m = nullptr;
  InputHold hold = InputHold::zero_order;
  std::vector<int> substeps;  ///< of interval [t_i, t_{i+1}]: ceil((t_{i+1} − t_i)/max_substep)
  SpoolLimits spool{};
  LoadProfile load{};         ///< F_L(t) = F_L + load.force_n(t, 0)

  LoggedInput() = default;
  LoggedInput(const std::vector<double>& t, const std::vector<double>& u, InputHold hold_kind, double max_substep_s,
              const SpoolLimits& limits, const LoadProfile& load_profile)
      : t_s(&t), u_sat_m(&u), hold(hold_kind), spool(limits), load(load_profile) {
    substeps.resize(t.size() > 0 ? t.size() - 1 : 0);
    for (std::size_t i = 0; i + 1 < t.size(); ++i) {
      substeps[i] = static_cast<int>(std::max(1.0, std::ceil((t[i + 1] - t[i]) / max_substep_s - 1e-9)));
    }
  }
  /// The spool at time τ inside interval i.
  [[nodiscard]] double spool_at(std::size_t i, double tau_s) const noexcept {
    return spool_in(i, tau_s);
  }
  /// The spool the valve gets over the sub-step [a, a + h] of the log's time when it gets the
  /// logged input `delay_s` late (at t what the log holds for t − delay_s; before the log's
  /// first row, that row's): u0, um, u1 at the sub-step's start, middle and end, as RK4 takes
  /// them. For a held input, all three are its mean over the window: each row's sat(u) weighed
  /// by its overlap, so that the response is continuous (piecewise linear) in the delay, and
  /// exact in the input's integral; for straight lines, the delayed lines' values.
  void delayed_spool(double a_s, double h_s, double delay_s, double& u0, double& um, double& u1) const noexcept {
    const auto& t = *t_s;
    const double s0 = a_s - delay_s;
    if (hold == InputHold::linear) {
      u0 = line_at(s0);
      um = line_at(s0 + 0.5 * h_s);
      u1 = line_at(s0 + h_s);
      return;
    }
    const double s1 = s0 + h_s;
    std::size_t k = row_at(s0);
    double sum = 0.0;
    double at = s0;
    while (at < s1) {
      const double end = k + 1 < t.size() ? std::min(s1, std::max(at, t[k + 1])) : s1;
      sum += spool_in(k, t[k]) * (end - at);
      at = end;
      if (k + 1 >= t.size()) break;
      ++k;
    }
    u0 = um = u1 = sum / h_s;
  }

 private:
  // The last row at or before s (row 0 before the log).
  [[nodiscard]] std::size_t row_at(double s) const noexcept {
    const auto& t = *t_s;
    const auto it = std::upper_bound(t.begin(), t.end(), s);
    return it == t.begin() ? 0 : static_cast<std::size_t>(it - t.begin() - 1);
  }
  // The straight lines' spool at s, held at the first and last rows' beyond the log.
  [[nodiscard]] double line_at(double s) const noexcept {
    const auto& t = *t_s;
    if (s <= t.front()) return ehs::sat((*u_sat_m).front(), spool);
    if (s >= t.back()) return ehs::sat((*u_sat_m).back(), spool);
    return spool_in(row_at(s), s);
  }
  [[nodiscard]] double spool_in(std::size_t i, double tau_s) const noexcept {
    const auto& t = *t_s;
    const auto& u = *u_sat_m;
    const double x = hold == InputHold::zero_order || i + 1 >= t.size()
                         ? u[i]
                         : u[i] + (u[i + 1] - u[i]) * (tau_s - t[i]) / (t[i + 1] - t[i]);
    return ehs::sat(x, spool);
  }
};

/// The prior's parameters with the estimated numbers in T: what the rig's components are built
/// from in the fit (read_number reads each number here; everything else is the prior's).
template <class T>
struct EstimatedPlant : ActuatorParams {
  PlantQuantities<T> q{};  ///< every estimable number, in kPlantQuantities' order

  EstimatedPlant(const ActuatorParams& prior, const PlantQuantities<T>& numbers) : ActuatorParams(prior), q(numbers) {}
  /// The number of `member` in T: its estimate, or the prior's value for a number that is not estimable.
  template <class U>
  [[nodiscard]] U number(double ActuatorParams::*member) const {
    for (std::size_t i = 0; i < kNumPlantQuantities; ++i) {
      if (kPlantQuantities[i].member == member) return q[i];
    }
    return U(this->*member);
  }
};

/// The paper's plant in T: eqs. (1)-(2) (actuator_rates.hpp, the law Actuator simulates), on
/// the state (y, ẏ, p_L): the places the rig's state gives them (RigPlaces).
template <class T>
struct PaperModel {
  static constexpr std::size_t kNumStates = 3;
  PlantCoefficients<T> c{};

  template <class Params>
  explicit PaperModel(const Params& p) : c(plant_coefficients_in<T>(p)) {}
  template <class U>
  void rates(const T* x, const U& u_sat_m, const T& load_force_n, T* dxdt) const noexcept {
    plant_rates(c, x[0], x[1], x[2], u_sat_m, load_force_n, dxdt[0], dxdt[1], dxdt[2]);
  }
  [[nodiscard]] T load_pressure(const T* x) const noexcept { return x[2]; }
  template <class U>
  [[nodiscard]] T metering(const U& u_sat_m, const T* /*x*/) const noexcept {
    return T(u_sat_m);
  }
};

/// The fit's plant in T and its constant load: `Model` is PaperModel for the paper's plant
/// (every component the paper's) and RigModel (rig_model.hpp) for any other. Both are the law
/// `ehsctl run` simulates for that plant; the paper's has three states to the rig's eight.
template <class T, template <class> class Model>
struct ResponseModel {
  static constexpr std::size_t kNumStates = Model<T>::kNumStates;
  using StateVector = std::array<T, kNumStates>;
  Model<T> plant;
  T load_force_n{};
};

/// f(the model of the prior plant with the numbers q, kPlantQuantities' order): a
/// ResponseModel<T, PaperModel> or a ResponseModel<T, RigModel>.
template <class T, class F>
decltype(auto) with_response_model(const ActuatorParams& prior, const PlantQuantities<T>& q, F&& f) {
  const EstimatedPlant<T> plant(prior, q);
  const T load = quantity<&ActuatorParams::load_force_n>(q);
  if (prior.is_paper_plant()) return f(ResponseModel<T, PaperModel>{PaperModel<T>(plant), load});
  return f(ResponseModel<T, RigModel>{RigModel<T>(plant), load});
}

/// The rig's state: RigPlaces' places, an unused one at 0.
template <class T>
using RigState = std::array<T, RigPlaces::kNumStates>;

/// Integrates the model's state x from row `first` to row `last` of the input, calling
/// at_row(i, x) with the state at each row i = first … last.
///
/// Flattened (every call inside inlined): left to itself, GCC 12 calls the dual numbers'
/// Eigen arithmetic out of line here once the model is a template argument, and the fit's
/// Jacobians took 1.7 times as long (perf: 47 % of the time in Eigen's assignment loops).
/// Not under the sanitizers: there the inlined instrumentation of every dual-number width
/// and model took one translation unit past 15 minutes and 5 GB to compile.
#if defined(__SANITIZE_ADDRESS__)
#define EHS_FIT_FLATTEN
#else
#define EHS_FIT_FLATTEN [[gnu::flatten]]
#endif
/// With `delay_s` ≠ 0 the input reaches the plant that late (LoggedInput::delayed_spool).
template <class M, class AtRow>
EHS_FIT_FLATTEN void integrate_rows(const M& m, const LoggedInput& in, std::size_t first, std::size_t last,
                    typename M::StateVector& x, AtRow&& at_row, double delay_s = 0.0) {
  using S = typename M::StateVector;
  using T = typename S::value_type;
  constexpr std::size_t n_x = M::kNumStates;
  const auto& t = *in.t_s;
  const auto rates = [&](double tau_s, double u_sat_m, const S& s, S& d) {
    const T load = m.load_force_n + in.load.force_n(tau_s, 0.0);
    m.plant.rates(s.data(), u_sat_m, load, d.data());
  };
  at_row(first, static_cast<const S&>(x));
  S k1, k2, k3, k4, tmp;
  for (std::size_t i = first; i < last; ++i) {
    const int n = in.substeps[i];
    const double h = (t[i + 1] - t[i]) / n;
    const bool held = in.hold == InputHold::zero_order;
    const double u_held = in.spool_at(i, t[i]);
    for (int j = 0; j < n; ++j) {
      const double t0 = t[i] + j * h;
      double u0 = u_held;
      double um = u_held;
      double u1 = u_held;
      if (delay_s != 0.0) {
        in.delayed_spool(t0, h, delay_s, u0, um, u1);
      } else if (!held) {
        u0 = in.spool_at(i, t0);
        um = in.spool_at(i, t0 + 0.5 * h);
        u1 = in.spool_at(i, t0 + h);
      }
      rates(t0, u0, x, k1);
      for (std::size_t c = 0; c < n_x; ++c) tmp[c] = x[c] + (0.5 * h) * k1[c];
      rates(t0 + 0.5 * h, um, tmp, k2);
      for (std::size_t c = 0; c < n_x; ++c) tmp[c] = x[c] + (0.5 * h) * k2[c];
      rates(t0 + 0.5 * h, um, tmp, k3);
      for (std::size_t c = 0; c < n_x; ++c) tmp[c] = x[c] + h * k3[c];
      rates(t0 + h, u1, tmp, k4);
      for (std::size_t c = 0; c < n_x; ++c) x[c] = x[c] + (h / 6.0) * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
    }
    at_row(i + 1, static_cast<const S&>(x));
  }
}

/// The plant's numbers of a scenario's plant, in kPlantQuantities' order.
[[nodiscard]] PlantQuantities<double> plant_quantities(const ActuatorParams& p);

/// y, ẏ, p_L at each row of (t, u): the open-loop response of `plant`, and the rig's p_A,
/// p_B (two chambers) and metering x_v (a spool with dynamics), each empty when the plant has
/// no such state. With LogEffects, as the log's instruments see it: the input delayed, each
/// sensor's offset added.
struct PlantResponse {
  std::vector<double> y_m;
  std::vector<double> y_dot_m_s;
  std::vector<double> p_L_pa;
  std::vector<double> p_A_pa;
  std::vector<double> p_B_pa;
  std::vector<double> x_v_m;
};
/// From y, ẏ, p_L = x0 (the cylinder's states at rest for that p_L, the spool at rest at 0:
/// RigActuator::initial), for the spool input `u_m` (sat(u) is applied: u_sat for the paper's
/// valve, the command for a spool with dynamics).
[[nodiscard]] PlantResponse simulate_response(const ActuatorParams& plant, const LoadProfile& load, const State& x0,
                                              const std::vector<double>& t_s, const std::vector<double>& u_m,
                                              InputHold hold, double max_substep_s = kDefaultMaxSubstep_s,
                                              const LogEffects& effects = {});
/// The same from a whole state of the rig.
[[nodiscard]] PlantResponse simulate_response(const ActuatorParams& plant, const LoadProfile& load,
                                              const RigState<double>& x0, const std::vector<double>& t_s,
                                              const std::vector<double>& u_m, InputHold hold, double max_substep_s,
                                              const LogEffects& effects = {});

}  // namespace ehs::fit
