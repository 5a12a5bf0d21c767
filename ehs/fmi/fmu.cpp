// The FMI 2.0 Co-Simulation functions of ehs_controller.fmu (EHS_FMU_KIND = 0), ehs_plant.fmu
// (1) and ehs_reference.fmu (2), over the C API's objects (ehs/c/handles.hpp).
//
// The instance follows the FMI 2.0 state machine: instantiated → initialization mode →
// step mode → terminated, with reset back to instantiated. A call out of order, a
// non-finite input, a parameter outside its scenario range or a step that is not positive is
// refused with fmi2Error and a message through the importer's logger; the instance is left
// as it was. A step that fails (the plant left the finite numbers) puts it in the error
// state, from which fmi2SetFMUstate or fmi2Reset recovers.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/core.h>

#include "ehs/c/ehs.h"
#include "ehs/c/handles.hpp"
#include "ehs/core/validation.hpp"
#include "ehs/fmi/fmi2/fmi2Functions.h"
#include "ehs/fmi/fmu_model.hpp"
#include "ehs/io/scenario_file.hpp"

#ifndef EHS_FMU_KIND
#error "EHS_FMU_KIND must be 0 (the controller FMU), 1 (the plant FMU) or 2 (the reference FMU)"
#endif
#define EHS_FMU_PLANT (EHS_FMU_KIND == 1)
#define EHS_FMU_REFERENCE (EHS_FMU_KIND == 2)

namespace {

using ehs::fmi::Causality;
using ehs::fmi::FmuKind;
using ehs::fmi::Variable;
using ehs::fmi::VarType;
namespace port = ehs::fmi::port;

#if EHS_FMU_PLANT
constexpr FmuKind kKind = FmuKind::plant;
constexpr std::size_t kPorts = port::p_count;
#elif EHS_FMU_REFERENCE
constexpr FmuKind kKind = FmuKind::reference;
constexpr std::size_t kPorts = port::r_count;
#else
constexpr FmuKind kKind = FmuKind::controller;
constexpr std::size_t kPorts = port::c_count;
#endif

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

static_assert(std::is_trivially_copyable_v<ehs::AnyController>, "the FMU state is serialized by copying its bytes");

/// What fmi2GetFMUstate saves: the time, the ports and the model's dynamic state.
struct Snapshot {
  std::uint64_t magic = 0x6568732d666d7532ULL;  // "ehs-fmu2"
  std::uint64_t interface_hash = 0;
  Phase phase = Phase::instantiated;
  double time_s = 0.0;
  std::array<double, kPorts> ports{};
  bool has_model = false;
#if EHS_FMU_PLANT
  decltype(ehs::c::Plant::x) x{};  // the paper's or the rig's state
  double plant_time_s = 0.0;
#elif EHS_FMU_REFERENCE
  // The reference has no state beyond the time.
#else
  alignas(ehs::AnyController) unsigned char law[sizeof(ehs::AnyController)]{};  // the law's bytes
#endif
};
static_assert(std::is_trivially_copyable_v<Snapshot>);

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
#if EHS_FMU_PLANT
  std::unique_ptr<ehs::c::Plant> model;
#elif EHS_FMU_REFERENCE
  std::unique_ptr<ehs::c::Trajectory> model;
#else
  std::unique_ptr<ehs::c::Controller> model;
#endif
};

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
void validate(const ehs::Scenario& s, ehs::check::Problems& problems) {
#if EHS_FMU_REFERENCE
  s.reference.validate(problems);
  problems.positive("simulation.sample_time_s", s.sim.sample_time_s);
#elif EHS_FMU_PLANT
  s.plant.validate(problems);
  s.load.validate(problems);
  problems.positive("simulation.dt_s", s.sim.dt_s);
  problems.finite("initial_state.y_m", s.sim.initial_state.y_m);
  problems.finite("initial_state.v_m_s", s.sim.initial_state.v_m_s);
  problems.finite("initial_state.p_L_pa", s.sim.initial_state.p_L_pa);
#else
  s.validate(problems);
#endif
}

/// Builds the controller or plant from the current parameters, if they changed.
bool ensure_model(Instance& in) {
  if (!in.model_stale && in.model) return true;
  try {
    ehs::check::Problems problems;
    validate(in.scenario, problems);
    problems.throw_if_any();
    in.model = std::make_unique<std::remove_reference_t<decltype(*in.model)>>(in.scenario);
  } catch (const std::exception&) {
    const auto e = ehs::c::error_from_current_exception();
    if (e == nullptr) error(in, "the parameters were refused");
    if (e != nullptr) {
      for (const std::string& m : e->messages) error(in, m);
    }
    return false;
  }
#if EHS_FMU_PLANT
  in.model->t_s = in.time_s;
#endif
  in.model_stale = false;
  in.outputs_stale = true;
  return true;
}

/// The outputs at the current inputs and states.
void compute_outputs(Instance& in) {
  if (!in.outputs_stale) return;
#if EHS_FMU_PLANT
  const ehs::Measurement m = ehs::c::plant_measurement(*in.model);
  in.ports[port::p_y] = m.y_m;
  in.ports[port::p_y_dot] = m.v_m_s;
  in.ports[port::p_p_L] = m.p_L_pa;
  in.ports[port::p_u_sat] = ehs::sat(in.ports[port::p_u], in.model->scenario.plant.spool);
#elif EHS_FMU_REFERENCE
  // On the controller's clock: a time within 0.1 % of T_s of k·T_s is taken as k·T_s exactly,
  // so that a master that adds up its steps (drifting by ~1e-10 s over 4e5 steps) samples y_d
  // where ehsctl's sampled mode does.
  const double ts = in.scenario.sim.sample_time_s;
  const double k = std::round(in.time_s / ts);
  const double t = std::abs(in.time_s - k * ts) <= 1e-3 * ts ? k * ts : in.time_s;
  ehs_reference_sample r{};
  (void)ehs::c::trajectory_sample(*in.model, t, r);
  in.ports[port::r_y_d] = r.y_d_m;
  in.ports[port::r_y_d_dot] = r.y_d_dot_m_s;
  in.ports[port::r_y_d_ddot] = r.y_d_ddot_m_s2;
  in.ports[port::r_y_d_dddot] = r.y_d_dddot_m_s3;
#else
  const auto& p = in.ports;
  const ehs_measurement m{p[port::c_y], p[port::c_y_dot], p[port::c_p_L]};
  const ehs_reference_sample r{p[port::c_y_d], p[port::c_y_d_dot], p[port::c_y_d_ddot], p[port::c_y_d_dddot]};
  double u = 0.0;
  ehs_signals s{};
  (void)ehs::c::controller_output(*in.model, m, r, u, &s);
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
#endif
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

template <class T>
fmi2Status get_values(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, T value[], VarType type,
                      const char* function) {
  if (c == nullptr) return fmi2Error;
  Instance& in = *static_cast<Instance*>(c);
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
  for (size_t i = 0; i < nvr; ++i) {
    const Variable* v = in.info.find(vr[i], type);
    double x = 0.0;
    if (v->causality == Causality::parameter) {
      const ehs::io::FieldValue fv = v->field->get(in.scenario);
      x = std::holds_alternative<bool>(fv) ? (std::get<bool>(fv) ? 1.0 : 0.0) : std::get<double>(fv);
    } else {
      x = in.ports[v->vr];
    }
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
  if (c == nullptr) return fmi2Error;
  Instance& in = *static_cast<Instance*>(c);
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

}  // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
  if (c == nullptr) return fmi2Error;
  Instance& in = *static_cast<Instance*>(c);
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
    log(*in, fmi2OK, "logCalls", fmt::format("fmi2Instantiate: {} from {}", id, file.string()));
    return in.release();
  } catch (...) {
    return nullptr;
  }
}

void fmi2FreeInstance(fmi2Component c) { delete static_cast<Instance*>(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean /*toleranceDefined*/, fmi2Real /*tolerance*/,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
  if (c == nullptr) return fmi2Error;
  Instance& in = *static_cast<Instance*>(c);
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
  if (c == nullptr) return fmi2Error;
  Instance& in = *static_cast<Instance*>(c);
  if (!allowed(in, {Phase::instantiated}, "fmi2EnterInitializationMode")) return fmi2Error;
  in.phase = Phase::initialization;
  return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  if (c == nullptr) return fmi2Error;
  Instance& in = *static_cast<Instance*>(c);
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
  if (c == nullptr) return fmi2Error;
  Instance& in = *static_cast<Instance*>(c);
  if (!allowed(in, {Phase::step}, "fmi2Terminate")) return fmi2Error;
  in.phase = Phase::terminated;
  return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
  if (c == nullptr) return fmi2Error;
  Instance& in = *static_cast<Instance*>(c);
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
  if (c == nullptr) return fmi2Error;
  if (nvr == 0) return fmi2OK;
  return error(*static_cast<Instance*>(c), "fmi2GetString: this FMU has no String variables");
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
  if (c == nullptr) return fmi2Error;
  if (nvr == 0) return fmi2OK;
  return error(*static_cast<Instance*>(c), "fmi2SetString: this FMU has no String variables");
}

// ---- FMU state: a copy of the time, the ports and the model's dynamic state

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
  if (c == nullptr) return fmi2Error;
  Instance& in = *static_cast<Instance*>(c);
  if (FMUstate == nullptr) return error(in, "fmi2GetFMUstate: FMUstate is NULL");
  if (!allowed(in, {Phase::initialization, Phase::step, Phase::terminated}, "fmi2GetFMUstate")) return fmi2Error;
  Snapshot* s = *FMUstate != nullptr ? static_cast<Snapshot*>(*FMUstate) : new (std::nothrow) Snapshot;
  if (s == nullptr) return error(in, "fmi2GetFMUstate: out of memory");
  *s = Snapshot{};
  s->interface_hash = in.interface_hash;
  s->phase = in.phase;
  s->time_s = in.time_s;
  s->ports = in.ports;
  s->has_model = in.model != nullptr && !in.model_stale;
  if (s->has_model) {
#if EHS_FMU_PLANT
    s->x = in.model->x;
    s->plant_time_s = in.model->t_s;
#elif EHS_FMU_REFERENCE
#else
    std::memcpy(s->law, &in.model->law, sizeof(ehs::AnyController));
#endif
  }
  *FMUstate = s;
  return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
  if (c == nullptr) return fmi2Error;
  Instance& in = *static_cast<Instance*>(c);
  if (FMUstate == nullptr) return error(in, "fmi2SetFMUstate: FMUstate is NULL");
  const Snapshot& s = *static_cast<const Snapshot*>(FMUstate);
  if (s.magic != Snapshot{}.magic || s.interface_hash != in.interface_hash) {
    return error(in, "fmi2SetFMUstate: the state is not one of this FMU's");
  }
  if (s.has_model && !ensure_model(in)) return fmi2Error;
  if (s.has_model) {
#if EHS_FMU_PLANT
    in.model->x = s.x;
    in.model->t_s = s.plant_time_s;
#elif EHS_FMU_REFERENCE
#else
    // The bytes of a law of the same type: the interface hash ties the state to this scenario's
    // controller, and the variant is trivially copyable.
    std::memcpy(static_cast<void*>(&in.model->law), s.law, sizeof(ehs::AnyController));
#endif
  }
  in.phase = s.phase;
  in.time_s = s.time_s;
  in.ports = s.ports;
  in.outputs_stale = true;
  return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
  if (c == nullptr) return fmi2Error;
  if (FMUstate == nullptr) return fmi2OK;
  delete static_cast<Snapshot*>(*FMUstate);
  *FMUstate = nullptr;
  return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate /*FMUstate*/, size_t* size) {
  if (c == nullptr) return fmi2Error;
  if (size == nullptr) return error(*static_cast<Instance*>(c), "fmi2SerializedFMUstateSize: size is NULL");
  *size = sizeof(Snapshot);
  return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size) {
  if (c == nullptr) return fmi2Error;
  Instance& in = *static_cast<Instance*>(c);
  if (FMUstate == nullptr || serializedState == nullptr) return error(in, "fmi2SerializeFMUstate: NULL argument");
  if (size < sizeof(Snapshot)) {
    return error(in, fmt::format("fmi2SerializeFMUstate: size = {}: must be at least {}", size, sizeof(Snapshot)));
  }
  std::memcpy(serializedState, FMUstate, sizeof(Snapshot));
  return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate* FMUstate) {
  if (c == nullptr) return fmi2Error;
  Instance& in = *static_cast<Instance*>(c);
  if (serializedState == nullptr || FMUstate == nullptr) return error(in, "fmi2DeSerializeFMUstate: NULL argument");
  if (size != sizeof(Snapshot)) {
    return error(in, fmt::format("fmi2DeSerializeFMUstate: size = {}: a state of this FMU is {} bytes", size,
                                 sizeof(Snapshot)));
  }
  Snapshot s;
  std::memcpy(&s, serializedState, sizeof(Snapshot));
  if (s.magic != Snapshot{}.magic || s.interface_hash != in.interface_hash) {
    return error(in, "fmi2DeSerializeFMUstate: the bytes are not a state of this FMU");
  }
  Snapshot* out = *FMUstate != nullptr ? static_cast<Snapshot*>(*FMUstate) : new (std::nothrow) Snapshot;
  if (out == nullptr) return error(in, "fmi2DeSerializeFMUstate: out of memory");
  *out = s;
  *FMUstate = out;
  return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2ValueReference[],
                                        size_t, const fmi2Real[], fmi2Real[]) {
  if (c == nullptr) return fmi2Error;
  return error(*static_cast<Instance*>(c), "fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative=false)");
}

// ---- Co-Simulation

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2Integer[],
                                       const fmi2Real[]) {
  if (c == nullptr) return fmi2Error;
  if (nvr == 0) return fmi2OK;
  return error(*static_cast<Instance*>(c), "fmi2SetRealInputDerivatives: inputs are held over a step (canInterpolateInputs=false)");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2Integer[],
                                        fmi2Real[]) {
  if (c == nullptr) return fmi2Error;
  if (nvr == 0) return fmi2OK;
  return error(*static_cast<Instance*>(c), "fmi2GetRealOutputDerivatives: not provided (maxOutputDerivativeOrder=0)");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean /*noSetFMUStatePriorToCurrentPoint*/) {
  if (c == nullptr) return fmi2Error;
  Instance& in = *static_cast<Instance*>(c);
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
#if EHS_FMU_PLANT
  in.model->external_force_n = in.ports[port::p_F_L];
  in.model->t_s = t;
  const ehs_status st = ehs::c::plant_step(*in.model, in.ports[port::p_u], h);
  if (st != EHS_OK) {
    in.phase = Phase::error;
    return error(in, fmt::format("fmi2DoStep: at t = {} the plant's state left the finite numbers over a step of {} s "
                                 "(a diverged loop; restore a state with fmi2SetFMUstate or fmi2Reset)",
                                 ehs::check::format_value(t), ehs::check::format_value(h)));
  }
#elif EHS_FMU_REFERENCE
  // y_d is a function of time alone: the step only moves the time.
#else
  const auto& p = in.ports;
  const ehs_measurement m{p[port::c_y], p[port::c_y_dot], p[port::c_p_L]};
  const ehs_reference_sample r{p[port::c_y_d], p[port::c_y_d_dot], p[port::c_y_d_ddot], p[port::c_y_d_dddot]};
  double u = 0.0;
  const ehs_status st = ehs::c::controller_update(*in.model, m, r, h, u, nullptr);
  if (st == EHS_INVALID_ARGUMENT) {
    return error(in, fmt::format("fmi2DoStep: communicationStepSize = {}: the controller takes at most {} s a step",
                                 ehs::check::format_value(h), ehs::check::format_value(ehs::c::kMaxControllerStepS)));
  }
  if (st == EHS_HELD) {
    log(in, fmi2Warning, "logStatusWarning",
        fmt::format("fmi2DoStep: at t = {} the law was not finite; u is held and the states frozen",
                    ehs::check::format_value(t)));
    in.time_s = t + h;
    in.outputs_stale = true;
    return fmi2Warning;
  }
#endif
  in.time_s = t + h;
  in.outputs_stale = true;
  return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c) {
  if (c == nullptr) return fmi2Error;
  return error(*static_cast<Instance*>(c), "fmi2CancelStep: fmi2DoStep never runs asynchronously here");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind, fmi2Status*) {
  if (c == nullptr) return fmi2Error;
  return fmi2Discard;  // no asynchronous step: there is no pending status to report
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
  if (c == nullptr) return fmi2Error;
  if (s == fmi2LastSuccessfulTime && value != nullptr) {
    *value = static_cast<Instance*>(c)->time_s;
    return fmi2OK;
  }
  return fmi2Discard;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind, fmi2Integer*) {
  return c == nullptr ? fmi2Error : fmi2Discard;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value) {
  if (c == nullptr) return fmi2Error;
  if (s == fmi2Terminated && value != nullptr) {
    *value = fmi2False;
    return fmi2OK;
  }
  return fmi2Discard;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind, fmi2String*) {
  return c == nullptr ? fmi2Error : fmi2Discard;
}

}  // extern "C"
