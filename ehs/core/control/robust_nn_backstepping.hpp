#pragma once
/// \file The paper's controller: robust backstepping with a single-neuron NN saturation
/// compensator, eqs. (11)-(27).
///
///   e = y_d − y                                              (11)
///   r = ė + k_e e                                            (12)
///   p_Ld = k_r r + ρ_r² r / (ρ_r |r|_ξ + ε_r)                (18)
///   z = p_L − p_Ld                                           (16)
///   v = −k_z z − ρ_z² z / (ρ_z |z| + ε_z) + δ̂,  u = v / θ_z0  (25)
///   δ̂ = ŵ σ(z),  σ(z) = tanh(s_σ z)                          (26)
///   dŵ/dt = −γ_w σ z − k_w γ_w |z| ŵ                         (27)
///
/// θ_z0 = √(p_s − sgn(u) p_L) > 0 makes sgn(u) = sgn(v), so θ_z0 is taken with sgn(v) and
/// floored to keep u finite (DESIGN.md §2). The z multiplying σ in (27), and |z| there, stay
/// in Pa; only σ's input is scaled by s_σ = 1e-5 /Pa (DESIGN.md §7).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/control/sampled_controller.hpp"
#include "ehs/core/math/smooth_abs.hpp"

#include "ehs/core/validation.hpp"

namespace ehs {

/// Gains and options of the paper's controller. Defaults are Section V's (DESIGN.md §8).
struct RobustNnConfig {
  double k_e = 1.0;        ///< k_e [1/s], > 0 (eq. 12).
  double k_r = 8e7;        ///< k_r [Pa·s/m], > 0 (eq. 18).
  double k_z = 1.5e-4;     ///< k_z [m·√Pa/Pa], > 0 (eq. 25).
  double gamma_w = 1e-4;   ///< Adaptation gain γ_w, > 0 (eq. 27).
  double k_w = 0.1;        ///< Leakage (σ-modification) gain k_w, > 0 (eq. 27).
  double rho_r = 4e3;      ///< Bound ρ_r on |f_r| [Pa], > 0, constant (eq. 15).
  double rho_z = 1.0;      ///< Bound ρ_z on |f_z|, > 0, constant (eq. 22).
  double eps_r = 1e-3;     ///< ε_r, > 0 (eq. 18).
  double eps_z = 1e-6;     ///< ε_z, > 0 (eq. 25).
  double xi = 1e-6;        ///< ξ of |r|_ξ [(m/s)²], > 0; not given by the paper (DESIGN.md §3).
  bool nn_enabled = true;  ///< false: δ̂ ≡ 0 and ŵ stays at its initial value (the paper's "without NN").
  double sigma_input_scale_per_pa = 1e-5;  ///< s_σ in σ = tanh(s_σ z) [1/Pa], > 0.
  /// Projection bound w̄ on |ŵ|; +inf (the paper's preset) disables the projection.
  double weight_bound = std::numeric_limits<double>::infinity();
  double w_hat_initial = 0.0;  ///< ŵ(0), finite, |ŵ(0)| ≤ w̄ (DESIGN.md §4: 0).
  /// Floor on θ_z0's argument p_s − sgn(v) p_L [Pa], > 0; keeps u finite (DESIGN.md §2).
  double theta_floor_pa = 1.0;
  double supply_pressure_pa = 40e5;  ///< p_s the controller assumes [Pa], > 0.
  ValveLaw valve_law = ValveLaw::signed_load_pressure;  ///< Form of θ_z0 (valve.hpp).

  /// Records every problem (field, value, allowed range) in `problems`.
  void validate(check::Problems& problems) const;
  /// Throws ValidationError (a std::invalid_argument) listing every problem.
  void validate() const;
};

/// The law is pure (evaluate, project); the sampled-data update() with its held output and
/// fault handling comes from SampledController. Its one state is ŵ.
class RobustNnBackstepping : public SampledController<RobustNnBackstepping, 1> {
 public:
  static constexpr std::string_view kName = "robust_nn_backstepping";

  /// Validates `config` (throws std::invalid_argument).
  explicit RobustNnBackstepping(const RobustNnConfig& config);

  [[nodiscard]] const RobustNnConfig& config() const noexcept { return c_; }
  [[nodiscard]] StateVector initial_state() const noexcept { return {c_.w_hat_initial}; }

  // ---- the equations, one function each ---------------------------------------------
  /// Virtual control p_Ld = k_r r + ρ_r² r/(ρ_r |r|_ξ + ε_r), eq. (18)   [Pa].
  /// The robust part is not bounded by ρ_r: for |r| ≪ √ξ, |r|_ξ ≈ r²/(2√ξ) ≪ |r|, and the
  /// term peaks at ρ_r² r*/(2ε_r) for r* = √(2√ξ ε_r/ρ_r). With the paper's ρ_r, ε_r and
  /// ξ = 1e-6 that is 1.79e5 Pa at |r| = 2.24e-5 m/s, 45 times ρ_r.
  [[nodiscard]] double virtual_pressure(double r_m_s) const noexcept;
  /// Robust bracket without δ̂: −k_z z − ρ_z² z/(ρ_z |z| + ε_z), eq. (25).
  [[nodiscard]] double robust_term(double z_pa) const noexcept;
  /// σ(z) = tanh(s_σ z), Section V.
  [[nodiscard]] double activation(double z_pa) const noexcept;
  /// dŵ/dt of eq. (27), with the projection onto |ŵ| ≤ w̄ when w̄ is finite.
  [[nodiscard]] double weight_rate(double w_hat, double sigma, double z_pa) const noexcept;
  /// θ_z0 = √(max(p_s − sgn(v) p_L, floor)), DESIGN.md §2   [√Pa].
  [[nodiscard]] double theta_z0_for(double v, double p_L_pa) const noexcept;

  /// Pure continuous-time law. Writes u and every intermediate signal to `out` and dŵ/dt to
  /// `dxc`. With non-finite inputs it sets out.measurement_ok = false, u = 0 and dŵ/dt = 0.
  void evaluate(const Measurement& m, const ReferenceSample& ref, const StateVector& xc,
                StateVector& dxc, ControlSignals& out) const noexcept;

  /// Clamp ŵ into [−w̄, w̄] (the identity when the projection is off).
  [[nodiscard]] StateVector project(const StateVector& xc) const noexcept;

  /// ŵ after the last sampled-data update().
  [[nodiscard]] double w_hat() const noexcept { return states()[0]; }

 private:
  RobustNnConfig c_;
  double sqrt_xi_ = 0.0;   // √ξ
  double rho_r2_ = 0.0;    // ρ_r²
  double rho_z2_ = 0.0;    // ρ_z²
  double sqrt_p_s_ = 0.0;  // √max(p_s, floor): θ_z0 of the signed law where v = 0
  double inv_sqrt_p_s_ = 0.0;  // its reciprocal
};

static_assert(ContinuousController<RobustNnBackstepping>);

// ---- the law, inline: the closed loop evaluates it at every integrator stage, and a real-time
// update() wants it in one piece. Across a translation unit g++ 12 also kept virtual_pressure()
// and activation() as calls (a fifth of a run's time, perf).

inline double RobustNnBackstepping::virtual_pressure(double r_m_s) const noexcept {
  // (18): p_Ld = k_r r + ρ_r² r / (ρ_r |r|_ξ + ε_r). With |r|_ξ = r²/q, q = √(r² + ξ) + √ξ
  // (smooth_abs.hpp), the robust part is ρ_r² r q / (ρ_r r² + ε_r q): one division, not two.
  const double r2 = r_m_s * r_m_s;
  if (r2 > 1e300) {  // r² would overflow: |r|_ξ = |r| − √ξ to every digit
    return c_.k_r * r_m_s + rho_r2_ * r_m_s / (c_.rho_r * smooth_abs(r_m_s, c_.xi) + c_.eps_r);
  }
  const double q = std::sqrt(r2 + c_.xi) + sqrt_xi_;
  return c_.k_r * r_m_s + rho_r2_ * r_m_s * q / (c_.rho_r * r2 + c_.eps_r * q);
}

inline double RobustNnBackstepping::robust_term(double z_pa) const noexcept {
  // (25) without δ̂: −k_z z − ρ_z² z / (ρ_z |z| + ε_z)
  return -c_.k_z * z_pa - rho_z2_ * z_pa / (c_.rho_z * std::abs(z_pa) + c_.eps_z);
}

inline double RobustNnBackstepping::activation(double z_pa) const noexcept {
  // tanh(x) = 1 − 2/(e^{2x} + 1): one exp instead of glibc's expm1-based tanh, which was a
  // fifth of a closed-loop step's time. Its error is absolute, ≤ 2e-16 (relative error grows
  // as |x| → 0, where σ ≈ x is tiny anyway); e^{2x} = inf gives 1 and 0 gives −1, so no NaN
  // for finite z.
  const double x = c_.sigma_input_scale_per_pa * z_pa;
  return 1.0 - 2.0 / (std::exp(2.0 * x) + 1.0);
}

inline double RobustNnBackstepping::weight_rate(double w_hat, double sigma, double z_pa) const noexcept {
  // (27): dŵ/dt = −γ_w σ z − k_w γ_w |z| ŵ
  const double rate = -c_.gamma_w * sigma * z_pa - c_.k_w * c_.gamma_w * std::abs(z_pa) * w_hat;
  // Projection: at the boundary |ŵ| = w̄, drop the outward component.
  if (std::abs(w_hat) >= c_.weight_bound && w_hat * rate > 0.0) return 0.0;
  return rate;
}

inline double RobustNnBackstepping::theta_z0_for(double v, double p_L_pa) const noexcept {
  const double s = c_.valve_law == ValveLaw::signed_load_pressure ? sgn(v) : 1.0;
  return std::sqrt(std::max(c_.supply_pressure_pa - s * p_L_pa, c_.theta_floor_pa));
}

inline void RobustNnBackstepping::evaluate(const Measurement& m, const ReferenceSample& ref,
                                    const StateVector& xc, StateVector& dxc,
                                    ControlSignals& out) const noexcept {
  if (!is_finite(m) || !is_finite(ref) || !std::isfinite(xc[0])) {
    out = ControlSignals{};
    out.measurement_ok = false;
    out.w_hat = xc[0];
    dxc[0] = 0.0;
    return;
  }
  const double w_hat = xc[0];
  const double e = ref.y_m - m.y_m;                      // (11)
  const double e_dot = ref.dy_m_s - m.v_m_s;
  const double r = e_dot + c_.k_e * e;                   // (12)
  const double p_Ld = virtual_pressure(r);               // (18)
  const double z = m.p_L_pa - p_Ld;                      // (16)
  double sigma = 0.0;
  double delta_hat = 0.0;
  if (c_.nn_enabled) {
    sigma = activation(z);
    delta_hat = w_hat * sigma;                           // (26)
    dxc[0] = weight_rate(w_hat, sigma, z);               // (27)
  } else {
    dxc[0] = 0.0;
  }
  // (25), ordered for latency: the loop's stages depend on each other, so what counts is the
  // chain from the state to u. θ_z0 for v > 0 and for v < 0 (DESIGN.md §2) and their
  // reciprocals depend on p_L alone, and the robust bracket on z alone: all of them are
  // formed while σ (an exp and a division) is being computed, and after σ only a product,
  // a sum, sgn v and a product remain. (The one-division form u = N/(D θ_z0) did fewer
  // divisions, but with two of them after σ; the 40 s runs measured it slower.)
  const bool signed_law = c_.valve_law == ValveLaw::signed_load_pressure;
  const double th_pos = theta_z0_for(1.0, m.p_L_pa);
  const double th_neg = theta_z0_for(-1.0, m.p_L_pa);
  const double inv_th_pos = 1.0 / th_pos;
  const double inv_th_neg = 1.0 / th_neg;
  const double v = robust_term(z) + delta_hat;             // (25), the bracket
  const bool v_neg = v < 0.0;
  const bool v_pos = v > 0.0 || !signed_law;  // v = 0, signed law: θ_z0 = √p_s (sgn 0 = 0)
  const double th0 = v_neg ? th_neg : (v_pos ? th_pos : sqrt_p_s_);
  out.u_m = v * (v_neg ? inv_th_neg : (v_pos ? inv_th_pos : inv_sqrt_p_s_));  // (25): u = v/θ_z0
  out.e_m = e;
  out.r_m_s = r;
  out.p_Ld_pa = p_Ld;
  out.z_pa = z;
  out.v = v;
  out.theta_z0 = th0;
  out.sigma = sigma;
  out.delta_hat = delta_hat;
  out.w_hat = w_hat;
  out.measurement_ok = true;
}

inline RobustNnBackstepping::StateVector RobustNnBackstepping::project(
    const StateVector& xc) const noexcept {
  return {std::clamp(xc[0], -c_.weight_bound, c_.weight_bound)};
}


}  // namespace ehs
