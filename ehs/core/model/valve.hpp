#pragma once
/// \file Servo-valve law: spool saturation and the load-flow equation of eq. (2).
///
/// The paper prints the flow term of eq. (2) as sat(u)·√(p_s − p_L)·sgn(u). Taken literally
/// that is |sat u|·√(p_s − p_L) ≥ 0, and the flow could never reverse. ehsctl uses the standard
/// critically-centred valve law (Merritt; Jelali & Kroll), with the sign inside the root
/// (DESIGN.md §1):
///   Q = C_d ω sat(u) √((p_s − sgn(sat u)·p_L)/ρ).
/// The root's argument is clamped at 0, so that |p_L| ≥ p_s gives no flow and never NaN.

#include <string_view>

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

/// Saturation remainder δ = u − sat(u), eq. (8)   [m].
[[nodiscard]] constexpr double saturation_excess(double u_m, const SpoolLimits& lim) noexcept {
  return u_m - sat(u_m, lim);
}

/// Which sign convention the valve law uses for the pressure drop across the metering edge.
enum class ValveLaw {
  /// √(p_s − sgn(x_v)·p_L): flow reverses with the spool (DESIGN.md §1). The default.
  signed_load_pressure,
  /// √(p_s − p_L)·x_v: the load-pressure sign is ignored, so the drop is under-estimated when
  /// the spool is negative. Offered only for the sensitivity study of the reproduction.
  unsigned_load_pressure,
};

/// Name of a valve law as scenarios and the command line spell it: "signed" or "unsigned".
[[nodiscard]] std::string_view to_string(ValveLaw law) noexcept;
/// Inverse of to_string(); throws std::invalid_argument listing the valid names.
[[nodiscard]] ValveLaw parse_valve_law(std::string_view name);

/// Pressure-drop root √(max(p_s − s·p_L, 0)) for a spool of sign s = sgn(x_v)   [√Pa].
/// This is θ_z0 of eq. (3) with the sign inside the root.
[[nodiscard]] inline double pressure_drop_root(double p_s_pa, double p_L_pa, double spool_sign,
                                               ValveLaw law = ValveLaw::signed_load_pressure) noexcept {
  const double s = law == ValveLaw::signed_load_pressure ? spool_sign : 1.0;
  const double arg = p_s_pa - s * p_L_pa;
  return arg > 0.0 ? std::sqrt(arg) : 0.0;
}

/// Load flow Q through the valve for an already-saturated spool position x_v   [m³/s]:
///   Q = C_d ω x_v √((p_s − sgn(x_v) p_L)/ρ).
/// Zero at x_v = 0, odd in x_v for p_L = 0, and finite for every finite input.
[[nodiscard]] inline double valve_flow(double x_v_m, double p_L_pa, double p_s_pa, double c_d,
                                       double omega_m, double rho_kg_m3,
                                       ValveLaw law = ValveLaw::signed_load_pressure) noexcept {
  return c_d * omega_m * x_v_m * pressure_drop_root(p_s_pa, p_L_pa, sgn(x_v_m), law) /
         std::sqrt(rho_kg_m3);
}

}  // namespace ehs
