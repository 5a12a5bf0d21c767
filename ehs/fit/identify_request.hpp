#pragma once
/// \file identify's request: what a front-end asks of a fit besides the log, validated once,
/// here, so that `ehsctl identify` and ehsctl.identify() refuse the same arguments with the
/// same problem, each in its own spelling (ArgumentError: "--segment 0" / "segment_s=0").

#include <string>
#include <vector>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/validation.hpp"
#include "ehs/fit/fit_parameters.hpp"
#include "ehs/fit/identify.hpp"
#include "ehs/fit/measured_log.hpp"

namespace ehs::fit {

// kEstimateArgument (fit_parameters.hpp) and kColumnsArgument (measured_log.hpp) sit with
// the parsers that refuse them.
inline constexpr Argument kInputHoldArgument{"input_hold", "--input-hold"};
inline constexpr Argument kDerivativesArgument{"derivatives", "--derivatives"};
inline constexpr Argument kSegmentArgument{"segment_s", "--segment"};
inline constexpr Argument kSubstepArgument{"max_substep_s", "--substep"};
inline constexpr Argument kMaxIterationsArgument{"max_iterations", "--max-iterations"};
inline constexpr Argument kThreadsArgument{"threads", "--threads"};

/// The largest RK4 sub-step a request may bound the fit's simulation by [s].
inline constexpr double kMaxRequestSubstepS = 1e-2;

/// What a front-end gives identify, as the user wrote it.
struct IdentifyRequest {
  std::string estimate{kDefaultEstimateKeys};  ///< scenario keys, comma-separated
  std::string columns;                         ///< SIGNAL=NAME[:UNIT],... (LogColumns::apply); empty: t, u_sat, y, p_L, y_dot in SI
  std::string input_hold = "zoh";              ///< "zoh" or "linear"
  std::string derivatives = "automatic";       ///< "automatic" or "numeric"
  double segment_s = 1.0;                      ///< multiple-shooting segment length
  double max_substep_s = 0.0;                  ///< in [0, kMaxRequestSubstepS]; 0: automatic
  int max_iterations = 100;                    ///< per pass, at least 1
  int threads = 2;                             ///< at least 1
};

/// A request checked against its prior: what the fit estimates, how the log is read, and the
/// fit's options (without progress and cancel, which are the front-end's).
struct IdentifyPlan {
  std::vector<FitParameter> parameters;
  LogColumns columns;
  IdentifyOptions options;
};

/// Checks the request, then the prior (require_paper_plant), then the keys against the prior
/// and the column mapping, all before any log is read. A refused argument is an ArgumentError
/// naming it; a prior that is not the paper's plant a std::invalid_argument.
[[nodiscard]] IdentifyPlan plan_identify(const Scenario& prior, const IdentifyRequest& request);

/// Something a front-end says of a log and a plan before the fit, without refusing it.
struct IdentifyNote {
  bool warning = false;  ///< the fit may suffer from it (else it is only said)
  std::string text;
};

/// What both front-ends say before the fit: a segment that covers the whole log (a note: one
/// segment, single shooting), and a log that starts away from the prior's initial state when
/// that state is not estimated (a warning: the first segment starts from the prior's).
[[nodiscard]] std::vector<IdentifyNote> identify_notes(const MeasuredLog& log, const Scenario& prior,
                                                      const IdentifyPlan& plan);

}  // namespace ehs::fit
