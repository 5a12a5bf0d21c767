#pragma once
/// \file The stability margins of the loop broken at the spool command (analysis/linearize.hpp's
/// loop_u), L(s) = C(s)P(s) with the sign of negative feedback, so that the return difference
/// is 1 + L, S = 1/(1 + L) and T = L/(1 + L):
///  - gain margin: at each phase crossover (L(jω) on the negative real axis, Im L changing sign
///    with Re L < 0) −20 log10 |L|; the one nearest 0 dB is reported (MATLAB's `margin`);
///  - phase margin: at each gain crossover (|L| = 1) 180° + ∠L, wrapped to (−180°, 180°]; the
///    smallest in magnitude is reported;
///  - disk margin (symmetric, Seiler, Packard & Gahinet, "An Introduction to Disk Margins",
///    IEEE Control Systems 40(5), 2020, eq. 6): α = 2 / max_ω |S − T|, the loop tolerating
///    any simultaneous gain and phase change in the disk of that size: gains in
///    [(1 − α/2)/(1 + α/2), (1 + α/2)/(1 − α/2)] and phases within ±2 atan(α/2);
///  - the peaks M_S = max |S| and M_T = max |T| and where they are.
/// Each crossing is found on a grid of 100 points a decade and refined by bisection in log f
/// (60 halvings), each peak by a golden-section search around the grid's largest value, all
/// on exact evaluations of L(jω). Stability is read from the eigenvalues: those of the open
/// loop's A with Re λ > 0 (Nyquist's P) and of the closed loop's A + B C.

#include <complex>
#include <cstddef>
#include <string>
#include <vector>

#include "ehs/core/analysis/linearize.hpp"

namespace ehs::freq {

struct LoopMargins {
  double gain_margin_db = 0.0;          ///< +inf: no phase crossover in the band
  double gain_margin_f_hz = 0.0;        ///< NaN without one
  double phase_margin_deg = 0.0;        ///< +inf: no gain crossover in the band
  double phase_margin_f_hz = 0.0;       ///< the crossover frequency; NaN without one
  double disk_alpha = 0.0;              ///< α of the symmetric disk margin; 0 for an unstable closed loop
  double disk_gain_low_db = 0.0;        ///< the disk's gain range [dB] (−inf/+inf for α ≥ 2)
  double disk_gain_high_db = 0.0;
  double disk_phase_deg = 0.0;          ///< ±2 atan(α/2) [deg]
  double disk_f_hz = 0.0;               ///< where |S − T| peaks
  double peak_sensitivity = 0.0;        ///< M_S
  double peak_sensitivity_f_hz = 0.0;
  double peak_complementary = 0.0;      ///< M_T
  double peak_complementary_f_hz = 0.0;
  std::vector<double> gain_crossovers_hz;   ///< every |L| = 1 in the band
  std::vector<double> phase_crossovers_hz;  ///< every crossing of the negative real axis
  std::size_t open_loop_unstable_poles = 0;  ///< of A (Re λ > 1e-9 |λ|max)
  std::size_t closed_loop_unstable_poles = 0;  ///< of A + B C
  bool closed_loop_stable = false;
  std::vector<std::string> notes;  ///< what the numbers mean at this point (artefacts, instability)
};

/// L(jω) = −[C (jωI − A)⁻¹ B + D] of the broken loop at each frequency [Hz].
[[nodiscard]] std::vector<std::complex<double>> loop_response(const LinearModel& loop, const std::vector<double>& f_hz);

/// The margins of `loop` (Linearization::loop_u) over [f_min_hz, f_max_hz]. `plant_fastest_rad_s`
/// is the plant's fastest physical mode (|λ|max of the plant's poles): a crossover far beyond it
/// is a boundary layer's gain, not the physics, and a note says so. `sample_time_s` > 0 adds a
/// note on the phase the zero-order hold's half-period delay takes at the crossover.
[[nodiscard]] LoopMargins loop_margins(const LinearModel& loop, double f_min_hz, double f_max_hz,
                                       double plant_fastest_rad_s, double sample_time_s = 0.0);

}  // namespace ehs::freq
