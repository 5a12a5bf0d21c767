// The FMI 2.0 Co-Simulation functions of ehs_controller.fmu (EHS_FMU_KIND = 0), ehs_plant.fmu
// (1) and ehs_reference.fmu (2), over the C API's objects (ehs/c/handles.hpp).
//
// The instance follows the FMI 2.0 state machine: instantiated → initialization mode →
// step mode → terminated, with reset back to instantiated. A call out of order, a
// non-finite input, a parameter outside its scenario range, a step that is not positive or
// too long, or a saved state that is not one of this FMU's is refused with fmi2Error and a
// message through the importer's logger; the instance is left as it was. A step that fails
// (the plant left the finite numbers) puts it in the error state, from which fmi2SetFMUstate
// or fmi2Reset recovers. No function returns fmi2OK with a value that is not finite.
//
// fmi2Component and fmi2FMUstate are handles of the table of live objects
// (ehs/c/handle_table.hpp), so a freed, foreign or twice-freed one is refused (fmi2Error; a
// component that is not live has no logger to tell) without reading freed memory.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include <fmt/core.h>

#include "ehs/c/ehs.h"
#include "ehs/c/handle_table.hpp"
#include "ehs/c/handles.hpp"
#include "ehs/core/validation.hpp"
#include "ehs/fmi/fmi2/fmi2Functions.h"
#include "ehs/fmi/fmu_model.hpp"
#include "ehs/fmi/fmu_state.hpp"
#include "ehs/io/scenario_file.hpp"

#ifndef EHS_FMU_KIND
#error "EHS_FMU_KIND must be 0 (the controller FMU), 1 (the plant FMU) or 2 (the reference FMU)"
#endif

namespace {

using ehs::c::Handle;
using ehs::c::HandleKind;
using ehs::fmi::Causality;
using ehs::fmi::FmuKind;
using ehs::fmi::Variable;
using ehs::fmi::VarType;
namespace port = ehs::fmi::port;

// What makes each FMU kind itself: its interface (ports), the model it runs, the checks of its
// parameters, and the parts of the FMI functions that differ (their outputs, the model's part of
// a saved state, a step), defined below where each is used. fmu.cpp is compiled once per kind,
// EHS_FMU_KIND naming the policy; only the chosen policy's functions are instantiated.
struct ControllerFmu {
  static constexpr FmuKind kKind = FmuKind::controller;
  // The fixed ports, then a slot for each signal a law may declare of its own (an output).
  static constexpr std::size_t kPorts = port::c_count + ehs::kMaxLawSignals;
  using Model = ehs::c::Controller;
  // The whole scenario.
  static void validate(const ehs::Scenario& s, ehs::check::Problems& problems) { s.validate(problems); }
  template <class I> static void model_built(I&) noexcept {}
  template <class I> static void compute_outputs(I& in);
  template <class I> static void write_model(ehs::fmi::state::Writer& w, const I& in);
  template <class F> static bool read_model(F& f, const ehs::Scenario& s, Model& model);
  template <class I> static fmi2Status step(I& in, double t, double h);
};
struct PlantFmu {
  static constexpr FmuKind kKind = FmuKind::plant;
  static constexpr std::size_t kPorts = port::p_count;
  using Model = ehs::c::Plant;
  // Its parameters, load, initial state and step only.
  static void validate(const ehs::Scenario& s, ehs::check::Problems& problems) {
    s.plant.validate(problems);
    s.load.validate(problems);
    problems.positive("simulation.dt_s", s.sim.dt_s);
    problems.finite("initial_state.y_m", s.sim.initial_state.y_m);
    problems.finite("initial_state.v_m_s", s.sim.initial_state.v_m_s);
    problems.finite("initial_state.p_L_pa", s.sim.initial_state.p_L_pa);
  }
  template <class I> static void model_built(I& in) noexcept { in.model->t_s = in.time_s; }
  template <class I> static void compute_outputs(I& in);
  template <class I> static void write_model(ehs::fmi::state::Writer& w, const I& in);
  template <class F> static bool read_model(F& f, const ehs::Scenario& s, Model& model);
  template <class I> static fmi2Status step(I& in, double t, double h);
};
struct ReferenceFmu {
  static constexpr FmuKind kKind = FmuKind::reference;
  static constexpr std::size_t kPorts = port::r_count;
  using Model = ehs::c::Trajectory;
  // The reference section and the sample grid.
  static void validate(const ehs::Scenario& s, ehs::check::Problems& problems) {
    s.reference.validate(problems);
    problems.positive("simulation.sample_time_s", s.sim.sample_time_s);
  }
  template <class I> static void model_built(I&) noexcept {}
  template <class I> static void compute_outputs(I& in);
  // y_d is a function of time alone: no model state to save, and a step only moves the time.
  template <class I> static void write_model(ehs::fmi::state::Writer&, const I&) noexcept {}
  template <class F> static bool read_model(F&, const ehs::Scenario&, Model&) noexcept { return true; }
  template <class I> static fmi2Status step(I&, double, double) noexcept { return fmi2OK; }
};

using Kind = std::tuple_element_t<EHS_FMU_KIND, std::tuple<ControllerFmu, PlantFmu, ReferenceFmu>>;
constexpr FmuKind kKind = Kind::kKind;
constexpr std::size_t kPorts = Kind::kPorts;
using Model = Kind::Model;

enum class Phase { instantiated, initialization, step, terminated, error };

constexpr const char* phase_name(Phase p) {
  switch (p) {
    case Phase::instantiated: return "instantiated";
    case Phase::initialization: return "initialization mode";
    case Phase::step: return "step mode";
    case Phase::terminated: return "terminated";
    case Phase::error: return "error";
  }
  return "";
}

/// A saved state (fmi2GetFMUstate, fmi2DeSerializeFMUstate): its bytes (fmu_state.hpp), checked
/// again whenever they are used, and the instance that made it, which frees it if the
/// importer does not.
struct SavedState {
  Handle owner = 0;
  std::vector<unsigned char> bytes;
};

struct Instance {
  std::string name;
  fmi2CallbackLogger logger = nullptr;
  fmi2ComponentEnvironment env = nullptr;
  bool logging_on = false;
  Phase phase = Phase::instantiated;
  ehs::Scenario base;      ///< resources/scenario.toml
  ehs::Scenario scenario;  ///< with the parameters set since
  ehs::fmi::ModelInfo info;
  std::uint64_t interface_hash = 0;
  std::array<double, kPorts> ports{};
  double start_time_s = 0.0;
  double time_s = 0.0;
  bool model_stale = true;    ///< parameters changed since the model was built
  bool outputs_stale = true;  ///< inputs or states changed since the outputs were computed
  std::unique_ptr<Model> model;
  Handle self = 0;              ///< this instance's handle
  std::vector<Handle> states;   ///< the saved states it made and that are not freed yet
};

/// The instance of handle `c`, or nullptr when `c` is not a live one of this binary.
Instance* instance(fmi2Component c) noexcept {
  return static_cast<Instance*>(ehs::c::find_handle(reinterpret_cast<Handle>(c), HandleKind::fmu_instance));
}

void log(const Instance& in, fmi2Status status, const char* category, const std::string& message) {
  if (in.logger == nullptr) return;
  if (status == fmi2OK && !in.logging_on) return;
  in.logger(in.env, in.name.c_str(), status, category, "%s", message.c_str());
}
fmi2Status error(Instance& in, const std::string& message) {
  log(in, fmi2Error, "logStatusError", message);
  return fmi2Error;
}

void reset_ports(Instance& in) {
  in.ports.fill(0.0);
  for (const Variable& v : in.info.variables) {
    if (v.causality == Causality::input) in.ports[v.vr] = v.start;
  }
}

std::uint64_t hash_text(std::string_view s) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

/// "file:///a/b%20c/resources" (or "file:/a/..." or a plain path) → /a/b c/resources.
bool resource_path(const char* uri, std::filesystem::path& out) {
  if (uri == nullptr || *uri == '\0') return false;
  std::string s(uri);
  if (s.rfind("file://", 0) == 0) {
    s = s.substr(7);
    if (s.rfind("localhost/", 0) == 0) s = s.substr(9);
  } else if (s.rfind("file:", 0) == 0) {
    s = s.substr(5);
  }
  std::string decoded;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) != 0 &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2])) != 0) {
      decoded += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      decoded += s[i];
    }
  }
  out = decoded;
  return true;
}

bool allowed(Instance& in, std::initializer_list<Phase> phases, const char* function) {
  for (const Phase p : phases) {
    if (in.phase == p) return true;
  }
  error(in, fmt::format("{}: not allowed in {} (the FMI 2.0 calling sequence)", function, phase_name(in.phase)));
  return false;
}

/// The checks of `ehsctl check` that concern this FMU. The controller's: the whole scenario.
/// The plant's: its parameters, load, initial state and step only, so that a plant step longer
/// than the scenario's controller period or output interval (which this FMU does not use) is
/// not refused. The reference's: the reference section and the sample grid.
void validate(const ehs::Scenario& s, ehs::check::Problems& problems) { Kind::validate(s, problems); }

/// Builds the controller or plant from the current parameters, if they changed.
bool ensure_model(Instance& in) {
  if (!in.model_stale && in.model) return true;
  try {
    ehs::check::Problems problems;
    validate(in.scenario, problems);
    problems.throw_if_any();
    in.model = std::make_unique<Model>(in.scenario);
  } catch (const std::exception&) {
    const auto e = ehs::c::error_from_current_exception();
    if (e == nullptr) error(in, "the parameters were refused");
    if (e != nullptr) {
      for (const std::string& m : e->messages) error(in, m);
    }
    return false;
  }
  Kind::model_built(in);
  in.model_stale = false;
  in.outputs_stale = true;
  return true;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class I>
void PlantFmu::compute_outputs(I& in) {
  const ehs::Measurement m = ehs::c::plant_measurement(*in.model);
  in.ports[port::p_y] = m.y_m;
  in.ports[port::p_y_dot] = m.v_m_s;
  in.ports[port::p_p_L] = m.p_L_pa;
  in.ports[port::p_u_sat] = ehs::sat(in.ports[port::p_u], in.model->scenario.plant.spool);
}

template <class I>
void ReferenceFmu::compute_outputs(I& in) {
  // On the controller's clock: a time within 0.1 % of T_s of k·T_s is taken as k·T_s exactly,
  // so that a master that adds up its steps (drifting by ~1e-10 s over 4e5 steps) samples y_d
  // where ehsctl's sampled mode does.
  const double ts = in.scenario.sim.sample_time_s;
  const double k = std::round(in.time_s / ts);
  const double t = std::abs(in.time_s - k * ts) <= 1e-3 * ts ? k * ts : in.time_s;
  // Not finite (a time past the reference's domain): get_values refuses the outputs.
  ehs_reference_sample r{kNaN, kNaN, kNaN, kNaN};
  (void)ehs::c::trajectory_sample(*in.model, t, r);
  in.ports[port::r_y_d] = r.y_d_m;
  in.ports[port::r_y_d_dot] = r.y_d_dot_m_s;
  in.ports[port::r_y_d_ddot] = r.y_d_ddot_m_s2;
  in.ports[port::r_y_d_dddot] = r.y_d_dddot_m_s3;
}

template <class I>
void ControllerFmu::compute_outputs(I& in) {
  const auto& p = in.ports;
  const ehs_measurement m{p[port::c_y], p[port::c_y_dot], p[port::c_p_L]};
  const ehs_reference_sample r{p[port::c_y_d], p[port::c_y_d_dot], p[port::c_y_d_ddot], p[port::c_y_d_dddot]};
  double u = 0.0;
  ehs_signals s{};
  // EHS_HELD: the held u, flagged in `fault`; the law's own signals into their slots.
  (void)ehs::c::controller_output(*in.model, m, r, u, &s, &in.ports[ehs::fmi::kFirstLawSignalVr]);
  in.ports[port::c_u] = u;
  in.ports[port::c_e] = s.e_m;
  in.ports[port::c_r] = s.r_m_s;
  in.ports[port::c_p_Ld] = s.p_Ld_pa;
  in.ports[port::c_z] = s.z_pa;
  in.ports[port::c_w_hat] = s.w_hat;
  in.ports[port::c_delta_hat] = s.delta_hat;
  in.ports[port::c_sigma] = s.sigma;
  in.ports[port::c_theta_z0] = s.theta_z0;
  in.ports[port::c_saturation] = s.saturation;
  in.ports[port::c_fault] = s.fault;
}

/// The outputs at the current inputs and states.
void compute_outputs(Instance& in) {
  if (!in.outputs_stale) return;
  Kind::compute_outputs(in);
  in.outputs_stale = false;
}

/// Sets parameter `v` of the scenario, refused when `ehsctl check` would refuse the value.
fmi2Status set_parameter(Instance& in, const Variable& v, const ehs::io::FieldValue& value) {
  ehs::Scenario trial = in.scenario;
  try {
    v.field->set(trial, value);
  } catch (const std::exception& e) {
    return error(in, fmt::format("{}: {}", v.name, e.what()));
  }
  ehs::check::Problems problems;
  validate(trial, problems);
  bool refused = false;
  for (const ehs::Problem& p : problems.items()) {
    if (p.field == v.name) {
      error(in, p.message());
      refused = true;
    }
  }
  if (refused) return fmi2Error;
  in.scenario = std::move(trial);
  in.model_stale = true;
  in.outputs_stale = true;
  return fmi2OK;
}

/// A parameter's value as fmi2GetReal gives it: ±inf (controller.weight_bound = inf, the
/// projection off) as ±DBL_MAX, the start value modelDescription.xml declares for it.
double parameter_value(const Instance& in, const Variable& v) {
  const ehs::io::FieldValue fv = v.field->get(in.scenario);
  const double x = std::holds_alternative<bool>(fv) ? (std::get<bool>(fv) ? 1.0 : 0.0) : std::get<double>(fv);
  return std::isinf(x) ? std::copysign(std::numeric_limits<double>::max(), x) : x;
}

template <class T>
fmi2Status get_values(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, T value[], VarType type,
                      const char* function) {
  Instance* found = instance(c);
  if (found == nullptr) return fmi2Error;
  Instance& in = *found;
  if (nvr == 0) return fmi2OK;
  if (vr == nullptr || value == nullptr) return error(in, fmt::format("{}: NULL array", function));
  if (!allowed(in, {Phase::initialization, Phase::step, Phase::terminated, Phase::error}, function)) return fmi2Error;
  bool need_outputs = false;
  for (size_t i = 0; i < nvr; ++i) {
    const Variable* v = in.info.find(vr[i], type);
    if (v == nullptr) return error(in, fmt::format("{}: no variable of this type has value reference {}", function, vr[i]));
    need_outputs = need_outputs || v->causality == Causality::output;
  }
  if (need_outputs && (!ensure_model(in))) return fmi2Error;
  if (need_outputs) compute_outputs(in);
  // Every value is checked before any is written: a refused call writes nothing.
  for (size_t i = 0; i < nvr; ++i) {
    const Variable* v = in.info.find(vr[i], type);
    const double x = v->causality == Causality::parameter ? parameter_value(in, *v) : in.ports[v->vr];
    if (!std::isfinite(x)) {
      return error(in, fmt::format("{}: {} = {} is not finite at t = {} (the model left the finite numbers)", function,
                                   v->name, ehs::check::format_value(x), ehs::check::format_value(in.time_s)));
    }
  }
  for (size_t i = 0; i < nvr; ++i) {
    const Variable* v = in.info.find(vr[i], type);
    const double x = v->causality == Causality::parameter ? parameter_value(in, *v) : in.ports[v->vr];
    if constexpr (std::is_same_v<T, fmi2Real>) {
      value[i] = x;
    } else {
      value[i] = static_cast<T>(x);
    }
  }
  return fmi2OK;
}

template <class T>
fmi2Status set_values(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const T value[], VarType type,
                      const char* function) {
  Instance* found = instance(c);
  if (found == nullptr) return fmi2Error;
  Instance& in = *found;
  if (nvr == 0) return fmi2OK;
  if (vr == nullptr || value == nullptr) return error(in, fmt::format("{}: NULL array", function));
  if (!allowed(in, {Phase::instantiated, Phase::initialization, Phase::step}, function)) return fmi2Error;
  // Every value is checked before any is applied: a refused call changes nothing.
  for (size_t i = 0; i < nvr; ++i) {
    const Variable* v = in.info.find(vr[i], type);
    if (v == nullptr) return error(in, fmt::format("{}: no variable of this type has value reference {}", function, vr[i]));
    if (v->causality == Causality::output) {
      return error(in, fmt::format("{}: {} is an output; it cannot be set", function, v->name));
    }
    const double x = static_cast<double>(value[i]);
    if (!std::isfinite(x)) {
      return error(in, fmt::format("{}: {} = {}: must be finite", function, v->name, ehs::check::format_value(x)));
    }
    if (v->causality == Causality::parameter && in.phase == Phase::step) {
      return error(in, fmt::format("{}: {} is a fixed parameter: set it before fmi2ExitInitializationMode", function,
                                   v->name));
    }
    if constexpr (std::is_same_v<T, fmi2Integer>) {
      if (v->field != nullptr && (x < v->field->min_value || x > v->field->max_value)) {
        return error(in, fmt::format("{} = {}: must be an integer in [{}, {}]", v->name, value[i],
                                     ehs::check::format_value(v->field->min_value),
                                     ehs::check::format_value(v->field->max_value)));
      }
    }
  }
  for (size_t i = 0; i < nvr; ++i) {
    const Variable* v = in.info.find(vr[i], type);
    if (v->causality == Causality::input) {
      in.ports[v->vr] = static_cast<double>(value[i]);
      in.outputs_stale = true;
      continue;
    }
    ehs::io::FieldValue fv;
    if constexpr (std::is_same_v<T, fmi2Boolean>) {
      fv = value[i] != fmi2False;
    } else {
      fv = static_cast<double>(value[i]);
    }
    if (const fmi2Status s = set_parameter(in, *v, fv); s != fmi2OK) return s;
  }
  return fmi2OK;
}

// ---- the saved state's fields (after fmu_state.hpp's header), in order:
//   phase (u8: 1 initialization mode, 2 step mode, 3 terminated), has_model (u8: 0 or 1),
//   time_s (f64), the ports (u32 count, then f64 each: the inputs, and 0 for each output),
//   the parameters (u32 count, then f64
//   each in modelDescription.xml's order; Boolean 0 or 1), and, with a model: the plant's
//   (u32 count, f64 x each, f64 plant time) or the controller's (u32 law index, u32 state
//   count, f64 states, the last valid signals as 10 f64 and a u8, f64 held u, u8 fault, u64
//   fault count). Nothing may follow.

std::uint8_t phase_code(Phase p) {
  switch (p) {
    case Phase::initialization: return 1;
    case Phase::step: return 2;
    case Phase::terminated: return 3;
    default: return 0;  // never saved: fmi2GetFMUstate refuses the other phases
  }
}

/// Whether port `i` (its value reference) is an output.
// Port i is an output: a fixed port of that causality, or a slot of the law's own signals
// (the controller's ports past its fixed ones; those its law does not declare stay 0).
bool is_output(const Instance& in, std::size_t i) {
  if (kKind == FmuKind::controller && i >= port::c_count) return true;
  return in.info.variables[i].causality == Causality::output;
}

std::vector<const Variable*> parameters(const Instance& in) {
  std::vector<const Variable*> out;
  for (const Variable& v : in.info.variables) {
    if (v.causality == Causality::parameter) out.push_back(&v);
  }
  return out;
}

double raw_parameter(const ehs::Scenario& s, const Variable& v) {
  const ehs::io::FieldValue fv = v.field->get(s);
  return std::holds_alternative<bool>(fv) ? (std::get<bool>(fv) ? 1.0 : 0.0) : std::get<double>(fv);
}

template <class Memory>
void put_memory(ehs::fmi::state::Writer& w, const Memory& m) {
  w.u32(static_cast<std::uint32_t>(m.states.size()));
  for (const double x : m.states) w.f64(x);
  const ehs::ControlSignals& g = m.signals;
  for (const double x : {g.u_m, g.e_m, g.r_m_s, g.p_Ld_pa, g.z_pa, g.v, g.theta_z0, g.sigma, g.delta_hat, g.w_hat}) w.f64(x);
  w.u8(g.measurement_ok ? 1 : 0);
  w.f64(m.held_u_m);
  w.u8(m.fault ? 1 : 0);
  w.u64(m.fault_count);
}

template <class I>
void PlantFmu::write_model(ehs::fmi::state::Writer& w, const I& in) {
  w.u32(static_cast<std::uint32_t>(in.model->x.size()));
  for (const double x : in.model->x) w.f64(x);
  w.f64(in.model->t_s);
}

template <class I>
void ControllerFmu::write_model(ehs::fmi::state::Writer& w, const I& in) {
  w.u32(static_cast<std::uint32_t>(in.model->law.index()));
  std::visit([&w](const auto& law) { put_memory(w, law.memory()); }, in.model->law);
}

std::vector<unsigned char> encode(const Instance& in) {
  ehs::fmi::state::Writer w;
  const bool has_model = in.model != nullptr && !in.model_stale;
  w.u8(phase_code(in.phase));
  w.u8(has_model ? 1 : 0);
  w.f64(in.time_s);
  // The inputs; the outputs are computed again after a restore, so they are written as 0 (a
  // restore would otherwise carry an output that is not finite into the state's check).
  w.u32(static_cast<std::uint32_t>(kPorts));
  for (std::size_t i = 0; i < kPorts; ++i) w.f64(is_output(in, i) ? 0.0 : in.ports[i]);
  const auto params = parameters(in);
  w.u32(static_cast<std::uint32_t>(params.size()));
  for (const Variable* v : params) w.f64(raw_parameter(in.scenario, *v));
  if (has_model) Kind::write_model(w, in);
  return std::move(w).finish(static_cast<std::uint32_t>(kKind), in.interface_hash);
}

/// A checked state, ready to become the instance's.
struct Decoded {
  Phase phase = Phase::instantiated;
  double time_s = 0.0;
  std::array<double, kPorts> ports{};
  ehs::Scenario scenario;
  std::unique_ptr<Model> model;  ///< nullptr: the state was saved before the model was built
};

/// What a kind's read_model() reads a saved state's fields with (decode(): each check logs
/// what it refuses, naming the byte `at`).
template <class Bad, class Truncated, class Finite, class Count, class Flag>
struct StateFields {
  ehs::fmi::state::Reader& r;
  std::size_t& at;  ///< where the field being read starts
  Bad& bad;
  Truncated& truncated;
  Finite& finite;
  Count& count;
  Flag& flag;
};

template <class F>
bool PlantFmu::read_model(F& f, const ehs::Scenario&, Model& model) {
  if (!f.count("the number of plant states", model.x.size())) return false;
  const ehs::UsedStates used = std::visit([](const auto& p) { return p.used_states(); }, model.actuator);
  for (std::size_t i = 0; i < model.x.size(); ++i) {
    if (!f.finite("a plant state", model.x[i])) return false;
    if (std::find(used.begin(), used.end(), i) == used.end() && model.x[i] != 0.0) {
      return f.bad("a plant state", fmt::format("{}: this plant has {} states; the others are 0",
                                              ehs::check::format_value(model.x[i]), used.size()));
    }
  }
  if (!f.finite("the plant's time", model.t_s)) return false;
  return true;
}

template <class F>
bool ControllerFmu::read_model(F& f, const ehs::Scenario& s, Model& model) {
  std::uint32_t index = 0;
  f.at = f.r.offset();
  if (!f.r.u32(index)) return f.truncated("the law's index");
  if (index != model.law.index()) {
    return f.bad("the law's index", fmt::format("{}: this FMU's controller ({}) is law {}", index,
                                              s.controller_type.name(), model.law.index()));
  }
  const bool ok = std::visit(
      [&](auto& law) {
        using Law = std::decay_t<decltype(law)>;
        typename Law::Memory m;
        if (!f.count("the number of controller states", Law::kNumStates)) return false;
        for (double& x : m.states) {
          if (!f.finite("a controller state", x)) return false;
        }
        ehs::ControlSignals& g = m.signals;
        for (double* x : {&g.u_m, &g.e_m, &g.r_m_s, &g.p_Ld_pa, &g.z_pa, &g.v, &g.theta_z0, &g.sigma, &g.delta_hat,
                          &g.w_hat}) {
          if (!f.finite("a signal", *x)) return false;
        }
        if (!f.flag("measurement_ok", g.measurement_ok)) return false;
        if (!f.finite("the held u", m.held_u_m)) return false;
        if (!f.flag("fault", m.fault)) return false;
        std::uint64_t faults = 0;
        f.at = f.r.offset();
        if (!f.r.u64(faults)) return f.truncated("the fault count");
        m.fault_count = static_cast<std::size_t>(faults);
        law.restore(m);
        for (std::size_t i = 0; i < Law::kNumStates; ++i) {
          if (law.states()[i] != m.states[i]) {
            return f.bad("a controller state",
                       fmt::format("{} = {}: outside the law's admissible set (projected to {})", Law::kStates[i].name,
                                   ehs::check::format_value(m.states[i]), ehs::check::format_value(law.states()[i])));
          }
        }
        return true;
      },
      model.law);
  return ok;
}

/// Checks every byte of a state against this instance (header, checksum, each field's range,
/// the parameters as `ehsctl check` checks them) and builds what it describes in `out`.
/// false: refused, with the reason logged; the instance is not touched.
bool decode(Instance& in, const unsigned char* bytes, std::size_t size, Decoded& out, const char* function) {
  namespace st = ehs::fmi::state;
  const std::string header = st::check_header(bytes, size, static_cast<std::uint32_t>(kKind), in.interface_hash);
  if (!header.empty()) {
    error(in, fmt::format("{}: {}", function, header));
    return false;
  }
  st::Reader r(bytes, size);
  std::size_t at = r.offset();  // where the field being read starts
  const auto bad = [&](const char* what, const std::string& why) {
    error(in, fmt::format("{}: byte {}: {}: {}", function, at, what, why));
    return false;
  };
  const auto truncated = [&](const char* what) { return bad(what, "the state ends before it"); };
  const auto finite = [&](const char* what, double& x) {
    at = r.offset();
    if (!r.f64(x)) return truncated(what);
    if (!std::isfinite(x)) return bad(what, fmt::format("{}: must be finite", ehs::check::format_value(x)));
    return true;
  };
  const auto count = [&](const char* what, std::size_t expected) {
    std::uint32_t n = 0;
    at = r.offset();
    if (!r.u32(n)) return truncated(what);
    if (n != expected) return bad(what, fmt::format("{}: this FMU's is {}", n, expected));
    return true;
  };
  const auto flag = [&](const char* what, bool& v) {
    std::uint8_t b = 0;
    at = r.offset();
    if (!r.u8(b)) return truncated(what);
    if (b > 1) return bad(what, fmt::format("{}: must be 0 or 1", b));
    v = b == 1;
    return true;
  };
  std::uint8_t phase = 0;
  at = r.offset();
  if (!r.u8(phase)) return truncated("the phase");
  switch (phase) {
    case 1: out.phase = Phase::initialization; break;
    case 2: out.phase = Phase::step; break;
    case 3: out.phase = Phase::terminated; break;
    default: return bad("the phase", fmt::format("{}: must be 1 (initialization mode), 2 (step mode) or 3 (terminated)", phase));
  }
  bool has_model = false;
  if (!flag("has_model", has_model)) return false;
  if (!has_model && out.phase != Phase::initialization) {
    return bad("has_model", fmt::format("0: a state in {} has its model", phase_name(out.phase)));
  }
  if (!finite("the time", out.time_s)) return false;
  if (!count("the number of ports", kPorts)) return false;
  for (std::size_t i = 0; i < kPorts; ++i) {
    double& x = out.ports[i];
    if (!finite(is_output(in, i) ? "an output" : "an input", x)) return false;
    if (is_output(in, i) && x != 0.0) {
      return bad("an output", fmt::format("{}: must be 0 (outputs are computed again after a restore, not saved)",
                                          ehs::check::format_value(x)));
    }
  }
  // The parameters: applied to the FMU's own scenario where they differ from it, then checked
  // as fmi2SetReal checks them.
  const auto params = parameters(in);
  if (!count("the number of parameters", params.size())) return false;
  ehs::Scenario s = in.base;
  for (const Variable* v : params) {
    double x = 0.0;
    at = r.offset();
    if (!r.f64(x)) return truncated(v->name.c_str());
    if (std::isnan(x)) return bad(v->name.c_str(), "nan: must be a number");
    if (v->type == VarType::boolean && x != 0.0 && x != 1.0) {
      return bad(v->name.c_str(), fmt::format("{}: a Boolean must be 0 or 1", ehs::check::format_value(x)));
    }
    if (v->type == VarType::integer &&
        (x != std::floor(x) || x < v->field->min_value || x > v->field->max_value)) {
      return bad(v->name.c_str(), fmt::format("{}: must be an integer in [{}, {}]", ehs::check::format_value(x),
                                              ehs::check::format_value(v->field->min_value),
                                              ehs::check::format_value(v->field->max_value)));
    }
    const double base = raw_parameter(s, *v);
    if (x == base || (std::isnan(x) && std::isnan(base))) continue;
    try {
      if (v->type == VarType::boolean) {
        v->field->set(s, ehs::io::FieldValue(x == 1.0));
      } else {
        v->field->set(s, ehs::io::FieldValue(x));
      }
    } catch (const std::exception& e) {
      return bad(v->name.c_str(), e.what());
    }
  }
  // The rule of fmi2SetReal for the parameters the state changed; and a state with a model
  // was saved when the whole scenario was valid (fmi2ExitInitializationMode checks it).
  ehs::check::Problems problems;
  validate(s, problems);
  bool refused = false;
  for (const ehs::Problem& p : problems.items()) {
    const bool changed = std::any_of(params.begin(), params.end(), [&](const Variable* v) {
      return v->name == p.field && raw_parameter(s, *v) != raw_parameter(in.base, *v);
    });
    if (changed || has_model) {
      error(in, fmt::format("{}: the state's parameters: {}", function, p.message()));
      refused = true;
    }
  }
  if (refused) return false;
  out.scenario = s;
  if (has_model) {
    try {
      out.model = std::make_unique<Model>(s);
    } catch (const std::exception& e) {
      return bad("the parameters", e.what());
    }
    StateFields<decltype(bad), decltype(truncated), decltype(finite), decltype(count), decltype(flag)> fields{
        r, at, bad, truncated, finite, count, flag};
    if (!Kind::read_model(fields, s, *out.model)) return false;
  }
  at = r.offset();
  if (!r.at_end()) return bad("the end", fmt::format("{} bytes follow the last field", size - r.offset()));
  return true;
}

/// The instance becomes what `d` describes.
void apply(Instance& in, Decoded& d) noexcept {
  in.scenario = std::move(d.scenario);
  in.model_stale = d.model == nullptr;
  in.model = std::move(d.model);
  in.phase = d.phase;
  in.time_s = d.time_s;
  in.ports = d.ports;
  in.outputs_stale = true;
}

SavedState* saved_state(fmi2FMUstate s) noexcept {
  return static_cast<SavedState*>(ehs::c::find_handle(reinterpret_cast<Handle>(s), HandleKind::fmu_state));
}

fmi2Status bad_state(Instance& in, const char* function, fmi2FMUstate s) {
  const auto h = reinterpret_cast<Handle>(s);
  if (h == 0) return error(in, fmt::format("{}: FMUstate is NULL", function));
  if (const char* other = ehs::c::live_handle_type(h)) {
    return error(in, fmt::format("{}: FMUstate = {:#x} is an {}, not an fmi2FMUstate", function, h, other));
  }
  return error(in, fmt::format("{}: FMUstate = {:#x} is not a live fmi2FMUstate (freed already, or never returned "
                               "by fmi2GetFMUstate or fmi2DeSerializeFMUstate)",
                               function, h));
}

// `bytes` into the state *FMUstate names (`reuse`), or into a new one whose handle *FMUstate
// gets: what fmi2GetFMUstate and fmi2DeSerializeFMUstate both end with. May throw bad_alloc.
fmi2Status store_state(Instance& in, std::vector<unsigned char> bytes, SavedState* reuse, fmi2FMUstate* FMUstate,
                       const char* function) {
  if (reuse != nullptr) {
    reuse->bytes = std::move(bytes);
    return fmi2OK;
  }
  auto saved = std::make_unique<SavedState>();
  saved->owner = in.self;
  saved->bytes = std::move(bytes);
  in.states.reserve(in.states.size() + 1);
  const Handle h = ehs::c::register_handle(saved.get(), HandleKind::fmu_state);
  if (h == 0) return error(in, fmt::format("{}: no handle left (every slot of the handle table is live)", function));
  saved.release();
  in.states.push_back(h);
  *FMUstate = reinterpret_cast<fmi2FMUstate>(h);
  return fmi2OK;
}

}  // namespace

// A step of the plant: RK4 sub-steps of simulation.dt_s over h, with the F_L input; fmi2Error
// (the state and its time kept) when it is refused or leaves the finite numbers.
template <class I>
fmi2Status PlantFmu::step(I& in, double t, double h) {
  // The work of a step is bounded: at most kMaxPlantSubSteps RK4 sub-steps.
  if (const ehs::c::SubSteps sub = ehs::c::plant_substeps(*in.model, h); !(sub.count <= ehs::c::kMaxPlantSubSteps)) {
    return error(in, fmt::format("fmi2DoStep: communicationStepSize = {}: takes {} RK4 sub-steps of simulation.dt_s = "
                                 "{} s; a step takes at most {} (communicationStepSize <= {} s)",
                                 ehs::check::format_value(h), ehs::check::format_value(sub.count),
                                 ehs::check::format_value(in.model->scenario.sim.dt_s),
                                 ehs::check::format_value(ehs::c::kMaxPlantSubSteps),
                                 ehs::check::format_value(ehs::c::kMaxPlantSubSteps * in.model->scenario.sim.dt_s)));
  }
  const double t_before = in.model->t_s;
  in.model->external_force_n = in.ports[port::p_F_L];
  in.model->t_s = t;
  const ehs_status st = ehs::c::plant_step(*in.model, in.ports[port::p_u], h);
  if (st != EHS_OK) {
    in.model->t_s = t_before;  // the state is kept as it was; so is its time
    if (st != EHS_DIVERGED) {
      return error(in, fmt::format("fmi2DoStep: the plant refused a step of {} s from t = {}", ehs::check::format_value(h),
                                   ehs::check::format_value(t)));
    }
    in.phase = Phase::error;
    return error(in, fmt::format("fmi2DoStep: at t = {} the plant's state left the finite numbers over a step of {} s "
                                 "(a diverged loop; restore a state with fmi2SetFMUstate or fmi2Reset)",
                                 ehs::check::format_value(t), ehs::check::format_value(h)));
  }
  return fmi2OK;
}

// A step of the controller: its law's states advanced over h at the inputs; fmi2Warning when
// the result was not finite (u held, states frozen).
template <class I>
fmi2Status ControllerFmu::step(I& in, double t, double h) {
  if (h > ehs::c::kMaxControllerStepS) {
    return error(in, fmt::format("fmi2DoStep: communicationStepSize = {}: the controller's states advance by explicit "
                                 "Euler over at most {} s a step",
                                 ehs::check::format_value(h), ehs::check::format_value(ehs::c::kMaxControllerStepS)));
  }
  const auto& p = in.ports;
  const ehs_measurement m{p[port::c_y], p[port::c_y_dot], p[port::c_p_L]};
  const ehs_reference_sample r{p[port::c_y_d], p[port::c_y_d_dot], p[port::c_y_d_ddot], p[port::c_y_d_dddot]};
  double u = 0.0;
  if (ehs::c::controller_update(*in.model, m, r, h, u, nullptr) == EHS_HELD) {
    log(in, fmi2Warning, "logStatusWarning",
        fmt::format("fmi2DoStep: at t = {} the law's result (u, or the states advanced over the step) was not "
                    "finite; u is held and the states frozen",
                    ehs::check::format_value(t)));
    return fmi2Warning;
  }
  return fmi2OK;
}

extern "C" {

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
  Instance* found = instance(c);
  if (found == nullptr) return fmi2Error;
  Instance& in = *found;
  for (size_t i = 0; i < nCategories; ++i) {
    const std::string_view cat = categories != nullptr && categories[i] != nullptr ? categories[i] : "";
    if (cat != "logStatusError" && cat != "logStatusWarning" && cat != "logCalls") {
      return error(in, fmt::format("fmi2SetDebugLogging: unknown log category '{}' (logStatusError, "
                                   "logStatusWarning, logCalls)", cat));
    }
  }
  in.logging_on = loggingOn != fmi2False;
  return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions,
                              fmi2Boolean /*visible*/, fmi2Boolean loggingOn) {
  try {
    auto in = std::make_unique<Instance>();
    in->name = instanceName != nullptr ? instanceName : "";
    if (functions != nullptr) {
      in->logger = functions->logger;
      in->env = functions->componentEnvironment;
    }
    in->logging_on = loggingOn != fmi2False;
    const std::string_view id = ehs::fmi::model_identifier(kKind);
    if (in->name.empty()) {
      error(*in, "fmi2Instantiate: the instance name is empty");
      return nullptr;
    }
    if (fmuType != fmi2CoSimulation) {
      error(*in, fmt::format("fmi2Instantiate: {} is a Co-Simulation FMU; Model Exchange is not provided", id));
      return nullptr;
    }
    std::filesystem::path resources;
    if (!resource_path(fmuResourceLocation, resources)) {
      error(*in, "fmi2Instantiate: fmuResourceLocation is empty; it must name the FMU's resources folder");
      return nullptr;
    }
    const std::filesystem::path file = resources / "scenario.toml";
    try {
      in->base = ehs::io::load_scenario(file);
    } catch (const std::exception& e) {
      error(*in, fmt::format("fmi2Instantiate: cannot use {}: {}", file.string(), e.what()));
      return nullptr;
    }
    in->scenario = in->base;
    in->info = ehs::fmi::model_info(kKind, in->base);
    if (fmuGUID == nullptr || in->info.guid != fmuGUID) {
      error(*in, fmt::format("fmi2Instantiate: GUID {} does not match this binary's {} for {}", fmuGUID != nullptr ? fmuGUID : "(null)",
                             in->info.guid, file.string()));
      return nullptr;
    }
    in->interface_hash = hash_text(in->info.guid);
    reset_ports(*in);
    const Handle h = ehs::c::register_handle(in.get(), HandleKind::fmu_instance);
    if (h == 0) {
      error(*in, "fmi2Instantiate: no handle left (every slot of the handle table is live, or no memory)");
      return nullptr;
    }
    in->self = h;
    log(*in, fmi2OK, "logCalls", fmt::format("fmi2Instantiate: {} from {}", id, file.string()));
    in.release();
    return reinterpret_cast<fmi2Component>(h);
  } catch (...) {
    return nullptr;
  }
}

// A component that is not live (freed already, or never one) is left alone: nothing to free.
void fmi2FreeInstance(fmi2Component c) {
  auto* in = static_cast<Instance*>(ehs::c::release_handle(reinterpret_cast<Handle>(c), HandleKind::fmu_instance));
  if (in == nullptr) return;
  // The saved states it made and the importer did not free (FMI 2.0: all its memory goes).
  for (const Handle s : in->states) {
    delete static_cast<SavedState*>(ehs::c::release_handle(s, HandleKind::fmu_state));
  }
  delete in;
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean /*toleranceDefined*/, fmi2Real /*tolerance*/,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
  Instance* found = instance(c);
  if (found == nullptr) return fmi2Error;
  Instance& in = *found;
  if (!allowed(in, {Phase::instantiated}, "fmi2SetupExperiment")) return fmi2Error;
  if (!std::isfinite(startTime)) {
    return error(in, fmt::format("fmi2SetupExperiment: startTime = {}: must be finite", startTime));
  }
  if (stopTimeDefined != fmi2False && !(stopTime >= startTime)) {
    return error(in, fmt::format("fmi2SetupExperiment: stopTime = {}: must be >= startTime = {}", stopTime, startTime));
  }
  in.start_time_s = startTime;
  in.time_s = startTime;
  return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  Instance* found = instance(c);
  if (found == nullptr) return fmi2Error;
  Instance& in = *found;
  if (!allowed(in, {Phase::instantiated}, "fmi2EnterInitializationMode")) return fmi2Error;
  in.phase = Phase::initialization;
  return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  Instance* found = instance(c);
  if (found == nullptr) return fmi2Error;
  Instance& in = *found;
  if (!allowed(in, {Phase::initialization}, "fmi2ExitInitializationMode")) return fmi2Error;
  try {
    if (!ensure_model(in)) return fmi2Error;
  } catch (...) {
    return error(in, "fmi2ExitInitializationMode: out of memory");
  }
  in.phase = Phase::step;
  return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) {
  Instance* found = instance(c);
  if (found == nullptr) return fmi2Error;
  Instance& in = *found;
  if (!allowed(in, {Phase::step}, "fmi2Terminate")) return fmi2Error;
  in.phase = Phase::terminated;
  return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
  Instance* found = instance(c);
  if (found == nullptr) return fmi2Error;
  Instance& in = *found;
  try {
    in.scenario = in.base;
  } catch (...) {
    return error(in, "fmi2Reset: out of memory");
  }
  in.model.reset();
  in.model_stale = true;
  in.outputs_stale = true;
  in.start_time_s = 0.0;
  in.time_s = 0.0;
  reset_ports(in);
  in.phase = Phase::instantiated;
  return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
  try {
    return get_values(c, vr, nvr, value, VarType::real, "fmi2GetReal");
  } catch (...) {
    return fmi2Fatal;
  }
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
  try {
    return get_values(c, vr, nvr, value, VarType::integer, "fmi2GetInteger");
  } catch (...) {
    return fmi2Fatal;
  }
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
  try {
    return get_values(c, vr, nvr, value, VarType::boolean, "fmi2GetBoolean");
  } catch (...) {
    return fmi2Fatal;
  }
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference /*vr*/[], size_t nvr, fmi2String /*value*/[]) {
  Instance* in = instance(c);
  if (in == nullptr) return fmi2Error;
  if (nvr == 0) return fmi2OK;
  return error(*in, "fmi2GetString: this FMU has no String variables");
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
  try {
    return set_values(c, vr, nvr, value, VarType::real, "fmi2SetReal");
  } catch (...) {
    return fmi2Fatal;
  }
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
  try {
    return set_values(c, vr, nvr, value, VarType::integer, "fmi2SetInteger");
  } catch (...) {
    return fmi2Fatal;
  }
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
  try {
    return set_values(c, vr, nvr, value, VarType::boolean, "fmi2SetBoolean");
  } catch (...) {
    return fmi2Fatal;
  }
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference /*vr*/[], size_t nvr, const fmi2String /*value*/[]) {
  Instance* in = instance(c);
  if (in == nullptr) return fmi2Error;
  if (nvr == 0) return fmi2OK;
  return error(*in, "fmi2SetString: this FMU has no String variables");
}

// ---- FMU state: the bytes of fmu_state.hpp (encode/decode above), held by a handle


fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
  Instance* found = instance(c);
  if (found == nullptr) return fmi2Error;
  Instance& in = *found;
  if (FMUstate == nullptr) return error(in, "fmi2GetFMUstate: FMUstate is NULL");
  if (!allowed(in, {Phase::initialization, Phase::step, Phase::terminated}, "fmi2GetFMUstate")) return fmi2Error;
  SavedState* reuse = nullptr;
  if (*FMUstate != nullptr) {
    reuse = saved_state(*FMUstate);
    if (reuse == nullptr) return bad_state(in, "fmi2GetFMUstate", *FMUstate);
  }
  try {
    return store_state(in, encode(in), reuse, FMUstate, "fmi2GetFMUstate");
  } catch (...) {
    return error(in, "fmi2GetFMUstate: out of memory");
  }
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
  Instance* found = instance(c);
  if (found == nullptr) return fmi2Error;
  Instance& in = *found;
  const SavedState* saved = saved_state(FMUstate);
  if (saved == nullptr) return bad_state(in, "fmi2SetFMUstate", FMUstate);
  try {
    Decoded d;
    if (!decode(in, saved->bytes.data(), saved->bytes.size(), d, "fmi2SetFMUstate")) return fmi2Error;
    apply(in, d);
    return fmi2OK;
  } catch (...) {
    return error(in, "fmi2SetFMUstate: out of memory");
  }
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
  Instance* found = instance(c);
  if (found == nullptr) return fmi2Error;
  if (FMUstate == nullptr || *FMUstate == nullptr) return fmi2OK;
  auto* saved = static_cast<SavedState*>(ehs::c::release_handle(reinterpret_cast<Handle>(*FMUstate), HandleKind::fmu_state));
  if (saved == nullptr) return bad_state(*found, "fmi2FreeFMUstate", *FMUstate);
  if (Instance* owner = static_cast<Instance*>(ehs::c::find_handle(saved->owner, HandleKind::fmu_instance))) {
    std::erase(owner->states, reinterpret_cast<Handle>(*FMUstate));
  }
  delete saved;
  *FMUstate = nullptr;
  return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t* size) {
  Instance* found = instance(c);
  if (found == nullptr) return fmi2Error;
  if (size == nullptr) return error(*found, "fmi2SerializedFMUstateSize: size is NULL");
  const SavedState* saved = saved_state(FMUstate);
  if (saved == nullptr) return bad_state(*found, "fmi2SerializedFMUstateSize", FMUstate);
  *size = saved->bytes.size();
  return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size) {
  Instance* found = instance(c);
  if (found == nullptr) return fmi2Error;
  Instance& in = *found;
  if (serializedState == nullptr) return error(in, "fmi2SerializeFMUstate: serializedState is NULL");
  const SavedState* saved = saved_state(FMUstate);
  if (saved == nullptr) return bad_state(in, "fmi2SerializeFMUstate", FMUstate);
  if (size < saved->bytes.size()) {
    return error(in, fmt::format("fmi2SerializeFMUstate: size = {}: the state is {} bytes (fmi2SerializedFMUstateSize)",
                                 size, saved->bytes.size()));
  }
  std::memcpy(serializedState, saved->bytes.data(), saved->bytes.size());
  return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate* FMUstate) {
  Instance* found = instance(c);
  if (found == nullptr) return fmi2Error;
  Instance& in = *found;
  if (serializedState == nullptr) return error(in, "fmi2DeSerializeFMUstate: serializedState is NULL");
  if (FMUstate == nullptr) return error(in, "fmi2DeSerializeFMUstate: FMUstate is NULL");
  SavedState* reuse = nullptr;
  if (*FMUstate != nullptr) {
    reuse = saved_state(*FMUstate);
    if (reuse == nullptr) return bad_state(in, "fmi2DeSerializeFMUstate", *FMUstate);
  }
  try {
    const auto* bytes = reinterpret_cast<const unsigned char*>(serializedState);
    Decoded d;
    if (!decode(in, bytes, size, d, "fmi2DeSerializeFMUstate")) return fmi2Error;
    return store_state(in, std::vector<unsigned char>(bytes, bytes + size), reuse, FMUstate,
                       "fmi2DeSerializeFMUstate");
  } catch (...) {
    return error(in, "fmi2DeSerializeFMUstate: out of memory");
  }
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2ValueReference[],
                                        size_t, const fmi2Real[], fmi2Real[]) {
  Instance* in = instance(c);
  if (in == nullptr) return fmi2Error;
  return error(*in, "fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative=false)");
}

// ---- Co-Simulation

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2Integer[],
                                       const fmi2Real[]) {
  Instance* in = instance(c);
  if (in == nullptr) return fmi2Error;
  if (nvr == 0) return fmi2OK;
  return error(*in, "fmi2SetRealInputDerivatives: inputs are held over a step (canInterpolateInputs=false)");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2Integer[],
                                        fmi2Real[]) {
  Instance* in = instance(c);
  if (in == nullptr) return fmi2Error;
  if (nvr == 0) return fmi2OK;
  return error(*in, "fmi2GetRealOutputDerivatives: not provided (maxOutputDerivativeOrder=0)");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean /*noSetFMUStatePriorToCurrentPoint*/) {
  Instance* found = instance(c);
  if (found == nullptr) return fmi2Error;
  Instance& in = *found;
  if (!allowed(in, {Phase::step}, "fmi2DoStep")) return fmi2Error;
  const double t = currentCommunicationPoint;
  const double h = communicationStepSize;
  if (!std::isfinite(h) || !(h > 0.0)) {
    return error(in, fmt::format("fmi2DoStep: communicationStepSize = {}: must be finite and > 0",
                                 ehs::check::format_value(h)));
  }
  if (!std::isfinite(t) || std::abs(t - in.time_s) > 1e-9 * std::max(1.0, std::abs(t)) + 1e-6 * h) {
    return error(in, fmt::format("fmi2DoStep: currentCommunicationPoint = {}: the FMU is at t = {} (restore an earlier "
                                 "time with fmi2SetFMUstate)",
                                 ehs::check::format_value(t), ehs::check::format_value(in.time_s)));
  }
  if (!(t + h > t) || !std::isfinite(t + h)) {
    return error(in, fmt::format("fmi2DoStep: communicationStepSize = {}: does not move the time t = {} (below its "
                                 "resolution, or past the largest double)",
                                 ehs::check::format_value(h), ehs::check::format_value(t)));
  }
  const fmi2Status st = Kind::step(in, t, h);
  if (st != fmi2OK && st != fmi2Warning) return st;
  in.time_s = t + h;
  in.outputs_stale = true;
  return st;
}

fmi2Status fmi2CancelStep(fmi2Component c) {
  Instance* in = instance(c);
  if (in == nullptr) return fmi2Error;
  return error(*in, "fmi2CancelStep: fmi2DoStep never runs asynchronously here");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind, fmi2Status*) {
  if (instance(c) == nullptr) return fmi2Error;
  return fmi2Discard;  // no asynchronous step: there is no pending status to report
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
  const Instance* in = instance(c);
  if (in == nullptr) return fmi2Error;
  if (s == fmi2LastSuccessfulTime && value != nullptr) {
    *value = in->time_s;
    return fmi2OK;
  }
  return fmi2Discard;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind, fmi2Integer*) {
  return instance(c) == nullptr ? fmi2Error : fmi2Discard;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value) {
  if (instance(c) == nullptr) return fmi2Error;
  if (s == fmi2Terminated && value != nullptr) {
    *value = fmi2False;
    return fmi2OK;
  }
  return fmi2Discard;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind, fmi2String*) {
  return instance(c) == nullptr ? fmi2Error : fmi2Discard;
}

}  // extern "C"
