#pragma once
/// \file Active disturbance rejection control (ADRC) with a linear extended state observer and
/// bandwidth parameterisation: Gao, "Scaling and bandwidth-parameterization based controller
/// tuning", Proc. American Control Conference 2003, eqs. (1)-(12); Han, "From PID to active
/// disturbance rejection control", IEEE Trans. Industrial Electronics 56(3), 2009. The law
/// practitioners put on hydraulic axes: it needs of the plant only its order n and its input
/// gain b0, and lumps everything else (the load, friction, the valve's and the chambers'
/// dynamics, the model's errors) into one total disturbance f that an observer estimates.
///
///   y⁽ⁿ⁾ = f + b0 ū                                                     (Gao 1)
///   ESO, ε = y − z_1:                                                  (Gao 6)
///     ż_i = z_{i+1} + β_i ε        (i < n)
///     ż_n = z_{n+1} + β_n ε + b0 ū
///     ż_{n+1} = β_{n+1} ε,        β_i = C(n+1, i) ω_o^i   (all poles at −ω_o)  (Gao 11)
///   u0 = Σ_{i=1..n} k_i (y_d⁽ⁱ⁻¹⁾ − z_i) + y_d⁽ⁿ⁾,  k_i = C(n, i−1) ω_c^{n−i+1}  (Gao 9-10)
///   v = (u0 − z_{n+1}) / b0                                            (Gao 8)
///
/// Two plant models, from eqs. (1)-(2) with p_L = 0 in the valve's root:
///   first_order (n = 1): the valve's flow moves the piston, A_p ẏ = Q: y' = f + b0 ū,
///     b0 = C_d ω √(p_s/ρ) / A_p [1/s] (the PID's inverse velocity feed-forward);
///   third_order (n = 3): the flow compresses the oil, the pressure accelerates the load:
///     y''' = f + b0 ū, b0 = (A_p/m)(4β_e/V_t) C_d ω √(p_s/ρ) [1/s³].
/// b0 is the nominal plant's times b0_scale (a smaller b0 is the usual robustness margin).
///
/// Flow linearisation (ehsctl's, optional): the valve's flow is C_d ω ū √((p_s − sgn(ū) p_L)/ρ),
/// so with the measured p_L the law commands u = v √p_s / θ, θ = √(max(p_s − sgn(v) p_L,
/// floor)), as the paper's eq. (25) divides by θ_z0; the observer is then fed the flow the
/// valve really gives, b0 ū θ(ū)/√p_s. Off, u = v and the observer sees b0 ū.
/// ū = sat(u) is the spool the valve gets, which the law knows (its limits): the observer
/// never winds up against the saturation.
///
/// States x_c = [z_1 … z_4]; the first-order model uses z_1 (ŷ) and z_2 (f̂), and leaves z_3,
/// z_4 at 0. Signals: e, u; r = ẏ_d − ẏ (the measured error rate); its own (kSignals) the
/// feedback, the disturbance compensation and the observer's error, each as spool.

#include <array>
#include <cstddef>
#include <string_view>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/control/sampled_controller.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/util/type_list.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

/// The plant model the observer assumes: its order n.
enum class AdrcModel {
  first_order,  ///< y' = f + b0 ū: the flow moves the piston
  third_order,  ///< y''' = f + b0 ū: eqs. (1)-(2)
};

[[nodiscard]] std::string_view to_string(AdrcModel m) noexcept;
/// "first_order" or "third_order"; throws std::invalid_argument naming both.
[[nodiscard]] AdrcModel parse_adrc_model(std::string_view name);

/// Defaults: the first-order model with ω_c = 50 rad/s, ω_o = 150 rad/s, chosen on the rig
/// preset (scenarios/rig_servo_valve.toml), whose 44 Hz spool (274 rad/s) bounds ω_o
/// (docs/comparison.md measures them).
struct AdrcConfig {
  static constexpr std::string_view kSection = "adrc";
  AdrcModel model = AdrcModel::first_order;
  double controller_bandwidth_rad_s = 50.0;  ///< ω_c [rad/s], > 0: the closed loop's poles
  double observer_bandwidth_rad_s = 150.0;   ///< ω_o [rad/s], > 0: the observer's poles
  double b0_scale = 1.0;                     ///< b0 / the nominal plant's, > 0
  bool flow_linearisation = true;            ///< divide by θ = √(p_s − sgn(v) p_L), as eq. (25)
  double theta_floor_pa = 1.0;               ///< floor on θ's argument [Pa], > 0

  template <class V>
  static constexpr void describe(V& v);
  void validate(check::Problems& problems) const;
  void validate() const;
};

class Adrc : public SampledController<Adrc, 4> {
 public:
  // ---- the registry's entry (registry.hpp)
  static constexpr std::string_view kName = "adrc";
  static constexpr std::string_view kDescription =
      "active disturbance rejection control: a linear extended state observer and bandwidth-parameterised "
      "feedback, first- or third-order plant model (Gao 2003)";
  using Configs = TypeList<AdrcConfig>;
  static constexpr bool kUsesNominalPlant = true;  ///< b0 and p_s
  /// What `ehsctl tune` searches without --gains: each gain over about two decades around
  /// its shipped value.
  static constexpr std::array<TuneRange, 3> kTuneRanges{{
      {"adrc.controller_bandwidth_rad_s", 5.0, 1000.0},
      {"adrc.observer_bandwidth_rad_s", 20.0, 5000.0},
      {"adrc.b0_scale", 0.1, 10.0},
  }};
  /// The observer's estimates: ŷ, then ẏ̂, ÿ̂ and f̂ (third order) or f̂ (first order).
  static constexpr std::array<StateInfo, 4> kStates{{{"z_1", "m", 0.01},
                                                     {"z_2", "m/s", 0.01},
                                                     {"z_3", "m/s^2", 1.0},
                                                     {"z_4", "m/s^3", 100.0}}};
  static constexpr std::array<LawSignal, 3> kSignals{{
      {"adrc_feedback", "m", "ADRC feedback u0/b0 (Gao 9), as spool"},
      {"adrc_disturbance", "m", "ADRC disturbance compensation -z_{n+1}/b0 (Gao 8), as spool"},
      {"adrc_observer_error", "m", "ADRC observer error y - z_1 (Gao 6)"},
  }};
  template <class Setup>
  static Adrc make(const Setup& setup) {
    return setup.template build<Adrc>(setup.template config<AdrcConfig>(), setup.nominal());
  }
  /// In sampled mode the observer is advanced by explicit Euler over each period T_s: it
  /// needs ω_o·T_s ≤ 1 (its poles then stay in [0, 1)).
  template <class Setup>
  static void check_sample_time(const Setup& setup, double sample_time_s, check::Problems& problems) {
    const AdrcConfig& c = setup.template config<AdrcConfig>();
    if (c.observer_bandwidth_rad_s * sample_time_s > 1.0) {
      problems.add("adrc.observer_bandwidth_rad_s", c.observer_bandwidth_rad_s,
                   "must be <= 1/simulation.sample_time_s = " + check::format_value(1.0 / sample_time_s) +
                       " in sampled mode (the observer is advanced by explicit Euler)");
    }
  }

  /// Validates `config` and `nominal` (throws std::invalid_argument).
  Adrc(const AdrcConfig& config, const ActuatorParams& nominal);
  /// The same law from a configuration and plant validated where they were made: no check, no
  /// throw (controller.hpp: Prevalidated).
  Adrc(const AdrcConfig& config, const ActuatorParams& nominal, Prevalidated) noexcept;

  [[nodiscard]] const AdrcConfig& config() const noexcept { return c_; }
  /// The plant's order n.
  [[nodiscard]] std::size_t order() const noexcept { return n_; }
  /// b0 [1/sⁿ]: the nominal plant's times b0_scale.
  [[nodiscard]] double b0() const noexcept { return b0_; }
  /// β_1 … β_{n+1} (Gao 11); the rest 0.
  [[nodiscard]] const std::array<double, 4>& observer_gains() const noexcept { return beta_; }
  /// k_1 … k_n (Gao 10); the rest 0.
  [[nodiscard]] const std::array<double, 3>& feedback_gains() const noexcept { return k_; }
  /// b0 for `model` of the plant `p` (scale 1), from eqs. (1)-(2) at p_L = 0.
  [[nodiscard]] static double nominal_b0(AdrcModel model, const ActuatorParams& p) noexcept;

  /// x_c = 0.
  [[nodiscard]] StateVector initial_state() const noexcept { return {}; }

  void evaluate(const Measurement& m, const ReferenceSample& ref, const StateVector& xc, StateVector& dxc,
                ControlSignals& out) const noexcept;
  [[nodiscard]] StateVector project(const StateVector& xc) const noexcept { return xc; }

 private:
  /// θ = √(max(p_s − sgn(s) p_L, floor)) [√Pa].
  [[nodiscard]] double theta(double s, double p_L_pa) const noexcept;

  AdrcConfig c_;
  SpoolLimits spool_;
  ValveLaw law_ = ValveLaw::signed_load_pressure;
  double supply_pressure_pa_ = 0.0;
  double sqrt_p_s_ = 0.0;
  std::size_t n_ = 3;
  double b0_ = 0.0;
  std::array<double, 4> beta_{};
  std::array<double, 3> k_{};
};

static_assert(ContinuousController<Adrc>);

template <class V>
constexpr void AdrcConfig::describe(V& v) {
  using C = AdrcConfig;
  v.section(kSection);
  v.choice("model",
           "The plant model of the observer: \"first_order\", y' = f + b0 u (the flow moves the piston), or "
           "\"third_order\", y''' = f + b0 u (eqs. (1)-(2)).",
           {"first_order", "third_order"}, &C::model, parse_adrc_model);
  v.number("controller_bandwidth_rad_s", "rad/s", "> 0", "Controller bandwidth ω_c: the closed loop's poles at −ω_c.",
           &C::controller_bandwidth_rad_s);
  v.number("observer_bandwidth_rad_s", "rad/s", "> 0; <= 1/sample_time_s in sampled mode",
           "Observer bandwidth ω_o: the extended state observer's poles at −ω_o.", &C::observer_bandwidth_rad_s);
  v.number("b0_scale", "-", "> 0", "b0 as a multiple of the nominal plant's input gain.", &C::b0_scale);
  v.flag("flow_linearisation",
         "Divide the command by θ = √(p_s − sgn(v) p_L)/√p_s with the measured p_L, as eq. (25) divides by θ_z0.",
         &C::flow_linearisation);
  v.number("theta_floor_pa", "Pa", "> 0", "Floor on θ's argument p_s − sgn(v) p_L.", &C::theta_floor_pa);
}

}  // namespace ehs
