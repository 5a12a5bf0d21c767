#pragma once
/// \file Servo-valve law: spool saturation and the load-flow equation of eq. (2).
///
/// The paper prints the flow term of eq. (2) as sat(u)·√(p_s − p_L)·sgn(u). Taken literally
/// that is |sat u|·√(p_s − p_L) ≥ 0, and the flow could never reverse. ehsctl uses the standard
/// critically-centred valve law (Merritt; Jelali & Kroll), with the sign inside the root
/// (docs/design.md §1):
///   Q = C_d ω sat(u) √((p_s − sgn(sat u)·p_L)/ρ).
/// The root's argument is clamped at 0, so that |p_L| ≥ p_s gives no flow and never NaN.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <string_view>
#include <type_traits>

#include "ehs/core/math/smooth_abs.hpp"

namespace ehs {

/// Spool travel limits u_l < 0 < u_u [m]. The paper's valve: ±7.9 mm.
struct SpoolLimits {
  double lower_m = -7.9e-3;  ///< u_l [m], < 0
  double upper_m = 7.9e-3;   ///< u_u [m], > 0
};

/// Spool saturation sat(u) = min(max(u, u_l), u_u)   [m].
[[nodiscard]] constexpr double sat(double u_m, const SpoolLimits& lim) noexcept {
  return u_m < lim.lower_m ? lim.lower_m : (u_m > lim.upper_m ? lim.upper_m : u_m);
}

/// sat(u) on any scalar T with < and > against double (a dual number, for identification).
template <class T>
[[nodiscard]] constexpr T sat(const T& u_m, const SpoolLimits& lim) noexcept {
  return u_m < lim.lower_m ? T(lim.lower_m) : (u_m > lim.upper_m ? T(lim.upper_m) : u_m);
}

/// Saturation remainder δ = u − sat(u), eq. (8)   [m].
[[nodiscard]] constexpr double saturation_excess(double u_m, const SpoolLimits& lim) noexcept {
  return u_m - sat(u_m, lim);
}

/// Which sign convention the valve law uses for the pressure drop across the metering edge.
enum class ValveLaw {
  /// √(p_s − sgn(x_v)·p_L): flow reverses with the spool (docs/design.md §1). The default.
  signed_load_pressure,
  /// √(p_s − p_L)·x_v: the load-pressure sign is ignored, so the drop is under-estimated when
  /// the spool is negative. Offered only for the sensitivity study of the reproduction.
  unsigned_load_pressure,
};

/// Name of a valve law as scenarios and the command line spell it: "signed" or "unsigned".
[[nodiscard]] std::string_view to_string(ValveLaw law) noexcept;
/// Inverse of to_string(); throws std::invalid_argument listing the valid names.
[[nodiscard]] ValveLaw parse_valve_law(std::string_view name);

/// The sign rule of every valve law here: the pressure drop across the metering edge for a
/// spool of sign s, p_s − s·p_L, with s = sgn(x_v) under the signed law and 1 under the
/// unsigned one (docs/design.md §1-§2) [Pa]. The plant and every model-based controller take
/// it from here; they differ only in what they do where it is ≤ 0 (the two roots below).
/// In the arithmetic of p_s (double; float for a single-precision law, robust_nn_backstepping.hpp).
template <std::floating_point T>
[[nodiscard]] constexpr T pressure_drop(T p_s_pa, std::type_identity_t<T> p_L_pa, std::type_identity_t<T> spool_sign,
                                        ValveLaw law) noexcept {
  return p_s_pa - (law == ValveLaw::signed_load_pressure ? spool_sign : T(1)) * p_L_pa;
}

/// The plant's root √(max(p_s − s·p_L, 0)) [√Pa]: θ_z0 of eq. (3) with the sign inside the
/// root. |p_L| ≥ p_s against the spool gives no flow, and never NaN.
[[nodiscard]] inline double pressure_drop_root(double p_s_pa, double p_L_pa, double spool_sign, ValveLaw law) noexcept {
  const double arg = pressure_drop(p_s_pa, p_L_pa, spool_sign, law);
  return arg > 0.0 ? std::sqrt(arg) : 0.0;
}

/// A controller's root √(max(p_s − s·p_L, floor)), floor > 0 [√Pa]: it divides by it, and
/// the floor keeps its u finite.
template <std::floating_point T>
[[nodiscard]] inline T floored_pressure_drop_root(T p_s_pa, std::type_identity_t<T> p_L_pa,
                                                  std::type_identity_t<T> spool_sign, ValveLaw law,
                                                  std::type_identity_t<T> floor_pa) noexcept {
  return std::sqrt(std::max(pressure_drop(p_s_pa, p_L_pa, spool_sign, law), floor_pa));
}

/// The critically-centred servo-valve of eq. (2): Q = C_d ω x_v √((p_s − sgn(x_v) p_L)/ρ).
/// The plant's flow and every model-based controller's valve gain come from this one type,
/// built from the parameters it assumes (the true plant's, or the nominal plant's).
class ValveModel {
 public:
  ValveModel() = default;
  /// C_d [–], ω [m], ρ [kg/m³], p_s [Pa], the law and the spool limits.
  ValveModel(double c_d, double omega_m, double rho_kg_m3, double p_s_pa, ValveLaw law,
             const SpoolLimits& spool) noexcept
      : flow_gain_(c_d * omega_m / std::sqrt(rho_kg_m3)), p_s_pa_(p_s_pa), law_(law), spool_(spool) {}

  /// Load flow for an already-saturated spool position x_v [m³/s]. Zero at x_v = 0, odd in
  /// x_v at p_L = 0, finite for every finite input.
  [[nodiscard]] double flow(double x_v_m, double p_L_pa) const noexcept {
    // Both roots depend on p_L alone, so they are taken without waiting for x_v (the end of
    // the controller's chain); x_v's sign then picks one. At x_v = 0 either gives Q = 0.
    const double root_pos = pressure_drop_root(p_s_pa_, p_L_pa, 1.0, law_);
    const double root_neg = pressure_drop_root(p_s_pa_, p_L_pa, -1.0, law_);
    return flow_gain_ * x_v_m * (x_v_m < 0.0 ? root_neg : root_pos);
  }
  /// Q/x_v for a spool of sign s at p_L, with the root's argument floored at floor > 0, as a
  /// controller that divides by it needs [m²/s].
  [[nodiscard]] double gain(double p_L_pa, double spool_sign, double floor_pa) const noexcept {
    return flow_gain_ * floored_pressure_drop_root(p_s_pa_, p_L_pa, spool_sign, law_, floor_pa);
  }
  /// The plant's pressure-drop root at p_L for a spool of sign s [√Pa].
  [[nodiscard]] double root(double p_L_pa, double spool_sign) const noexcept {
    return pressure_drop_root(p_s_pa_, p_L_pa, spool_sign, law_);
  }
  [[nodiscard]] double sat(double u_m) const noexcept { return ehs::sat(u_m, spool_); }

  [[nodiscard]] double flow_gain() const noexcept { return flow_gain_; }  ///< C_d ω/√ρ
  [[nodiscard]] double supply_pressure_pa() const noexcept { return p_s_pa_; }
  [[nodiscard]] ValveLaw law() const noexcept { return law_; }
  [[nodiscard]] const SpoolLimits& spool() const noexcept { return spool_; }

 private:
  double flow_gain_ = 0.0;  // C_d ω / √ρ   [m²/√(kg/m³)]
  double p_s_pa_ = 0.0;
  ValveLaw law_ = ValveLaw::signed_load_pressure;
  SpoolLimits spool_{};
};

}  // namespace ehs
