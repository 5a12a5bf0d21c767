#pragma once
/// \file Saturation-aware backstepping: the backstepping law of backstepping.hpp with an
/// auxiliary system driven by the saturation excess, in the manner of Chen, Ge & Ren,
/// "Robust tracking control of uncertain MIMO nonlinear systems with input saturation",
/// Automatica 47(3), 2011.
///
/// With b_u = K_h g the nominal gain from spool to ṗ_L and Δu = sat(u) − u, the auxiliary
/// state λ [Pa] follows what the saturation withholds from the pressure loop:
///   λ̇ = −c_λ λ + b_u Δu − [|λ| ≥ μ] (|z̄₃ b_u Δu| + ½ (b_u Δu)²/c_λ) λ/λ²
/// and the last stage acts on the compensated error z̄₃ = z₃ − λ:
///   g u = (α̇₂ − c₃ z̄₃ − (A_p/m) z₂ − c_λ λ)/K_h + A_p ẏ + C_tl p_L.
/// Then ż̄₃ = −c₃ z̄₃ − (A_p/m) z₂ whether or not the spool saturates (nominal plant), so the
/// pressure loop does not wind up on a demand the valve cannot meet; λ decays back to 0 once
/// the spool leaves its limit. The bracketed term is Chen, Ge & Ren's: it keeps λ bounded
/// when Δu persists. Three choices are ours and named here:
///   - their law is λ̇ = 0 inside |λ| < μ, which, from λ(0) = 0, never starts; the linear
///     part −c_λ λ + b_u Δu is kept everywhere and only their extra term is switched at μ;
///   - their ½ΔuᵀΔu carries no unit; here it is weighted by 1/c_λ, which makes it Pa/s;
///   - the term is off by default (μ = inf). On this plant b_u Δu reaches 1e8 Pa/s, the term
///     then exceeds 1e11 Pa/s at |λ| = μ and flips λ across ±μ at every step: on the paper
///     scenario with μ = 1e3 Pa, 10133 saturation entries and max |e| = 118 mm. λ stays
///     bounded without it, since λ̇ = −c_λ λ + b_u Δu is a stable filter of a bounded input.
/// Signals: as backstepping.hpp, with z = z̄₃. λ is the law's state (kStates), not a signal:
/// w_hat, the NN weight of the paper's law, stays 0.

#include <limits>
#include <string_view>

#include "ehs/core/control/backstepping.hpp"

namespace ehs {

struct AuxBacksteppingConfig {
  static constexpr std::string_view kSection = "aux_backstepping";
  double c_lambda_per_s = 50.0;  ///< c_λ [1/s], > 0.
  /// μ, where the boundedness term starts [Pa], > 0; inf (the default) turns it off.
  double mu_pa = std::numeric_limits<double>::infinity();

  /// The scenario keys, parameters.hpp.
  template <class V>
  static constexpr void describe(V& v) {
    using C = AuxBacksteppingConfig;
    v.section(kSection);
    v.number("c_lambda_per_s", "1/s", "> 0", "Decay rate c_λ of the auxiliary state λ.", &C::c_lambda_per_s);
    v.number("mu_pa", "Pa", "> 0, or inf",
             "|λ| from which Chen, Ge & Ren's boundedness term acts; inf (the default) turns it off.", &C::mu_pa);
  }
  void validate(check::Problems& problems) const;
  void validate() const;
};

class AuxBackstepping : public SampledController<AuxBackstepping, 1> {
 public:
  // ---- the registry's entry (registry.hpp)
  static constexpr std::string_view kName = "aux_backstepping";
  static constexpr std::string_view kDescription =
      "backstepping with an auxiliary system driven by the saturation excess (Chen, Ge & Ren 2011)";
  /// The stage gains are [backstepping]'s, shared with plain backstepping.
  using Configs = TypeList<BacksteppingConfig, AuxBacksteppingConfig>;
  static constexpr bool kUsesNominalPlant = true;
  /// What `ehsctl tune` searches without --gains: each gain over about two decades around
  /// its shipped value.
  static constexpr std::array<TuneRange, 4> kTuneRanges{{
      {"backstepping.c1_per_s", 1.0, 500.0},
      {"backstepping.c2_per_s", 10.0, 5000.0},
      {"backstepping.c3_per_s", 100.0, 50000.0},
      {"aux_backstepping.c_lambda_per_s", 1.0, 1000.0},
  }};
  /// λ, a pressure that reaches about 1.6e5 Pa on the paper run: scaled as p_L.
  static constexpr std::array<StateInfo, 1> kStates{{{"lambda", "Pa", 1e5}}};
  template <class Setup>
  static AuxBackstepping make(const Setup& setup) {
    return setup.template build<AuxBackstepping>(setup.template config<BacksteppingConfig>(),
                                                 setup.template config<AuxBacksteppingConfig>(), setup.nominal());
  }

  /// The stage gains c₁…c₃ are `stages`' (shared with plain backstepping, so the two differ
  /// only by the auxiliary system); `spool` is the valve's limits.
  AuxBackstepping(const BacksteppingConfig& stages, const AuxBacksteppingConfig& aux,
                  const ActuatorParams& nominal);
  /// The same law from a configuration and plant validated where they were made: no check, no
  /// throw (controller.hpp: Prevalidated).
  AuxBackstepping(const BacksteppingConfig& stages, const AuxBacksteppingConfig& aux, const ActuatorParams& nominal,
                  Prevalidated) noexcept;

  [[nodiscard]] const BacksteppingModel& model() const noexcept { return model_; }
  [[nodiscard]] const AuxBacksteppingConfig& config() const noexcept { return c_; }
  [[nodiscard]] StateVector initial_state() const noexcept { return {0.0}; }

  /// λ̇ for the state λ, compensated error z̄₃ and input shortfall b_u Δu [Pa/s].
  [[nodiscard]] double lambda_rate(double lambda_pa, double z3_bar_pa, double shortfall_pa_s) const noexcept;

  void evaluate(const Measurement& m, const ReferenceSample& ref, const StateVector& xc,
                StateVector& dxc, ControlSignals& out) const noexcept;
  [[nodiscard]] StateVector project(const StateVector& xc) const noexcept { return xc; }

 private:
  BacksteppingModel model_;
  AuxBacksteppingConfig c_;
};

static_assert(ContinuousController<AuxBackstepping>);

}  // namespace ehs
