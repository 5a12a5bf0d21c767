#include "ehs/freq/frf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ehs/core/sim/run.hpp"

namespace ehs::freq {

FrfSignals record_frf_signals(const Scenario& scenario, double skip_s) {
  FrfSignals s;
  s.fs_hz = 1.0 / scenario.sim.output_interval_s;
  auto sink = [&](const Sample& smp) {
    if (smp.t_s + 1e-12 < skip_s) return;
    s.t_s.push_back(smp.t_s);
    s.y_d_m.push_back(smp.ref.y_m);
    s.y_m.push_back(smp.x.y_m);
    s.u_sat_m.push_back(smp.u_sat_m);
  };
  s.sim = run_scenario(scenario, sink).sim;
  return s;
}

namespace {
FrfEstimate estimate(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                     double fs, const FrfOptions& o) {
  FrfEstimate e;
  e.name = name;
  e.spectra = welch(x, y, fs, o.segments, o.window);
  e.frf = h1_estimate(e.spectra);
  const double pmax = *std::max_element(e.spectra.pxx.begin(), e.spectra.pxx.end());
  for (std::size_t b = 0; b < e.frf.f_hz.size(); ++b) {
    e.valid.push_back(b > 0 && e.frf.coherence[b] >= o.min_coherence && e.spectra.pxx[b] >= 1e-4 * pmax);
  }
  return e;
}
}  // namespace

FrfResult estimate_frf(const FrfSignals& s, const FrfOptions& o) {
  FrfResult r;
  r.closed_loop = estimate("closed_loop", s.y_d_m, s.y_m, s.fs_hz, o);
  r.plant = estimate("plant", s.u_sat_m, s.y_m, s.fs_hz, o);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.bandwidth_hz = nan;
  r.lowest_valid_hz = nan;
  r.highest_valid_hz = nan;
  const auto& e = r.closed_loop;
  double ref_db = nan, prev_db = nan, prev_f = nan;
  for (std::size_t b = 0; b < e.frf.f_hz.size(); ++b) {
    if (!e.valid[b]) continue;
    const double f = e.frf.f_hz[b];
    const double db = 20.0 * std::log10(std::abs(e.frf.h[b]));
    if (std::isnan(ref_db)) {
      ref_db = db;
      r.lowest_valid_hz = f;
    }
    r.highest_valid_hz = f;
    if (std::isnan(r.bandwidth_hz) && db < ref_db - 3.0 && !std::isnan(prev_db)) {
      const double t = (ref_db - 3.0 - prev_db) / (db - prev_db);
      r.bandwidth_hz = std::pow(10.0, std::log10(prev_f) + t * (std::log10(f) - std::log10(prev_f)));
    }
    prev_db = db;
    prev_f = f;
  }
  return r;
}

std::complex<double> interpolate(const FrequencyResponseEstimate& e, double f_hz) {
  const auto it = std::lower_bound(e.f_hz.begin(), e.f_hz.end(), f_hz);
  if (it == e.f_hz.begin()) return e.h.front();
  if (it == e.f_hz.end()) return e.h.back();
  const auto i = static_cast<std::size_t>(it - e.f_hz.begin());
  const double t = (f_hz - e.f_hz[i - 1]) / (e.f_hz[i] - e.f_hz[i - 1]);
  return (1.0 - t) * e.h[i - 1] + t * e.h[i];
}

}  // namespace ehs::freq
