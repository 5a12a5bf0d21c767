#include "ehs/freq/report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "ehs/core/sim/operating_point.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/gnuplot.hpp"
#include "ehs/io/mat_file.hpp"
#include "ehs/io/summary.hpp"

namespace ehs::freq {

namespace {

using json = nlohmann::ordered_json;

json matrix_json(const std::vector<double>& v, std::size_t rows, std::size_t cols) {
  json m = json::array();
  for (std::size_t i = 0; i < rows; ++i) {
    json row = json::array();
    for (std::size_t k = 0; k < cols; ++k) row.push_back(v[i * cols + k]);
    m.push_back(row);
  }
  return m;
}

json signals_json(const std::vector<SignalInfo>& s) {
  json a = json::array();
  for (const auto& x : s) a.push_back({{"name", x.name}, {"unit", x.unit}, {"scale", x.scale}});
  return a;
}

json poles_json(const std::vector<Pole>& p) {
  json a = json::array();
  for (const auto& x : p) {
    a.push_back({{"re", x.value.real()},
                 {"im", x.value.imag()},
                 {"natural_frequency_rad_s", x.natural_frequency_rad_s},
                 {"natural_frequency_hz", x.natural_frequency_rad_s / (2.0 * std::numbers::pi)},
                 {"damping_ratio", x.damping_ratio}});
  }
  return a;
}

json model_json(const LinearModel& m) {
  json steps = json::array();
  for (const auto& s : m.a_steps) steps.push_back({{"step", s.step}, {"error_estimate", s.error_estimate}});
  json bsteps = json::array();
  for (const auto& s : m.b_steps) bsteps.push_back({{"step", s.step}, {"error_estimate", s.error_estimate}});
  return {{"states", signals_json(m.states)},
          {"inputs", signals_json(m.inputs)},
          {"input_derivative_order", m.input_derivative_order},
          {"outputs", signals_json(m.outputs)},
          {"A", matrix_json(m.a, m.n(), m.n())},
          {"B", matrix_json(m.b, m.n(), m.m())},
          {"C", matrix_json(m.c, m.p(), m.n())},
          {"D", matrix_json(m.d, m.p(), m.m())},
          {"A_column_steps", steps},
          {"B_column_steps", bsteps}};
}

// Row-major n × m to MATLAB's column-major.
io::MatMatrix mat(const std::string& name, const std::vector<double>& v, std::size_t rows, std::size_t cols) {
  io::MatMatrix m{name, rows, cols, std::vector<double>(rows * cols), {}};
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t k = 0; k < cols; ++k) m.real[k * rows + i] = v[i * cols + k];
  }
  return m;
}

io::MatMatrix complex_column(const std::string& name, const std::vector<std::complex<double>>& v) {
  io::MatMatrix m{name, v.size(), 1, {}, {}};
  for (const auto& z : v) {
    m.real.push_back(z.real());
    m.imag.push_back(z.imag());
  }
  if (v.empty()) m.imag.clear();
  return m;
}

std::vector<std::complex<double>> pole_values(const std::vector<Pole>& p) {
  std::vector<std::complex<double>> v;
  for (const auto& x : p) v.push_back(x.value);
  return v;
}

// ASCII for the MAT-file's char arrays (matio sizes them in bytes, MATLAB reads characters):
// "m·√Pa" -> "m*sqrt(Pa)"-like "m*sqrtPa".
std::string ascii(std::string t) {
  const std::pair<const char*, const char*> subs[] = {{"\u00b7", "*"}, {"\u221a", "sqrt"}, {"\u00b2", "^2"}};
  for (const auto& [from, to] : subs) {
    for (std::size_t pos; (pos = t.find(from)) != std::string::npos;) t.replace(pos, std::string(from).size(), to);
  }
  std::string out;
  for (const char c : t) {
    if (static_cast<unsigned char>(c) < 128) out += c;
  }
  return out;
}

std::vector<std::string> names_of(const std::vector<SignalInfo>& s, bool units) {
  std::vector<std::string> v;
  for (const auto& x : s) v.push_back(ascii(units ? x.unit : x.name));
  return v;
}

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string("nan"); }

const std::array<std::pair<const char*, const char*>, 2> kTerminals = {{
    {"png", "set terminal pngcairo size 1100,900 enhanced font 'DejaVu Sans,12' linewidth 1"},
    {"svg", "set terminal svg size 1100,900 enhanced font 'DejaVu Sans,12' linewidth 1 background '#ffffff'"},
}};

// A closed-loop pole this many times faster than the plant's fastest is a boundary layer's.
constexpr double kLayerFactor = 100.0;

// The eigenvalue table; `plant_fastest_rad_s` > 0 marks each pole "unstable" (Re λ > 0) or
// "layer" (|λ| above kLayerFactor times it: a relay's linearised gain, not the hydraulics).
std::string poles_table(const std::vector<Pole>& poles, const std::vector<SignalInfo>& states,
                        double plant_fastest_rad_s = 0.0) {
  std::string s = fmt::format("  {:>16} {:>16} {:>14} {:>14} {:>10}\n", "Re [1/s]", "Im [1/s]", "w_n [rad/s]",
                              "f_n [Hz]", "zeta");
  double scale = 0.0;
  for (const auto& p : poles) scale = std::max(scale, std::abs(p.value));
  for (const auto& p : poles) {
    const char* what = is_unstable(p, scale)                                               ? "  unstable"
                       : plant_fastest_rad_s > 0.0 && std::abs(p.value) > kLayerFactor * plant_fastest_rad_s ? "  layer"
                                                                                                             : "";
    s += fmt::format("  {:>16.6g} {:>16.6g} {:>14.6g} {:>14.6g} {:>10}{}\n", p.value.real(), p.value.imag(),
                     p.natural_frequency_rad_s, p.natural_frequency_rad_s / (2.0 * std::numbers::pi),
                     std::isfinite(p.damping_ratio) ? fmt::format("{:.4f}", p.damping_ratio) : std::string("-"),
                     plant_fastest_rad_s > 0.0 ? what : "");
  }
  std::string names;
  for (const auto& x : states) names += (names.empty() ? "" : ", ") + x.name + " [" + x.unit + "]";
  return "  states: " + names + "\n" + s;
}

}  // namespace

std::vector<double> unwrapped_phase_deg(const std::vector<std::complex<double>>& h) {
  std::vector<double> out;
  bool have = false;
  double prev = 0.0;
  for (const auto& z : h) {
    double p = std::arg(z) * 180.0 / std::numbers::pi;
    if (!std::isfinite(p)) {
      out.push_back(p);
      continue;
    }
    if (have) {
      while (p - prev > 180.0) p -= 360.0;
      while (p - prev < -180.0) p += 360.0;
    }
    out.push_back(p);
    prev = p;
    have = true;
  }
  return out;
}

LinearizationReport analyse(const Linearization& lin, const std::string& at, const std::vector<double>& f_hz,
                            double sample_time_s) {
  LinearizationReport r;
  r.lin = lin;
  r.at = at;
  r.closed_loop_poles = poles(lin.closed_loop);
  r.plant_poles = poles(lin.plant);
  r.f_hz = f_hz;
  r.closed_loop_bode = frequency_response(lin.closed_loop, f_hz);
  r.plant_bode = frequency_response(lin.plant, f_hz);
  r.closed_loop_bandwidth_hz = bandwidth_hz(f_hz, r.closed_loop_bode);
  r.loop_bode = loop_response(lin.loop_u, f_hz);
  double fastest = 0.0;
  for (const Pole& p : r.plant_poles) fastest = std::max(fastest, std::abs(p.value));
  r.margins = loop_margins(lin.loop_u, f_hz.front(), f_hz.back(), fastest, sample_time_s);
  const auto single = frequency_response(lin.closed_loop_yd, f_hz);
  for (std::size_t i = 0; i < f_hz.size(); ++i) {
    for (const auto* g : {&r.closed_loop_bode, &r.plant_bode}) {
      const char* which = g == &r.plant_bode ? "plant's" : "closed loop's";
      if (!std::isfinite((*g)[i].real()) || !std::isfinite((*g)[i].imag())) {
        throw std::invalid_argument(fmt::format("the {} response at f = {:g} Hz is not finite (jω against the model's "
                                                "rates loses every digit there); narrow --f-min/--f-max",
                                                which, f_hz[i]));
      }
      if (std::abs((*g)[i]) == 0.0) {
        // A magnitude of −∞ dB: the input does not reach y at all (a saturated spool's B = 0).
        std::string why;
        for (const auto& note : lin.notes) {
          if (note.find("saturated") != std::string::npos) why = "; " + note;
        }
        throw std::invalid_argument(fmt::format("the {} response is exactly zero at f = {:g} Hz (-inf dB): u does not "
                                                "reach y at this point{}; linearize where the spool is within its "
                                                "limits",
                                                which, f_hz[i], why));
      }
    }
    r.single_input_max_db_difference =
        std::max(r.single_input_max_db_difference, std::abs(20.0 * std::log10(std::abs(single[i] / r.closed_loop_bode[i]))));
  }
  return r;
}

namespace {

// nyquist.png/.svg (L(jw) near -1, the unit circle and the disk margin's critical point) and
// loop_bode.png/.svg (|L|, arg L, |S| and |T| with the crossovers marked), from loop.csv.
std::vector<std::string> loop_figures(const std::filesystem::path& dir, const LinearizationReport& r) {
  using io::gnuplot_quote;
  const LoopMargins& m = r.margins;
  std::string marks;
  if (std::isfinite(m.phase_margin_f_hz)) {
    marks += fmt::format("set arrow from {0},graph 0 to {0},graph 1 nohead dt 2 lc rgb '#2ca02c'\n"
                         "set label 'PM {1:.3g} deg' at {0},graph 0.92 offset 0.5,0 tc rgb '#2ca02c'\n",
                         m.phase_margin_f_hz, m.phase_margin_deg);
  }
  if (std::isfinite(m.gain_margin_f_hz)) {
    marks += fmt::format("set arrow from {0},graph 0 to {0},graph 1 nohead dt 2 lc rgb '#9467bd'\n"
                         "set label 'GM {1:.3g} dB' at {0},graph 0.8 offset 0.5,0 tc rgb '#9467bd'\n",
                         m.gain_margin_f_hz, m.gain_margin_db);
  }
  const std::string csv = gnuplot_quote("loop.csv");
  const std::string bode = fmt::format(
      "set multiplot layout 2,1 title 'Loop broken at the spool command, at {0}: L = C P'\n{1}"
      "set ylabel 'magnitude [dB]'\nset xlabel ''\n"
      "plot {2} u 1:4 w l lw 2 lc rgb '#1f77b4' t '|L|', '' u 1:6 w l lw 1.5 lc rgb '#d62728' t '|S|', '' u 1:7 w l "
      "lw 1.5 lc rgb '#ff7f0e' t '|T|', 0 w l lc rgb '#808080' notitle\n"
      "set ylabel 'phase of L [deg]'\nset xlabel 'f [Hz]'\nunset label\n"
      "plot {2} u 1:5 w l lw 2 lc rgb '#1f77b4' t 'arg L'\n"
      "unset multiplot\nunset arrow\nunset label\n",
      r.at, marks, csv);
  const std::string nyquist = fmt::format(
      "unset logscale x\nset size ratio -1\nset xrange [-3:1]\nset yrange [-2:2]\n"
      "set xlabel 'Re L'\nset ylabel 'Im L'\n"
      "set title 'Nyquist of L at {0}: disk margin alpha = {1:.3g}, peak |S| = {2:.3g}'\n"
      "set label 1 '-1' at -1,0 point pt 2 ps 2 lc rgb '#d62728' offset -1.5,-1\n"
      "set parametric\nset trange [0:2*pi]\n"
      "plot {3} u 2:3 w l lw 2 lc rgb '#1f77b4' t 'L(jw), w > 0', '' u 2:(-$3) w l lw 1 dt 2 lc rgb '#1f77b4' t "
      "'w < 0', cos(t),sin(t) w l lc rgb '#808080' t '|L| = 1', -1+cos(t)/{2},sin(t)/{2} w l lc rgb '#d62728' t "
      "'|1 + L| = 1/peak |S|'\nunset parametric\nunset label 1\n",
      r.at, m.disk_alpha, m.peak_sensitivity, csv);
  std::string g = "# The loop's figures of ehsctl linearize, from loop.csv. Run again with: gnuplot loop.gp\n"
                  "set datafile separator ','\nset grid lw 0.5 lc rgb '#d0d0d0'\nset key box opaque samplen 2.5\n";
  std::vector<std::string> files;
  for (const auto& [ext, term] : kTerminals) {
    const std::string b = std::string("loop_bode.") + ext;
    const std::string n = std::string("nyquist.") + ext;
    g += fmt::format("\n{}\nset logscale x\nunset size\nunset xrange\nunset yrange\nset autoscale\nunset title\n"
                     "set output {}\n{}set output\n",
                     term, gnuplot_quote(io::pending_name(b)), bode);
    g += fmt::format("set output {}\n{}set output\nunset size\nset autoscale\n", gnuplot_quote(io::pending_name(n)),
                     nyquist);
    files.push_back(b);
    files.push_back(n);
  }
  io::run_gnuplot(dir, "loop.gp", g, files);
  return files;
}

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json margins_json(const LoopMargins& m) {
  return {{"break_point", "the spool command u (the plant's input); L = C P with negative feedback"},
          {"gain_margin_db", finite_or_null(m.gain_margin_db)},
          {"gain_margin_f_hz", finite_or_null(m.gain_margin_f_hz)},
          {"phase_margin_deg", finite_or_null(m.phase_margin_deg)},
          {"gain_crossover_f_hz", finite_or_null(m.phase_margin_f_hz)},
          {"disk_margin_alpha", finite_or_null(m.disk_alpha)},
          {"disk_gain_margin_db", {finite_or_null(m.disk_gain_low_db), finite_or_null(m.disk_gain_high_db)}},
          {"disk_phase_margin_deg", finite_or_null(m.disk_phase_deg)},
          {"disk_margin_f_hz", finite_or_null(m.disk_f_hz)},
          {"peak_sensitivity", finite_or_null(m.peak_sensitivity)},
          {"peak_sensitivity_db", finite_or_null(20.0 * std::log10(m.peak_sensitivity))},
          {"peak_sensitivity_f_hz", finite_or_null(m.peak_sensitivity_f_hz)},
          {"peak_complementary_sensitivity", finite_or_null(m.peak_complementary)},
          {"peak_complementary_sensitivity_f_hz", finite_or_null(m.peak_complementary_f_hz)},
          {"gain_crossovers_hz", m.gain_crossovers_hz},
          {"phase_crossovers_hz", m.phase_crossovers_hz},
          {"open_loop_unstable_poles", m.open_loop_unstable_poles},
          {"closed_loop_unstable_poles", m.closed_loop_unstable_poles},
          {"closed_loop_stable", m.closed_loop_stable},
          {"notes", m.notes}};
}

// "12.3 dB at 45.6 Hz", or what there is instead.
std::string at_text(double value, const char* unit, double f_hz, const char* none) {
  if (!std::isfinite(value)) return none;
  return fmt::format("{:.4g} {} at {:.4g} Hz", value, unit, f_hz);
}

}  // namespace

std::string margins_text(const LoopMargins& m) {
  std::string t = "loop broken at the spool command (L = C P):\n";
  t += fmt::format("  gain margin {}, phase margin {}\n",
                   at_text(m.gain_margin_db, "dB", m.gain_margin_f_hz, "inf (no phase crossover in the band)"),
                   at_text(m.phase_margin_deg, "deg", m.phase_margin_f_hz, "inf (no gain crossover in the band)"));
  t += fmt::format("  disk margin alpha = {:.4g}: gain in [{:.3g}, {:.3g}] dB and phase +-{:.3g} deg together, at "
                   "{:.4g} Hz\n",
                   m.disk_alpha, m.disk_gain_low_db, m.disk_gain_high_db, m.disk_phase_deg, m.disk_f_hz);
  t += fmt::format("  peak |S| {:.4g} ({:.3g} dB) at {:.4g} Hz, peak |T| {:.4g} ({:.3g} dB) at {:.4g} Hz\n",
                   m.peak_sensitivity, 20.0 * std::log10(m.peak_sensitivity), m.peak_sensitivity_f_hz,
                   m.peak_complementary, 20.0 * std::log10(m.peak_complementary), m.peak_complementary_f_hz);
  t += fmt::format("  closed loop {} ({} unstable eigenvalue(s) of A + BC; the open loop has {})\n",
                   m.closed_loop_stable ? "stable" : "UNSTABLE", m.closed_loop_unstable_poles,
                   m.open_loop_unstable_poles);
  for (const auto& n : m.notes) t += "  note: " + n + "\n";
  return t;
}

std::vector<std::string> write_linearization_outputs(const std::filesystem::path& dir, const Scenario& s,
                                                     const LinearizationReport& r, bool figures) {
  const Linearization& l = r.lin;
  const OperatingPoint& pt = l.point;
  json point = {{"at", r.at},
                {"t_s", pt.t_s},
                {"equilibrium", pt.equilibrium},
                {"held", pt.held},
                {"x", pt.x},
                {"x_names", json::array()},
                {"rates", pt.rates},
                {"reference", {{"y_d_m", pt.ref.y_m}, {"y_d_dot_m_s", pt.ref.dy_m_s}, {"y_d_ddot_m_s2", pt.ref.ddy_m_s2},
                               {"y_d_dddot_m_s3", pt.ref.dddy_m_s3}}},
                {"u_m", pt.u_m}};
  const auto cl_mag = magnitude_db(r.closed_loop_bode), cl_ph = unwrapped_phase_deg(r.closed_loop_bode);
  const auto p_mag = magnitude_db(r.plant_bode), p_ph = unwrapped_phase_deg(r.plant_bode);
  json doc = {
      {"scenario", s.name},
      {"controller", std::string(s.controller_type.name())},
      {"plant_kind", s.plant.is_paper_plant() ? "paper" : "rig"},
      {"method", "central differences, steps 1e-3 ... 1e-17 x max(|x_j|, scale_j), each refined by one Richardson "
                 "step; the step whose halving agrees best is kept (ehs/core/analysis/linearize.hpp)"},
      {"operating_point", point},
      {"notes", l.notes},
      {"closed_loop", model_json(l.closed_loop)},
      {"closed_loop_y_d", model_json(l.closed_loop_yd)},
      {"closed_loop_y_d_exact", l.proper_realisation_exact},
      {"closed_loop_y_d_max_db_difference", r.single_input_max_db_difference},
      {"plant", model_json(l.plant)},
      {"closed_loop_eigenvalues", poles_json(r.closed_loop_poles)},
      {"plant_eigenvalues", poles_json(r.plant_poles)},
      {"closed_loop_bandwidth_hz", r.closed_loop_bandwidth_hz},
      {"loop_u", model_json(l.loop_u)},
      {"margins", margins_json(r.margins)},
      {"bode", {{"f_hz", r.f_hz},
                {"closed_loop_magnitude_db", cl_mag},
                {"closed_loop_phase_deg", cl_ph},
                {"plant_magnitude_db", p_mag},
                {"plant_phase_deg", p_ph}}},
  };
  io::write_file_atomically(dir / "linearization.json", doc.dump(2) + "\n");
  // MAT: A, B, C, D are the closed loop with y_d alone as input (ss(A,B,C,D) in MATLAB);
  // B_ref the four reference inputs; *_plant the plant u -> y; *_loop the loop broken at u
  // (L = -ss(A_loop, B_loop, C_loop, D_loop): margin(L) in MATLAB).
  const LinearModel& cy = l.closed_loop_yd;
  const LinearModel& cl = l.closed_loop;
  const LinearModel& pl = l.plant;
  std::vector<io::MatMatrix> ms = {
      mat("A", cy.a, cy.n(), cy.n()),       mat("B", cy.b, cy.n(), 1),           mat("C", cy.c, 1, cy.n()),
      mat("D", cy.d, 1, 1),                 mat("B_ref", cl.b, cl.n(), cl.m()),  mat("D_ref", cl.d, 1, cl.m()),
      mat("A_plant", pl.a, pl.n(), pl.n()), mat("B_plant", pl.b, pl.n(), 1),     mat("C_plant", pl.c, 1, pl.n()),
      mat("D_plant", pl.d, 1, 1),           mat("x0", pt.x, pt.x.size(), 1),
      mat("A_loop", l.loop_u.a, l.loop_u.n(), l.loop_u.n()), mat("B_loop", l.loop_u.b, l.loop_u.n(), 1),
      mat("C_loop", l.loop_u.c, 1, l.loop_u.n()),             mat("D_loop", l.loop_u.d, 1, 1),
      complex_column("eigenvalues", pole_values(r.closed_loop_poles)),
      complex_column("plant_eigenvalues", pole_values(r.plant_poles)),
      mat("bode_f_hz", r.f_hz, r.f_hz.size(), 1),
      complex_column("bode_closed_loop", r.closed_loop_bode),
      complex_column("bode_plant", r.plant_bode)};
  io::write_mat_variables(dir / "linearization.mat", ms,
                          {{"state_names", names_of(cy.states, false)},
                           {"state_units", names_of(cy.states, true)},
                           {"plant_state_names", names_of(pl.states, false)},
                           {"plant_state_units", names_of(pl.states, true)},
                           {"ref_input_names", names_of(cl.inputs, false)}});
  std::string csv = "f_hz,closed_loop_magnitude_db,closed_loop_phase_deg,plant_magnitude_db,plant_phase_deg\n";
  for (std::size_t i = 0; i < r.f_hz.size(); ++i) {
    csv += fmt::format("{},{},{},{},{}\n", r.f_hz[i], cl_mag[i], cl_ph[i], p_mag[i], p_ph[i]);
  }
  io::write_file_atomically(dir / "bode.csv", csv);
  std::string loop_csv = "f_hz,loop_re,loop_im,loop_magnitude_db,loop_phase_deg,sensitivity_db,complementary_db\n";
  const auto l_ph = unwrapped_phase_deg(r.loop_bode);
  for (std::size_t i = 0; i < r.f_hz.size(); ++i) {
    const std::complex<double> v = r.loop_bode[i];
    loop_csv += fmt::format("{},{},{},{},{},{},{}\n", r.f_hz[i], v.real(), v.imag(), 20.0 * std::log10(std::abs(v)),
                            l_ph[i], -20.0 * std::log10(std::abs(1.0 + v)), 20.0 * std::log10(std::abs(v / (1.0 + v))));
  }
  io::write_file_atomically(dir / "loop.csv", loop_csv);
  if (!figures) return {};
  using io::gnuplot_quote;
  std::string g = "# Bode of ehsctl linearize's models, from bode.csv. Run again with: gnuplot bode.gp\n"
                  "set datafile separator ','\nset grid lw 0.5 lc rgb '#d0d0d0'\nset logscale x\n"
                  "set key box opaque samplen 2.5\n";
  const std::string body = fmt::format(
      "set multiplot layout 2,1 title 'Linearised at {}: closed loop y_d -> y and plant u -> y'\n"
      "set ylabel 'magnitude [dB]'\nset xlabel ''\n"
      "plot {} u 1:2 w l lw 2 lc rgb '#1f77b4' t 'closed loop y/y_d', '' u 1:4 w l lw 2 lc rgb '#d62728' t "
      "'plant y/u [m/m]'\n"
      "set ylabel 'phase [deg]'\nset xlabel 'f [Hz]'\n"
      "plot {} u 1:3 w l lw 2 lc rgb '#1f77b4' t 'closed loop', '' u 1:5 w l lw 2 lc rgb '#d62728' t 'plant'\n"
      "unset multiplot\n",
      r.at, gnuplot_quote("bode.csv"), gnuplot_quote("bode.csv"));
  std::vector<std::string> files;
  for (const auto& [ext, term] : kTerminals) {
    const std::string name = std::string("bode.") + ext;
    g += fmt::format("\n{}\nset output {}\n{}set output\n", term, gnuplot_quote(io::pending_name(name)), body);
    files.push_back(name);
  }
  io::run_gnuplot(dir, "bode.gp", g, files);
  for (const std::string& f : loop_figures(dir, r)) files.push_back(f);
  return files;
}

std::string linearization_text(const Scenario& s, const LinearizationReport& r) {
  const Linearization& l = r.lin;
  std::string t = fmt::format("ehsctl linearize: {} ({}, {} plant) at {}\n", s.name, s.controller_type.name(),
                              s.plant.is_paper_plant() ? "paper" : "rig", r.at);
  t += "  operating point: " + l.point.held + "\n   ";
  for (std::size_t i = 0; i < l.closed_loop.n(); ++i) {
    t += fmt::format(" {} = {:.6g} {}{}", l.closed_loop.states[i].name, l.point.x[i < l.point.x.size() ? i : 0],
                     l.closed_loop.states[i].unit, i + 1 < l.closed_loop.n() ? "," : "");
  }
  t += fmt::format("; y_d = {:.6g} m, u = {:.6g} m\n", l.point.ref.y_m, l.point.u_m);
  for (const auto& n : l.notes) t += "  note: " + n + "\n";
  t += fmt::format("closed loop (y_d -> y), {} states, eigenvalues:\n", l.closed_loop.n());
  double fastest = 0.0;
  for (const Pole& p : r.plant_poles) fastest = std::max(fastest, std::abs(p.value));
  t += poles_table(r.closed_loop_poles, l.closed_loop.states, fastest);
  const std::size_t unstable = unstable_count(r.closed_loop_poles);  // as the table marks them
  std::size_t layers = 0;
  for (const Pole& p : r.closed_loop_poles) layers += std::abs(p.value) > kLayerFactor * fastest ? 1U : 0U;
  if (unstable > 0) {
    t += fmt::format("  unstable: {} eigenvalue(s) in the right half-plane: the loop diverges from this point in the "
                     "linear sense (its margins below say by how much)\n",
                     unstable);
  }
  if (layers > 0) {
    t += fmt::format("  layer: faster than {} times the plant's fastest mode ({} /s): a boundary layer's linearised "
                     "gain (a relay inside its layer), not a mode of the hydraulics\n",
                     kLayerFactor, num(fastest));
  }
  t += fmt::format("plant (u -> y), {} states, eigenvalues:\n", l.plant.n());
  t += poles_table(r.plant_poles, l.plant.states);
  t += fmt::format("closed-loop bandwidth (-3 dB): {} Hz", num(r.closed_loop_bandwidth_hz));
  if (!std::isfinite(r.closed_loop_bandwidth_hz) && !r.f_hz.empty()) {
    t += fmt::format(" (above {} Hz, the grid's end)", num(r.f_hz.back()));
  } else if (2.0 * std::numbers::pi * r.closed_loop_bandwidth_hz > kLayerFactor * fastest) {
    t += " (a boundary layer's pole sets it, not the loop's physics: see \"layer\" above)";
  }
  t += "\n";
  t += margins_text(r.margins);
  return t;
}

std::vector<std::string> write_frf_outputs(const std::filesystem::path& dir, const Scenario& s, const FrfReport& r,
                                           bool figures) {
  const FrfEstimate& cl = r.result.closed_loop;
  const FrfEstimate& pl = r.result.plant;
  const auto cl_ph = unwrapped_phase_deg(cl.frf.h), pl_ph = unwrapped_phase_deg(pl.frf.h);
  std::string csv =
      "f_hz,closed_loop_magnitude_db,closed_loop_phase_deg,closed_loop_coherence,closed_loop_valid,"
      "plant_magnitude_db,plant_phase_deg,plant_coherence,plant_valid,y_d_psd_m2_hz\n";
  const auto cell = [](double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string("NaN"); };
  for (std::size_t b = 1; b < cl.frf.f_hz.size(); ++b) {
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", cl.frf.f_hz[b], cell(20.0 * std::log10(std::abs(cl.frf.h[b]))),
                       cell(cl_ph[b]), cell(cl.frf.coherence[b]), cl.valid[b] ? 1 : 0,
                       cell(20.0 * std::log10(std::abs(pl.frf.h[b]))), cell(pl_ph[b]), cell(pl.frf.coherence[b]),
                       pl.valid[b] ? 1 : 0, cell(cl.spectra.pxx[b]));
  }
  io::write_file_atomically(dir / "frf.csv", csv);
  const auto at = [](std::complex<double> h) {
    return json{{"magnitude_db", 20.0 * std::log10(std::abs(h))}, {"phase_deg", std::arg(h) * 180.0 / std::numbers::pi},
                {"phase_lag_deg", -std::arg(h) * 180.0 / std::numbers::pi}};
  };
  std::size_t cl_valid = 0, pl_valid = 0;
  for (std::size_t b = 0; b < cl.valid.size(); ++b) {
    cl_valid += cl.valid[b] ? 1U : 0U;
    pl_valid += pl.valid[b] ? 1U : 0U;
  }
  json doc = {
      {"scenario", s.name},
      {"controller", std::string(s.controller_type.name())},
      {"reference", std::string(s.reference.type.name())},
      {"method", "Welch: segments with 50 % overlap, mean removed, windowed; H1 = Pxy/Pxx, coherence = "
                 "|Pxy|^2/(Pxx Pyy) (ehs/freq/welch.hpp)"},
      {"estimates", {{"closed_loop", "y_d -> y"}, {"plant", "u_sat -> y (the loop's plant, from the same run)"}}},
      {"samples", r.samples},
      {"sample_rate_hz", r.fs_hz},
      {"segments", cl.spectra.segments},
      {"segment_length", cl.spectra.segment_length},
      {"resolution_hz", cl.spectra.resolution_hz},
      {"window", r.options.window == Window::hann ? "hann" : "rectangular"},
      {"overlap", 0.5},
      {"min_coherence", r.options.min_coherence},
      {"valid_bins", {{"closed_loop", cl_valid}, {"plant", pl_valid}}},
      {"valid_band_hz", {r.result.lowest_valid_hz, r.result.highest_valid_hz}},
      {"bandwidth_hz", r.result.bandwidth_hz},
      {"bandwidth_note", std::isfinite(r.result.bandwidth_hz)
                             ? "closed loop -3 dB below its lowest valid bin"
                             : "not reached within the valid band: the bandwidth is above valid_band_hz[1]"},
      {"at_frequency_hz", r.at_frequency_hz},
      {"closed_loop_at", at(r.closed_loop_at)},
      {"plant_at", at(r.plant_at)},
  };
  io::write_file_atomically(dir / "summary.json", doc.dump(2) + "\n");
  if (!figures) return {};
  using io::gnuplot_quote;
  std::string g = "# Frequency responses estimated by ehsctl frf, from frf.csv. Run again with: gnuplot frf.gp\n"
                  "set datafile separator ','\nset datafile missing 'NaN'\nset grid lw 0.5 lc rgb '#d0d0d0'\n"
                  "set logscale x\nset key box opaque samplen 2.5\n";
  const std::string f = gnuplot_quote("frf.csv");
  // One frequency axis for the three panels: the valid bins of either estimate, and up to twice
  // beyond them, so that the coherence shows where it falls without stretching the others.
  double f_lo = std::numeric_limits<double>::infinity(), f_hi = 0.0;
  for (std::size_t b = 1; b < cl.frf.f_hz.size(); ++b) {
    if (!cl.valid[b] && !pl.valid[b]) continue;
    f_lo = std::min(f_lo, cl.frf.f_hz[b]);
    f_hi = std::max(f_hi, cl.frf.f_hz[b]);
  }
  if (cl.frf.f_hz.size() > 1) {
    if (!(f_hi > 0.0)) {
      f_lo = cl.frf.f_hz[1];
      f_hi = cl.frf.f_hz.back();
    }
    g += fmt::format("set xrange [{}:{}]\n", num(f_lo / 1.5), num(std::min(2.0 * f_hi, cl.frf.f_hz.back())));
  }
  const std::string body = fmt::format(
      "set multiplot layout 3,1 title 'Estimated frequency responses ({1} segments, {2} Hz resolution)'\n"
      "set ylabel 'magnitude [dB]'\nset xlabel ''\n"
      "plot {0} u 1:($5>0?$2:1/0) w lp pt 7 ps 0.4 lw 1.5 lc rgb '#1f77b4' t 'closed loop y/y_d', "
      "'' u 1:($9>0?$6:1/0) w lp pt 7 ps 0.4 lw 1.5 lc rgb '#d62728' t 'plant y/u_{{sat}}'\n"
      "set ylabel 'phase [deg]'\n"
      "plot {0} u 1:($5>0?$3:1/0) w lp pt 7 ps 0.4 lw 1.5 lc rgb '#1f77b4' t 'closed loop', "
      "'' u 1:($9>0?$7:1/0) w lp pt 7 ps 0.4 lw 1.5 lc rgb '#d62728' t 'plant'\n"
      "set ylabel 'coherence'\nset xlabel 'f [Hz]'\nset yrange [0:1.05]\n"
      "plot {0} u 1:4 w l lw 1.5 lc rgb '#1f77b4' t 'closed loop', '' u 1:8 w l lw 1.5 lc rgb '#d62728' t 'plant'\n"
      "unset multiplot\nset yrange [*:*]\n",
      f, cl.spectra.segments, num(cl.spectra.resolution_hz));
  std::vector<std::string> files;
  for (const auto& [ext, term] : kTerminals) {
    const std::string name = std::string("frf.") + ext;
    g += fmt::format("\n{}\nset output {}\n{}set output\n", term, gnuplot_quote(io::pending_name(name)), body);
    files.push_back(name);
  }
  io::run_gnuplot(dir, "frf.gp", g, files);
  return files;
}

std::string frf_text(const Scenario& s, const FrfReport& r) {
  const auto& cl = r.result.closed_loop;
  std::string t = fmt::format("ehsctl frf: {} ({}, reference {}), {} samples at {} Hz, {} segments of {} ({} Hz)\n",
                              s.name, s.controller_type.name(), s.reference.type.name(), r.samples, num(r.fs_hz),
                              cl.spectra.segments, cl.spectra.segment_length, num(cl.spectra.resolution_hz));
  t += fmt::format("  valid band (coherence >= {}): {} - {} Hz\n", r.options.min_coherence,
                   num(r.result.lowest_valid_hz), num(r.result.highest_valid_hz));
  t += fmt::format("  closed-loop bandwidth (-3 dB): {}\n",
                   std::isfinite(r.result.bandwidth_hz) ? num(r.result.bandwidth_hz) + " Hz"
                                                        : "above " + num(r.result.highest_valid_hz) + " Hz");
  t += fmt::format("  at {} Hz: closed loop {} dB, phase lag {} deg; plant {} dB, phase {} deg\n",
                   num(r.at_frequency_hz), num(20.0 * std::log10(std::abs(r.closed_loop_at))),
                   num(-std::arg(r.closed_loop_at) * 180.0 / std::numbers::pi),
                   num(20.0 * std::log10(std::abs(r.plant_at))), num(std::arg(r.plant_at) * 180.0 / std::numbers::pi));
  return t;
}

LinearizationReport run_linearize(const Scenario& s, const LinearizeRequest& request) {
  const LinearizeAt at = parse_linearize_at(request.at);
  const std::vector<double> grid = log_grid(request.f_min_hz, request.f_max_hz, request.per_decade);
  if (at.kind == LinearizeAt::Kind::position && !(at.value >= 0.0 && at.value <= s.plant.stroke_m)) {
    throw ArgumentError(kAtArgument, "y=" + check::format_value(at.value),
                        "Y must be in [0, plant.stroke_m = " + check::format_value(s.plant.stroke_m) + "] m");
  }
  return analyse(linearize_scenario(s, at), request.at, grid,
                 s.sim.mode == SimMode::sampled ? s.sim.sample_time_s : 0.0);
}

FrfReport run_frf(const Scenario& s, const FrfRequest& q, const std::string& source) {
  FrfOptions fo;
  fo.window = parse_window(q.window);  // throws, naming the allowed windows
  if (q.segments < 2 || q.segments > 10000) {
    // One segment has no average: its coherence |P_xy|²/(P_xx P_yy) is 1 at every bin whatever
    // the data, so every bin would pass as valid and the estimate would carry no error measure.
    throw ArgumentError(kSegmentsArgument, std::to_string(q.segments),
                        "allowed 2 to 10000 (the coherence needs an average over segments: with one it is 1 at every "
                        "frequency, whatever the data)");
  }
  if (!(q.min_coherence >= 0.0 && q.min_coherence <= 1.0)) {
    throw ArgumentError(kMinCoherenceArgument, fmt::format("{}", q.min_coherence), "allowed [0, 1]");
  }
  fo.segments = q.segments;
  fo.min_coherence = q.min_coherence;
  const std::string kind(s.reference.type.name());
  if (kind != "chirp" && kind != "multisine") {
    throw std::invalid_argument(fmt::format("{}: reference.type = \"{}\": frf needs a broadband excitation; allowed: {}",
                                            source, kind, kFrfReferences));
  }
  if (!(q.skip_s >= 0.0 && q.skip_s < s.sim.duration_s)) {
    throw ArgumentError(kSkipArgument, fmt::format("{} s", q.skip_s),
                        fmt::format("allowed [0, simulation.duration_s = {}) s", s.sim.duration_s));
  }
  const double fs = 1.0 / s.sim.output_interval_s;
  if (!(q.at_frequency_hz >= 0.0 && q.at_frequency_hz < 0.5 * fs)) {
    throw ArgumentError(kAtFrequencyArgument, fmt::format("{} Hz", q.at_frequency_hz),
                        fmt::format("allowed (0, {}) Hz (below the Nyquist frequency of "
                                    "simulation.output_interval_s = {} s)",
                                    0.5 * fs, s.sim.output_interval_s));
  }
  const double samples = std::floor((s.sim.duration_s - q.skip_s) * fs + 1e-9) + 1.0;
  const double segments = static_cast<double>(q.segments);
  if (2.0 * std::floor(samples / (segments + 1.0)) < 8.0) {
    throw ArgumentError(kSegmentsArgument, std::to_string(q.segments),
                        fmt::format("{} samples leave fewer than 8 per segment; allowed at most {}", samples,
                                    std::max(2.0, std::floor(samples / 4.0) - 1.0)));
  }
  const FrfSignals sig = record_frf_signals(s, q.skip_s);
  if (sig.sim.status != SimStatus::ok) {
    throw FrfRunStopped(fmt::format("the run stopped early: {}; nothing written", io::describe_stop(sig.sim)));
  }
  FrfReport report;
  report.result = estimate_frf(sig, fo);
  report.options = fo;
  report.samples = sig.y_m.size();
  report.fs_hz = sig.fs_hz;
  const double lo = report.result.lowest_valid_hz, hi = report.result.highest_valid_hz;
  if (!std::isfinite(lo)) {
    // Why, in the numbers the user can change: how often the spool sat at its limits (a
    // saturated loop is not linear) and the reference's amplitude.
    const SpoolLimits& spool = s.nominal().spool;
    std::size_t at_limit = 0;
    for (const double u : sig.u_sat_m) at_limit += (u >= spool.upper_m || u <= spool.lower_m) ? 1U : 0U;
    const double fraction = sig.u_sat_m.empty() ? 0.0 : static_cast<double>(at_limit) / static_cast<double>(sig.u_sat_m.size());
    const double amplitude = kind == "chirp" ? s.reference.params_of<Chirp>().amplitude_m : 0.0;
    std::string hint;
    if (fraction > 0.01) {
      hint = fmt::format("; the spool sat at its limits in {:.1f} % of the samples, where the loop is not linear: "
                         "lower the reference's amplitude{} (scenarios/small_chirp.toml excites with 1e-5 m about "
                         "mid-stroke)",
                         100.0 * fraction,
                         amplitude > 0.0 ? fmt::format(" (reference.amplitude_m = {} m)", amplitude) : std::string());
    } else {
      hint = "; a smaller amplitude, more --segments or a lower --min-coherence may find a band";
    }
    throw ArgumentError(kMinCoherenceArgument, fmt::format("{}", q.min_coherence),
                        "no frequency bin reaches that coherence: the run excites nothing linear enough to estimate" +
                            hint + "; nothing written");
  }
  report.at_frequency_hz = q.at_frequency_hz > 0.0 ? q.at_frequency_hz : std::sqrt(lo * hi);
  if (report.at_frequency_hz < lo || report.at_frequency_hz > hi) {
    throw ArgumentError(kAtFrequencyArgument, fmt::format("{} Hz", report.at_frequency_hz),
                        fmt::format("outside the valid band {} - {} Hz (coherence >= {}); nothing written", lo, hi,
                                    q.min_coherence));
  }
  report.closed_loop_at = interpolate(report.result.closed_loop.frf, report.at_frequency_hz);
  report.plant_at = interpolate(report.result.plant.frf, report.at_frequency_hz);
  return report;
}

}  // namespace ehs::freq
