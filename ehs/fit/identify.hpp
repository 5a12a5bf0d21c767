#pragma once
/// \file Identification of the plant of eqs. (1)-(2) from a measured log, by output-error
/// least squares: the model is driven by the logged u_sat and simulated by the plant's own
/// law (plant_response.hpp), and its y (and p_L, where logged) are compared with the log's,
/// each weighted by its noise level, estimated from the data.
///
/// Method (docs/identification.md):
///  - multiple shooting: the log is cut into segments of about `segment_s`, each simulated
///    from its own initial state (y, ẏ, p_L), extra unknowns tied to the previous segment's
///    end by continuity residuals weighted a thousand times the data's, so that a long log
///    and a poor start do not diverge; the first segment starts from the prior's initial
///    state unless initial_state.* keys are estimated;
///  - Ceres' Levenberg-Marquardt, positive parameters as logarithms within a factor
///    kLogSearchFactor of the prior, the others within the schema's range;
///  - the noise levels: first from third differences of the log (a robust high-pass
///    estimate), then from the residuals at the optimum, and the fit repeated with them;
///  - the covariance σ²(JᵀJ)⁻¹ at the optimum, with the segments' states eliminated (a Schur
///    complement), in the physical parameters by the delta method; a direction along which
///    the data do not change the fit is named instead of being inverted. Each standard error
///    adds (in quadrature) the estimate's shift from the simulation's own discretisation
///    error, so that a noise-free log's interval is not narrower than what the fit resolves.

#include <atomic>
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/fit/fit_parameters.hpp"
#include "ehs/fit/measured_log.hpp"
#include "ehs/fit/plant_response.hpp"

namespace ehs::fit {

/// How the Jacobian of the residuals is computed.
enum class Derivatives {
  automatic,  ///< dual numbers (Ceres' Jet) carried through the plant's integration
  numeric,    ///< central differences of the integration in double
};

/// One iteration of the solver, for a progress line.
struct IterationReport {
  int pass = 0;           ///< the noise-level pass (1, 2, ...)
  int iteration = 0;
  double cost = 0.0;      ///< ½ Σ r²
  double step_norm = 0.0; ///< |Δz| in the search coordinates
};

struct IdentifyOptions {
  InputHold hold = InputHold::zero_order;
  Derivatives derivatives = Derivatives::automatic;
  double segment_s = 1.0;                        ///< multiple-shooting segment length [s]
  /// RK4 sub-step bound [s]; 0: resolving_substep() of the prior (plant_response.hpp).
  double max_substep_s = 0.0;
  int max_iterations = 100;                      ///< per pass
  /// The log's first rows not compared with the plant (a start the model cannot follow).
  std::size_t skip_first_rows = 0;
  int threads = 2;
  std::function<void(const IterationReport&)> progress;  ///< none: silent
  /// When set and it becomes true, the solver stops at its next iteration and identify()
  /// throws FitCancelled (Ctrl-C in Python).
  const std::atomic<bool>* cancel = nullptr;
};

/// identify() stopped because IdentifyOptions::cancel was set.
class FitCancelled : public std::runtime_error {
 public:
  FitCancelled() : std::runtime_error("the fit was cancelled") {}
};

/// One estimated key at the optimum.
struct ParameterEstimate {
  FitParameter parameter;
  double value = 0.0;
  double std_error = 0.0;  ///< in the physical unit (delta method); inf when not identifiable
  /// The part of std_error that is the simulation's, not the noise's: the shift of the
  /// estimate when the sub-step is halved, doubled (it dominates only a noise-free log).
  double numerical_error = 0.0;
  double lower95 = 0.0;    ///< 95 % interval (in the search coordinate, mapped back: asymmetric for a log)
  double upper95 = 0.0;
  bool identifiable = true;
};

/// A measured signal and how the model fits it.
struct ChannelFit {
  std::string name;                 ///< "y", "p_L"
  std::string unit;
  std::size_t samples = 0;
  double noise_sigma = 0.0;         ///< estimated at the optimum (the weight used)
  /// The noise level measured in the log before the fit, independent of the model: the
  /// high-pass estimate (third differences), at least the resolution of the values (the
  /// smallest step between two rows, /√12). The residual is judged against it.
  double measured_noise = 0.0;
  double rms_residual = 0.0;
  double lag1_autocorrelation = 0.0;
};

/// How a fit ended:
///  - converged: the solver converged, and the model explains the log;
///  - not_converged: the solver stopped short (iterations, a failed evaluation);
///  - unexplained: the solver converged, but the identified model does not explain the log:
///    a channel's residual is well above the noise measured in the log before the fit (the
///    high-pass estimate, kExplainedFactor times), no estimate is identifiable, or an estimate
///    sits on a bound of its search. IdentifyResult::message says which.
enum class FitStatus { converged, not_converged, unexplained };

/// A channel is explained when its residual RMS is within this factor of the noise level
/// measured in the log before the fit (white noise: 1).
inline constexpr double kExplainedFactor = 3.0;

/// The most RK4 sub-steps one pass over the log may take (an evaluation of the residuals).
inline constexpr double kMaxFitSubsteps = 2e7;

/// The most unknowns one segment's residuals depend on (the estimated plant numbers and the
/// segment's initial state) for which the derivatives are carried as dual numbers: 12 rig
/// numbers and 6 states, with room; beyond it they are central differences. (Each width is
/// the integration compiled once more for both models.)
inline constexpr int kMaxFitUnknowns = 24;

struct IdentifyResult {
  FitStatus status = FitStatus::not_converged;
  std::string message;              ///< the solver's termination
  std::vector<ParameterEstimate> estimates;
  std::vector<std::vector<double>> correlation;
  std::vector<std::string> warnings;
  std::vector<ChannelFit> channels;
  /// The factor (1 + ρ)/(1 − ρ) of the residuals' lag-1 autocorrelation ρ ≥ 0 applied to the
  /// covariance: 1 for white noise, larger when the residuals are model error, not noise.
  double covariance_inflation = 1.0;
  int iterations = 0;
  int passes = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  std::size_t segments = 0;
  /// The fit's free unknowns: the estimates and every searched state of the segments (what
  /// model selection counts, model_selection.hpp).
  std::size_t unknowns = 0;
  double substep_s = 0.0;           ///< the largest sub-step used
  Scenario identified;              ///< the prior with the estimates
  LogEffects log_effects;           ///< the log.* estimates (the rest 0): not the plant's
  /// the identified plant's response to the log, from its initial state, as the log sees it
  /// (log_effects applied)
  PlantResponse simulated;
};

/// Identifies `parameters` of `prior`'s plant from `log`. Throws std::invalid_argument for
/// settings that cannot be used (no plant parameter, a segment shorter than two rows, a spool
/// with dynamics and no command logged, more than kMaxFitSubsteps sub-steps a pass), and
/// LogError for a log the plant cannot have made (check_log_against_plant).
///
/// The model is the prior's whole plant (rig_model.hpp): its spool, cylinder, friction and end
/// stops, the paper's eqs. (1)-(2) when each is the paper's. A spool with dynamics is driven by
/// the logged command (u_sat, or sat(u)) and a logged x_v is compared with its state; with two
/// chambers, logged p_A and p_B are compared with theirs (else a logged p_L with p_A − α p_B).
[[nodiscard]] IdentifyResult identify(const MeasuredLog& log, const Scenario& prior,
                                      const std::vector<FitParameter>& parameters,
                                      const IdentifyOptions& options = {});

/// The residuals of the multiple-shooting problem and their Jacobian at a point of the
/// search coordinates, for tests: the plant parameters, then each segment's initial state
/// (scaled by RigActuator::kStates): y, ẏ and the states the plant's components have (the
/// lumped cylinder's p_L; p_A and p_B; x_v, ẋ_v), the same places in every segment.
struct ShootingJacobian {
  std::vector<double> point;        ///< the search coordinates evaluated at
  std::vector<double> residuals;
  std::vector<std::vector<double>> jacobian;  ///< [residual][coordinate]
};
[[nodiscard]] ShootingJacobian shooting_jacobian(const MeasuredLog& log, const Scenario& prior,
                                                 const std::vector<FitParameter>& parameters,
                                                 const IdentifyOptions& options,
                                                 const std::vector<double>* point = nullptr);

/// The logged channels identify compares with `plant`'s response, in its order: y; p_A and p_B
/// where the plant has two chambers and the log both, else p_L where the log has it; x_v where
/// the spool has dynamics and the log has x_v.
[[nodiscard]] std::vector<std::string> compared_channels(const ActuatorParams& plant, const MeasuredLog& log);

[[nodiscard]] std::string_view to_string(FitStatus status) noexcept;

}  // namespace ehs::fit
