#pragma once
/// \file A linear model's poles and frequency response (ehs::freq, on Eigen): what
/// `ehsctl linearize` reports of analysis/linearize.hpp's models.

#include <complex>
#include <cstddef>
#include <vector>

#include "ehs/core/analysis/linearize.hpp"

namespace ehs::freq {

/// One eigenvalue λ of A with ω_n = |λ| and ζ = −Re λ / |λ| (NaN for λ = 0).
struct Pole {
  std::complex<double> value;
  double natural_frequency_rad_s = 0.0;
  double damping_ratio = 0.0;
};

/// The eigenvalues of A, sorted by |λ| (then by Im λ). A is first scaled by the states' scales
/// and balanced (Parlett-Reinsch, powers of 2: a diagonal similarity, so the eigenvalues do
/// not change), since the paper's loop spans ~20 decades in its entries.
[[nodiscard]] std::vector<Pole> poles(const LinearModel& m);

/// λ lies in the right half-plane beyond rounding: Re λ > max(1e-9 |λ|, 100 ε max|λ|), with
/// `largest_abs` = max|λ| of its matrix (the eigenvalues' rounding is relative to the largest,
/// and a loop's boundary layers put that at 1e13 /s: against 1e-9 of it a physical +1e4 /s
/// pole would pass for stable).
[[nodiscard]] bool is_unstable(const Pole& p, double largest_abs) noexcept;
/// How many of `ps` are unstable (is_unstable against their own largest |λ|).
[[nodiscard]] std::size_t unstable_count(const std::vector<Pole>& ps) noexcept;

/// G(jω) = Σ_j (jω)^{order_j} [C (jωI − A)⁻¹ B_j + D_j] of output `output` for each
/// frequency [Hz], each by an LU solve of the balanced (jωI − A), never an inverse.
[[nodiscard]] std::vector<std::complex<double>> frequency_response(const LinearModel& m,
                                                                   const std::vector<double>& f_hz,
                                                                   std::size_t output = 0);

/// The frequencies a Bode grid may span [Hz]: beyond them jω meets the plant's largest rates
/// (4β_e/V_t·C ~ 1e4 1/s, boundary layers ~ 1e13 1/s) at no digit, or overflows.
inline constexpr double kBodeMinHz = 1e-9;
inline constexpr double kBodeMaxHz = 1e15;
/// The most points a Bode grid holds.
inline constexpr std::size_t kBodeMaxPoints = 100'000;

/// The grid's arguments, as ehsctl.linearize() and `ehsctl linearize` spell them.
inline constexpr Argument kFMinArgument{"f_min_hz", "--f-min"};
inline constexpr Argument kFMaxArgument{"f_max_hz", "--f-max"};
inline constexpr Argument kPerDecadeArgument{"per_decade", "--per-decade"};

/// `per_decade` frequencies a decade from f_min to f_max [Hz], both included. Throws
/// ArgumentError unless kBodeMinHz ≤ f_min < f_max ≤ kBodeMaxHz, per_decade in [1, 1000] and
/// the grid within kBodeMaxPoints.
[[nodiscard]] std::vector<double> log_grid(double f_min_hz, double f_max_hz, std::size_t per_decade);

/// The first frequency where |G| falls 3 dB below |G| at the first frequency, linearly
/// interpolated in log f and dB; NaN when it never does.
[[nodiscard]] double bandwidth_hz(const std::vector<double>& f_hz, const std::vector<std::complex<double>>& g);

/// 20 log10 |g| and arg g in degrees, the phase unwrapped along the vector.
[[nodiscard]] std::vector<double> magnitude_db(const std::vector<std::complex<double>>& g);
[[nodiscard]] std::vector<double> phase_deg(const std::vector<std::complex<double>>& g);

}  // namespace ehs::freq
