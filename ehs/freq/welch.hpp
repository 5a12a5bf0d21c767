#pragma once
/// \file Welch's spectral estimate of a frequency response (ehs::freq, on FFTW): the signals
/// cut into K segments of length L with 50 % overlap, each with its mean removed and windowed
/// (Hann by default), and
///   P_xx(f) = c Σ_k |X_k(f)|²,  P_yy(f) = c Σ_k |Y_k(f)|²,  P_xy(f) = c Σ_k X_k(f)* Y_k(f),
/// one-sided densities with c = 2/(K f_s Σ w²) (1/(K f_s Σ w²) at 0 and f_s/2), so that
/// Σ P_xx Δf is the variance of x (Parseval);
///   H1(f) = P_xy / P_xx,   γ²(f) = |P_xy|² / (P_xx P_yy).
/// The resolution is Δf = f_s / L.

#include <complex>
#include <cstddef>
#include <string_view>
#include <vector>

#include "ehs/core/validation.hpp"

namespace ehs::freq {

/// The window and the segment count, as each front-end spells them (ArgumentError).
inline constexpr Argument kWindowArgument{"window", "--window"};
inline constexpr Argument kSegmentsArgument{"segments", "--segments"};

enum class Window { hann, rectangular };
/// "hann" or "rectangular"; throws std::invalid_argument naming the allowed values.
[[nodiscard]] Window parse_window(std::string_view text);

struct Spectra {
  std::vector<double> f_hz;
  std::vector<double> pxx, pyy;                 ///< [unit²/Hz]
  std::vector<std::complex<double>> pxy;        ///< [unit_x·unit_y/Hz]
  std::size_t segment_length = 0;               ///< L
  std::size_t segments = 0;                     ///< K
  double resolution_hz = 0.0;                   ///< f_s / L
};

/// Welch's estimate of x's and y's auto- and cross-spectra, sampled at f_s [Hz] with K
/// segments. Throws std::invalid_argument when the lengths differ, K < 1 or a segment would
/// hold fewer than 8 samples.
[[nodiscard]] Spectra welch(const std::vector<double>& x, const std::vector<double>& y, double fs_hz,
                            std::size_t segments, Window window = Window::hann);

/// H1 = P_xy/P_xx and γ² = |P_xy|²/(P_xx P_yy) per bin (NaN where P_xx = 0).
struct FrequencyResponseEstimate {
  std::vector<double> f_hz;
  std::vector<std::complex<double>> h;
  std::vector<double> coherence;
};
[[nodiscard]] FrequencyResponseEstimate h1_estimate(const Spectra& s);

}  // namespace ehs::freq
