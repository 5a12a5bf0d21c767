#pragma once
/// \file The paper's Section V study as a reference point: its reported numbers, and whether a
/// scenario is that study (so that tables show the paper's value only beside a comparable run).

#include <optional>

#include "ehs/core/sim/scenario.hpp"

namespace ehs::io {

/// The window of the paper's error table [s].
inline constexpr TimeWindow kPaperWindow{22.0, 23.0};
/// Max |e| over [22, 23] s reported by the paper [m]: with the NN term, and without it.
inline constexpr double kPaperWindowErrorProposedM = 2.27e-3;
inline constexpr double kPaperWindowErrorWithoutNnM = 2.83e-3;
/// The improvement the paper reports, (2.83 − 2.27)/2.83 [–].
inline constexpr double kPaperImprovement = 0.1978;

/// The paper's max |e| over [22, 23] s for this scenario's case (with or without NN), when its
/// plant, valve, controller gains and reference are the paper's; std::nullopt otherwise. The
/// simulation settings (mode, step, T_s) may differ: they are what a sensitivity study varies.
[[nodiscard]] std::optional<double> paper_window_error_m(const Scenario& scenario);

}  // namespace ehs::io
