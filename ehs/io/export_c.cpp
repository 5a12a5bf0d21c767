#include "ehs/io/export_c.hpp"

#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>
#include <vector>

#include <fmt/core.h>

#include "ehs/core/control/single_precision.hpp"
#include "ehs/embedded/param_layout.hpp"

namespace ehs::io {

namespace {

/// A value as C source: exact (%.17g round-trips a double), with NAN and INFINITY for those.
std::string c_number(double x) {
  if (std::isnan(x)) return "NAN";
  if (std::isinf(x)) return x > 0.0 ? "INFINITY" : "-INFINITY";
  std::string s = fmt::format("{:.17g}", x);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

/// A comment's text with "*/" and newlines out of the way.
std::string comment_text(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\n') {
      out += ' ';
    } else if (s[i] == '*' && i + 1 < s.size() && s[i + 1] == '/') {
      out += "* ";
    } else {
      out += s[i];
    }
  }
  return out;
}

std::string choice_comment(mcu::NameList names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += fmt::format("{}{} {}", i ? ", " : "", i, names[i]);
  return out;
}

struct ParameterField {
  std::string field;
  std::string key;
  std::string value;  ///< write_slots()'s value, as C
  std::string what;   ///< unit or kind, and the doc
};

/// Each slot's field, key and comment; the values are write_slots()'s (the one encoding).
struct Describer {
  std::vector<ParameterField> rows;
  void add(const mcu::SlotInfo& s, std::string what) {
    rows.push_back({c_field_name(s.section, s.key), fmt::format("{}.{}", s.section, s.key), {}, std::move(what)});
  }
  static std::string unit(const mcu::SlotInfo& s) { return s.unit.empty() ? "-" : std::string(s.unit); }
  void number(const mcu::SlotInfo& s, double&) { add(s, fmt::format("[{}] {}", unit(s), comment_text(s.doc))); }
  void flag(const mcu::SlotInfo& s, bool&) { add(s, "flag, 0 or 1: " + comment_text(s.doc)); }
  template <class E>
  void choice(const mcu::SlotInfo& s, E&, mcu::NameList names) {
    add(s, fmt::format("choice ({}): {}", choice_comment(names), comment_text(s.doc)));
  }
  void optional_number(const mcu::SlotInfo& s, std::optional<double>&) {
    add(s, fmt::format("[{}], NAN: the plant's: {}", unit(s), comment_text(s.doc)));
  }
  template <class E>
  void optional_choice(const mcu::SlotInfo& s, std::optional<E>&, mcu::NameList names) {
    add(s, fmt::format("choice ({}), -1: the plant's: {}", choice_comment(names), comment_text(s.doc)));
  }
};

template <class Entry>
ExportedC export_entry(const Scenario& scenario, std::string_view source, bool single) {
  using Law = LawOf<Entry>;
  mcu::ControllerInputs<Entry> in;
  in.sample_time_s = scenario.sim.sample_time_s;
  [&]<class... Cs>(TypeList<Cs...>) { ((in.template config<Cs>() = scenario.template config<Cs>()), ...); }(
      typename Entry::Configs{});
  in.nominal = scenario.nominal();
  Describer w;
  mcu::for_each_slot<Entry>(in, w);
  std::vector<double> values(w.rows.size());
  if (mcu::write_slots<Entry>(in, values.data(), values.size()) != values.size()) {
    throw std::logic_error("export-c: the layout's slots and its values part");
  }
  for (std::size_t i = 0; i < values.size(); ++i) w.rows[i].value = c_number(values[i]);
  std::set<std::string> seen;
  for (const ParameterField& r : w.rows) {
    if (!seen.insert(r.field).second) throw std::logic_error("export-c: two keys make the C field " + r.field);
  }
  const auto layout = mcu::layout_summary<Entry>();
  ExportedC out;
  out.law = std::string(Entry::kName);
  out.count = w.rows.size();
  out.layout = layout.hash;
  // The law's size on this host bounds its size on a 32-bit chip (doubles are 8-aligned on both,
  // pointers and size_t shrink); ehs_mcu.cpp checks it where it is compiled.
  std::size_t law_bytes = sizeof(Law);
  if constexpr (kHasSinglePrecision<Entry>) {
    if (single) law_bytes = sizeof(decltype(Entry::make(std::declval<const SinglePrecisionSetup&>())));
  } else if (single) {
    throw std::invalid_argument(fmt::format("controller.type = \"{}\" has no single-precision law; these have: {}",
                                            Entry::kName, single_precision_names()));
  }
  out.single_precision = single;
  // The mark that init built it (8 bytes), the law, its period.
  out.controller_bytes = (law_bytes + 2 * sizeof(double) + 7) / 8 * 8;
  const std::size_t law_index = [] {
    std::size_t i = 0;
    for (const ControllerType t : kAllControllers) {
      if (t.name() == Entry::kName) return i;
      ++i;
    }
    return i;
  }();
  std::string states;
  std::string state_units;
  for (std::size_t i = 0; i < Law::kStates.size(); ++i) {
    states += fmt::format("{}\"{}\"", i ? ", " : "", Law::kStates[i].name);
    state_units += fmt::format("{}\"{}\"", i ? ", " : "", Law::kStates[i].unit);
  }
  std::string& h = out.params_h;
  h += fmt::format(
      "/* ehs_params.h: the parameters of {law} on a chip (ehs_mcu.h), generated by\n"
      " * `ehsctl export-c {src}`. Do not edit: export again. To change a value at run time, copy\n"
      " * ehs_scenario_params, write the field and ehs_mcu_init() the copy: init checks the flags' and\n"
      " * choices' codes and the period, not the bounds export-c checked (docs/scenarios.md). */\n"
      "#ifndef EHS_PARAMS_H_\n#define EHS_PARAMS_H_\n\n"
      "#define EHS_PARAMS_LAW {idx}  /* {law}: its place in ehsctl's registry */\n"
      "#define EHS_PARAMS_LAW_NAME \"{law}\"\n"
      "#define EHS_PARAMS_SINGLE {single}  /* 1: the law computes in float (a single-precision FPU) */\n"
      "#define EHS_PARAMS_COUNT {n}  /* doubles in ehs_params */\n"
      "#define EHS_PARAMS_LAYOUT 0x{lay:08x}u  /* the keys' fingerprint: ehs_mcu_init() refuses another */\n"
      "#define EHS_CONTROLLER_BYTES {bytes}  /* the law's storage (ehs_mcu_controller) */\n"
      "#define EHS_STATE_COUNT {ns}\n"
      "#define EHS_STATE_NAMES {{{st}}}\n"
      "#define EHS_STATE_UNITS {{{su}}}\n\n"
      "typedef struct ehs_params {{\n",
      fmt::arg("law", out.law), fmt::arg("src", comment_text(source)), fmt::arg("idx", law_index),
      fmt::arg("n", out.count), fmt::arg("lay", out.layout), fmt::arg("bytes", out.controller_bytes),
      fmt::arg("ns", Law::kStates.size()), fmt::arg("single", single ? 1 : 0), fmt::arg("st", states), fmt::arg("su", state_units));
  for (const ParameterField& r : w.rows) h += fmt::format("  double {}; /* {}: {} */\n", r.field, r.key, r.what);
  h += "} ehs_params;\n\n/* The scenario's values (ehs_params.c). */\nextern const ehs_params ehs_scenario_params;\n\n"
       "#endif /* EHS_PARAMS_H_ */\n";
  std::string& c = out.params_c;
  c += fmt::format("/* ehs_params.c: the values of {} from `ehsctl export-c {}`. Do not edit: export again. */\n"
                   "#include <math.h>\n\n#include \"ehs_params.h\"\n\nconst ehs_params ehs_scenario_params = {{\n",
                   out.law, comment_text(source));
  for (const ParameterField& r : w.rows) c += fmt::format("    {}, /* {} */\n", r.value, r.key);
  c += "};\n";
  return out;
}

}  // namespace

std::string c_field_name(std::string_view section, std::string_view key) {
  std::string out = fmt::format("{}_{}", section, key);
  for (char& ch : out) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_';
    if (!ok) ch = '_';
  }
  return out;
}

ExportedC export_c(const Scenario& scenario, std::string_view source, bool single_precision) {
  std::optional<ExportedC> out;
  [&]<class... Es>(TypeList<Es...>) {
    ((scenario.controller_type.name() == Es::kName
          ? (void)(out = export_entry<Es>(scenario, source, single_precision))
          : void()),
     ...);
  }(ControllerRegistry{});
  if (!out) throw std::logic_error("export-c: the scenario's controller is not in the registry");
  return *out;
}

}  // namespace ehs::io
