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

#include <array>
#include <cstddef>
#include <limits>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/control/sampled_controller.hpp"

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
};

static_assert(ContinuousController<RobustNnBackstepping>);

}  // namespace ehs
