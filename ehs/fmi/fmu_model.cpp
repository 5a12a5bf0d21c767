// The FMUs' variables, GUID and modelDescription.xml, from the scenario schema.
#include "ehs/fmi/fmu_model.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>

#include <fmt/core.h>

#include "ehs/core/control/controller_type.hpp"
#include "ehs/core/model/rig_actuator.hpp"
#include "ehs/core/sim/timeseries_columns.hpp"

namespace ehs::fmi {
namespace {

struct Port {
  std::string_view name;
  Causality causality;
  VarType type;
  std::string_view unit;
  std::string_view description;
  bool feedthrough;
};

// An output that is a column of the time series: its unit and description are the column's
// (sim/timeseries_columns.hpp), so that the FMU and timeseries.csv name a signal alike.
constexpr Port column_port(std::string_view name, bool feedthrough) {
  const std::size_t i = timeseries_column_index(name);
  if (i == kNumTimeseriesColumns) throw "an FMU output named as a column must be one";  // a compile-time error
  return {name, Causality::output, VarType::real, kTimeseriesColumns[i].unit, kTimeseriesColumns[i].description,
          feedthrough};
}

// Controller ports, in port::Controller order.
constexpr std::array<Port, port::c_count> kControllerPorts{{
    {"y", Causality::input, VarType::real, "m", "Measured piston position y", false},
    {"y_dot", Causality::input, VarType::real, "m/s", "Measured piston velocity dy/dt", false},
    {"p_L", Causality::input, VarType::real, "Pa", "Measured load pressure p_L", false},
    {"y_d", Causality::input, VarType::real, "m", "Reference position y_d", false},
    {"y_d_dot", Causality::input, VarType::real, "m/s", "First derivative of y_d", false},
    {"y_d_ddot", Causality::input, VarType::real, "m/s²", "Second derivative of y_d", false},
    {"y_d_dddot", Causality::input, VarType::real, "m/s³", "Third derivative of y_d", false},
    column_port("u", true),
    column_port("e", true),
    column_port("r", true),
    column_port("p_Ld", true),
    column_port("z", true),
    column_port("w_hat", true),
    column_port("delta_hat", true),
    column_port("sigma", true),
    column_port("theta_z0", true),
    {"saturation", Causality::output, VarType::integer, "", "+1: u above the upper spool limit; -1: below the lower; 0: inside", true},
    {"fault", Causality::output, VarType::boolean, "", "true when the inputs or the law were not finite (u held)", true},
}};

constexpr std::array<Port, port::p_count> kPlantPorts{{
    {"u", Causality::input, VarType::real, "m", "Commanded spool position u (saturated inside, eq. 5)", false},
    {"F_L", Causality::input, VarType::real, "N", "External load force, added to the scenario's load F_L(t) (eq. 1)", false},
    column_port("y", false),
    column_port("y_dot", false),
    column_port("p_L", false),
    column_port("u_sat", true),
}};

constexpr std::array<Port, port::r_count> kReferencePorts{{
    {"y_d", Causality::output, VarType::real, "m", "Reference position y_d at the FMU's time", false},
    {"y_d_dot", Causality::output, VarType::real, "m/s", "First derivative of y_d", false},
    {"y_d_ddot", Causality::output, VarType::real, "m/s²", "Second derivative of y_d", false},
    {"y_d_dddot", Causality::output, VarType::real, "m/s³", "Third derivative of y_d", false},
}};

std::string unit_or_empty(std::string_view unit) { return unit == "-" ? std::string() : std::string(unit); }

// The sections of ActuatorParams::describe, in its order.
struct PlantSections : NullFieldVisitor<ActuatorParams> {
  std::vector<std::string_view> names;
  void section(std::string_view name) { names.push_back(name); }
};

// The parameters' sections of each FMU: the plant's own, for the plant; for a controller, the
// sections of its nominal plant (those with a key not tagged rig_only) and its own.
std::vector<std::string_view> parameter_sections(FmuKind kind, const Scenario& s) {
  if (kind == FmuKind::reference) return {"reference"};
  PlantSections plant;
  ActuatorParams::describe(plant);
  std::vector<std::string_view> sections;
  for (const std::string_view sec : plant.names) {
    const auto& fields = io::scenario_fields();
    const bool nominal = std::any_of(fields.begin(), fields.end(), [&](const io::FieldSpec& f) {
      return f.section == sec && !f.tags.rig_only;
    });
    if (kind == FmuKind::plant || nominal) sections.push_back(sec);
  }
  if (kind == FmuKind::plant) {
    sections.push_back("load");
    sections.push_back("initial_state");
  } else {
    for (std::string_view sec : s.controller_type.info().sections) sections.push_back(sec);
  }
  return sections;
}

// Keys of the parameter sections that are not parameters of this FMU: the controller's
// type is the FMU's interface; the controller's nominal plant reads none of the keys tagged
// rig_only (the rig's physics and the stroke: ActuatorParams::describe), which only the
// plant FMU simulates.
bool excluded(FmuKind kind, const io::FieldSpec& f) {
  if (f.full_key() == "controller.type") return true;
  return kind != FmuKind::plant && f.tags.rig_only;
}

// Bumped when the mapping of variables to the binary's behaviour changes without the variable
// list changing, so that an old modelDescription.xml is refused by a new binary.
constexpr int kInterfaceVersion = 1;

// FNV-1a, 64-bit, from a given basis: two of them make the 128 bits of the GUID.
std::uint64_t fnv1a(std::string_view text, std::uint64_t basis) {
  std::uint64_t h = basis;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

std::string_view causality_text(Causality c) {
  switch (c) {
    case Causality::parameter: return "parameter";
    case Causality::input: return "input";
    case Causality::output: return "output";
  }
  return "";
}

std::string_view variability_text(const Variable& v) {
  if (v.causality == Causality::parameter) return "fixed";
  return v.type == VarType::real ? "continuous" : "discrete";
}

std::string xml_escape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string real_text(double v) {
  if (std::isinf(v)) return v > 0 ? "1.7976931348623157e308" : "-1.7976931348623157e308";
  return fmt::format("{}", v);
}

// ---- units: a small parser for the schema's unit texts ("m³/(s·Pa)", "m·√Pa", "Pa^1.5")

struct Dims {
  double kg = 0, m = 0, s = 0, rad = 0;
  Dims& operator+=(const Dims& o) { kg += o.kg; m += o.m; s += o.s; rad += o.rad; return *this; }
  Dims scaled(double k) const { return {kg * k, m * k, s * k, rad * k}; }
};

class UnitParser {
 public:
  explicit UnitParser(std::string_view text) : t_(text) {}
  bool parse(Dims& out) {
    if (!product(out)) return false;
    return pos_ == t_.size();
  }

 private:
  bool starts(std::string_view token) const { return t_.substr(pos_, token.size()) == token; }
  bool product(Dims& out) {
    Dims d;
    if (!factor(d)) return false;
    out += d;
    for (;;) {
      if (starts("·") || starts("*")) {
        pos_ += starts("*") ? 1 : std::string_view("·").size();
        Dims f;
        if (!factor(f)) return false;
        out += f;
      } else if (starts("/")) {
        ++pos_;
        Dims f;
        if (!factor(f)) return false;
        out += f.scaled(-1.0);
      } else {
        return true;
      }
    }
  }
  bool factor(Dims& out) {
    if (starts("√")) {
      pos_ += std::string_view("√").size();
      Dims f;
      if (!factor(f)) return false;
      out += f.scaled(0.5);
      return true;
    }
    Dims base;
    if (starts("(")) {
      ++pos_;
      if (!product(base) || !starts(")")) return false;
      ++pos_;
    } else if (!atom(base)) {
      return false;
    }
    double power = 1.0;
    if (starts("²")) {
      power = 2.0;
      pos_ += std::string_view("²").size();
    } else if (starts("³")) {
      power = 3.0;
      pos_ += std::string_view("³").size();
    } else if (starts("^")) {
      ++pos_;
      std::size_t end = pos_;
      while (end < t_.size() && (std::isdigit(static_cast<unsigned char>(t_[end])) != 0 || t_[end] == '.')) ++end;
      if (end == pos_) return false;
      power = std::stod(std::string(t_.substr(pos_, end - pos_)));
      pos_ = end;
    }
    out += base.scaled(power);
    return true;
  }
  bool atom(Dims& out) {
    static const std::array<std::pair<std::string_view, Dims>, 8> kAtoms{{
        {"kg", {1, 0, 0, 0}},
        {"Hz", {0, 0, -1, 0}},
        {"Pa", {1, -1, -2, 0}},
        {"rad", {0, 0, 0, 1}},
        {"N", {1, 1, -2, 0}},
        {"m", {0, 1, 0, 0}},
        {"s", {0, 0, 1, 0}},
        {"1", {0, 0, 0, 0}},
    }};
    for (const auto& [name, dims] : kAtoms) {
      if (starts(name)) {
        pos_ += name.size();
        out = dims;
        return true;
      }
    }
    return false;
  }
  std::string_view t_;
  std::size_t pos_ = 0;
};

bool integral(double x) { return std::abs(x - std::round(x)) < 1e-12; }

}  // namespace

std::string_view model_identifier(FmuKind kind) noexcept {
  switch (kind) {
    case FmuKind::controller: return "ehs_controller";
    case FmuKind::plant: return "ehs_plant";
    case FmuKind::reference: return "ehs_reference";
  }
  return "";
}

BaseUnit base_unit(std::string_view unit) {
  Dims d;
  UnitParser p(unit);
  if (unit.empty() || !p.parse(d)) return {};
  if (!integral(d.kg) || !integral(d.m) || !integral(d.s) || !integral(d.rad)) return {};
  return {static_cast<int>(std::lround(d.kg)), static_cast<int>(std::lround(d.m)), static_cast<int>(std::lround(d.s)),
          static_cast<int>(std::lround(d.rad)), true};
}

const Variable* ModelInfo::find(unsigned vr, VarType type) const noexcept {
  for (const Variable& v : variables) {
    if (v.vr == vr && v.type == type) return &v;
  }
  return nullptr;
}

ModelInfo model_info(FmuKind kind, const Scenario& scenario) {
  ModelInfo info;
  info.kind = kind;
  const auto add_ports = [&info](const auto& ports) {
    unsigned vr = 0;
    for (const Port& p : ports) {
      Variable v;
      v.name = p.name;
      v.vr = vr++;
      v.causality = p.causality;
      v.type = p.type;
      v.unit = p.unit;
      v.description = p.description;
      v.direct_feedthrough = p.feedthrough;
      info.variables.push_back(std::move(v));
    }
  };
  switch (kind) {
    case FmuKind::controller: add_ports(kControllerPorts); break;
    case FmuKind::plant: add_ports(kPlantPorts); break;
    case FmuKind::reference: add_ports(kReferencePorts); break;
  }
  if (kind == FmuKind::controller) {  // the law's own signals, as timeseries.csv's columns of its runs
    unsigned vr = kFirstLawSignalVr;
    for (const LawSignal& s : scenario.controller_type.info().signals) {
      Variable v;
      v.name = s.name;
      v.vr = vr++;
      v.causality = Causality::output;
      v.type = VarType::real;
      v.unit = s.unit;
      v.description = s.description;
      v.direct_feedthrough = true;
      info.variables.push_back(std::move(v));
    }
  }
  const std::vector<std::string_view> sections = parameter_sections(kind, scenario);
  unsigned vr = kFirstParameterVr;
  for (const io::FieldSpec& f : io::scenario_fields()) {
    const bool wanted = std::find(sections.begin(), sections.end(), f.section) != sections.end() ||
                        (kind == FmuKind::plant && f.full_key() == "simulation.dt_s") ||
                        (kind == FmuKind::reference && f.full_key() == "simulation.sample_time_s");
    if (!wanted || excluded(kind, f)) continue;
    Variable v;
    v.causality = Causality::parameter;
    v.field = &f;
    v.name = f.full_key();
    v.unit = unit_or_empty(f.unit);
    v.description = std::string(f.doc);
    const io::FieldValue value = f.get(scenario);
    switch (f.kind) {
      case io::ValueKind::number: v.type = VarType::real; v.start = std::get<double>(value); break;
      case io::ValueKind::integer: v.type = VarType::integer; v.start = std::get<double>(value); break;
      case io::ValueKind::boolean: v.type = VarType::boolean; v.start = std::get<bool>(value) ? 1.0 : 0.0; break;
      default: continue;  // choices, texts and lists are the baked scenario's, not parameters
    }
    v.vr = vr++;
    info.variables.push_back(std::move(v));
  }
  // The GUID: a hash of the interface (names, references, causalities, types, units), not of
  // the start values, so that the same binary answers every scenario with this interface.
  std::string signature = fmt::format("ehsctl-fmi2|{}|{}", model_identifier(kind), kInterfaceVersion);
  for (const Variable& v : info.variables) {
    signature += fmt::format("|{}:{}:{}:{}:{}", v.name, v.vr, causality_text(v.causality), static_cast<int>(v.type),
                             v.unit);
  }
  const std::uint64_t a = fnv1a(signature, 14695981039346656037ULL);
  const std::uint64_t b = fnv1a(signature, 0x9E3779B97F4A7C15ULL);
  info.guid = fmt::format("{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}", a >> 32, (a >> 16) & 0xFFFF, a & 0xFFFF,
                          b >> 48, b & 0xFFFFFFFFFFFFULL);
  return info;
}

std::string model_description_xml(FmuKind kind, const Scenario& scenario) {
  const ModelInfo info = model_info(kind, scenario);
  const std::string_view id = model_identifier(kind);
  std::string x;
  x += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  const std::string description =
      kind == FmuKind::reference
          ? fmt::format("ehsctl: the {} reference of scenario '{}', y_d and three derivatives at the FMU's time "
                        "(on the grid k·simulation.sample_time_s)",
                        scenario.reference.type.name(), scenario.name)
      : kind == FmuKind::controller
          ? fmt::format("ehsctl: the {} controller of scenario '{}' (sampled-data: u at the inputs' instant, "
                        "states advanced by fmi2DoStep)",
                        scenario.controller_type.name(), scenario.name)
          : fmt::format("ehsctl: the electro-hydraulic actuator of scenario '{}', eqs. (1)-(10), integrated by RK4 "
                        "sub-steps of simulation.dt_s inside fmi2DoStep",
                        scenario.name);
  x += fmt::format(
      "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"{}\" description=\"{}\" author=\"ehsctl\" "
      "version=\"{}\" generationTool=\"ehsctl {}\" variableNamingConvention=\"structured\" "
      "numberOfEventIndicators=\"0\">\n",
      id, info.guid, xml_escape(description), EHS_VERSION, EHS_VERSION);
  x += fmt::format(
      "  <CoSimulation modelIdentifier=\"{}\" needsExecutionTool=\"false\" "
      "canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" "
      "maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" "
      "canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" "
      "providesDirectionalDerivative=\"false\"/>\n",
      id);
  std::set<std::string> units;
  for (const Variable& v : info.variables) {
    if (!v.unit.empty() && v.type == VarType::real) units.insert(v.unit);
  }
  x += "  <UnitDefinitions>\n";
  for (const std::string& u : units) {
    const BaseUnit b = base_unit(u);
    if (!b.ok) {
      x += fmt::format("    <Unit name=\"{}\"/>\n", xml_escape(u));
      continue;
    }
    std::string attrs;
    if (b.kg != 0) attrs += fmt::format(" kg=\"{}\"", b.kg);
    if (b.m != 0) attrs += fmt::format(" m=\"{}\"", b.m);
    if (b.s != 0) attrs += fmt::format(" s=\"{}\"", b.s);
    if (b.rad != 0) attrs += fmt::format(" rad=\"{}\"", b.rad);
    x += fmt::format("    <Unit name=\"{}\">\n      <BaseUnit{}/>\n    </Unit>\n", xml_escape(u), attrs);
  }
  x += "  </UnitDefinitions>\n";
  x += "  <LogCategories>\n"
       "    <Category name=\"logStatusError\" description=\"Errors: bad calls, inputs and parameters\"/>\n"
       "    <Category name=\"logStatusWarning\" description=\"Warnings\"/>\n"
       "    <Category name=\"logCalls\" description=\"Every FMI call (when logging is on)\"/>\n"
       "  </LogCategories>\n";
  x += fmt::format("  <DefaultExperiment startTime=\"0.0\" stopTime=\"{}\" stepSize=\"{}\"/>\n",
                   real_text(scenario.sim.duration_s), real_text(scenario.sim.sample_time_s));
  x += "  <ModelVariables>\n";
  std::vector<std::size_t> outputs;
  std::vector<std::size_t> inputs;
  for (std::size_t i = 0; i < info.variables.size(); ++i) {
    const Variable& v = info.variables[i];
    if (v.causality == Causality::output) outputs.push_back(i + 1);
    if (v.causality == Causality::input) inputs.push_back(i + 1);
    x += fmt::format("    <!-- index {} -->\n", i + 1);
    x += fmt::format("    <ScalarVariable name=\"{}\" valueReference=\"{}\" causality=\"{}\" variability=\"{}\"",
                     xml_escape(v.name), v.vr, causality_text(v.causality), variability_text(v));
    if (v.causality == Causality::parameter) x += " initial=\"exact\"";
    x += fmt::format(" description=\"{}\">\n", xml_escape(v.description));
    const bool has_start = v.causality != Causality::output;
    switch (v.type) {
      case VarType::real: {
        x += "      <Real";
        if (!v.unit.empty()) x += fmt::format(" unit=\"{}\"", xml_escape(v.unit));
        if (has_start) x += fmt::format(" start=\"{}\"", real_text(v.start));
        x += "/>\n";
        break;
      }
      case VarType::integer: {
        x += "      <Integer";
        if (v.field != nullptr) {
          x += fmt::format(" min=\"{}\" max=\"{}\"", static_cast<long long>(std::max(v.field->min_value, -2147483648.0)),
                           static_cast<long long>(std::min(v.field->max_value, 2147483647.0)));
        }
        if (has_start) x += fmt::format(" start=\"{}\"", static_cast<long long>(v.start));
        x += "/>\n";
        break;
      }
      case VarType::boolean:
        x += has_start ? fmt::format("      <Boolean start=\"{}\"/>\n", v.start != 0.0 ? "true" : "false")
                       : std::string("      <Boolean/>\n");
        break;
    }
    x += "    </ScalarVariable>\n";
  }
  x += "  </ModelVariables>\n";
  x += "  <ModelStructure>\n    <Outputs>\n";
  std::string input_list;
  for (const std::size_t idx : inputs) {
    if (!input_list.empty()) input_list += ' ';
    input_list += std::to_string(idx);
  }
  for (const std::size_t idx : outputs) {
    const Variable& v = info.variables[idx - 1];
    // Direct feedthrough: the controller's outputs depend on all its inputs; the plant's u_sat
    // on u alone; its states on no input (they move only in fmi2DoStep).
    std::string deps;
    if (v.direct_feedthrough) deps = kind == FmuKind::controller ? input_list : std::to_string(port::p_u + 1);
    x += fmt::format("      <Unknown index=\"{}\" dependencies=\"{}\"/>\n", idx, deps);
  }
  x += "    </Outputs>\n    <InitialUnknowns>\n";
  for (const std::size_t idx : outputs) x += fmt::format("      <Unknown index=\"{}\"/>\n", idx);
  x += "    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n";
  return x;
}

std::string variables_markdown(FmuKind kind, const Scenario& scenario) {
  const ModelInfo info = model_info(kind, scenario);
  std::string t = fmt::format("#### {}.fmu\n\n| variable | causality | type | unit | start | meaning |\n|---|---|---|---|---|---|\n",
                              model_identifier(kind));
  for (const Variable& v : info.variables) {
    std::string start = "—";
    if (v.causality != Causality::output) {
      start = v.type == VarType::boolean ? (v.start != 0.0 ? "true" : "false") : real_text(v.start);
    }
    const std::string_view type = v.type == VarType::real ? "Real" : (v.type == VarType::integer ? "Integer" : "Boolean");
    t += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", v.name, causality_text(v.causality), type,
                     v.unit.empty() ? "–" : v.unit, start, v.description);
  }
  return t;
}

}  // namespace ehs::fmi
