#pragma once
/// \file The paper's law carried through the spool by command-filtered backstepping (Farrell,
/// Polycarpou, Sharma & Dong, "Command filtered backstepping", IEEE Trans. Automatic Control
/// 54(6), 2009, eqs. (6), (11)-(13)): the paper's eqs. (11)-(27) give the spool position the
/// pressure stage asks for, x_vd = v/θ_z0; one more step makes the real spool follow it.
///
///   x_vd = v/θ_z0,  v = −k_z z − ρ_z² z̄/(ρ_z |z̄| + ε_z) + ŵ σ(z̄)      paper (25)-(26), z̄ below
///   the command filter (Farrell 6) turns x_vd into x_c1 and its rate x_c2, and the spool step
///   makes the law's model of the spool x̂_v follow x_c1 (spool_step.hpp, SpoolStep)
///   compensated error (Farrell 11-13): the pressure stage gets g k_q θ_z0 x_c1 where it asked
///   for g k_q v (ṗ_L of eq. 2, g = 4β_e/V_t, k_q = C_d ω/√ρ), so
///     dξ/dt = −k_ξ ξ + g k_q (θ_z0 x_c1 − v),   k_ξ = g k_q k_z,   z̄ = z − ξ,
///   and then dz̄/dt = −k_ξ z̄ + … as the paper's z obeys without a spool: the robust term, σ
///   and the adaptation (27) take z̄.
///   integral action (disturbance_observer.hpp): p_Ld = (18) + F_f(ẏ_d)/A_p + f̂_r and
///   v = (25) − f̂_z, f̂_r and f̂_z the observers' estimates of eq. (13)'s f_r (beyond the
///   friction feed-forward) and eq. (20)'s f_z (with the law's spool model x̂_v as x_v).
///
/// Its gains are the paper's law's ([controller]); the filter and the spool step are
/// [command_filter]'s, the observer [disturbance_observer]'s. States x_c = [ŵ, x_c1, x_c2, x̂_v,
/// ξ, q_r, q_z]. Signals: the paper's fields (z the uncompensated z) and its own: x_vd, x_c1,
/// x̂_v, ξ, f̂_r and f̂_z.

#include <array>
#include <string_view>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/control/disturbance_observer.hpp"
#include "ehs/core/control/robust_nn_backstepping.hpp"
#include "ehs/core/control/sampled_controller.hpp"
#include "ehs/core/control/spool_step.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/util/type_list.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

class CfBackstepping : public SampledController<CfBackstepping, 7> {
 public:
  // ---- the registry's entry (registry.hpp)
  static constexpr std::string_view kName = "cf_backstepping";
  static constexpr std::string_view kDescription =
      "the paper's law carried through the spool: command-filtered backstepping with compensated errors and the "
      "paper's NN compensator (Farrell et al. 2009), and a disturbance observer for integral action";
  using Configs = TypeList<RobustNnConfig, CommandFilterConfig, DisturbanceObserverConfig>;
  static constexpr bool kUsesNominalPlant = true;  ///< p_s, g k_q and the spool's lag
  /// What `ehsctl tune` searches without --gains: each gain over about two decades around
  /// its shipped value.
  static constexpr std::array<TuneRange, 7> kTuneRanges{{
      {"controller.k_e", 0.1, 100.0},
      {"controller.k_r", 8e5, 8e9},
      {"controller.k_z", 1.5e-6, 1.5e-2},
      {"controller.gamma_w", 1e-6, 1e-2},
      {"command_filter.natural_frequency_rad_s", 20.0, 5000.0},
      {"disturbance_observer.motion_bandwidth_rad_s", 1.0, 1000.0},
      {"disturbance_observer.pressure_bandwidth_rad_s", 3.0, 3000.0},
  }};
  static constexpr std::array<StateInfo, 7> kStates{{{"w_hat", "m·√Pa", 1.0},
                                                     {"x_c1", "m", 1e-3},
                                                     {"x_c2", "m/s", 1.0},
                                                     {"x_v_hat", "m", 1e-3},
                                                     {"xi", "Pa", 1e5},
                                                     {"dob_q_r", "Pa", 1e5},
                                                     {"dob_q_z", "m·√Pa", 1.0}}};
  static constexpr std::array<LawSignal, 6> kSignals{{
      {"cf_x_vd", "m", "command-filtered backstepping: the spool the pressure stage asks for, v/theta_z0"},
      {"cf_x_c", "m", "command-filtered backstepping: the filtered command x_c1 (Farrell 6)"},
      {"cf_x_v_hat", "m", "command-filtered backstepping: the law's model of the spool"},
      {"cf_xi", "Pa", "command-filtered backstepping: the compensating signal xi (Farrell 11)"},
      {"cf_f_r_hat", "Pa", "command-filtered backstepping: the disturbance observer's estimate of f_r (eq. 13)"},
      {"cf_f_z_hat", "m·√Pa", "command-filtered backstepping: the disturbance observer's estimate of f_z (eq. 20)"},
  }};
  template <class Setup>
  static CfBackstepping make(const Setup& setup) {
    return setup.template build<CfBackstepping>(setup.template config<RobustNnConfig>(),
                                                setup.template config<CommandFilterConfig>(),
                                                setup.template config<DisturbanceObserverConfig>(), setup.nominal());
  }
  /// In sampled mode the filter and the observer are advanced by explicit Euler: they need
  /// ω_f T_s ≤ 0.5 and L T_s ≤ 0.5.
  template <class Setup>
  static void check_sample_time(const Setup& setup, double sample_time_s, check::Problems& problems) {
    setup.template config<CommandFilterConfig>().check_sample_time(sample_time_s, problems);
    setup.template config<DisturbanceObserverConfig>().check_sample_time(sample_time_s, problems);
  }

  /// Validates the configurations and `nominal` (throws std::invalid_argument).
  CfBackstepping(const RobustNnConfig& paper, const CommandFilterConfig& filter,
                 const DisturbanceObserverConfig& observer, const ActuatorParams& nominal);
  /// The same law from a configuration and plant validated where they were made: no check, no
  /// throw (controller.hpp: Prevalidated).
  CfBackstepping(const RobustNnConfig& paper, const CommandFilterConfig& filter,
                 const DisturbanceObserverConfig& observer, const ActuatorParams& nominal, Prevalidated) noexcept;

  [[nodiscard]] const RobustNnBackstepping& paper_law() const noexcept { return paper_; }
  [[nodiscard]] const CommandFilterConfig& filter_config() const noexcept { return step_.config(); }
  [[nodiscard]] const PaperErrorObservers& observers() const noexcept { return dob_; }
  /// τ of the spool the law inverts [s] (0: a direct spool).
  [[nodiscard]] double spool_time_constant_s() const noexcept { return step_.spool_time_constant_s(); }
  /// g k_q = (4β_e/V_t) C_d ω/√ρ [Pa/(s·m·√Pa)].
  [[nodiscard]] double pressure_flow_gain() const noexcept { return g_kq_; }
  /// k_ξ = g k_q k_z [1/s].
  [[nodiscard]] double compensation_rate_per_s() const noexcept { return k_xi_; }

  [[nodiscard]] StateVector initial_state() const noexcept { return {paper_.config().w_hat_initial, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}; }

  void evaluate(const Measurement& m, const ReferenceSample& ref, const StateVector& xc, StateVector& dxc,
                ControlSignals& out) const noexcept;
  /// ŵ clamped into [−w̄, w̄], as the paper's law; the filter's, the spool's, ξ and the observers' as they are.
  [[nodiscard]] StateVector project(const StateVector& xc) const noexcept;

 private:
  RobustNnBackstepping paper_;
  SpoolStep step_;
  PaperErrorObservers dob_;
  double g_kq_ = 0.0;
  double k_xi_ = 0.0;
};

static_assert(ContinuousController<CfBackstepping>);

}  // namespace ehs
