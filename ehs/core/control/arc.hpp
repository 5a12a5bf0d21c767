#pragma once
/// \file Adaptive robust control (ARC) of a valve-controlled cylinder: Yao, Bu, Reedy and Chiu,
/// "Adaptive robust motion control of single-rod hydraulic actuators: theory and experiments",
/// IEEE/ASME Trans. Mechatronics 5(1), 2000, §III (the design by backstepping, the
/// discontinuous projection of Yao & Tomizuka 1997). A model-based compensation whose
/// parameters (the load mass, the viscous and the Coulomb friction, a lumped disturbance) are
/// adapted within known bounds, and a robust feedback that keeps the transient bounded
/// whatever the adaptation is doing.
///
/// The motion step (Yao eqs. 11-16), with z_1 = y − y_d:
///   ẋ_2eq = ẏ_d − k_1 z_1,  z_2 = ẏ − ẋ_2eq                             (the switching function)
///   m ÿ = F − b ẏ − F_c S_f(ẏ) + d,  F = A_p p_L,  S_f = tanh(ẏ/v_f)      (the model)
///   F_Ld = F_a + F_s,  F_a = θ̂_m ẍ_2eq + θ̂_b ẏ + θ̂_f S_f(ẏ) − θ̂_d,  F_s = −k_2 z_2
/// so that m ż_2 = z_3 − k_2 z_2 + θ̃ᵀφ with φ = [ẍ_2eq, ẏ, S_f(ẏ), −1], θ̃ = θ̂ − θ, z_3 = F − F_Ld;
///   θ̂̇ = Proj_θ̂(−Γ φ z_2)                                                (Yao eq. 9)
/// where Proj stops a component at its bound [θ_min, θ_max] when the rate would take it out.
///
/// The pressure step (Yao eqs. 17-22), on eq. (2) of the paper with the measured p_L (for two
/// chambers, p_L = p_A − (A_B/A_A) p_B is the force over A_A, the motion step's F):
///   ż_3 = A_p ṗ_L − Ḟ_Ld,  ṗ_L = (4β_e/V_t)(−A_p ẏ − C_tl p_L + Q_L)
///   Q_Ld = A_p ẏ + C_tl p_L + V_t/(4β_e A_p) (Ḟ_Ldc − k_3s z_3 − κ z_2),  κ = k_1 k_2
///   k_3s = k_3 + margin·|∂F_Ld/∂ẏ|/θ̂_m,  ∂F_Ld/∂ẏ = θ̂_b + θ̂_f S_f' − k_2 − θ̂_m k_1
/// with Ḟ_Ldc the part of Ḟ_Ld that can be computed: ÿ replaced by the model's estimate
/// (F − θ̂_b ẏ − θ̂_f S_f + θ̂_d)/θ̂_m and θ̂̇ by the adaptation law. V = ½ m z_2² + z_3²/(2κ)
/// + ½ θ̃ᵀΓ⁻¹θ̃ then decreases as −k_2 z_2² − (k_3/κ) z_3² where the model holds. The part of
/// Ḟ_Ld that cannot be computed, ∂F_Ld/∂ẏ (ÿ − ÿ̂) = ∂F_Ld/∂ẏ · θ̃ᵀφ/m, closes a loop through the
/// adaptation that a force loop slower than |∂F_Ld/∂ẏ|/m cannot hold (measured: on Table I's
/// plant, b = 2200 N·s/m, the disturbance estimate alone made k_3 = 150 /s diverge); the robust
/// gain k_3s, in the role of Yao's h_3 term (eq. 21), outruns it. The spool is the force rate
/// Ḟ_d = Ḟ_Ldc − k_3s z_3 − κ z_2 inverted through the valve:
///   lumped (eq. 2): u = Q_Ld √ρ / (C_d ω θ(Q_Ld, p_L)), θ = √(p_s − sgn p_L), floored, as
///     eq. (25) of the paper divides by θ_z0;
///   two chambers (the nominal plant's plant.model = "two_chamber"; Yao's P_1, P_2):
///     Ḟ = A_A ṗ_A − A_B ṗ_B = Ḟ_free + β_e k x_v (A_A R_A/V_A + A_B R_B/V_B), solved for x_v,
///     with V_A(y), V_B(y) at the measured y, R the metering edges' roots for the sign of x_v,
///     and the chamber pressures p_L splits into at rest (chamber_pressures_at_rest): the law
///     reads y, ẏ and p_L as every law here does, so this split is its one approximation.
///
/// Through the spool (arc.spool_step, on by default, where the nominal plant has valve dynamics):
/// the force rate asked for passes through the valve's lag, which a force loop faster than the
/// spool cannot ignore. The spool x_vd that gives Ḟ_d = Ḟ_Ldc − k_3s z̄_3 − κ z_2 goes through
/// [command_filter]'s filter and spool step (spool_step.hpp), and the force it then gets,
/// G x_c1 where it asked for G x_vd (Ḟ = Ḟ_free + G x_v), is taken out of the force error by
/// Farrell's compensating signal (eq. 11):
///   ξ̇ = −k_3s ξ + G (x_c1 − x_vd),   z̄_3 = z_3 − ξ.
///
/// States x_c = [θ̂_m, θ̂_b, θ̂_f, θ̂_d, x_c1, x_c2, x̂_v, ξ], θ̂ started at the nominal plant's m,
/// b, its Coulomb force (0 without friction) and −F_L. Own signals: F_a, F_s, z_3 [N], x_vd [m]
/// and ξ [N].

#include <array>
#include <cstddef>
#include <string_view>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/control/sampled_controller.hpp"
#include "ehs/core/control/spool_step.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/model/two_chamber.hpp"
#include "ehs/core/util/type_list.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

/// Defaults: the gains `ehsctl benchmark` tuned on its rig task (scenarios/benchmark/rig.toml,
/// the rig preset's plant started on its reference), rounded; docs/benchmark.md. k_2 = 1e4 N·s/m
/// is a stiff motion loop (k_2/m ≈ 3300 rad/s) that the spool step lets the force loop serve.
struct ArcConfig {
  static constexpr std::string_view kSection = "arc";
  double k1_per_s = 60.0;                 ///< k_1 [1/s], > 0
  double k2_n_s_m = 1e4;                  ///< k_2 [N·s/m], > 0
  double k3_per_s = 150.0;                ///< k_3 [1/s], > 0
  // The adaptation rates, in SI (θ̂ per φ·z_2 per second), ≥ 0. Each adaptation is an
  // integral action on z_2 whose loop, at about √(Γ_i φ_i²/m), must stay under the force
  // loop's k_3: Γ_f (φ of order 1) at 3e3 puts it near 30 rad/s on a 3 kg load, Γ_d at 30 (the
  // benchmark's) near 3 rad/s, and
  // Γ_m at 1e3 with ẍ_2eq of order 1 m/s² in a transient near 18 rad/s (at 1e5, 180 rad/s
  // outran k_3 = 150 /s and drove θ̂_m to its bound within milliseconds, measured).
  double gamma_mass = 1e3;                ///< Γ_m (φ_m = ẍ_2eq)
  double gamma_damping = 1e6;             ///< Γ_b (φ_b = ẏ)
  double gamma_coulomb = 3e3;             ///< Γ_f (φ_f = S_f(ẏ))
  double gamma_disturbance = 30.0;        ///< Γ_d (φ_d = −1)
  double mass_bound_scale = 3.0;          ///< θ_m within [m/s, m·s] of the nominal m, > 1
  double damping_bound_scale = 3.0;       ///< θ_b within [0, b·s + 1000 N·s/m], > 0
  double coulomb_max_n = 300.0;           ///< θ_f within [0, this] [N], > 0
  double disturbance_max_n = 1000.0;      ///< θ_d within −F_L ± this [N], > 0
  double friction_velocity_m_s = 1e-3;    ///< v_f of S_f = tanh(ẏ/v_f) [m/s], > 0
  double theta_floor_pa = 1.0;            ///< floor on θ's argument [Pa], > 0
  /// The force loop's robust gain: k_3 + margin·|∂F_Ld/∂ẏ|/θ̂_m, ≥ 0 (below 1 the estimates'
  /// errors can outrun the loop through the acceleration estimate).
  double robust_margin = 1.1;
  /// Carry the design through the nominal plant's spool (valve.dynamics) by [command_filter]'s
  /// filter and spool step (spool_step.hpp), with the compensated force error z̄_3 = z_3 − ξ
  /// (Farrell eq. 11) in the force loop. Without valve dynamics there is no step.
  bool spool_step = true;

  template <class V>
  static constexpr void describe(V& v);
  void validate(check::Problems& problems) const;
  void validate() const;
};

class Arc : public SampledController<Arc, 8> {
 public:
  // ---- the registry's entry (registry.hpp)
  static constexpr std::string_view kName = "arc";
  static constexpr std::string_view kDescription =
      "adaptive robust control: backstepping with discontinuous-projection adaptation of m, b, F_c and a lumped "
      "disturbance (Yao, Bu, Reedy, Chiu 2000)";
  using Configs = TypeList<ArcConfig, CommandFilterConfig>;
  static constexpr bool kUsesNominalPlant = true;
  static constexpr std::array<TuneRange, 6> kTuneRanges{{
      {"arc.k1_per_s", 3.0, 300.0},
      {"arc.k2_n_s_m", 10.0, 10000.0},
      {"arc.k3_per_s", 3.0, 1500.0},
      {"arc.gamma_disturbance", 30.0, 3e5},
      {"arc.robust_margin", 0.0, 3.0},
      {"command_filter.natural_frequency_rad_s", 20.0, 5000.0},
  }};
  /// θ̂: 1 kg, 100 N·s/m, 10 N, 10 N as the error control's scales; then the spool step's
  /// x_c1, x_c2, x̂_v (spool_step.hpp) and the compensating signal ξ.
  static constexpr std::array<StateInfo, 8> kStates{{{"theta_m", "kg", 1.0},
                                                     {"theta_b", "N·s/m", 100.0},
                                                     {"theta_f", "N", 10.0},
                                                     {"theta_d", "N", 10.0},
                                                     {"x_c1", "m", 1e-3},
                                                     {"x_c2", "m/s", 1.0},
                                                     {"x_v_hat", "m", 1e-3},
                                                     {"xi", "N", 10.0}}};
  static constexpr std::array<LawSignal, 5> kSignals{{
      {"arc_model_force", "N", "ARC model compensation F_a (Yao 14)"},
      {"arc_robust_force", "N", "ARC robust feedback F_s = -k_2 z_2 (Yao 14)"},
      {"arc_force_error", "N", "ARC force error z_3 = A_p p_L - F_Ld (Yao 17)"},
      {"arc_x_vd", "m", "ARC: the spool the force step asks for"},
      {"arc_xi", "N", "ARC: the compensating signal xi of the spool step (Farrell 11)"},
  }};
  template <class Setup>
  static Arc make(const Setup& setup) {
    return setup.template build<Arc>(setup.template config<ArcConfig>(), setup.template config<CommandFilterConfig>(),
                                     setup.nominal());
  }
  /// In sampled mode the spool step's filter is advanced by explicit Euler.
  template <class Setup>
  static void check_sample_time(const Setup& setup, double sample_time_s, check::Problems& problems) {
    if (setup.template config<ArcConfig>().spool_step) {
      setup.template config<CommandFilterConfig>().check_sample_time(sample_time_s, problems);
    }
  }

  /// Validates the configurations and `nominal` (throws std::invalid_argument).
  Arc(const ArcConfig& config, const CommandFilterConfig& filter, const ActuatorParams& nominal);
  /// The same law from a configuration and plant validated where they were made: no check, no
  /// throw (controller.hpp: Prevalidated).
  Arc(const ArcConfig& config, const CommandFilterConfig& filter, const ActuatorParams& nominal, Prevalidated) noexcept;
  /// With [command_filter]'s defaults.
  Arc(const ArcConfig& config, const ActuatorParams& nominal) : Arc(config, CommandFilterConfig{}, nominal) {}

  [[nodiscard]] const ArcConfig& config() const noexcept { return c_; }
  /// The bounds of θ̂ [m, b, F_c, d].
  [[nodiscard]] const std::array<double, 4>& theta_min() const noexcept { return lo_; }
  [[nodiscard]] const std::array<double, 4>& theta_max() const noexcept { return hi_; }

  /// Whether the law is carried through the nominal plant's spool (arc.spool_step and a
  /// nominal valve.dynamics).
  [[nodiscard]] bool steps_through_spool() const noexcept { return through_spool_; }

  /// θ̂(0): the nominal plant's m, b, F_c (0 without friction) and −F_L; the rest 0.
  [[nodiscard]] StateVector initial_state() const noexcept { return theta0_; }

  void evaluate(const Measurement& m, const ReferenceSample& ref, const StateVector& xc, StateVector& dxc,
                ControlSignals& out) const noexcept;
  /// θ̂ clamped to its bounds (the integrator may step a little past one).
  [[nodiscard]] StateVector project(const StateVector& xc) const noexcept;

 private:
  /// The spool that gives the force rate Ḟ_d through the valve: on eq. (2) (lumped), or on
  /// the two chambers' continuity equations (two_chamber.hpp) at the measured y and the chamber
  /// pressures p_L splits into at rest. Writes the valve root the division used and the force
  /// rate per metre of spool G (Ḟ = Ḟ_free + G x_v) [N/(s·m)].
  [[nodiscard]] double spool_for_force_rate(const Measurement& m, double force_rate_n_s, double& root,
                                            double& gain) const noexcept;

  ArcConfig c_;
  SpoolStep step_;
  bool through_spool_ = false;
  SpoolLimits spool_;
  ValveLaw law_ = ValveLaw::signed_load_pressure;
  double area_m2_ = 0.0;            // A_p
  double pressure_gain_ = 0.0;      // 4 β_e / V_t [Pa/m³]
  double leakage_ = 0.0;            // C_tl
  double flow_gain_ = 0.0;          // C_d ω / √ρ
  double supply_pressure_pa_ = 0.0;
  // The nominal plant's two-chamber cylinder, when it has one: its constants and volumes.
  bool two_chamber_ = false;
  TwoChamberCylinder<> cylinder_;
  StateVector theta0_{};
  std::array<double, 4> lo_{};
  std::array<double, 4> hi_{};
};

static_assert(ContinuousController<Arc>);

template <class V>
constexpr void ArcConfig::describe(V& v) {
  using C = ArcConfig;
  v.section(kSection);
  v.number("k1_per_s", "1/s", "> 0", "k_1 of the switching function z_2 = ż_1 + k_1 z_1 (Yao 11).", &C::k1_per_s);
  v.number("k2_n_s_m", "N·s/m", "> 0", "k_2 of the robust feedback F_s = −k_2 z_2 (Yao 14).", &C::k2_n_s_m);
  v.number("k3_per_s", "1/s", "> 0", "k_3: the force loop's rate, ż_3 = −k_3 z_3 − κ z_2 (Yao 20).", &C::k3_per_s);
  v.number("gamma_mass", "-", ">= 0", "Adaptation rate Γ_m of the mass estimate (SI units of θ̂_m per φ z_2).",
           &C::gamma_mass);
  v.number("gamma_damping", "-", ">= 0", "Adaptation rate Γ_b of the viscous damping estimate.", &C::gamma_damping);
  v.number("gamma_coulomb", "-", ">= 0", "Adaptation rate Γ_f of the Coulomb force estimate.", &C::gamma_coulomb);
  v.number("gamma_disturbance", "-", ">= 0", "Adaptation rate Γ_d of the lumped disturbance estimate.",
           &C::gamma_disturbance);
  v.number("mass_bound_scale", "-", "> 1", "θ̂_m stays within [m/s, m·s] of the nominal mass m.",
           &C::mass_bound_scale);
  v.number("damping_bound_scale", "-", "> 0", "θ̂_b stays within [0, s·b + 1000 N·s/m] of the nominal b.",
           &C::damping_bound_scale);
  v.number("coulomb_max_n", "N", "> 0", "θ̂_f (the Coulomb force) stays within [0, this].", &C::coulomb_max_n);
  v.number("disturbance_max_n", "N", "> 0", "θ̂_d (the lumped disturbance) stays within −F_L ± this.",
           &C::disturbance_max_n);
  v.number("friction_velocity_m_s", "m/s", "> 0", "v_f of the friction's shape S_f(ẏ) = tanh(ẏ/v_f).",
           &C::friction_velocity_m_s);
  v.number("theta_floor_pa", "Pa", "> 0", "Floor on the valve root's argument p_s − sgn(Q) p_L.", &C::theta_floor_pa);
  v.number("robust_margin", "-", ">= 0",
           "The force loop runs at k_3 + margin·|∂F_Ld/∂ẏ|/θ̂_m: the acceleration estimate carries the estimates' "
           "errors into the loop with that gain.",
           &C::robust_margin);
  v.flag("spool_step",
         "Carry the design through the nominal plant's spool (valve.dynamics) by [command_filter]'s filter and spool "
         "step, with the compensated force error z̄_3 = z_3 − ξ (Farrell eq. 11).",
         &C::spool_step);
}

}  // namespace ehs
