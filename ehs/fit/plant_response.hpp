#pragma once
/// \file The plant's response to a logged spool signal: eqs. (1)-(2) (actuator_rates.hpp, the
/// law `ehsctl run` simulates) integrated from one log row to the next by classical RK4 with
/// sub-steps of at most a given length, the spool held (or interpolated) between rows.
/// Templated on the scalar, so that identification can carry derivatives through it.
///
/// The sub-step matters: the plant is stiff in p_L (the hydraulic capacitance V_t/4β_e
/// against the leakage and the valve: eigenvalues of some 10³ 1/s for Table I), and a
/// simulation coarser than the one that made the log biases what is fitted to it. The
/// default bound, 1e-5 s, is the loops' own dt (docs/design.md §6).

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "ehs/core/model/actuator.hpp"
#include "ehs/core/model/actuator_rates.hpp"
#include "ehs/core/model/load.hpp"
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
/// `max_abs_spool_m` (the valve's flow-pressure slope adds to the leakage). RK4's error in a
/// mode of hλ = 0.1 is some 1e-6 of it, far below what a fit can see; at most 1e-4 s.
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
    const auto& t = *t_s;
    const auto& u = *u_sat_m;
    const double x = hold == InputHold::zero_order || i + 1 >= t.size()
                         ? u[i]
                         : u[i] + (u[i + 1] - u[i]) * (tau_s - t[i]) / (t[i + 1] - t[i]);
    return ehs::sat(x, spool);
  }
};

/// The model of eqs. (1)-(2) in T: the coefficient groups and the constant load.
template <class T>
struct ResponseModel {
  PlantCoefficients<T> c;
  T load_force_n{};
};

/// From the plant quantities (m, b, k, A_p, F_L, β_e, V_t, C_tl, ρ, p_s, C_d, ω), each found
/// by its member (plant_quantities.hpp).
template <class T>
[[nodiscard]] ResponseModel<T> response_model(const PlantQuantities<T>& q, ValveLaw law) {
  using P = ActuatorParams;
  ResponseModel<T> m;
  m.c = plant_coefficients(quantity<&P::mass_kg>(q), quantity<&P::damping_n_s_m>(q), quantity<&P::stiffness_n_m>(q),
                           quantity<&P::piston_area_m2>(q), quantity<&P::bulk_modulus_pa>(q),
                           quantity<&P::half_volume_m3>(q), quantity<&P::leakage_m3_s_pa>(q),
                           quantity<&P::discharge_coeff>(q), quantity<&P::area_gradient_m>(q),
                           quantity<&P::oil_density_kg_m3>(q), quantity<&P::supply_pressure_pa>(q), law);
  m.load_force_n = quantity<&P::load_force_n>(q);
  return m;
}

/// Integrates the state x = (y, ẏ, p_L) from row `first` to row `last` of the input,
/// calling at_row(i, x) with the state at each row i = first … last.
template <class T, class AtRow>
void integrate_rows(const ResponseModel<T>& m, const LoggedInput& in, std::size_t first, std::size_t last,
                    std::array<T, 3>& x, AtRow&& at_row) {
  const auto& t = *in.t_s;
  const auto rates = [&](double tau_s, double x_v_m, const std::array<T, 3>& s, std::array<T, 3>& d) {
    const T load = m.load_force_n + in.load.force_n(tau_s, 0.0);
    plant_rates(m.c, s[0], s[1], s[2], x_v_m, load, d[0], d[1], d[2]);
  };
  at_row(first, static_cast<const std::array<T, 3>&>(x));
  std::array<T, 3> k1, k2, k3, k4, tmp;
  for (std::size_t i = first; i < last; ++i) {
    const int n = in.substeps[i];
    const double h = (t[i + 1] - t[i]) / n;
    const bool held = in.hold == InputHold::zero_order;
    const double u_held = in.spool_at(i, t[i]);
    for (int j = 0; j < n; ++j) {
      const double t0 = t[i] + j * h;
      const double u0 = held ? u_held : in.spool_at(i, t0);
      const double um = held ? u_held : in.spool_at(i, t0 + 0.5 * h);
      const double u1 = held ? u_held : in.spool_at(i, t0 + h);
      rates(t0, u0, x, k1);
      for (std::size_t c = 0; c < 3; ++c) tmp[c] = x[c] + (0.5 * h) * k1[c];
      rates(t0 + 0.5 * h, um, tmp, k2);
      for (std::size_t c = 0; c < 3; ++c) tmp[c] = x[c] + (0.5 * h) * k2[c];
      rates(t0 + 0.5 * h, um, tmp, k3);
      for (std::size_t c = 0; c < 3; ++c) tmp[c] = x[c] + h * k3[c];
      rates(t0 + h, u1, tmp, k4);
      for (std::size_t c = 0; c < 3; ++c) x[c] = x[c] + (h / 6.0) * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
    }
    at_row(i + 1, static_cast<const std::array<T, 3>&>(x));
  }
}

/// The plant's numbers of a scenario's plant, in kPlantQuantities' order.
[[nodiscard]] PlantQuantities<double> plant_quantities(const ActuatorParams& p);

/// y, ẏ, p_L at each row of (t, u_sat): the open-loop response of `plant` from `x0`.
struct PlantResponse {
  std::vector<double> y_m;
  std::vector<double> y_dot_m_s;
  std::vector<double> p_L_pa;
};
[[nodiscard]] PlantResponse simulate_response(const ActuatorParams& plant, const LoadProfile& load, const State& x0,
                                              const std::vector<double>& t_s, const std::vector<double>& u_sat_m,
                                              InputHold hold, double max_substep_s = kDefaultMaxSubstep_s);

}  // namespace ehs::fit
