#pragma once
/// \file The lumped uncertain terms of the error system, f_r (eq. 14) and f_z (eq. 21),
/// evaluated along a run, so that the bounds the design assumes, |f_r| ≤ ρ_r (15) and
/// |f_z| ≤ ρ_z (22), can be held against what the closed loop actually does.
///
///   (m/A_p) ṙ = f_r − e − p_L                                                       (13)
///   f_r = (k y_d + b ẏ_d + m ÿ_d + F_L)/A_p + (m k_e − b)/A_p r
///         + (b k_e/A_p − m k_e²/A_p − k/A_p + 1) e                                  (14)
///   θ_z1 ż = f_z + r + θ_z0 u − δ̄  =  f_z + r + θ_z0 sat(u)                         (20), (10)
///   f_z = −θ_z2 ẏ_d − θ_z1 ṗ_Ld − θ_z2 k_e e + (θ_z2 − 1) r − θ_z3 (z + p_Ld)
///
/// (21) as printed has (θ_z2 − θ_z3 k_r − 1) r − θ_z3 z: it writes θ_z3 p_Ld as θ_z3 k_r r,
/// dropping the robust part ρ_r² r/(ρ_r|r|_ξ + ε_r) of p_Ld (18). Only the form above makes
/// (20) hold exactly; f_z_as_printed() keeps the printed one for comparison. f_r and f_z are
/// in the units of their equations: f_r in Pa, f_z in m·√Pa (the units of θ_z0 u).

#include "ehs/core/control/robust_nn_backstepping.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/reference/trajectory.hpp"

namespace ehs {

/// What the closed loop is doing at one instant, as the error system sees it.
struct ErrorSystemPoint {
  State x{};              ///< Plant state.
  ReferenceSample ref{};  ///< y_d and its derivatives.
  double u_m = 0.0;       ///< Commanded spool position (before saturation).
};

/// f_r of eq. (14) [Pa], from the plant's true parameters and the controller's k_e.
[[nodiscard]] double lumped_f_r(const ActuatorParams& plant, const RobustNnConfig& c,
                                const ErrorSystemPoint& pt) noexcept;

/// ṗ_Ld = (∂p_Ld/∂r) ṙ [Pa/s], with ṙ = ÿ_d − ÿ + k_e(ẏ_d − ẏ) and ÿ from eq. (1).
[[nodiscard]] double virtual_pressure_rate(const Actuator& plant, const RobustNnBackstepping& ctrl,
                                           const ErrorSystemPoint& pt) noexcept;

/// f_z defined by (20) (see the \file note) [m·√Pa].
[[nodiscard]] double lumped_f_z(const Actuator& plant, const RobustNnBackstepping& ctrl,
                                const ErrorSystemPoint& pt) noexcept;

/// f_z of eq. (21) exactly as printed [m·√Pa]; differs from lumped_f_z by θ_z3 times the
/// robust part of p_Ld.
[[nodiscard]] double lumped_f_z_as_printed(const Actuator& plant, const RobustNnBackstepping& ctrl,
                                           const ErrorSystemPoint& pt) noexcept;

}  // namespace ehs
