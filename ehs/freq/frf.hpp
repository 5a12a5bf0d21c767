#pragma once
/// \file `ehsctl frf`: the closed loop's frequency response y_d → y and the plant's u_sat → y,
/// estimated (welch.hpp, H1 with coherence) from a run of a scenario whose reference is a
/// chirp or a multisine.
///
/// "The loop's" response is the plant's, u_sat → y: the spool the valve got against the
/// position, from the same closed-loop run. The run is noise-free, so y is a function of u_sat
/// alone and H1 is unbiased despite the feedback (with measurement noise it would not be).
/// L = y/e was not chosen: with the paper's law e is ~1e-6 of y_d (its bandwidth is ~1e5 Hz),
/// below the integrator's own error, so its estimate would be noise.

#include <cstddef>
#include <string>
#include <vector>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/sim/sim_result.hpp"
#include "ehs/freq/welch.hpp"

namespace ehs::freq {

/// The reference kinds frf accepts.
inline constexpr const char* kFrfReferences = "chirp, multisine";

/// The recorded signals at the output interval.
struct FrfSignals {
  double fs_hz = 0.0;
  std::vector<double> t_s, y_d_m, y_m, u_sat_m;
  SimResult sim;
};

/// Runs `scenario` as `ehsctl run` does and keeps t, y_d, y, u_sat at every output time from
/// t = skip_s on.
[[nodiscard]] FrfSignals record_frf_signals(const Scenario& scenario, double skip_s);

struct FrfOptions {
  std::size_t segments = 8;
  Window window = Window::hann;
  double min_coherence = 0.99;  ///< A bin counts (bandwidth, agreement) when γ² ≥ this
};

/// One estimate: H1 and γ² per bin, and which bins carry the excitation.
struct FrfEstimate {
  std::string name;  ///< "closed_loop" (y_d → y) or "plant" (u_sat → y)
  Spectra spectra;
  FrequencyResponseEstimate frf;
  std::vector<bool> valid;  ///< γ² ≥ min_coherence and P_xx ≥ 1e-4 max P_xx
};

struct FrfResult {
  FrfEstimate closed_loop, plant;
  double bandwidth_hz = 0.0;        ///< closed loop −3 dB below its first valid bin; NaN when not reached
  double highest_valid_hz = 0.0;    ///< the last valid closed-loop bin
  double lowest_valid_hz = 0.0;
};

/// Both estimates from the signals. Throws std::invalid_argument for too few samples per
/// segment (welch).
[[nodiscard]] FrfResult estimate_frf(const FrfSignals& s, const FrfOptions& o);

/// H at f [Hz], linearly interpolated (complex) between the two bins around it.
[[nodiscard]] std::complex<double> interpolate(const FrequencyResponseEstimate& e, double f_hz);

}  // namespace ehs::freq
