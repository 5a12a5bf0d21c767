#include "ehs/freq/welch.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fftw3.h>

namespace ehs::freq {

namespace {
struct PlanDeleter {
  void operator()(fftw_plan_s* p) const { fftw_destroy_plan(p); }
};
struct BufferDeleter {
  void operator()(void* p) const { fftw_free(p); }
};
}  // namespace

Window parse_window(std::string_view text) {
  if (text == "hann") return Window::hann;
  if (text == "rectangular") return Window::rectangular;
  throw ArgumentError(kWindowArgument, std::string(text), "allowed are hann, rectangular");
}

Spectra welch(const std::vector<double>& x, const std::vector<double>& y, double fs_hz, std::size_t segments,
              Window window) {
  if (x.size() != y.size()) throw std::invalid_argument("welch: x and y differ in length");
  if (segments < 1) throw ArgumentError(kSegmentsArgument, std::to_string(segments), "must be at least 1");
  if (!(fs_hz > 0.0)) throw std::invalid_argument("welch: the sample rate must be > 0");
  // K segments of L, overlapping by L/2: (K + 1) L/2 <= N.
  const std::size_t half = x.size() / (segments + 1);
  const std::size_t len = 2 * half;
  if (len < 8) {
    throw ArgumentError(kSegmentsArgument, std::to_string(segments),
                        "with " + std::to_string(x.size()) + " samples a segment would hold " + std::to_string(len) +
                            " (at least 8 needed); use fewer segments or a longer run");
  }
  std::vector<double> w(len, 1.0);
  double w2 = 0.0;
  for (std::size_t n = 0; n < len; ++n) {
    // The periodic Hann window, 0.5 (1 − cos(2π n/L)).
    if (window == Window::hann) w[n] = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * static_cast<double>(n) / static_cast<double>(len)));
    w2 += w[n] * w[n];
  }
  const std::size_t bins = len / 2 + 1;
  std::unique_ptr<double, BufferDeleter> in(static_cast<double*>(fftw_malloc(sizeof(double) * len)));
  std::unique_ptr<fftw_complex, BufferDeleter> out_x(static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * bins)));
  std::unique_ptr<fftw_complex, BufferDeleter> out_y(static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * bins)));
  const int n_fft = static_cast<int>(len);
  std::unique_ptr<fftw_plan_s, PlanDeleter> plan_x(fftw_plan_dft_r2c_1d(n_fft, in.get(), out_x.get(), FFTW_ESTIMATE));
  std::unique_ptr<fftw_plan_s, PlanDeleter> plan_y(fftw_plan_dft_r2c_1d(n_fft, in.get(), out_y.get(), FFTW_ESTIMATE));
  Spectra s;
  s.segment_length = len;
  s.segments = segments;
  s.resolution_hz = fs_hz / static_cast<double>(len);
  s.f_hz.resize(bins);
  s.pxx.assign(bins, 0.0);
  s.pyy.assign(bins, 0.0);
  s.pxy.assign(bins, {0.0, 0.0});
  const auto load = [&](const std::vector<double>& v, std::size_t start) {
    double mean = 0.0;
    for (std::size_t n = 0; n < len; ++n) mean += v[start + n];
    mean /= static_cast<double>(len);
    for (std::size_t n = 0; n < len; ++n) in.get()[n] = (v[start + n] - mean) * w[n];
  };
  for (std::size_t k = 0; k < segments; ++k) {
    const std::size_t start = k * half;
    load(x, start);
    fftw_execute(plan_x.get());
    load(y, start);
    fftw_execute(plan_y.get());
    for (std::size_t b = 0; b < bins; ++b) {
      const std::complex<double> X(out_x.get()[b][0], out_x.get()[b][1]);
      const std::complex<double> Y(out_y.get()[b][0], out_y.get()[b][1]);
      s.pxx[b] += std::norm(X);
      s.pyy[b] += std::norm(Y);
      s.pxy[b] += std::conj(X) * Y;
    }
  }
  // One-sided densities: c = 2/(K f_s Σw²), halved at 0 and at f_s/2 (L even).
  for (std::size_t b = 0; b < bins; ++b) {
    const double c = (b == 0 || b == bins - 1 ? 1.0 : 2.0) / (static_cast<double>(segments) * fs_hz * w2);
    s.f_hz[b] = static_cast<double>(b) * s.resolution_hz;
    s.pxx[b] *= c;
    s.pyy[b] *= c;
    s.pxy[b] *= c;
  }
  return s;
}

FrequencyResponseEstimate h1_estimate(const Spectra& s) {
  FrequencyResponseEstimate e;
  e.f_hz = s.f_hz;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t b = 0; b < s.f_hz.size(); ++b) {
    if (s.pxx[b] > 0.0 && s.pyy[b] > 0.0) {
      e.h.push_back(s.pxy[b] / s.pxx[b]);
      e.coherence.push_back(std::norm(s.pxy[b]) / (s.pxx[b] * s.pyy[b]));
    } else {
      e.h.emplace_back(nan, nan);
      e.coherence.push_back(nan);
    }
  }
  return e;
}

}  // namespace ehs::freq
