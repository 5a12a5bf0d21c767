#pragma once
/// \file Held-out validation of an identified plant (`ehsctl identify --validate`): the plant
/// is simulated, open loop, on the logged u_sat of a log it was not fitted to, from that log's
/// own first row, and each logged channel is scored as MATLAB's `compare` scores it:
///   fit = 100 · (1 − ‖x − x̂‖ / ‖x − mean(x)‖)  [%],
/// the normalised root-mean-square error as a percentage: 100 is a perfect prediction, 0 is no
/// better than the log's mean, and it is negative when worse than that. The initial state is
/// estimated from the log's start, as compare does by default.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "ehs/core/model/actuator.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "ehs/fit/measured_log.hpp"
#include "ehs/fit/plant_response.hpp"

namespace ehs::fit {

/// The held-out fit below which identify warns that the plant does not predict the other log.
inline constexpr double kPoorValidationPercent = 90.0;

/// The fewest rows of the window the held-out log's initial state is estimated on.
inline constexpr std::size_t kInitialStateRows = 100;

/// One channel of the held-out log and how the identified plant predicts it.
struct ChannelValidation {
  std::string name;             ///< "y", "p_L", "y_dot"
  std::string unit;
  std::size_t samples = 0;
  double fit_percent = 0.0;     ///< 100 (1 − ‖x − x̂‖/‖x − x̄‖)
  double rms_error = 0.0;       ///< RMS of x − x̂, in the unit
  double max_abs_error = 0.0;   ///< the largest |x − x̂|, in the unit
};

struct Validation {
  std::string log_file;
  std::size_t rows = 0;
  double duration_s = 0.0;
  State initial_state{};        ///< estimated (estimate_initial_state)
  std::vector<ChannelValidation> channels;  ///< empty when the simulation diverged
  PlantResponse simulated;      ///< the plant's response, row for row
  /// The first row where the simulation is not finite (the identified plant is unstable on
  /// this log, or the sub-step does not resolve it): nothing is scored, validation.csv is not
  /// written and both front-ends refuse the result (exit 3). Empty when it is finite throughout.
  std::optional<std::size_t> diverged_row;
  std::size_t diverged_line = 0;  ///< its line in the file
  double diverged_at_s = 0.0;     ///< its time [s]

  [[nodiscard]] bool diverged() const noexcept { return diverged_row.has_value(); }
  /// "the identified plant's simulation of the held-out log F is not finite from row N (t = … s) on"
  [[nodiscard]] std::string diverged_text() const;
};

/// 100 (1 − ‖measured − simulated‖ / ‖measured − mean(measured)‖). A measured channel that is
/// constant scores 100 when predicted exactly and −inf otherwise; the vectors have one size.
[[nodiscard]] double fit_percent(const std::vector<double>& measured, const std::vector<double>& simulated);

/// The held-out log's initial state, as MATLAB's compare estimates it: the (y, ẏ, p_L) from
/// which the plant best predicts the first tenth of the log (at least kInitialStateRows rows),
/// least squares on y and p_L (where logged), each in its spread over that window, started
/// from the first row (its y, its ẏ or the slope of y, its p_L or the scenario's). A start
/// from the first row alone misses ẏ (the slope of a few rows sees the acceleration), and the
/// integrating cylinder carries that error as an offset through the whole log.
[[nodiscard]] State estimate_initial_state(const MeasuredLog& log, const Scenario& identified, InputHold hold,
                                           double max_substep_s, const LogEffects& effects = {});

/// The plant of `identified` simulated on `log`'s u_sat from estimate_initial_state() (InputHold
/// and the sub-step bound as the fit used), each logged channel scored; or, when the simulation
/// is not finite, the row where it stops being so (Validation::diverged_row) and no scores.
/// `effects` (the fit's log.* estimates) apply to the held-out log as to the fitted one: the same
/// rig's drive and sensors.
[[nodiscard]] Validation validate(const MeasuredLog& log, const Scenario& identified, InputHold hold,
                                  double max_substep_s, const LogEffects& effects = {});

/// t, u_sat, then each logged channel measured and simulated: validation.csv.
[[nodiscard]] std::string validation_csv(const MeasuredLog& log, const Validation& v);

}  // namespace ehs::fit
