#include "ehs/io/scenario_schema.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <initializer_list>
#include <optional>

#include "ehs/core/parameters.hpp"
#include "ehs/core/sim/integrator_choice.hpp"

#include "ehs/core/validation.hpp"

namespace ehs::io {

namespace {

using Get = std::function<FieldValue(const Scenario&)>;
using Set = std::function<void(Scenario&, const FieldValue&)>;

// A field's description, without its accessors.
FieldSpec field(std::string_view section, std::string_view key, ValueKind kind, std::string_view unit,
                std::string_view allowed, std::string_view doc) {
  FieldSpec f;
  f.section = section;
  f.key = key;
  f.kind = kind;
  f.unit = unit;
  f.allowed = allowed;
  f.doc = doc;
  return f;
}

// A number field bound to one double of the Scenario.
template <typename Access>
FieldSpec number(std::string_view section, std::string_view key, std::string_view unit,
                 std::string_view allowed, std::string_view doc, Access access) {
  FieldSpec f = field(section, key, ValueKind::number, unit, allowed, doc);
  f.get = [access](const Scenario& s) -> FieldValue { return access(const_cast<Scenario&>(s)); };
  f.set = [access](Scenario& s, const FieldValue& v) { access(s) = std::get<double>(v); };
  return f;
}

FieldSpec choice(std::string_view section, std::string_view key, std::string_view doc,
                 std::vector<std::string_view> choices, Get get, Set set) {
  FieldSpec f = field(section, key, ValueKind::choice, "-", "", doc);
  f.choices = std::move(choices);
  f.get = std::move(get);
  f.set = std::move(set);
  return f;
}

// An array-of-numbers field bound to one std::vector<double> of the Scenario.
template <typename Access>
FieldSpec numbers(std::string_view section, std::string_view key, std::string_view unit,
                  std::string_view allowed, std::string_view doc, Access access) {
  FieldSpec f = field(section, key, ValueKind::numbers, unit, allowed, doc);
  f.get = [access](const Scenario& s) -> FieldValue { return access(const_cast<Scenario&>(s)); };
  f.set = [access](Scenario& s, const FieldValue& v) { access(s) = std::get<std::vector<double>>(v); };
  return f;
}

// A choice field for an enum with to_string() and a parser.
template <typename Access, typename Parse>
FieldSpec enum_choice(std::string_view section, std::string_view key, std::string_view doc,
                      std::vector<std::string_view> choices, Access access, Parse parse) {
  return choice(
      section, key, doc, std::move(choices),
      [access](const Scenario& s) -> FieldValue { return std::string(to_string(access(const_cast<Scenario&>(s)))); },
      [access, parse](Scenario& s, const FieldValue& v) { access(s) = parse(std::get<std::string>(v)); });
}

// Text made while building the schema, kept for the program's life (FieldSpec holds views).
std::string_view kept(std::string text) {
  static std::deque<std::string> store;
  return store.emplace_back(std::move(text));
}

// A member reached by a path of member pointers: follow(o, &T::a, &A::b) is o.a.b.
template <class Obj, class P, class... Ps>
auto& follow(Obj& o, P p, Ps... ps) {
  if constexpr (sizeof...(Ps) == 0) {
    return o.*p;
  } else {
    return follow(o.*p, ps...);
  }
}

// Adds a field; a key declared twice (a reference key that several kinds share) keeps the first
// declaration's text and getter, and its setter then sets both.
void add_field(std::vector<FieldSpec>& fields, FieldSpec f) {
  for (auto& g : fields) {
    if (g.section == f.section && g.key == f.key) {
      g.set = [first = std::move(g.set), second = std::move(f.set)](Scenario& s, const FieldValue& v) {
        first(s, v);
        second(s, v);
      };
      return;
    }
  }
  fields.push_back(std::move(f));
}

// The visitor of parameters.hpp: turns a struct's describe() into fields of the schema, each
// reaching the struct in a Scenario through `access`.
template <class T, class Access>
class SchemaVisitor {
 public:
  using Names = std::initializer_list<std::string_view>;
  SchemaVisitor(std::vector<FieldSpec>& fields, Access access) : fields_(fields), access_(access) {}

  void section(std::string_view name) { section_ = name; }

  template <class... Path>
  void number(std::string_view key, std::string_view unit, std::string_view allowed, std::string_view doc,
              Path... path) {
    number(key, unit, allowed, doc, ParameterTags{}, path...);
  }
  template <class... Path>
  void number(std::string_view key, std::string_view unit, std::string_view allowed, std::string_view doc,
              ParameterTags tags, Path... path) {
    const Access access = access_;
    FieldSpec f = io::number(section_, key, unit, allowed, doc,
                             [access, path...](Scenario& s) -> double& { return follow(access(s), path...); });
    f.tags = tags;
    add_field(fields_, std::move(f));
  }

  void flag(std::string_view key, std::string_view doc, bool T::*m, ParameterTags tags = {}) {
    const Access access = access_;
    FieldSpec f = field(section_, key, ValueKind::boolean, "-", "true or false", doc);
    f.get = [access, m](const Scenario& s) -> FieldValue { return access(const_cast<Scenario&>(s)).*m; };
    f.set = [access, m](Scenario& s, const FieldValue& v) { access(s).*m = std::get<bool>(v); };
    f.tags = tags;
    add_field(fields_, std::move(f));
  }

  template <class E, class Parse>
  void choice(std::string_view key, std::string_view doc, Names names, E T::*m, Parse parse,
              ParameterTags tags = {}) {
    choice_of(key, doc, std::vector<std::string_view>(names), m, parse, tags);
  }
  /// A choice among a registry's names (plant_components.hpp).
  template <class E, class Parse, std::size_t N>
  void choice(std::string_view key, std::string_view doc, const std::array<std::string_view, N>& names, E T::*m,
              Parse parse, ParameterTags tags = {}) {
    choice_of(key, doc, std::vector<std::string_view>(names.begin(), names.end()), m, parse, tags);
  }
  template <class E, class Parse>
  void choice_of(std::string_view key, std::string_view doc, std::vector<std::string_view> names, E T::*m,
                 Parse parse, ParameterTags tags) {
    const Access access = access_;
    FieldSpec f = enum_choice(section_, key, doc, std::move(names),
                              [access, m](Scenario& s) -> E& { return access(s).*m; }, parse);
    f.tags = tags;
    add_field(fields_, std::move(f));
  }

  void numbers(std::string_view key, std::string_view unit, std::string_view allowed, std::string_view doc,
               std::vector<double> T::*m) {
    const Access access = access_;
    add_field(fields_, io::numbers(section_, key, unit, allowed, doc,
                                   [access, m](Scenario& s) -> std::vector<double>& { return access(s).*m; }));
  }

  template <class I>
  void integer(std::string_view key, std::uint64_t min, std::uint64_t max, std::string_view doc, I T::*m) {
    const Access access = access_;
    // "0 or 1", or "an integer in [0, 2^53]"
    const std::string hi = max == (std::uint64_t{1} << 53) ? std::string("2^53") : std::to_string(max);
    FieldSpec f = field(section_, key, ValueKind::integer, "-",
                        kept(max == min + 1 ? std::to_string(min) + " or " + hi
                                            : "an integer in [" + std::to_string(min) + ", " + hi + "]"),
                        doc);
    f.min_value = static_cast<double>(min);
    f.max_value = static_cast<double>(max);
    f.get = [access, m](const Scenario& s) -> FieldValue {
      return static_cast<double>(access(const_cast<Scenario&>(s)).*m);
    };
    f.set = [access, m](Scenario& s, const FieldValue& v) { access(s).*m = static_cast<I>(std::get<double>(v)); };
    add_field(fields_, std::move(f));
  }

  void text(std::string_view key, std::string_view allowed, std::string_view doc, std::string T::*m) {
    const Access access = access_;
    FieldSpec f = field(section_, key, ValueKind::text, "-", allowed, doc);
    f.get = [access, m](const Scenario& s) -> FieldValue { return access(const_cast<Scenario&>(s)).*m; };
    f.set = [access, m](Scenario& s, const FieldValue& v) { access(s).*m = std::get<std::string>(v); };
    add_field(fields_, std::move(f));
  }

  // An override of the nominal plant's value: reads as the value in force.
  void number_or_plant(std::string_view key, std::string_view unit, std::string_view allowed, std::string_view doc,
                       std::optional<double> T::*m, double ActuatorParams::*plant) {
    const Access access = access_;
    FieldSpec f = field(section_, key, ValueKind::number, unit, allowed, doc);
    f.get = [access, m, plant](const Scenario& s) -> FieldValue {
      return (access(const_cast<Scenario&>(s)).*m).value_or(s.nominal().*plant);
    };
    f.set = [access, m](Scenario& s, const FieldValue& v) { access(s).*m = std::get<double>(v); };
    add_field(fields_, std::move(f));
  }

  template <class E, class Parse>
  void choice_or_plant(std::string_view key, std::string_view doc, Names names, std::optional<E> T::*m,
                       Parse parse, E ActuatorParams::*plant) {
    const Access access = access_;
    add_field(fields_, io::choice(section_, key, doc, std::vector<std::string_view>(names),
                              [access, m, plant](const Scenario& s) -> FieldValue {
                                return std::string(to_string((access(const_cast<Scenario&>(s)).*m).value_or(s.nominal().*plant)));
                              },
                              [access, m, parse](Scenario& s, const FieldValue& v) {
                                access(s).*m = parse(std::get<std::string>(v));
                              }));
  }

 private:
  std::vector<FieldSpec>& fields_;
  Access access_;
  std::string_view section_;
};

// The fields of one parameter struct T, reached by `access` in a Scenario.
template <class T, class Access>
void describe_fields(std::vector<FieldSpec>& fields, Access access) {
  static_assert(DescribedParameters<T>);
  SchemaVisitor<T, Access> v(fields, access);
  T::describe(v);
}

std::vector<FieldSpec> make_fields() {
  std::vector<FieldSpec> f;
  // ---- top level
  {
    FieldSpec name = field("", "name", ValueKind::text, "-", "non-empty; letters, digits, '_', '-', '.'",
                           "Name of the study, as summary.json and the tables show it.");
    name.get = [](const Scenario& s) -> FieldValue { return s.name; };
    name.set = [](Scenario& s, const FieldValue& v) { s.name = std::get<std::string>(v); };
    f.push_back(std::move(name));
  }
  // ---- [plant] and [valve]: eqs. (1)-(2), (8), Table I
  describe_fields<ActuatorParams>(f, [](Scenario& s) -> ActuatorParams& { return s.plant; });
  // ---- [load]: F_L(t) on top of plant.load_force_n
  f.push_back(enum_choice("load", "type",
                          "External load F_L(t) = plant.load_force_n + \"constant\": 0, \"step\": step_n from "
                          "step_time_s on, \"sinusoid\": amplitude_n·sin(2π frequency_hz t), \"csv\": the samples "
                          "of load.file, interpolated. The controllers do not know it.",
                          {"constant", "step", "sinusoid", "csv"}, [](Scenario& s) -> LoadType& { return s.load.type; },
                          parse_load_type));
  f.push_back(number("load", "step_n", "N", "finite", "Load step ΔF (load.type = \"step\").",
                     [](Scenario& s) -> double& { return s.load.step_n; }));
  f.push_back(number("load", "step_time_s", "s", ">= 0", "Time of the load step.",
                     [](Scenario& s) -> double& { return s.load.step_time_s; }));
  f.push_back(number("load", "amplitude_n", "N", "finite", "Amplitude of the sinusoidal load.",
                     [](Scenario& s) -> double& { return s.load.amplitude_n; }));
  f.push_back(number("load", "frequency_hz", "Hz", ">= 0", "Frequency of the sinusoidal load.",
                     [](Scenario& s) -> double& { return s.load.frequency_hz; }));
  {
    FieldSpec file = field("load", "file", ValueKind::text, "-", "a CSV file of t [s], F_L [N] rows (csv)",
                           "csv: the load's samples ΔF(t), added to plant.load_force_n, relative to the scenario "
                           "file; read as reference.file is (docs/scenarios.md, CSV references), and they must "
                           "cover [0, simulation.duration_s].");
    file.get = [](const Scenario& s) -> FieldValue { return s.load.file; };
    file.set = [](Scenario& s, const FieldValue& v) { s.load.file = std::get<std::string>(v); };
    f.push_back(std::move(file));
  }
  f.push_back(enum_choice("load", "interpolation",
                          "csv: ΔF between the samples, as reference.interpolation: \"pchip\" (monotone, never "
                          "past the samples), \"cubic\" (natural spline) or \"linear\".",
                          {"pchip", "cubic", "linear"},
                          [](Scenario& s) -> TableInterpolation& { return s.load.interpolation; },
                          parse_table_interpolation));
  // ---- [controller], [pid], ...: the registry's controllers and their configurations
  {
    std::vector<std::string_view> names;
    std::string sections;
    for (const auto& info : kControllerInfos) names.push_back(info.name);
    ControllerConfigs{}.for_each([&sections](const auto& c) {
      sections.append(sections.empty() ? "[" : ", [").append(c.kSection).append("]");
    });
    const std::string_view doc = kept("The control law (`ehsctl controllers`). Its gains are in the sections " + sections + ".");
    f.push_back(enum_choice("controller", "type", doc, std::move(names),
                            [](Scenario& s) -> ControllerType& { return s.controller_type; }, parse_controller_type));
  }
  for_each_type(ControllerConfigList{}, [&f](auto config) {
    using C = typename decltype(config)::type;
    describe_fields<C>(f, [](Scenario& s) -> C& { return s.config<C>(); });
  });
  // ---- [reference]: the registry's kinds (ehs/core/reference/registry.hpp) and their keys
  {
    std::vector<std::string_view> names;
    std::string doc = "The reference y_d:";
    for (const auto t : ReferenceType::all()) {
      names.push_back(t.name());
      doc.append(names.size() == 1 ? " \"" : "; \"").append(t.name()).append("\" ").append(t.description());
    }
    doc.append(".");
    f.push_back(enum_choice("reference", "type", kept(std::move(doc)), std::move(names),
                            [](Scenario& s) -> ReferenceType& { return s.reference.type; }, parse_reference_type));
  }
  for_each_type(ReferenceRegistry{}, [&f](auto kind) {
    using K = typename decltype(kind)::type;
    describe_fields<typename K::Params>(f, [](Scenario& s) -> typename K::Params& {
      return s.reference.params_of<K>();
    });
  });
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
  {
    // Every name, what each is and what "auto" picks: from the integrator registry.
    std::string doc = "Continuous mode: \"" + std::string(kAutoIntegratorName) + "\" (the default), " +
                      std::string(kAutoIntegratorDescription) + ": " + describe_auto_choice();
    for (const auto& m : integrator_infos()) doc.append("; \"").append(m.name).append("\", ").append(m.description);
    doc.append(".");
    const auto names = integrator_names();
    f.push_back(choice("simulation", "integrator", kept(std::move(doc)),
                       std::vector<std::string_view>(names.begin(), names.end()),
                       [](const Scenario& s) -> FieldValue { return std::string(to_string(s.sim.integrator)); },
                       [](Scenario& s, const FieldValue& v) { s.sim.integrator = parse_integrator(std::get<std::string>(v)); }));
  }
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
                     kept(adaptive_integrator_names() +
                          ": relative tolerance of the local error; absolute ones are rel_tol times 0.01 m, "
                          "0.01 m/s, 1e5 Pa and 1 (ŵ)."),
                     [](Scenario& s) -> double& { return s.sim.rel_tol; }));
  f.push_back(number("simulation", "divergence_position_m", "m", "> 0",
                     "The run stops as diverged when |y| exceeds this or a state is not finite.",
                     [](Scenario& s) -> double& { return s.sim.divergence_position_m; }));
  // ---- [uncertainty]: for `ehsctl montecarlo` (ehs/core/sim/uncertainty.hpp)
  for (std::size_t i = 0; i < kNumUncertainParameters; ++i) {
    const UncertainParameter& p = kUncertainParameters[i];
    FieldSpec x = field("uncertainty", p.key, ValueKind::spread, p.unit,
                        "\"none\", \"uniform X%\", \"normal X%\", \"uniform X\", \"normal X\"", p.doc);
    x.get = [i](const Scenario& s) -> FieldValue { return s.uncertainty.spreads[i].to_string(); };
    x.set = [i](Scenario& s, const FieldValue& v) { s.uncertainty.spreads[i] = parse_spread(std::get<std::string>(v)); };
    f.push_back(std::move(x));
  }
  // ---- [sensor]: sampled mode only (ehs/core/sim/sensor.hpp)
  describe_fields<SensorSpec>(f, [](Scenario& s) -> SensorSpec& { return s.sensor; });
  // ---- [metrics]
  {
    FieldSpec w = field("metrics", "windows_s", ValueKind::windows, "s", "pairs [t0, t1] with 0 <= t0 < t1 <= duration_s",
                        "Windows over which max |e| and RMS e are also reported. Unset, the paper's [22, 23] for the "
                        "paper's reference on a horizon that reaches 23 s, and none otherwise.");
    w.get = [](const Scenario& s) -> FieldValue { return s.windows; };
    w.set = [](Scenario& s, const FieldValue& v) { s.windows = std::get<std::vector<TimeWindow>>(v); };
    f.push_back(std::move(w));
  }
  f.push_back(number("metrics", "final_cycle_s", "s", ">= 0",
                     "Length of the final window of e_F; 0: the reference's cycle (1/f; scurve: last move and "
                     "dwell; step: one dwell), or the last 10 % of the horizon when it has none.",
                     [](Scenario& s) -> double& { return s.final_cycle_s; }));
  f.push_back(number("metrics", "settling_band", "-", "> 0 and < 1",
                     "step, scurve: the settling band of the step-response metrics, a fraction of each move "
                     "(0.02: 2 %).",
                     [](Scenario& s) -> double& { return s.settling_band; }));
  // Each section's keys together, sections in order of first appearance (a struct's
  // describe() may declare keys of several sections).
  std::vector<std::string_view> order;
  for (const auto& x : f) {
    if (std::find(order.begin(), order.end(), x.section) == order.end()) order.push_back(x.section);
  }
  std::stable_sort(f.begin(), f.end(), [&order](const FieldSpec& a, const FieldSpec& b) {
    return std::find(order.begin(), order.end(), a.section) < std::find(order.begin(), order.end(), b.section);
  });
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

std::string toml_quoted(std::string_view s) {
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
    // The distance is at least the difference of the lengths, and a match must be within a
    // third of the shorter: a word far longer than every candidate (a 1 MB key) costs nothing.
    const std::size_t diff = word.size() > c.size() ? word.size() - c.size() : c.size() - word.size();
    if (diff > std::max<std::size_t>(1, std::min(word.size(), c.size()) / 3) || diff >= best_d) continue;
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
  if (const auto* s = std::get_if<std::string>(&value)) return toml_quoted(*s);  // also spreads
  if (const auto* v = std::get_if<std::vector<double>>(&value)) {
    std::string out(1, '[');
    for (std::size_t i = 0; i < v->size(); ++i) out.append(i == 0 ? "" : ", ").append(number_text((*v)[i]));
    return out + "]";
  }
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
