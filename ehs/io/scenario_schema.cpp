#include "ehs/io/scenario_schema.hpp"

#include <algorithm>
#include <cmath>

#include "ehs/core/validation.hpp"

namespace ehs::io {

namespace {

using Get = std::function<FieldValue(const Scenario&)>;
using Set = std::function<void(Scenario&, const FieldValue&)>;

// A number field bound to one double of the Scenario.
template <typename Access>
FieldSpec number(std::string_view section, std::string_view key, std::string_view unit,
                 std::string_view allowed, std::string_view doc, Access access) {
  FieldSpec f;
  f.section = section;
  f.key = key;
  f.kind = ValueKind::number;
  f.unit = unit;
  f.allowed = allowed;
  f.doc = doc;
  f.get = [access](const Scenario& s) -> FieldValue { return access(const_cast<Scenario&>(s)); };
  f.set = [access](Scenario& s, const FieldValue& v) { access(s) = std::get<double>(v); };
  return f;
}

FieldSpec choice(std::string_view section, std::string_view key, std::string_view doc,
                 std::vector<std::string_view> choices, Get get, Set set) {
  FieldSpec f;
  f.section = section;
  f.key = key;
  f.kind = ValueKind::choice;
  f.unit = "-";
  f.doc = doc;
  f.choices = std::move(choices);
  f.get = std::move(get);
  f.set = std::move(set);
  return f;
}

std::vector<FieldSpec> make_fields() {
  std::vector<FieldSpec> f;
  // ---- top level
  {
    FieldSpec name;
    name.section = "";
    name.key = "name";
    name.kind = ValueKind::text;
    name.unit = "-";
    name.allowed = "non-empty; letters, digits, '_', '-', '.'";
    name.doc = "Name of the study, as summary.json and the tables show it.";
    name.get = [](const Scenario& s) -> FieldValue { return s.name; };
    name.set = [](Scenario& s, const FieldValue& v) { s.name = std::get<std::string>(v); };
    f.push_back(std::move(name));
  }
  // ---- [plant]: eqs. (1)-(2), Table I
  f.push_back(number("plant", "mass_kg", "kg", "> 0", "Load mass m (eq. 1).",
                     [](Scenario& s) -> double& { return s.plant.mass_kg; }));
  f.push_back(number("plant", "damping_n_s_m", "N·s/m", ">= 0", "Viscous damping b (eq. 1).",
                     [](Scenario& s) -> double& { return s.plant.damping_n_s_m; }));
  f.push_back(number("plant", "stiffness_n_m", "N/m", ">= 0", "Load spring constant k (eq. 1).",
                     [](Scenario& s) -> double& { return s.plant.stiffness_n_m; }));
  f.push_back(number("plant", "piston_area_m2", "m²", "> 0", "Piston area A_p (eqs. 1-2).",
                     [](Scenario& s) -> double& { return s.plant.piston_area_m2; }));
  f.push_back(number("plant", "load_force_n", "N", "finite", "Constant external load F_L (eq. 1).",
                     [](Scenario& s) -> double& { return s.plant.load_force_n; }));
  f.push_back(number("plant", "bulk_modulus_pa", "Pa", "> 0", "Effective bulk modulus β_e (eq. 2).",
                     [](Scenario& s) -> double& { return s.plant.bulk_modulus_pa; }));
  f.push_back(number("plant", "half_volume_m3", "m³", "> 0", "Half-volume of the cylinder V_t (eq. 2).",
                     [](Scenario& s) -> double& { return s.plant.half_volume_m3; }));
  f.push_back(number("plant", "leakage_m3_s_pa", "m³/(s·Pa)", ">= 0",
                     "Total leakage coefficient C_tl (eq. 2).",
                     [](Scenario& s) -> double& { return s.plant.leakage_m3_s_pa; }));
  f.push_back(number("plant", "oil_density_kg_m3", "kg/m³", "> 0", "Oil density ρ (eq. 2).",
                     [](Scenario& s) -> double& { return s.plant.oil_density_kg_m3; }));
  f.push_back(number("plant", "supply_pressure_pa", "Pa", "> 0", "Supply pressure p_s (eq. 2); 40e5 = 40 bar.",
                     [](Scenario& s) -> double& { return s.plant.supply_pressure_pa; }));
  // ---- [valve]: the servo-valve and its saturation, eqs. (2), (8)
  f.push_back(choice("valve", "law",
                     "Load-flow law: \"signed\" = √(p_s − sgn(x_v)·p_L), flow reverses with the spool "
                     "(DESIGN.md §1); \"unsigned\" = √(p_s − p_L), for the sensitivity study only.",
                     {"signed", "unsigned"},
                     [](const Scenario& s) -> FieldValue { return std::string(to_string(s.plant.valve_law)); },
                     [](Scenario& s, const FieldValue& v) { s.plant.valve_law = parse_valve_law(std::get<std::string>(v)); }));
  f.push_back(number("valve", "discharge_coeff", "-", "> 0", "Discharge coefficient C_d (eq. 2).",
                     [](Scenario& s) -> double& { return s.plant.discharge_coeff; }));
  f.push_back(number("valve", "area_gradient_m", "m", "> 0", "Area gradient of the spool ω (eq. 2).",
                     [](Scenario& s) -> double& { return s.plant.area_gradient_m; }));
  f.push_back(number("valve", "spool_lower_m", "m", "< 0", "Lower spool limit u_l of sat(u) (eq. 8).",
                     [](Scenario& s) -> double& { return s.plant.spool.lower_m; }));
  f.push_back(number("valve", "spool_upper_m", "m", "> 0", "Upper spool limit u_u of sat(u) (eq. 8).",
                     [](Scenario& s) -> double& { return s.plant.spool.upper_m; }));
  // ---- [controller]: eqs. (11)-(27)
  f.push_back(choice("controller", "type", "The control law.", {"robust_nn_backstepping"},
                     [](const Scenario&) -> FieldValue { return std::string(RobustNnBackstepping::kName); },
                     [](Scenario&, const FieldValue&) {}));
  {
    FieldSpec nn;
    nn.section = "controller";
    nn.key = "nn_enabled";
    nn.kind = ValueKind::boolean;
    nn.unit = "-";
    nn.allowed = "true or false";
    nn.doc = "true: the NN compensator δ̂ = ŵ σ(z) of eq. (26) is on; false: the paper's \"without NN\" case.";
    nn.get = [](const Scenario& s) -> FieldValue { return s.controller.nn_enabled; };
    nn.set = [](Scenario& s, const FieldValue& v) { s.controller.nn_enabled = std::get<bool>(v); };
    f.push_back(std::move(nn));
  }
  f.push_back(number("controller", "k_e", "1/s", "> 0", "Gain k_e of r = ė + k_e e (eq. 12).",
                     [](Scenario& s) -> double& { return s.controller.k_e; }));
  f.push_back(number("controller", "k_r", "Pa·s/m", "> 0", "Gain k_r of the virtual pressure p_Ld (eq. 18).",
                     [](Scenario& s) -> double& { return s.controller.k_r; }));
  f.push_back(number("controller", "k_z", "m/√Pa", "> 0", "Gain k_z of the control law (eq. 25).",
                     [](Scenario& s) -> double& { return s.controller.k_z; }));
  f.push_back(number("controller", "gamma_w", "m/(√Pa·s)", "> 0", "Adaptation gain γ_w (eq. 27).",
                     [](Scenario& s) -> double& { return s.controller.gamma_w; }));
  f.push_back(number("controller", "k_w", "-", "> 0", "Leakage gain k_w of the weight update (eq. 27).",
                     [](Scenario& s) -> double& { return s.controller.k_w; }));
  f.push_back(number("controller", "rho_r", "Pa", "> 0", "Bound ρ_r on |f_r| (eqs. 15, 18).",
                     [](Scenario& s) -> double& { return s.controller.rho_r; }));
  f.push_back(number("controller", "rho_z", "m·√Pa", "> 0", "Bound ρ_z on |f_z| (eqs. 22, 25).",
                     [](Scenario& s) -> double& { return s.controller.rho_z; }));
  f.push_back(number("controller", "eps_r", "Pa·m/s", "> 0", "ε_r of the robust term (eq. 18).",
                     [](Scenario& s) -> double& { return s.controller.eps_r; }));
  f.push_back(number("controller", "eps_z", "m·Pa^1.5", "> 0", "ε_z of the robust term (eq. 25).",
                     [](Scenario& s) -> double& { return s.controller.eps_z; }));
  f.push_back(number("controller", "xi", "(m/s)²", "> 0",
                     "ξ of |r|_ξ = √(r² + ξ) − √ξ (eq. 18); not given by the paper (DESIGN.md §3).",
                     [](Scenario& s) -> double& { return s.controller.xi; }));
  f.push_back(number("controller", "sigma_input_scale_per_pa", "1/Pa", "> 0",
                     "Input scale s of σ(z) = tanh(s·z) (eq. 26, DESIGN.md §7).",
                     [](Scenario& s) -> double& { return s.controller.sigma_input_scale_per_pa; }));
  f.push_back(number("controller", "weight_bound", "m·√Pa", "> 0, or inf",
                     "Projection bound w̄ on |ŵ|; inf (the paper's) turns the projection off.",
                     [](Scenario& s) -> double& { return s.controller.weight_bound; }));
  f.push_back(number("controller", "w_hat_initial", "m·√Pa", "finite, |ŵ(0)| <= weight_bound",
                     "Initial NN weight ŵ(0) (DESIGN.md §4).",
                     [](Scenario& s) -> double& { return s.controller.w_hat_initial; }));
  f.push_back(number("controller", "theta_floor_pa", "Pa", "> 0",
                     "Floor on θ_z0's argument p_s − sgn(v)·p_L, keeps u finite (DESIGN.md §2).",
                     [](Scenario& s) -> double& { return s.controller.theta_floor_pa; }));
  f.push_back(number("controller", "supply_pressure_pa", "Pa", "> 0",
                     "Supply pressure the controller assumes; defaults to plant.supply_pressure_pa.",
                     [](Scenario& s) -> double& { return s.controller.supply_pressure_pa; }));
  f.push_back(choice("controller", "valve_law",
                     "Valve law the controller's θ_z0 assumes; defaults to valve.law.", {"signed", "unsigned"},
                     [](const Scenario& s) -> FieldValue { return std::string(to_string(s.controller.valve_law)); },
                     [](Scenario& s, const FieldValue& v) { s.controller.valve_law = parse_valve_law(std::get<std::string>(v)); }));
  // ---- [reference]: y_d and its derivatives
  f.push_back(choice("reference", "type", "The reference trajectory: y_d = offset + amplitude·sin(2π f t + phase).",
                     {"sinusoid"}, [](const Scenario&) -> FieldValue { return std::string("sinusoid"); },
                     [](Scenario&, const FieldValue&) {}));
  f.push_back(number("reference", "offset_m", "m", "finite", "Offset c of y_d.",
                     [](Scenario& s) -> double& { return s.reference.offset_m; }));
  f.push_back(number("reference", "amplitude_m", "m", "finite", "Amplitude a of y_d.",
                     [](Scenario& s) -> double& { return s.reference.amplitude_m; }));
  f.push_back(number("reference", "frequency_hz", "Hz", ">= 0", "Frequency f of y_d.",
                     [](Scenario& s) -> double& { return s.reference.frequency_hz; }));
  f.push_back(number("reference", "phase_rad", "rad", "finite", "Phase φ of y_d.",
                     [](Scenario& s) -> double& { return s.reference.phase_rad; }));
  // ---- [initial_state]
  f.push_back(number("initial_state", "y_m", "m", "finite", "Initial piston position y(0).",
                     [](Scenario& s) -> double& { return s.sim.initial_state.y_m; }));
  f.push_back(number("initial_state", "v_m_s", "m/s", "finite", "Initial piston velocity ẏ(0).",
                     [](Scenario& s) -> double& { return s.sim.initial_state.v_m_s; }));
  f.push_back(number("initial_state", "p_L_pa", "Pa", "finite", "Initial load pressure p_L(0).",
                     [](Scenario& s) -> double& { return s.sim.initial_state.p_L_pa; }));
  // ---- [simulation]
  f.push_back(choice("simulation", "mode",
                     "\"continuous\": the paper's, the controller at every integrator stage; "
                     "\"sampled\": the controller every sample_time_s with a zero-order hold.",
                     {"continuous", "sampled"},
                     [](const Scenario& s) -> FieldValue { return std::string(to_string(s.sim.mode)); },
                     [](Scenario& s, const FieldValue& v) { s.sim.mode = parse_sim_mode(std::get<std::string>(v)); }));
  f.push_back(choice("simulation", "integrator",
                     "Continuous mode: \"rk4\", fixed-step classical Runge-Kutta at dt_s (DESIGN.md §6, the "
                     "reference); \"dopri5\", Dormand-Prince 5(4) with error control (rel_tol), dt_s its smallest step.",
                     {"rk4", "dopri5"},
                     [](const Scenario& s) -> FieldValue { return std::string(to_string(s.sim.integrator)); },
                     [](Scenario& s, const FieldValue& v) { s.sim.integrator = parse_integrator(std::get<std::string>(v)); }));
  f.push_back(number("simulation", "dt_s", "s", "> 0, divides duration_s and output_interval_s",
                     "Integration step.", [](Scenario& s) -> double& { return s.sim.dt_s; }));
  f.push_back(number("simulation", "sample_time_s", "s", ">= dt_s, a multiple of dt_s (sampled mode)",
                     "Controller period T_s in sampled mode.",
                     [](Scenario& s) -> double& { return s.sim.sample_time_s; }));
  f.push_back(number("simulation", "duration_s", "s", "> 0, a multiple of dt_s", "Horizon.",
                     [](Scenario& s) -> double& { return s.sim.duration_s; }));
  f.push_back(number("simulation", "output_interval_s", "s", ">= dt_s, a multiple of dt_s",
                     "Interval between rows of timeseries.csv.",
                     [](Scenario& s) -> double& { return s.sim.output_interval_s; }));
  f.push_back(number("simulation", "rel_tol", "-", "> 0 and < 1",
                     "dopri5: relative tolerance of the local error; absolute ones are rel_tol times 0.01 m, "
                     "0.01 m/s, 1e5 Pa and 1 (ŵ).",
                     [](Scenario& s) -> double& { return s.sim.rel_tol; }));
  f.push_back(number("simulation", "divergence_position_m", "m", "> 0",
                     "The run stops as diverged when |y| exceeds this or a state is not finite.",
                     [](Scenario& s) -> double& { return s.sim.divergence_position_m; }));
  // ---- [uncertainty]: for `ehsctl montecarlo`
  auto spread = [&f](std::string_view key, std::string_view unit, std::string_view doc, Spread UncertaintySpec::*m) {
    FieldSpec x;
    x.section = "uncertainty";
    x.key = key;
    x.kind = ValueKind::spread;
    x.unit = unit;
    x.allowed = "\"none\", \"uniform X%\", \"normal X%\", \"uniform X\", \"normal X\"";
    x.doc = doc;
    x.get = [m](const Scenario& s) -> FieldValue { return (s.uncertainty.*m).to_string(); };
    x.set = [m](Scenario& s, const FieldValue& v) { s.uncertainty.*m = parse_spread(std::get<std::string>(v)); };
    f.push_back(std::move(x));
  };
  spread("mass_kg", "kg", "Spread of the true m around plant.mass_kg (X% of it, or X kg).", &UncertaintySpec::mass);
  spread("damping_n_s_m", "N·s/m", "Spread of the true b.", &UncertaintySpec::damping);
  spread("bulk_modulus_pa", "Pa", "Spread of the true β_e.", &UncertaintySpec::bulk_modulus);
  spread("leakage_m3_s_pa", "m³/(s·Pa)", "Spread of the true C_tl.", &UncertaintySpec::leakage);
  spread("valve_gain", "-", "Spread of the true C_d·ω (drawn on valve.discharge_coeff).", &UncertaintySpec::valve_gain);
  spread("half_volume_m3", "m³", "Spread of the true V_t.", &UncertaintySpec::half_volume);
  spread("supply_pressure_pa", "Pa", "Spread of the true p_s (the controller keeps its nominal p_s).",
         &UncertaintySpec::supply_pressure);
  spread("load_force_n", "N", "Spread of the true F_L; the paper's is 0, so give it in N (\"uniform 50\").",
         &UncertaintySpec::load_force);
  // ---- [metrics]
  {
    FieldSpec w;
    w.section = "metrics";
    w.key = "windows_s";
    w.kind = ValueKind::windows;
    w.unit = "s";
    w.allowed = "pairs [t0, t1] with 0 <= t0 < t1 <= duration_s";
    w.doc = "Windows over which max |e| and RMS e are also reported; the paper's is [22, 23].";
    w.get = [](const Scenario& s) -> FieldValue { return s.windows; };
    w.set = [](Scenario& s, const FieldValue& v) { s.windows = std::get<std::vector<TimeWindow>>(v); };
    f.push_back(std::move(w));
  }
  return f;
}

// Optimal-string-alignment distance: insertions, deletions, substitutions and swaps of two
// neighbours ("mdoe" → "mode") each cost 1.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  std::vector<std::size_t> d((n + 1) * (m + 1));
  auto at = [&](std::size_t i, std::size_t j) -> std::size_t& { return d[i * (m + 1) + j]; };
  for (std::size_t i = 0; i <= n; ++i) at(i, 0) = i;
  for (std::size_t j = 0; j <= m; ++j) at(0, j) = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      at(i, j) = std::min({at(i - 1, j) + 1, at(i, j - 1) + 1, at(i - 1, j - 1) + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        at(i, j) = std::min(at(i, j), at(i - 2, j - 2) + 1);
      }
    }
  }
  return at(n, m);
}

std::string number_text(double v) {
  std::string t = check::format_value(v);
  // TOML needs a '.' or an exponent to read a float; "nan" and "inf" are TOML floats too.
  if (std::isfinite(v) && t.find_first_of(".e") == std::string::npos) t += ".0";
  return t;
}

std::string quoted(std::string_view s) {
  std::string out(1, '"');
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  out += '"';
  return out;
}

}  // namespace

std::string FieldSpec::full_key() const {
  if (section.empty()) return std::string(key);
  std::string k(section);
  k.append(".").append(key);
  return k;
}

const std::vector<FieldSpec>& scenario_fields() {
  static const std::vector<FieldSpec> fields = make_fields();
  return fields;
}

const std::vector<std::string_view>& scenario_sections() {
  static const std::vector<std::string_view> sections = [] {
    std::vector<std::string_view> out;
    for (const auto& f : scenario_fields()) {
      if (!f.section.empty() && std::find(out.begin(), out.end(), f.section) == out.end()) {
        out.push_back(f.section);
      }
    }
    return out;
  }();
  return sections;
}

const FieldSpec* find_field(std::string_view section, std::string_view key) {
  for (const auto& f : scenario_fields()) {
    if (f.section == section && f.key == key) return &f;
  }
  return nullptr;
}

std::string closest_match(std::string_view word, std::span<const std::string_view> candidates) {
  std::string best;
  std::size_t best_d = std::string_view::npos;
  for (const auto c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = std::string(c);
    }
  }
  const std::size_t limit = std::max<std::size_t>(1, std::min(word.size(), best.size()) / 3);
  return best_d <= limit ? best : std::string();
}

bool same_values(const Scenario& a, const Scenario& b, std::span<const std::string_view> sections,
                 std::span<const std::string_view> except) {
  for (const auto& f : scenario_fields()) {
    if (std::find(sections.begin(), sections.end(), f.section) == sections.end()) continue;
    const std::string key = f.full_key();
    if (std::find(except.begin(), except.end(), key) != except.end()) continue;
    if (f.get(a) != f.get(b)) return false;
  }
  return true;
}

std::string toml_text(const FieldValue& value) {
  if (const auto* d = std::get_if<double>(&value)) return number_text(*d);
  if (const auto* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
  if (const auto* s = std::get_if<std::string>(&value)) return quoted(*s);  // also spreads
  const auto& windows = std::get<std::vector<TimeWindow>>(value);
  std::string out(1, '[');
  for (std::size_t i = 0; i < windows.size(); ++i) {
    if (i > 0) out += ", ";
    out.append("[").append(number_text(windows[i].t0_s)).append(", ");
    out.append(number_text(windows[i].t1_s)).append("]");
  }
  out += ']';
  return out;
}

}  // namespace ehs::io
