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
/// floored to keep u finite (docs/design.md §2). The z multiplying σ in (27), and |z| there,
/// stay in Pa; only σ's input is scaled by s_σ = 1e-5 /Pa (docs/design.md §7). p_s and the
/// valve law are the nominal plant's (what every model-based controller assumes), unless the
/// configuration overrides them.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <concepts>
#include <optional>
#include <string_view>
#include <type_traits>
#include <variant>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/util/type_list.hpp"
#include "ehs/core/control/sampled_controller.hpp"
#include "ehs/core/math/smooth_abs.hpp"

#include "ehs/core/validation.hpp"

namespace ehs {

/// Gains and options of the paper's controller. Defaults are Section V's (docs/design.md §8).
struct RobustNnConfig {
  static constexpr std::string_view kSection = "controller";

  double k_e = 1.0;        ///< k_e [1/s], > 0 (eq. 12).
  double k_r = 8e7;        ///< k_r [Pa·s/m], > 0 (eq. 18).
  double k_z = 1.5e-4;     ///< k_z [m·√Pa/Pa], > 0 (eq. 25).
  double gamma_w = 1e-4;   ///< Adaptation gain γ_w, > 0 (eq. 27).
  double k_w = 0.1;        ///< Leakage (σ-modification) gain k_w, > 0 (eq. 27).
  double rho_r = 4e3;      ///< Bound ρ_r on |f_r| [Pa], > 0, constant (eq. 15).
  double rho_z = 1.0;      ///< Bound ρ_z on |f_z|, > 0, constant (eq. 22).
  double eps_r = 1e-3;     ///< ε_r, > 0 (eq. 18).
  double eps_z = 1e-6;     ///< ε_z, > 0 (eq. 25).
  double xi = 1e-6;        ///< ξ of |r|_ξ [(m/s)²], > 0; not given by the paper (docs/design.md §3).
  bool nn_enabled = true;  ///< false: δ̂ ≡ 0 and ŵ stays at its initial value (the paper's "without NN").
  double sigma_input_scale_per_pa = 1e-5;  ///< s_σ in σ = tanh(s_σ z) [1/Pa], > 0.
  /// Projection bound w̄ on |ŵ|; +inf (the paper's preset) disables the projection.
  double weight_bound = std::numeric_limits<double>::infinity();
  double w_hat_initial = 0.0;  ///< ŵ(0), finite, |ŵ(0)| ≤ w̄ (docs/design.md §4: 0).
  /// Floor on θ_z0's argument p_s − sgn(v) p_L [Pa], > 0; keeps u finite (docs/design.md §2).
  double theta_floor_pa = 1.0;
  /// Friction feed-forward (not the paper's): add the nominal plant's friction at the desired
  /// velocity to (18), p_Ld += F_f(ẏ_d)/A_p, with F_f the [friction] model (none: nothing).
  bool friction_compensation = false;
  /// p_s the controller assumes [Pa], > 0; unset: the nominal plant's.
  std::optional<double> supply_pressure_pa;
  /// Form of θ_z0 (valve.hpp); unset: the nominal plant's.
  std::optional<ValveLaw> valve_law;

  /// The scenario keys, parameters.hpp.
  template <class V>
  static constexpr void describe(V& v);

  /// Records every problem (field, value, allowed range) in `problems`.
  void validate(check::Problems& problems) const;
  /// Throws ValidationError (a std::invalid_argument) listing every problem.
  void validate() const;
};

/// The law is pure (evaluate, project); the sampled-data update() with its held output and
/// fault handling comes from SampledController. Its one state is ŵ.
///
/// T is the arithmetic of the law: double (RobustNnBackstepping, what every loop of ehsctl runs),
/// or float, for a chip whose FPU has single precision only (docs/embedded.md: its precision
/// study). The configuration stays in double; the law holds its gains in T, converts the
/// measurement and the reference to T where they enter, and returns u as a double.
template <std::floating_point T>
class BasicRobustNnBackstepping : public SampledController<BasicRobustNnBackstepping<T>, 1, T> {
  using Base = SampledController<BasicRobustNnBackstepping<T>, 1, T>;

 public:
  using typename Base::StateVector;
  using Base::states;
  // ---- the registry's entry (registry.hpp)
  static constexpr std::string_view kName = "robust_nn_backstepping";
  static constexpr std::string_view kDescription =
      "the paper's robust backstepping, eqs. (11)-(25), with the single-neuron NN saturation compensator of "
      "eqs. (26)-(27)";
  using Configs = TypeList<RobustNnConfig>;
  static constexpr bool kUsesNominalPlant = true;  ///< p_s and the valve law, unless overridden
  /// What `ehsctl tune` searches without --gains: each gain over about two decades around
  /// its shipped value.
  static constexpr std::array<TuneRange, 4> kTuneRanges{{
      {"controller.k_e", 0.1, 100.0},
      {"controller.k_r", 8e5, 8e9},
      {"controller.k_z", 1.5e-6, 1.5e-2},
      {"controller.gamma_w", 1e-6, 1e-2},
  }};
  /// ŵ, which reaches about 8 m·√Pa on the paper run.
  static constexpr std::array<StateInfo, 1> kStates{{{"w_hat", "m·√Pa", 1.0}}};
  /// The law in the setup's arithmetic (double, unless it names another: SetupScalar).
  template <class Setup>
  static BasicRobustNnBackstepping<SetupScalar<Setup>> make(const Setup& setup) {
    return setup.template build<BasicRobustNnBackstepping<SetupScalar<Setup>>>(setup.template config<RobustNnConfig>(),
                                                                              setup.nominal());
  }

  /// Validates `config` and `nominal` (throws std::invalid_argument). The law takes p_s and
  /// the valve law from `nominal` where `config` does not override them.
  BasicRobustNnBackstepping(const RobustNnConfig& config, const ActuatorParams& nominal);
  /// The same law from a configuration and plant validated where they were made: no check, no
  /// throw (controller.hpp: Prevalidated).
  BasicRobustNnBackstepping(const RobustNnConfig& config, const ActuatorParams& nominal, Prevalidated) noexcept;

  [[nodiscard]] const RobustNnConfig& config() const noexcept { return c_; }
  /// The p_s [Pa] and valve law in force (the override, or the nominal plant's).
  [[nodiscard]] double supply_pressure_pa() const noexcept { return supply_pressure_pa_; }
  [[nodiscard]] ValveLaw valve_law() const noexcept { return valve_law_; }
  [[nodiscard]] StateVector initial_state() const noexcept { return {static_cast<T>(c_.w_hat_initial)}; }

  // ---- the equations, one function each ---------------------------------------------
  /// Virtual control p_Ld = k_r r + ρ_r² r/(ρ_r |r|_ξ + ε_r), eq. (18)   [Pa].
  /// The robust part is not bounded by ρ_r: for |r| ≪ √ξ, |r|_ξ ≈ r²/(2√ξ) ≪ |r|, and the
  /// term peaks at ρ_r² r*/(2ε_r) for r* = √(2√ξ ε_r/ρ_r). With the paper's ρ_r, ε_r and
  /// ξ = 1e-6 that is 1.79e5 Pa at |r| = 2.24e-5 m/s, 45 times ρ_r.
  [[nodiscard]] T virtual_pressure(T r_m_s) const noexcept;
  /// Robust bracket without δ̂: −k_z z − ρ_z² z/(ρ_z |z| + ε_z), eq. (25).
  [[nodiscard]] T robust_term(T z_pa) const noexcept;
  /// σ(z) = tanh(s_σ z), Section V.
  [[nodiscard]] T activation(T z_pa) const noexcept;
  /// dŵ/dt of eq. (27), with the projection onto |ŵ| ≤ w̄ when w̄ is finite.
  [[nodiscard]] T weight_rate(T w_hat, T sigma, T z_pa) const noexcept;
  /// θ_z0 = √(max(p_s − sgn(v) p_L, floor)), docs/design.md §2   [√Pa].
  [[nodiscard]] T theta_z0_for(T v, T p_L_pa) const noexcept;
  /// The friction feed-forward added to p_Ld, F_f(ẏ_d)/A_p [Pa] (0 when off), and its rate
  /// for ÿ_d, F_f'(ẏ_d) ÿ_d/A_p [Pa/s]; the friction model is evaluated in double.
  [[nodiscard]] T friction_pressure(T dy_d_m_s) const noexcept;
  [[nodiscard]] T friction_pressure_rate(T dy_d_m_s, T ddy_d_m_s2) const noexcept;

  /// Pure continuous-time law. Writes u and every intermediate signal to `out` and dŵ/dt to
  /// `dxc`. With non-finite inputs it sets out.measurement_ok = false, u = 0 and dŵ/dt = 0.
  void evaluate(const Measurement& m, const ReferenceSample& ref, const StateVector& xc,
                StateVector& dxc, ControlSignals& out) const noexcept;

  // ---- the relay of (25), for integrating its sliding stretches (sim/sliding_system.hpp)
  /// ρ_z: the relay term −ρ_z² z/(ρ_z|z| + ε_z) lies in (−ρ_z, ρ_z).
  [[nodiscard]] double relay_bound() const noexcept { return c_.rho_z; }
  /// The band |z| < ρ_z/(2 k_z) around the surface within which the relay is stronger than
  /// twice (25)'s linear term, k_z |z| [Pa]: where sliding_system.hpp lets the relay take its
  /// equivalent value (3333 Pa with the paper's gains).
  [[nodiscard]] double surface_band_pa() const noexcept { return 0.5 * c_.rho_z / c_.k_z; }
  /// dp_Ld/dr of eq. (18) [Pa·s/m].
  [[nodiscard]] T virtual_pressure_slope(T r_m_s) const noexcept;

  /// What (25)'s relay term is chosen from (sliding_system.hpp): z, ṗ_Ld (for the plant's
  /// acceleration), θ_z0 for v > 0 and v < 0, and δ̂ at the point.
  struct RelayPoint {
    T z_pa, p_Ld_rate_pa_s, theta_pos, theta_neg, delta_hat;
  };
  /// evaluate() with the relay term of (25) replaced by φ = relay(RelayPoint): v = −k_z z + φ + δ̂,
  /// u = v/θ_z0(sgn v). ṗ_Ld = dp_Ld/dr · ṙ, ṙ = ÿ_d − ÿ + k_e (ẏ_d − ẏ), for the plant's
  /// acceleration ÿ = accel. With non-finite inputs, as evaluate().
  template <class Relay>
  void evaluate_with_relay(const Measurement& m, const ReferenceSample& ref, const StateVector& xc,
                           StateVector& dxc, ControlSignals& out, double accel_m_s2,
                           const Relay& relay) const noexcept;

  /// Clamp ŵ into [−w̄, w̄] (the identity when the projection is off).
  [[nodiscard]] StateVector project(const StateVector& xc) const noexcept;

  /// ŵ after the last sampled-data update().
  [[nodiscard]] double w_hat() const noexcept { return static_cast<double>(states()[0]); }

 private:
  /// (11), (12), (18), (16), (26) and (27) at a point with finite inputs: what (25) is formed
  /// from, by evaluate() and evaluate_with_relay(). Writes dŵ/dt to dxc.
  struct Errors {
    T e, e_dot, r, p_Ld, z, sigma, delta_hat;
  };
  [[nodiscard]] Errors errors(const Measurement& m, const ReferenceSample& ref, T w_hat,
                              StateVector& dxc) const noexcept;
  /// θ_z0 of (25) for v > 0 and v < 0 at p_L (docs/design.md §2), and their reciprocals. They
  /// depend on p_L alone, so they are formed off the chain from the state to u, and
  /// u = v/θ_z0(sgn v) is one product at its end.
  struct ValveRoots {
    T pos, neg, inv_pos, inv_neg;
  };
  [[nodiscard]] ValveRoots valve_roots(T p_L_pa) const noexcept;
  /// The signals of a valid evaluation, with (25)'s v and u = v/θ_z0(sgn v) (θ_z0 = √p_s at
  /// v = 0 under the signed law, where sgn 0 = 0).
  void record(const Errors& q, T w_hat, T v, const ValveRoots& th, ControlSignals& out) const noexcept;

  RobustNnConfig c_;
  /// The gains of the equations, in T: the configuration's, converted once.
  struct Gains {
    T k_e, k_r, k_z, gamma_w, k_w, rho_r, rho_z, eps_r, eps_z, xi, s_sigma, weight_bound, theta_floor;
  };
  Gains g_{};
  T supply_pressure_pa_ = 0;
  ValveLaw valve_law_ = ValveLaw::signed_load_pressure;
  RebindTypes<std::variant, FrictionRegistry> friction_{};  // the nominal plant's friction law
  double inv_piston_area_ = 0.0;        // 1/A_p of the nominal plant
  T sqrt_xi_ = 0;   // √ξ
  T rho_r2_ = 0;    // ρ_r²
  T rho_z2_ = 0;    // ρ_z²
  T sqrt_p_s_ = 0;  // √max(p_s, floor): θ_z0 of the signed law where v = 0
  T inv_sqrt_p_s_ = 0;  // its reciprocal
  /// r² beyond which r² could overflow T in (18): there |r|_ξ = |r| − √ξ to every digit.
  static constexpr T kSquareLimit = std::is_same_v<T, double> ? T(1e300) : T(1e30);
};

/// The paper's law as every loop of ehsctl runs it: in double.
using RobustNnBackstepping = BasicRobustNnBackstepping<double>;
/// In single precision, for a chip with a single-precision FPU (docs/embedded.md).
using RobustNnBacksteppingF32 = BasicRobustNnBackstepping<float>;

static_assert(ContinuousController<RobustNnBackstepping>);

/// The paper's law without the NN term, its "without NN" case: robust_nn_backstepping with
/// controller.nn_enabled forced false. A registry entry of its own, with the same law.
struct RobustBackstepping {
  static constexpr std::string_view kName = "robust_backstepping";
  static constexpr std::string_view kDescription =
      "the paper's robust backstepping without the NN term (its \"without NN\" case)";
  using Configs = TypeList<RobustNnConfig>;
  static constexpr bool kUsesNominalPlant = true;
  /// What `ehsctl tune` searches without --gains: each gain over about two decades around
  /// its shipped value.
  static constexpr std::array<TuneRange, 3> kTuneRanges{{
      {"controller.k_e", 0.1, 100.0},
      {"controller.k_r", 8e5, 8e9},
      {"controller.k_z", 1.5e-6, 1.5e-2},
  }};
  template <class Setup>
  static BasicRobustNnBackstepping<SetupScalar<Setup>> make(const Setup& setup) {
    RobustNnConfig c = setup.template config<RobustNnConfig>();
    c.nn_enabled = false;
    return setup.template build<BasicRobustNnBackstepping<SetupScalar<Setup>>>(c, setup.nominal());
  }
};

// ---- the law, inline: the closed loop evaluates it at every integrator stage, and a real-time
// update() wants it in one piece. Across a translation unit g++ 12 also kept virtual_pressure()
// and activation() as calls (a fifth of a run's time, perf).

template <std::floating_point T>
inline T BasicRobustNnBackstepping<T>::virtual_pressure(T r_m_s) const noexcept {
  // (18): p_Ld = k_r r + ρ_r² r / (ρ_r |r|_ξ + ε_r). With |r|_ξ = r²/q, q = √(r² + ξ) + √ξ
  // (smooth_abs.hpp), the robust part is ρ_r² r q / (ρ_r r² + ε_r q): one division, not two.
  const T r2 = r_m_s * r_m_s;
  if (r2 > kSquareLimit) {  // r² would overflow: |r|_ξ = |r| − √ξ to every digit
    return g_.k_r * r_m_s + rho_r2_ * r_m_s / (g_.rho_r * (std::abs(r_m_s) - sqrt_xi_) + g_.eps_r);
  }
  const T q = std::sqrt(r2 + g_.xi) + sqrt_xi_;
  return g_.k_r * r_m_s + rho_r2_ * r_m_s * q / (g_.rho_r * r2 + g_.eps_r * q);
}

template <std::floating_point T>
inline T BasicRobustNnBackstepping<T>::robust_term(T z_pa) const noexcept {
  // (25) without δ̂: −k_z z − ρ_z² z / (ρ_z |z| + ε_z)
  return -g_.k_z * z_pa - rho_z2_ * z_pa / (g_.rho_z * std::abs(z_pa) + g_.eps_z);
}

template <std::floating_point T>
inline T BasicRobustNnBackstepping<T>::activation(T z_pa) const noexcept {
  // tanh(x) = 1 − 2/(e^{2x} + 1): one exp instead of glibc's expm1-based tanh, which was a
  // fifth of a closed-loop step's time. Its error is absolute, ≤ 2e-16 in double (relative
  // error grows as |x| → 0, where σ ≈ x is tiny anyway); e^{2x} = inf gives 1 and 0 gives −1,
  // so no NaN for finite z.
  const T x = g_.s_sigma * z_pa;
  return T(1) - T(2) / (std::exp(T(2) * x) + T(1));
}

template <std::floating_point T>
inline T BasicRobustNnBackstepping<T>::weight_rate(T w_hat, T sigma, T z_pa) const noexcept {
  // (27): dŵ/dt = −γ_w σ z − k_w γ_w |z| ŵ
  const T rate = -g_.gamma_w * sigma * z_pa - g_.k_w * g_.gamma_w * std::abs(z_pa) * w_hat;
  // Projection: at the boundary |ŵ| = w̄, drop the outward component.
  if (std::abs(w_hat) >= g_.weight_bound && w_hat * rate > T(0)) return T(0);
  return rate;
}

template <std::floating_point T>
inline T BasicRobustNnBackstepping<T>::theta_z0_for(T v, T p_L_pa) const noexcept {
  return floored_pressure_drop_root(supply_pressure_pa_, p_L_pa, sgn(v), valve_law_, g_.theta_floor);
}

template <std::floating_point T>
inline typename BasicRobustNnBackstepping<T>::Errors BasicRobustNnBackstepping<T>::errors(
    const Measurement& m, const ReferenceSample& ref, T w_hat, StateVector& dxc) const noexcept {
  // The measurement and the reference enter the law's arithmetic here.
  const T y = static_cast<T>(m.y_m);
  const T v = static_cast<T>(m.v_m_s);
  const T p_L = static_cast<T>(m.p_L_pa);
  const T y_d = static_cast<T>(ref.y_m);
  const T dy_d = static_cast<T>(ref.dy_m_s);
  Errors q{};
  q.e = y_d - y;                                         // (11)
  q.e_dot = dy_d - v;
  q.r = q.e_dot + g_.k_e * q.e;                          // (12)
  q.p_Ld = virtual_pressure(q.r);                        // (18)
  if (c_.friction_compensation) q.p_Ld += friction_pressure(dy_d);
  q.z = p_L - q.p_Ld;                                    // (16)
  if (c_.nn_enabled) {
    q.sigma = activation(q.z);
    q.delta_hat = w_hat * q.sigma;                       // (26)
    dxc[0] = weight_rate(w_hat, q.sigma, q.z);           // (27)
  } else {
    dxc[0] = T(0);
  }
  return q;
}

template <std::floating_point T>
inline typename BasicRobustNnBackstepping<T>::ValveRoots BasicRobustNnBackstepping<T>::valve_roots(
    T p_L_pa) const noexcept {
  const T pos = theta_z0_for(T(1), p_L_pa);
  const T neg = theta_z0_for(T(-1), p_L_pa);
  return {pos, neg, T(1) / pos, T(1) / neg};
}

template <std::floating_point T>
inline void BasicRobustNnBackstepping<T>::record(const Errors& q, T w_hat, T v, const ValveRoots& th,
                                                 ControlSignals& out) const noexcept {
  const bool v_neg = v < T(0);
  const bool v_pos = v > T(0) || valve_law_ != ValveLaw::signed_load_pressure;
  const T theta = v_neg ? th.neg : (v_pos ? th.pos : sqrt_p_s_);
  out.u_m = v * (v_neg ? th.inv_neg : (v_pos ? th.inv_pos : inv_sqrt_p_s_));  // u = v/θ_z0
  out.e_m = q.e;
  out.r_m_s = q.r;
  out.p_Ld_pa = q.p_Ld;
  out.z_pa = q.z;
  out.v = v;
  out.theta_z0 = theta;
  out.sigma = q.sigma;
  out.delta_hat = q.delta_hat;
  out.w_hat = w_hat;
  out.measurement_ok = true;
}

template <std::floating_point T>
inline void BasicRobustNnBackstepping<T>::evaluate(const Measurement& m, const ReferenceSample& ref,
                                                   const StateVector& xc, StateVector& dxc,
                                                   ControlSignals& out) const noexcept {
  if (!is_finite(m) || !is_finite(ref) || !std::isfinite(xc[0])) {
    out = ControlSignals{};
    out.measurement_ok = false;
    out.w_hat = xc[0];
    dxc[0] = T(0);
    return;
  }
  const T w_hat = xc[0];
  const Errors q = errors(m, ref, w_hat, dxc);
  // (25), ordered for latency: the loop's stages depend on each other, so what counts is the
  // chain from the state to u. θ_z0 for both signs with their reciprocals (valve_roots) and
  // the robust bracket on z alone are formed while σ (an exp and a division) is being
  // computed, and after σ only a product, a sum, sgn v and a product remain. (The
  // one-division form u = N/(D θ_z0) did fewer divisions, but with two of them after σ; the
  // 40 s runs measured it slower.)
  const ValveRoots th = valve_roots(static_cast<T>(m.p_L_pa));
  const T v = robust_term(q.z) + q.delta_hat;         // (25), the bracket
  record(q, w_hat, v, th, out);
}

template <std::floating_point T>
inline T BasicRobustNnBackstepping<T>::friction_pressure(T dy_d_m_s) const noexcept {
  if (!c_.friction_compensation) return T(0);
  const double v = static_cast<double>(dy_d_m_s);
  return static_cast<T>(visit_component(friction_, [v](const auto& f) { return f.force_n(v); }) * inv_piston_area_);
}

template <std::floating_point T>
inline T BasicRobustNnBackstepping<T>::friction_pressure_rate(T dy_d_m_s, T ddy_d_m_s2) const noexcept {
  if (!c_.friction_compensation) return T(0);
  const double v = static_cast<double>(dy_d_m_s);
  return static_cast<T>(visit_component(friction_, [v](const auto& f) { return f.force_slope_n_s_m(v); }) *
                        static_cast<double>(ddy_d_m_s2) * inv_piston_area_);
}

template <std::floating_point T>
inline T BasicRobustNnBackstepping<T>::virtual_pressure_slope(T r_m_s) const noexcept {
  // d/dr of (18): k_r + ρ_r² (D − r dD/dr)/D², D = ρ_r |r|_ξ + ε_r, d|r|_ξ/dr = r/√(r² + ξ).
  // |r|_ξ = r²/(√(r² + ξ) + √ξ), as in virtual_pressure: no cancellation, one root.
  const T r2 = r_m_s * r_m_s;
  const T root = std::sqrt(r2 + g_.xi);
  const T den = g_.rho_r * r2 / (root + sqrt_xi_) + g_.eps_r;
  return g_.k_r + rho_r2_ * (den - g_.rho_r * r2 / root) / (den * den);
}

template <std::floating_point T>
template <class Relay>
inline void BasicRobustNnBackstepping<T>::evaluate_with_relay(const Measurement& m, const ReferenceSample& ref,
                                                              const StateVector& xc, StateVector& dxc,
                                                              ControlSignals& out, double accel_m_s2,
                                                              const Relay& relay) const noexcept {
  if (!is_finite(m) || !is_finite(ref) || !std::isfinite(xc[0])) {
    evaluate(m, ref, xc, dxc, out);  // u = 0, held
    return;
  }
  const T w_hat = xc[0];
  const Errors q = errors(m, ref, w_hat, dxc);
  const T r_dot = (static_cast<T>(ref.ddy_m_s2) - static_cast<T>(accel_m_s2)) + g_.k_e * q.e_dot;
  const ValveRoots th = valve_roots(static_cast<T>(m.p_L_pa));  // as in evaluate(): off the chain to u
  T p_Ld_rate = virtual_pressure_slope(q.r) * r_dot;
  if (c_.friction_compensation) {
    p_Ld_rate += friction_pressure_rate(static_cast<T>(ref.dy_m_s), static_cast<T>(ref.ddy_m_s2));
  }
  const T phi = relay(RelayPoint{q.z, p_Ld_rate, th.pos, th.neg, q.delta_hat});
  const T v = -g_.k_z * q.z + phi + q.delta_hat;    // (25) with φ for the relay term
  record(q, w_hat, v, th, out);
}

template <std::floating_point T>
inline typename BasicRobustNnBackstepping<T>::StateVector BasicRobustNnBackstepping<T>::project(
    const StateVector& xc) const noexcept {
  return {std::clamp(xc[0], -g_.weight_bound, g_.weight_bound)};
}

template <class V>
constexpr void RobustNnConfig::describe(V& v) {
  using C = RobustNnConfig;
  v.section(kSection);  // eqs. (11)-(27)
  v.flag("nn_enabled",
         "true: the NN compensator δ̂ = ŵ σ(z) of eq. (26) is on; false: the paper's \"without NN\" case.",
         &C::nn_enabled);
  v.number("k_e", "1/s", "> 0", "Gain k_e of r = ė + k_e e (eq. 12).", &C::k_e);
  v.number("k_r", "Pa·s/m", "> 0", "Gain k_r of the virtual pressure p_Ld (eq. 18).", &C::k_r);
  v.number("k_z", "m/√Pa", "> 0", "Gain k_z of the control law (eq. 25).", &C::k_z);
  v.number("gamma_w", "m/(√Pa·s)", "> 0", "Adaptation gain γ_w (eq. 27).", &C::gamma_w);
  v.number("k_w", "-", "> 0", "Leakage gain k_w of the weight update (eq. 27).", &C::k_w);
  v.number("rho_r", "Pa", "> 0", "Bound ρ_r on |f_r| (eqs. 15, 18).", &C::rho_r);
  v.number("rho_z", "m·√Pa", "> 0", "Bound ρ_z on |f_z| (eqs. 22, 25).", &C::rho_z);
  v.number("eps_r", "Pa·m/s", "> 0", "ε_r of the robust term (eq. 18).", &C::eps_r);
  v.number("eps_z", "m·Pa^1.5", "> 0", "ε_z of the robust term (eq. 25).", &C::eps_z);
  v.number("xi", "(m/s)²", "> 0",
           "ξ of |r|_ξ = √(r² + ξ) − √ξ (eq. 18); not given by the paper (docs/design.md §3).", &C::xi);
  v.number("sigma_input_scale_per_pa", "1/Pa", "> 0", "Input scale s of σ(z) = tanh(s·z) (eq. 26, docs/design.md §7).",
           &C::sigma_input_scale_per_pa);
  v.number("weight_bound", "m·√Pa", "> 0, or inf", "Projection bound w̄ on |ŵ|; inf (the paper's) turns the projection off.",
           &C::weight_bound);
  v.number("w_hat_initial", "m·√Pa", "finite, |ŵ(0)| <= weight_bound", "Initial NN weight ŵ(0) (docs/design.md §4).",
           &C::w_hat_initial);
  v.number("theta_floor_pa", "Pa", "> 0",
           "Floor on θ_z0's argument p_s − sgn(v)·p_L, keeps u finite (docs/design.md §2).", &C::theta_floor_pa);
  v.flag("friction_compensation",
         "Add the nominal plant's [friction] force at the desired velocity to eq. (18): p_Ld += F_f(ẏ_d)/A_p "
         "(not the paper's; off).",
         &C::friction_compensation);
  v.number_or_plant("supply_pressure_pa", "Pa", "> 0",
                    "Supply pressure the controller assumes; unset: plant.supply_pressure_pa.",
                    &C::supply_pressure_pa, &ActuatorParams::supply_pressure_pa);
  v.choice_or_plant("valve_law", "Valve law the controller's θ_z0 assumes; unset: valve.law.", {"signed", "unsigned"},
                    &C::valve_law, parse_valve_law, &ActuatorParams::valve_law);
}

}  // namespace ehs
