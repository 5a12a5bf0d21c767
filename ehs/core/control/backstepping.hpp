#pragma once
/// \file Model-based backstepping for the third-order model with nominal parameters, in the
/// manner of Kaddissi, Kenné & Saad, "Identification and real-time control of an
/// electrohydraulic servo system based on nonlinear backstepping", IEEE/ASME Trans.
/// Mechatronics 12(1), 2007. No robust or adaptive term: the model is taken as exact, and the
/// spool saturation is not seen.
///
/// With x = [y, ẏ, p_L], the nominal m, b, k, F_L, A_p, β_e, V_t, C_tl, C_d ω, ρ, p_s, and
/// a(x) = (A_p p_L − b ẏ − k y − F_L)/m the model's ÿ (eq. 1):
///   z₁ = y − y_d,                    α₁ = ẏ_d − c₁ z₁
///   z₂ = ẏ − α₁,                     α₂ = (m/A_p)(α̇₁ − c₂ z₂ − z₁) + (b ẏ + k y + F_L)/A_p
///   z₃ = p_L − α₂
///   g u = (α̇₂ − c₃ z₃ − (A_p/m) z₂)/K_h + A_p ẏ + C_tl p_L,   K_h = 4β_e/V_t
/// with g = C_d ω √((p_s − sgn(u) p_L)/ρ) the valve gain of eq. (2) (sgn(u) = sgn of the
/// right-hand side, as docs/design.md §2 does for θ_z0, and the root's argument floored). Then
/// V = ½(z₁² + z₂² + z₃²) has V̇ = −c₁z₁² − c₂z₂² − c₃z₃² for the nominal plant without
/// saturation. The derivatives are analytic:
///   α̇₁ = ÿ_d − c₁ ż₁,  ż₁ = ẏ − ẏ_d,  α̈₁ = y_d⁽³⁾ − c₁ (a − ÿ_d),  ż₂ = a − α̇₁
///   α̇₂ = (m/A_p)(α̈₁ − c₂ ż₂ − ż₁) + (b a + k ẏ)/A_p
/// Signals: e = −z₁, r = −z₂ (= ė + c₁ e, the paper's r with k_e = c₁), p_Ld = α₂, z = z₃,
/// θ_z0 = √ of the valve-gain root.

#include <string_view>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/control/sampled_controller.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/util/type_list.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

/// Gains c₁, c₂, c₃, tuned on the paper scenario (docs/comparison.md says how).
struct BacksteppingConfig {
  static constexpr std::string_view kSection = "backstepping";
  double c1_per_s = 20.0;     ///< c₁ [1/s], > 0.
  double c2_per_s = 200.0;    ///< c₂ [1/s], > 0.
  double c3_per_s = 2000.0;   ///< c₃ [1/s], > 0.
  double theta_floor_pa = 1.0;  ///< Floor on p_s − sgn(u) p_L in the valve gain [Pa], > 0.

  /// The scenario keys, parameters.hpp.
  template <class V>
  static constexpr void describe(V& v);
  void validate(check::Problems& problems) const;
  void validate() const;
};

/// The backstepping stages at one instant, shared by the saturation-aware variant.
struct BacksteppingStages {
  double z1_m = 0.0;       ///< y − y_d
  double z2_m_s = 0.0;     ///< ẏ − α₁
  double alpha2_pa = 0.0;  ///< α₂, the pressure the position loop asks for
  double z3_pa = 0.0;      ///< p_L − α₂
  double dalpha2_pa_s = 0.0;  ///< α̇₂
};

/// The nominal model the design uses, from the scenario's plant (not the true plant of a
/// Monte Carlo run).
class BacksteppingModel {
 public:
  /// Validates `config` and `nominal` (throws std::invalid_argument).
  BacksteppingModel(const BacksteppingConfig& config, const ActuatorParams& nominal);
  /// Without the checks (controller.hpp: Prevalidated).
  BacksteppingModel(const BacksteppingConfig& config, const ActuatorParams& nominal, Prevalidated) noexcept;

  [[nodiscard]] const BacksteppingConfig& config() const noexcept { return c_; }
  [[nodiscard]] const ActuatorParams& nominal() const noexcept { return p_; }

  /// z₁, z₂, α₂, z₃ and α̇₂ (the header's equations).
  [[nodiscard]] BacksteppingStages stages(const Measurement& m, const ReferenceSample& ref) const noexcept;
  /// The spool u that gives the valve flow q (= g u) at p_L [m], and the root √(…) used.
  [[nodiscard]] double spool_for_flow(double q_m3_s, double p_L_pa, double& root_sqrt_pa) const noexcept;
  /// The flow g u the law asks for when the pressure error it acts on is z₃ − λ (λ = 0: plain
  /// backstepping), plus the term w added to α̇₂ − c₃(z₃ − λ) − (A_p/m) z₂ [m³/s].
  [[nodiscard]] double demanded_flow(const Measurement& m, const BacksteppingStages& st, double lambda_pa,
                                     double extra_pa_s) const noexcept;
  /// K_h = 4β_e/V_t [Pa/m³].
  [[nodiscard]] double pressure_gain() const noexcept { return k_h_; }
  /// g/u: the valve's flow per metre of spool at p_L for a spool of sign s [m²/s].
  [[nodiscard]] double valve_gain(double p_L_pa, double spool_sign) const noexcept {
    return valve_.gain(p_L_pa, spool_sign, c_.theta_floor_pa);
  }

 private:
  BacksteppingConfig c_;
  ActuatorParams p_;
  ValveModel valve_;  // the nominal plant's
  double k_h_;
};

class Backstepping : public SampledController<Backstepping, 0> {
 public:
  // ---- the registry's entry (registry.hpp)
  static constexpr std::string_view kName = "backstepping";
  static constexpr std::string_view kDescription =
      "model-based backstepping with nominal parameters, saturation not seen (Kaddissi, Kenne & Saad 2007)";
  using Configs = TypeList<BacksteppingConfig>;
  static constexpr bool kUsesNominalPlant = true;
  /// What `ehsctl tune` searches without --gains: each gain over about two decades around
  /// its shipped value.
  static constexpr std::array<TuneRange, 3> kTuneRanges{{
      {"backstepping.c1_per_s", 1.0, 500.0},
      {"backstepping.c2_per_s", 10.0, 5000.0},
      {"backstepping.c3_per_s", 100.0, 50000.0},
  }};
  static constexpr std::array<StateInfo, 0> kStates{};
  template <class Setup>
  static Backstepping make(const Setup& setup) {
    return setup.template build<Backstepping>(setup.template config<BacksteppingConfig>(), setup.nominal());
  }

  /// Validates `config` and `nominal` (throws std::invalid_argument).
  Backstepping(const BacksteppingConfig& config, const ActuatorParams& nominal);
  /// The same law from a configuration and plant validated where they were made: no check, no
  /// throw (controller.hpp: Prevalidated).
  Backstepping(const BacksteppingConfig& config, const ActuatorParams& nominal, Prevalidated) noexcept;

  [[nodiscard]] const BacksteppingModel& model() const noexcept { return model_; }
  [[nodiscard]] StateVector initial_state() const noexcept { return {}; }
  void evaluate(const Measurement& m, const ReferenceSample& ref, const StateVector& xc,
                StateVector& dxc, ControlSignals& out) const noexcept;
  [[nodiscard]] StateVector project(const StateVector& xc) const noexcept { return xc; }

 private:
  BacksteppingModel model_;
};

static_assert(ContinuousController<Backstepping>);

template <class V>
constexpr void BacksteppingConfig::describe(V& v) {
  using C = BacksteppingConfig;
  v.section(kSection);  // also aux_backstepping's stages
  v.number("c1_per_s", "1/s", "> 0", "Position-stage gain c1.", &C::c1_per_s);
  v.number("c2_per_s", "1/s", "> 0", "Velocity-stage gain c2.", &C::c2_per_s);
  v.number("c3_per_s", "1/s", "> 0", "Pressure-stage gain c3.", &C::c3_per_s);
  v.number("theta_floor_pa", "Pa", "> 0", "Floor on p_s − sgn(u)·p_L in the valve gain, keeps u finite.",
           &C::theta_floor_pa);
}

}  // namespace ehs
