#include "ehs/fit/identify_report.hpp"

#include <filesystem>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ehs/io/atomic_file.hpp"
#include "ehs/io/gnuplot.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/io/scenario_schema.hpp"

namespace ehs::fit {

namespace {

using nlohmann::json;

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string g(double v) { return fmt::format("{}", v); }

const ParameterEstimate* estimate_of(const IdentifyResult& r, const std::string& key) {
  for (const auto& e : r.estimates) {
    if (e.parameter.key == key) return &e;
  }
  return nullptr;
}

std::string interval_comment(const ParameterEstimate& e) {
  if (!e.identifiable) {
    return fmt::format("identified from the log but not identifiable: see summary.json's warnings (prior {} {})",
                       g(e.parameter.prior), e.parameter.unit);
  }
  return fmt::format("identified: 95 % interval [{:.8g}, {:.8g}] {}, standard error {:.3g} (prior {})", e.lower95,
                     e.upper95, e.parameter.unit, e.std_error, g(e.parameter.prior));
}

}  // namespace

std::string identified_name(const std::string& log_file) {
  std::string stem = std::filesystem::path(log_file).stem().string();
  for (char& c : stem) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.';
    if (!ok) c = '_';
  }
  return stem.empty() ? std::string("identified") : stem + "_identified";
}

std::string identified_toml(const IdentifyResult& r, const IdentifyRun& run) {
  std::string out = fmt::format(
      "# ehsctl identify: {} fitted to {}{}; status {}.\n"
      "# Every other key is the prior's. The estimated keys carry their 95 % interval.\n",
      run.prior_file.empty() ? std::string("the built-in scenario") : run.prior_file, run.log_file,
      "", to_string(r.status));
  // The log's effects are the rig's drive and sensors, not its plant: no scenario key holds them.
  for (const auto& e : r.estimates) {
    if (!e.parameter.log_effect) continue;
    out.append(fmt::format("# {} = {:.6g} {}{}: not a plant key; {}\n", e.parameter.key, e.value, e.parameter.unit,
                           e.parameter.index == kInputDelay
                               ? fmt::format(" ({:.3f} samples of the log)", e.value / e.parameter.scale)
                               : std::string(),
                           interval_comment(e)));
  }
  // Named after the log, not the prior: a plant fitted to a rig's log is no longer "paper",
  // and every title of a run of it says whose plant it is.
  Scenario identified = r.identified;
  identified.name = identified_name(run.log_file);
  std::string_view section = "\x01";
  for (const auto& f : io::scenario_fields()) {
    if (f.section != section) {
      section = f.section;
      if (!section.empty()) out.append("\n[").append(section).append("]\n");
    }
    std::string line = fmt::format("{} = {}", f.key, io::toml_text(f.get(identified)));
    std::string comment = f.unit == "-" ? std::string() : fmt::format("[{}]", f.unit);
    if (!f.allowed.empty()) comment.append(comment.empty() ? "" : " ").append(f.allowed);
    if (const ParameterEstimate* e = estimate_of(r, f.full_key())) comment = interval_comment(*e);
    if (!comment.empty()) line = fmt::format("{:<44}# {}", line + " ", comment);
    out.append(line).append("\n");
  }
  return out;
}

json validation_document(const Validation* v) {
  if (v == nullptr) return nullptr;
  json channels = json::array();
  for (const auto& c : v->channels) {
    channels.push_back({{"signal", c.name},
                        {"unit", c.unit},
                        {"samples", c.samples},
                        {"fit_percent", number_or_null(c.fit_percent)},
                        {"rms_error", c.rms_error},
                        {"max_abs_error", c.max_abs_error}});
  }
  return {{"log", v->log_file},
          {"rows", v->rows},
          {"diverged_at_line", v->diverged() ? json(v->diverged_line) : json(nullptr)},
          {"duration_s", v->duration_s},
          {"initial_state",
           {{"y_m", v->initial_state.y_m}, {"v_m_s", v->initial_state.v_m_s}, {"p_L_pa", v->initial_state.p_L_pa}}},
          {"channels", channels}};
}

json summary_document(const IdentifyResult& r, const IdentifyRun& run, const Validation* validation) {
  json est = json::array();
  json effects = json::object();
  for (const auto& e : r.estimates) {
    if (!e.parameter.log_effect) continue;
    effects[std::string(e.parameter.key.substr(4))] = e.value;
    if (e.parameter.index == kInputDelay) effects["input_delay_samples"] = e.value / e.parameter.scale;
  }
  for (const auto& e : r.estimates) {
    est.push_back({{"key", e.parameter.key},
                   {"symbol", e.parameter.symbol},
                   {"unit", e.parameter.unit},
                   {"prior", e.parameter.prior},
                   {"estimate", e.value},
                   {"std_error", number_or_null(e.std_error)},
                   {"numerical_error", number_or_null(e.numerical_error)},
                   {"ci95", {number_or_null(e.lower95), number_or_null(e.upper95)}},
                   {"identifiable", e.identifiable},
                   {"search", e.parameter.transform == Transform::log ? "log" : "linear"},
                   {"bounds", {number_or_null(e.parameter.lower), number_or_null(e.parameter.upper)}}});
  }
  json corr = json::array();
  for (const auto& row : r.correlation) {
    json jr = json::array();
    for (const double v : row) jr.push_back(number_or_null(v));
    corr.push_back(jr);
  }
  json keys = json::array();
  for (const auto& e : r.estimates) keys.push_back(e.parameter.key);
  json channels = json::array();
  for (const auto& c : r.channels) {
    channels.push_back({{"signal", c.name},
                        {"unit", c.unit},
                        {"samples", c.samples},
                        {"noise_sigma", c.noise_sigma},
                        {"measured_noise", c.measured_noise},
                        {"residual_rms", c.rms_residual},
                        {"lag1_autocorrelation", c.lag1_autocorrelation}});
  }
  const json doc = {
      {"command", "identify"},
      {"status", std::string(to_string(r.status))},
      {"message", r.message},
      {"log", run.log_file},
      {"prior", run.prior_file.empty() ? json(nullptr) : json(run.prior_file)},
      {"estimates", est},
      {"log_effects", effects},
      {"correlation", {{"keys", keys}, {"matrix", corr}}},
      {"warnings", r.warnings},
      {"channels", channels},
      {"covariance_inflation", r.covariance_inflation},
      {"validation", validation_document(validation)},
      {"model_selection", run.model_selection},
      {"solver",
       {{"iterations", r.iterations},
        {"passes", r.passes},
        {"initial_cost", r.initial_cost},
        {"final_cost", r.final_cost},
        {"segments", r.segments},
        {"segment_s", run.options.segment_s},
        {"substep_s", r.substep_s},
        {"input_hold", run.options.hold == InputHold::zero_order ? "zero_order" : "linear"},
        {"derivatives", run.options.derivatives == Derivatives::automatic ? "automatic" : "numeric"},
        {"wall_time_s", run.wall_time_s}}},
  };
  return doc;
}

std::string summary_json(const IdentifyResult& r, const IdentifyRun& run, const Validation* validation) {
  return summary_document(r, run, validation).dump(2) + "\n";
}

std::string fit_csv(const MeasuredLog& log, const IdentifyResult& r) {
  // A rig's own channels last, where both the log and the identified plant have them.
  const bool chambers = log.has_chambers() && !r.simulated.p_A_pa.empty();
  const bool spool = log.has_x_v() && !r.simulated.x_v_m.empty();
  std::string out = "t,u_sat,y,y_sim,y_residual";
  if (log.has_p_L()) out += ",p_L,p_L_sim,p_L_residual";
  out += log.has_y_dot() ? ",y_dot,y_dot_sim" : ",y_dot_sim";
  if (chambers) out += ",p_A,p_A_sim,p_A_residual,p_B,p_B_sim,p_B_residual";
  if (spool) out += ",x_v,x_v_sim,x_v_residual";
  out += "\n";
  const auto triple = [](double measured, double simulated) {
    return fmt::format(",{},{},{}", measured, simulated, measured - simulated);
  };
  for (std::size_t i = 0; i < log.rows(); ++i) {
    out += fmt::format("{},{},{},{},{}", log.t_s[i], log.u_sat_m[i], log.y_m[i], r.simulated.y_m[i],
                       log.y_m[i] - r.simulated.y_m[i]);
    if (log.has_p_L()) {
      out += fmt::format(",{},{},{}", log.p_L_pa[i], r.simulated.p_L_pa[i], log.p_L_pa[i] - r.simulated.p_L_pa[i]);
    }
    if (log.has_y_dot()) out += fmt::format(",{}", log.y_dot_m_s[i]);
    out += fmt::format(",{}", r.simulated.y_dot_m_s[i]);
    if (chambers) out += triple(log.p_A_pa[i], r.simulated.p_A_pa[i]) + triple(log.p_B_pa[i], r.simulated.p_B_pa[i]);
    if (spool) out += triple(log.x_v_m[i], r.simulated.x_v_m[i]);
    out += "\n";
  }
  return out;
}

std::string log_csv(const std::vector<double>& t_s, const std::vector<double>& u_sat_m, const PlantResponse& response) {
  const bool chambers = !response.p_A_pa.empty();
  const bool spool = !response.x_v_m.empty();
  std::string out = "t,u_sat,y,p_L,y_dot";
  if (chambers) out += ",p_A,p_B";
  if (spool) out += ",x_v";
  out += "\n";
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    out += fmt::format("{},{},{},{},{}", t_s[i], u_sat_m[i], response.y_m[i], response.p_L_pa[i],
                       response.y_dot_m_s[i]);
    if (chambers) out += fmt::format(",{},{}", response.p_A_pa[i], response.p_B_pa[i]);
    if (spool) out += fmt::format(",{}", response.x_v_m[i]);
    out += "\n";
  }
  return out;
}

AmplitudeSpectrum amplitude_spectrum(const std::vector<double>& t_s, const std::vector<double>& x,
                                     std::size_t segment) {
  AmplitudeSpectrum out;
  const std::size_t n = std::min(t_s.size(), x.size());
  if (n < 8 || segment < 8) return out;
  std::size_t l = 8;
  while (2 * l <= std::min(n, segment)) l *= 2;
  std::vector<double> dt;
  for (std::size_t i = 1; i < n; ++i) dt.push_back(t_s[i] - t_s[i - 1]);
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  const double fs = 1.0 / dt[dt.size() / 2];
  // Hann window (periodic) and the twiddles e^{-2πi m/L}.
  std::vector<double> w(l), c(l), sn(l);
  double wsum = 0.0;
  for (std::size_t m = 0; m < l; ++m) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(m) / static_cast<double>(l);
    w[m] = 0.5 - 0.5 * std::cos(a);
    c[m] = std::cos(a);
    sn[m] = std::sin(a);
    wsum += w[m];
  }
  const std::size_t bins = l / 2;
  std::vector<double> power(bins + 1, 0.0);
  std::size_t segments = 0;
  std::vector<double> seg(l);
  for (std::size_t start = 0; start + l <= n; start += l / 2, ++segments) {
    double mean = 0.0;
    for (std::size_t m = 0; m < l; ++m) mean += x[start + m] / static_cast<double>(l);
    for (std::size_t m = 0; m < l; ++m) seg[m] = (x[start + m] - mean) * w[m];
    for (std::size_t k = 1; k <= bins; ++k) {
      double re = 0.0, im = 0.0;
      std::size_t idx = 0;
      for (std::size_t m = 0; m < l; ++m, idx = (idx + k) % l) {
        re += seg[m] * c[idx];
        im -= seg[m] * sn[idx];
      }
      const double a = (k == bins ? 1.0 : 2.0) * std::sqrt(re * re + im * im) / wsum;
      power[k] += a * a;
    }
  }
  for (std::size_t k = 1; k <= bins; ++k) {
    out.f_hz.push_back(fs * static_cast<double>(k) / static_cast<double>(l));
    out.amplitude.push_back(std::sqrt(power[k] / static_cast<double>(segments)));
  }
  return out;
}

namespace {

std::string correlation_csv(const IdentifyResult& r) {
  std::string out = "key";
  for (const auto& e : r.estimates) out += "," + e.parameter.key;
  out += "\n";
  for (std::size_t a = 0; a < r.estimates.size(); ++a) {
    out += r.estimates[a].parameter.key;
    for (const double v : r.correlation[a]) out += std::isfinite(v) ? fmt::format(",{}", v) : std::string(",NaN");
    out += "\n";
  }
  return out;
}

// Whether residual_spectrum.csv has p_L's column: the log's p_L and its simulation, row for row.
bool spectrum_has_p_L(const MeasuredLog& log, const IdentifyResult& r) {
  return log.has_p_L() && r.simulated.p_L_pa.size() == log.rows();
}

// residual_spectrum.csv: the amplitude spectra of the residuals of y and p_L (measured −
// simulated), Welch's average over segments of 1024 rows.
std::string residual_spectrum_csv(const MeasuredLog& log, const IdentifyResult& r) {
  const std::size_t n = log.rows();
  const bool p_L = spectrum_has_p_L(log, r);
  std::vector<double> ry(n), rp(p_L ? n : 0);
  for (std::size_t i = 0; i < n && i < r.simulated.y_m.size(); ++i) {
    ry[i] = log.y_m[i] - r.simulated.y_m[i];
    if (p_L) rp[i] = log.p_L_pa[i] - r.simulated.p_L_pa[i];
  }
  constexpr std::size_t kSegment = 1024;
  const AmplitudeSpectrum sy = amplitude_spectrum(log.t_s, ry, kSegment);
  const AmplitudeSpectrum sp = p_L ? amplitude_spectrum(log.t_s, rp, kSegment) : AmplitudeSpectrum{};
  std::string csv = p_L ? "f_hz,y_amplitude_m,p_L_amplitude_pa\n" : "f_hz,y_amplitude_m\n";
  for (std::size_t k = 0; k < sy.f_hz.size(); ++k) {
    csv += p_L ? fmt::format("{},{},{}\n", sy.f_hz[k], sy.amplitude[k], sp.amplitude[k])
               : fmt::format("{},{}\n", sy.f_hz[k], sy.amplitude[k]);
  }
  return csv;
}

// The settings of identify's time-series figures: CSV, a grid, SI columns plotted in mm and bar.
constexpr const char* kTimeSeriesPreamble =
    "set datafile separator ','\nset grid lw 0.5 lc rgb '#d0d0d0'\nset key box opaque samplen 2.5\n"
    "set terminal pngcairo size 1200,700 enhanced font 'DejaVu Sans,12'\nset xlabel 't [s]'\n"
    "mm(x) = 1e3*x\nbar(x) = 1e-5*x\n";

std::string figures_script(const MeasuredLog& log, const IdentifyResult& r) {
  using io::gnuplot_quote;
  using io::pending_name;
  std::string s;
  s += "# Figures of ehsctl identify, drawn from fit.csv and correlation.csv (SI units; plotted in s, mm\n";
  s += "# and bar). Run again with: gnuplot figures.gp\n";
  s += kTimeSeriesPreamble;
  const std::string csv = gnuplot_quote("fit.csv");
  // The whole log, and beneath it two windows of a twentieth of it (its start, its middle):
  // over a long log of a fast multisine the whole is one band, and the fit is read in the zooms.
  const double t0 = log.t_s.front(), t1 = log.t_s.back();
  const double zoom = (t1 - t0) / 20.0;
  const double mid = t0 + 0.5 * (t1 - t0);
  s += "set terminal pngcairo size 1200,900 enhanced font 'DejaVu Sans,12'\n";
  s += fmt::format("set output {0}\nset multiplot title 'Position: measured and simulated (identified plant)'\n"
                   "set origin 0,0.45\nset size 1,0.5\nset title 'the whole log'\nset ylabel 'y [mm]'\n"
                   "plot {1} u 1:(mm($3)) w l lw 2 lc rgb '#7f7f7f' t 'measured', "
                   "'' u 1:(mm($4)) w l lw 1.2 lc rgb '#d62728' t 'simulated'\n"
                   "set size 0.5,0.45\nset origin 0,0\nset title {2} noenhanced\nset xrange [{3}:{4}]\n"
                   "plot {1} u 1:(mm($3)) w lp pt 7 ps 0.3 lw 2 lc rgb '#7f7f7f' t 'measured', "
                   "'' u 1:(mm($4)) w l lw 1.2 lc rgb '#d62728' t 'simulated'\n"
                   "set origin 0.5,0\nset title {5} noenhanced\nset xrange [{6}:{7}]\nset ylabel ''\n"
                   "plot {1} u 1:(mm($3)) w lp pt 7 ps 0.3 lw 2 lc rgb '#7f7f7f' t 'measured', "
                   "'' u 1:(mm($4)) w l lw 1.2 lc rgb '#d62728' t 'simulated'\n"
                   "unset multiplot\nset output\nset xrange [*:*]\nset size 1,1\nset origin 0,0\n"
                   "set terminal pngcairo size 1200,700 enhanced font 'DejaVu Sans,12'\n",
                   gnuplot_quote(pending_name("fit_y.png")), csv,
                   gnuplot_quote(fmt::format("its start, {:.4g}-{:.4g} s", t0, t0 + zoom)), t0, t0 + zoom,
                   gnuplot_quote(fmt::format("its middle, {:.4g}-{:.4g} s", mid, mid + zoom)), mid, mid + zoom);
  if (log.has_p_L()) {
    s += fmt::format("set output {}\nset title 'Load pressure: measured and simulated (identified plant)'\n"
                     "set ylabel 'p_L [bar]'\nplot {} u 1:(bar($6)) w l lw 2 lc rgb '#7f7f7f' t 'measured', "
                     "'' u 1:(bar($7)) w l lw 1.2 lc rgb '#d62728' t 'simulated'\nset output\n",
                     gnuplot_quote(pending_name("fit_p_L.png")), csv);
  }
  s += fmt::format("set output {}\n", gnuplot_quote(pending_name("residuals.png")));
  if (log.has_p_L()) {
    s += "set multiplot layout 2,1 title 'Residuals, measured - simulated'\nset title ''\n";
    s += fmt::format("set ylabel 'y [mm]'\nplot {} u 1:(mm($5)) w l lw 1 lc rgb '#1f77b4' t 'y'\n", csv);
    s += fmt::format("set ylabel 'p_L [bar]'\nplot {} u 1:(bar($8)) w l lw 1 lc rgb '#2ca02c' t 'p_L'\n", csv);
    s += "unset multiplot\nset output\n";
  } else {
    s += fmt::format("set title 'Residuals, measured - simulated'\nset ylabel 'y [mm]'\n"
                     "plot {} u 1:(mm($5)) w l lw 1 lc rgb '#1f77b4' t 'y'\nset output\n",
                     csv);
  }
  s += fmt::format("set output {}\nset title 'Residual amplitude spectra (Welch, Hann): flat is noise, a peak is "
                   "what the model misses'\nset logscale xy\nset xlabel 'f [Hz]'\nset format y '%g'\n",
                   gnuplot_quote(pending_name("residual_spectrum.png")));
  if (spectrum_has_p_L(log, r)) {
    s += fmt::format("set ylabel 'y [mm], p_L [bar]'\nplot {0} u 1:(mm($2)) w l lw 1.5 lc rgb '#1f77b4' t 'y [mm]', "
                     "'' u 1:(bar($3)) w l lw 1.5 lc rgb '#2ca02c' t 'p_L [bar]'\n",
                     gnuplot_quote("residual_spectrum.csv"));
  } else {
    s += fmt::format("set ylabel 'y [mm]'\nplot {} u 1:(mm($2)) w l lw 1.5 lc rgb '#1f77b4' t 'y'\n",
                     gnuplot_quote("residual_spectrum.csv"));
  }
  s += "set output\nunset logscale xy\nset format y '% h'\nset xlabel 't [s]'\n";
  const std::size_t n = r.estimates.size();
  const double edge = static_cast<double>(n) - 0.5;
  s += fmt::format("set terminal pngcairo size 900,800 enhanced font 'DejaVu Sans,11'\nset output {}\n",
                   gnuplot_quote(pending_name("correlation.png")));
  s += "set title 'Correlation of the estimates'\nunset grid\nunset key\nset xlabel ''\nset ylabel ''\n";
  s += fmt::format("set xrange [-0.5:{}]\nset yrange [{}:-0.5]\nset cbrange [-1:1]\n", edge, edge);
  s += "set palette defined (-1 '#2166ac', 0 '#f7f7f7', 1 '#b2182b')\nset xtics rotate by 30 right noenhanced\n"
       "set ytics noenhanced\n";
  std::string tics;
  for (std::size_t i = 0; i < n; ++i) {
    tics += fmt::format("{}{} {}", i == 0 ? "" : ", ", gnuplot_quote(r.estimates[i].parameter.key), i);
  }
  s += fmt::format("set xtics ({})\nset ytics ({})\n", tics, tics);
  s += fmt::format("plot {} matrix rowheaders columnheaders w image, '' matrix rowheaders columnheaders "
                   "u 1:2:(sprintf('%.2f', $3)) w labels\nset output\n",
                   gnuplot_quote("correlation.csv"));
  return s;
}

// The held-out log's figures, from validation.csv: y, and p_L where logged.
std::string validation_script(const MeasuredLog& log, const Validation& v) {
  using io::gnuplot_quote;
  using io::pending_name;
  std::string s;
  s += "# The held-out validation of ehsctl identify, drawn from validation.csv. Run again with:\n";
  s += "# gnuplot validation.gp\n";
  s += kTimeSeriesPreamble;
  const std::string csv = gnuplot_quote("validation.csv");
  const auto fit_of = [&](const std::string& name) {
    for (const auto& c : v.channels) {
      if (c.name == name) return fmt::format("{:.1f} %", c.fit_percent);
    }
    return std::string("-");
  };
  s += fmt::format("set output {}\nset title {}\nset ylabel 'y [mm]'\n"
                   "plot {} u 1:(mm($3)) w l lw 2 lc rgb '#7f7f7f' t 'measured (held out)', "
                   "'' u 1:(mm($4)) w l lw 1.2 lc rgb '#d62728' t 'simulated'\nset output\n",
                   gnuplot_quote(pending_name("validation_y.png")),
                   gnuplot_quote("Held-out position: measured and predicted (fit " + fit_of("y") + ")"), csv);
  if (log.has_p_L()) {
    s += fmt::format("set output {}\nset title {}\nset ylabel 'p_L [bar]'\n"
                     "plot {} u 1:(bar($5)) w l lw 2 lc rgb '#7f7f7f' t 'measured (held out)', "
                     "'' u 1:(bar($6)) w l lw 1.2 lc rgb '#d62728' t 'simulated'\nset output\n",
                     gnuplot_quote(pending_name("validation_p_L.png")),
                     gnuplot_quote("Held-out load pressure: measured and predicted (fit " + fit_of("p_L") + ")"),
                     csv);
  }
  return s;
}

}  // namespace

std::vector<std::string> write_identify_outputs(const std::filesystem::path& dir, const MeasuredLog& log,
                                                const IdentifyResult& r, const IdentifyRun& run, bool figures,
                                                const MeasuredLog* validation_log, const Validation* validation) {
  // A held-out simulation that diverged is said in summary.json; nothing of it is drawn or written.
  const bool validated = validation_log != nullptr && validation != nullptr && !validation->diverged();
  io::write_file_atomically(dir / "identified.toml", identified_toml(r, run));
  io::write_file_atomically(dir / "summary.json", summary_json(r, run, validation_log != nullptr ? validation : nullptr));
  io::write_file_atomically(dir / "fit.csv", fit_csv(log, r));
  io::write_file_atomically(dir / "correlation.csv", correlation_csv(r));
  io::write_file_atomically(dir / "residual_spectrum.csv", residual_spectrum_csv(log, r));
  if (validated) io::write_file_atomically(dir / "validation.csv", validation_csv(*validation_log, *validation));
  std::vector<std::string> files;
  if (!figures) return files;
  files = {"fit_y.png", "residuals.png", "residual_spectrum.png", "correlation.png"};
  if (log.has_p_L()) files.insert(files.begin() + 1, "fit_p_L.png");
  io::run_gnuplot(dir, "figures.gp", figures_script(log, r), files);
  if (validated) {
    std::vector<std::string> held_out{"validation_y.png"};
    if (validation_log->has_p_L()) held_out.push_back("validation_p_L.png");
    io::run_gnuplot(dir, "validation.gp", validation_script(*validation_log, *validation), held_out);
    files.insert(files.end(), held_out.begin(), held_out.end());
  }
  return files;
}

}  // namespace ehs::fit
