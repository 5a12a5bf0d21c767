#pragma once
/// \file Piston friction beyond the paper's viscous b ẏ: the Stribeck curve, regularised. Two
/// stateless plant components (plant_components.hpp): none, and the curve, written once on a
/// scalar T (double to simulate, a dual number to identify).
///
///   F_f(ẏ) = [F_C + (F_S − F_C) exp(−(ẏ/v_S)²)] · tanh(ẏ/v_reg)
/// with static F_S ≥ Coulomb F_C ≥ 0, Stribeck velocity v_S and regularisation velocity
/// v_reg ≪ v_S; viscous friction stays plant.damping_n_s_m (eq. 1's b).
///
/// Why regularised Stribeck and not LuGre: LuGre's bristle state is stiff (σ_0 of 1e5–1e7 N/m
/// on a 3 kg load is a 30–300 Hz mode with a tiny damping ratio) and adds a state that no
/// sensor reads; the tanh keeps the state count, is smooth, and costs the error-controlled
/// integrators one more smooth term. What it gives up is true sticking: a piston held by a
/// force below F_S creeps at about v_reg·F/F_S instead of standing still. For tracking studies,
/// where the piston crosses ẏ = 0 rather than dwelling there, the difference is the creep
/// (docs/fidelity.md measures the cost).

#include <array>
#include <cmath>
#include <string_view>

#include "ehs/core/model/component_columns.hpp"
#include "ehs/core/parameters.hpp"
#include "ehs/core/state_info.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

/// Viscous b ẏ only (the paper): no force beyond eq. (1)'s.
template <class T = double>
class NoFriction {
 public:
  static constexpr std::string_view kName = "none";
  static constexpr std::string_view kDescription = "viscous b ẏ only (the paper)";
  static constexpr std::array<StateInfo, 0> kStates{};
  static constexpr ComponentColumns kColumns = ComponentColumns::none;

  constexpr NoFriction() noexcept = default;
  template <class Params>
  explicit constexpr NoFriction(const Params& /*plant*/) noexcept {}

  [[nodiscard]] static constexpr T force_n(const T& /*v_m_s*/) noexcept { return T(0.0); }
  /// dF_f/dẏ [N·s/m].
  [[nodiscard]] static constexpr T force_slope_n_s_m(const T& /*v_m_s*/) noexcept { return T(0.0); }
};

/// The Stribeck curve's friction.* keys.
struct StribeckFrictionParameters {
  double static_friction_n = 40.0;            ///< F_S [N]
  double coulomb_friction_n = 25.0;           ///< F_C [N]
  double stribeck_velocity_m_s = 5e-3;        ///< v_S [m/s]
  double friction_regularisation_m_s = 1e-4;  ///< v_reg [m/s]

  template <class P, class V>
  static constexpr void describe(V& v, std::string_view section) {
    if (section != "friction") return;
    using S = StribeckFrictionParameters;
    constexpr ParameterTags rig{.rig_only = true};
    v.number("static_force_n", "N", ">= coulomb_force_n", "Static (breakaway) friction F_S.",
             {.symbol = "F_S", .estimable = true, .log_scale = true, .rig_only = true, .draw = 12,
              .spread_doc = "Spread of the true friction.static_force_n; a draw below the run's F_C is raised to it."},
             member_of<P>(&S::static_friction_n));
    v.number("coulomb_force_n", "N", ">= 0", "Coulomb friction F_C.",
             {.symbol = "F_C", .estimable = true, .log_scale = true, .rig_only = true, .draw = 11,
              .spread_doc = "Spread of the true friction.coulomb_force_n (friction.model = \"stribeck\")."},
             member_of<P>(&S::coulomb_friction_n));
    v.number("stribeck_velocity_m_s", "m/s", "> 0", "Stribeck velocity v_S.",
             {.symbol = "v_S", .estimable = true, .log_scale = true, .rig_only = true},
             member_of<P>(&S::stribeck_velocity_m_s));
    v.number("regularisation_velocity_m_s", "m/s", "> 0, < stribeck_velocity_m_s",
             "Velocity v_reg of the tanh that replaces sgn(ẏ).", rig, member_of<P>(&S::friction_regularisation_m_s));
  }

  /// F_S ≥ F_C and v_reg < v_S (each key's own bound is describe()'s).
  template <class P>
  static void validate(const P& p, check::Problems& problems) {
    const double f_s = p.static_friction_n;
    const double f_c = p.coulomb_friction_n;
    if (std::isfinite(f_c) && f_c >= 0.0 && std::isfinite(f_s) && !(f_s >= f_c)) {
      problems.add("friction.static_force_n", f_s,
                   "must be finite and >= friction.coulomb_force_n = " + check::format_value(f_c));
    } else if (!std::isfinite(f_s)) {
      problems.add("friction.static_force_n", f_s, "must be finite and >= friction.coulomb_force_n");
    }
    const auto is_positive = [](double v) { return std::isfinite(v) && v > 0.0; };
    if (is_positive(p.stribeck_velocity_m_s) && is_positive(p.friction_regularisation_m_s) &&
        !(p.friction_regularisation_m_s < p.stribeck_velocity_m_s)) {
      problems.add("friction.regularisation_velocity_m_s", p.friction_regularisation_m_s,
                   "must be < friction.stribeck_velocity_m_s = " + check::format_value(p.stribeck_velocity_m_s) +
                       " (the tanh must be sharper than the Stribeck dip)");
    }
  }
};

/// The regularised Stribeck curve F_f(ẏ) above.
template <class T = double>
class StribeckFriction {
 public:
  using Parameters = StribeckFrictionParameters;
  static constexpr std::string_view kName = "stribeck";
  static constexpr std::string_view kDescription = "plus [F_C + (F_S − F_C) exp(−(ẏ/v_S)²)] tanh(ẏ/v_reg)";
  static constexpr std::array<StateInfo, 0> kStates{};
  static constexpr ComponentColumns kColumns = ComponentColumns::none;

  StribeckFriction() = default;
  /// F_S ≥ F_C ≥ 0 [N], v_S > v_reg > 0 [m/s].
  StribeckFriction(const T& static_n, const T& coulomb_n, const T& stribeck_velocity_m_s,
                   const T& regularisation_velocity_m_s) noexcept
      : coulomb_n_(coulomb_n), static_minus_coulomb_n_(static_n - coulomb_n),
        inv_stribeck_velocity_(1.0 / stribeck_velocity_m_s),
        inv_regularisation_velocity_(1.0 / regularisation_velocity_m_s) {}
  /// From the plant's parameters (ActuatorParams: the friction.* keys).
  template <class Params>
    requires requires(const Params& p) { p.stribeck_velocity_m_s; }
  explicit StribeckFriction(const Params& p)
      : StribeckFriction(read_number<T>(p, &Parameters::static_friction_n),
                         read_number<T>(p, &Parameters::coulomb_friction_n),
                         read_number<T>(p, &Parameters::stribeck_velocity_m_s),
                         read_number<T>(p, &Parameters::friction_regularisation_m_s)) {}

  /// F_f(ẏ) [N], opposing ẏ: subtract it from the force balance (eq. 1).
  [[nodiscard]] T force_n(const T& v_m_s) const noexcept {
    using std::exp;
    using std::tanh;
    const T s = v_m_s * inv_stribeck_velocity_;
    return (coulomb_n_ + static_minus_coulomb_n_ * exp(-s * s)) * tanh(v_m_s * inv_regularisation_velocity_);
  }
  /// dF_f/dẏ [N·s/m]: −2 (F_S − F_C) (ẏ/v_S²) exp(−(ẏ/v_S)²) tanh(ẏ/v_reg)
  ///                  + [F_C + (F_S − F_C) exp(−(ẏ/v_S)²)] (1 − tanh²(ẏ/v_reg))/v_reg.
  [[nodiscard]] T force_slope_n_s_m(const T& v_m_s) const noexcept {
    using std::exp;
    using std::tanh;
    const T s = v_m_s * inv_stribeck_velocity_;
    const T bump = static_minus_coulomb_n_ * exp(-s * s);
    const T th = tanh(v_m_s * inv_regularisation_velocity_);
    return -2.0 * bump * s * inv_stribeck_velocity_ * th +
           (coulomb_n_ + bump) * (1.0 - th * th) * inv_regularisation_velocity_;
  }

 private:
  T coulomb_n_{};                    // F_C [N]
  T static_minus_coulomb_n_{};       // F_S − F_C [N]
  T inv_stribeck_velocity_{};        // 1/v_S [s/m]
  T inv_regularisation_velocity_{};  // 1/v_reg [s/m]
};

}  // namespace ehs
