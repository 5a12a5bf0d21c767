// The C API (ehs.h) over ehs::core and the scenario reader of ehs::io. Every entry point is
// noexcept: exceptions stop here and become an ehs_error or a status. Every entry point looks
// its handles up in the handle table (handle_table.hpp) before it touches an object, and every
// refusal leaves a message in this thread's ehs_last_error().
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <new>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <fmt/format.h>

#include "ehs/c/ehs.h"
#include "ehs/c/handle_table.hpp"
#include "ehs/c/handles.hpp"
#include "ehs/core/validation.hpp"
#include "ehs/io/scenario_file.hpp"

#ifndef EHS_VERSION
#error "EHS_VERSION must be defined by the build"
#endif

namespace ehs::c {

Controller::Controller(const Scenario& s)
    : scenario(s),
      law(make_controller(s.controller_type, s.controllers, s.nominal())),
      spool(s.nominal().spool),
      warning(continuous_gains_warning(s, "the C API's controller")) {}

Plant::Plant(const Scenario& s) : scenario(s), actuator(make_plant(s.plant, s.load)) {
  set_plant_state(*this, s.sim.initial_state);
}

namespace {

std::unique_ptr<Error> error_from_problems(const std::vector<Problem>& problems) {
  auto e = std::make_unique<Error>();
  for (const Problem& p : problems) {
    e->keys.push_back(p.field);
    e->messages.push_back(p.message());
  }
  return e;
}

void join_text(Error& e) {
  for (const std::string& m : e.messages) {
    e.text += m;
    e.text += '\n';
  }
}

void to_core(const ehs_measurement& m, const ehs_reference_sample& r, Measurement& meas, ReferenceSample& ref) noexcept {
  meas = {m.y_m, m.y_dot_m_s, m.p_L_pa};
  ref = {r.y_d_m, r.y_d_dot_m_s, r.y_d_ddot_m_s2, r.y_d_dddot_m_s3};
}

void to_c(const ControlSignals& s, const SpoolLimits& lim, bool fault, ehs_signals& out) noexcept {
  out.u_m = s.u_m;
  out.e_m = s.e_m;
  out.r_m_s = s.r_m_s;
  out.p_Ld_pa = s.p_Ld_pa;
  out.z_pa = s.z_pa;
  out.w_hat = s.w_hat;
  out.delta_hat = s.delta_hat;
  out.sigma = s.sigma;
  out.theta_z0 = s.theta_z0;
  out.saturation = s.u_m > lim.upper_m ? 1 : (s.u_m < lim.lower_m ? -1 : 0);
  out.fault = fault ? 1 : 0;
}

}  // namespace

std::unique_ptr<Error> error_from_current_exception() noexcept {
  try {
    try {
      throw;
    } catch (const io::ScenarioError& e) {
      auto err = std::make_unique<Error>();
      for (const io::Diagnostic& d : e.diagnostics()) {
        err->keys.push_back(d.key);
        err->messages.push_back(d.message());
      }
      join_text(*err);
      return err;
    } catch (const ValidationError& e) {
      auto err = error_from_problems(e.problems());
      join_text(*err);
      return err;
    } catch (const std::exception& e) {
      return make_error("", e.what());
    } catch (...) {
      return make_error("", "unknown error");
    }
  } catch (...) {
    return nullptr;  // out of memory while reporting
  }
}

std::unique_ptr<Error> make_error(const std::string& key, const std::string& message) noexcept {
  try {
    auto e = std::make_unique<Error>();
    e->keys.push_back(key);
    e->messages.push_back(message);
    join_text(*e);
    return e;
  } catch (...) {
    return nullptr;
  }
}

namespace {
// The plant's own state vector from the handle's, and back.
template <class P>
typename P::StateVector own_state(const Plant& p) noexcept {
  typename P::StateVector x{};
  for (std::size_t i = 0; i < P::kNumStates; ++i) x[i] = p.x[i];
  return x;
}
}  // namespace

void set_plant_state(Plant& p, const State& x0) noexcept {
  std::visit(
      [&p, &x0](const auto& plant) {
        const auto x = plant.initial(x0);
        p.x = {};
        for (std::size_t i = 0; i < x.size(); ++i) p.x[i] = x[i];
      },
      p.actuator);
}

Measurement plant_measurement(const Plant& p) noexcept {
  return std::visit(
      [&p](const auto& plant) {
        using P = std::decay_t<decltype(plant)>;
        return plant.measure(own_state<P>(p));
      },
      p.actuator);
}

SubSteps plant_substeps(const Plant& p, double h_s) noexcept {
  const double dt = p.scenario.sim.dt_s;
  // A step that is n·dt to within rounding takes n sub-steps of dt exactly: sampled mode's
  // arithmetic, so that a co-simulation reproduces `ehsctl run --mode sampled` bit for bit.
  const double ratio = h_s / dt;
  const double nearest = std::round(ratio);
  if (nearest < 1.0 || std::abs(ratio - nearest) > 1e-9 * nearest) {
    const double n = std::ceil(ratio);
    return {n, h_s / n};
  }
  return {nearest, dt};
}

namespace {
// The integration itself, for a step plant_step() has checked.
template <class P>
ehs_status step_plant(Plant& p, const P& plant, double u_m, double h_s, const SubSteps sub) noexcept {
  using X = typename P::StateVector;
  const double t0 = p.t_s;
  const double f_ext = p.external_force_n;
  const auto rhs = [&plant, u_m, f_ext](const X& x, X& dxdt, double t) noexcept {
    if (f_ext == 0.0) {
      plant.derivatives(t, x, u_m, dxdt);
      return;
    }
    const double load_n = plant.load().force_n(t, plant.params().load_force_n) + f_ext;
    if constexpr (std::is_same_v<P, Actuator>) {
      StateDerivative d;
      plant.derivatives_with_load(Actuator::outputs(x), u_m, load_n, d);
      dxdt = {d.dy_m_s, d.dv_m_s2, d.dp_L_pa_s};
    } else {
      plant.derivatives_with_load(x, u_m, load_n, dxdt);
    }
  };
  boost::numeric::odeint::runge_kutta4<X> stepper;
  X x = own_state<P>(p);
  const auto steps = static_cast<std::size_t>(sub.count);
  for (std::size_t i = 0; i < steps; ++i) {
    stepper.do_step(rhs, x, t0 + static_cast<double>(i) * sub.size_s, sub.size_s);
  }
  for (const double xi : x) {
    if (!std::isfinite(xi)) return EHS_DIVERGED;
  }
  for (std::size_t i = 0; i < x.size(); ++i) p.x[i] = x[i];
  p.t_s = t0 + h_s;
  return EHS_OK;
}
}  // namespace

ehs_status plant_step(Plant& p, double u_m, double h_s) noexcept {
  if (!std::isfinite(h_s) || !(h_s > 0.0) || std::isnan(u_m)) return EHS_INVALID_ARGUMENT;
  const SubSteps sub = plant_substeps(p, h_s);
  if (!(sub.count <= kMaxPlantSubSteps)) return EHS_INVALID_ARGUMENT;
  if (!(p.t_s + h_s > p.t_s) || !std::isfinite(p.t_s + h_s)) return EHS_INVALID_ARGUMENT;
  return std::visit([&p, u_m, h_s, sub](const auto& plant) { return step_plant(p, plant, u_m, h_s, sub); },
                    p.actuator);
}

ehs_status controller_update(Controller& c, const ehs_measurement& measurement, const ehs_reference_sample& reference,
                             double dt_s, double& u_m, ehs_signals* signals) noexcept {
  if (!std::isfinite(dt_s) || dt_s < 0.0 || dt_s > kMaxControllerStepS) return EHS_INVALID_ARGUMENT;
  Measurement m;
  ReferenceSample r;
  to_core(measurement, reference, m, r);
  return std::visit(
      [&](auto& law) noexcept {
        u_m = law.update(m, r, dt_s);
        const bool fault = law.fault();
        if (signals != nullptr) to_c(law.signals(), c.spool, fault, *signals);
        return fault ? EHS_HELD : EHS_OK;
      },
      c.law);
}

ehs_status controller_output(const Controller& c, const ehs_measurement& measurement,
                             const ehs_reference_sample& reference, double& u_m, ehs_signals* signals,
                             double* own) noexcept {
  Measurement m;
  ReferenceSample r;
  to_core(measurement, reference, m, r);
  return std::visit(
      [&](const auto& law) noexcept {
        ControlSignals s;
        const bool ok = law.peek(m, r, s);
        u_m = s.u_m;
        if (signals != nullptr) to_c(s, c.spool, !ok, *signals);
        if (own != nullptr) std::copy(s.own.begin(), s.own.end(), own);
        return ok ? EHS_OK : EHS_HELD;
      },
      c.law);
}

ehs_status trajectory_sample(const Trajectory& r, double t_s, ehs_reference_sample& out) noexcept {
  if (!std::isfinite(t_s)) return EHS_INVALID_ARGUMENT;
  const ReferenceSample x = r.reference.sample(t_s);
  if (!is_finite(x)) return EHS_INVALID_ARGUMENT;
  out = {x.y_m, x.dy_m_s, x.ddy_m_s2, x.dddy_m_s3};
  return EHS_OK;
}

}  // namespace ehs::c

// ------------------------------------------------------------------ handles and messages

namespace {
/// A number in a message: the shortest text that reads back as it (1e+09, 0.0001, nan), as
/// `ehsctl check` and the FMUs write numbers.
struct Shown {
  double v;
};
}  // namespace

template <>
struct fmt::formatter<Shown> : fmt::formatter<fmt::string_view> {
  auto format(Shown x, fmt::format_context& ctx) const {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, x.v);
    return fmt::formatter<fmt::string_view>::format(fmt::string_view(buf, static_cast<std::size_t>(r.ptr - buf)), ctx);
  }
};

namespace {

using ehs::c::Handle;
using ehs::c::HandleKind;

// This thread's last message (ehs_last_error). Written with format_to_n into the buffer: an
// error in the loop allocates nothing.
thread_local char t_last_error[1024] = "";

template <class T>
decltype(auto) shown(const T& x) noexcept {
  if constexpr (std::is_same_v<T, double>) {
    return Shown{x};
  } else {
    return (x);
  }
}

template <class... Args>
void fail(const char* format, const Args&... args) noexcept {
  try {
    const auto end = fmt::format_to_n(t_last_error, sizeof t_last_error - 1, fmt::runtime(format), shown(args)...);
    *end.out = '\0';
  } catch (...) {
    std::strcpy(t_last_error, "(the message could not be formatted)");
  }
}

template <class T>
struct KindOf : KindOf<std::remove_const_t<T>> {};
template <>
struct KindOf<ehs::c::Error> {
  static constexpr HandleKind kind = HandleKind::error;
};
template <>
struct KindOf<ehs::c::Controller> {
  static constexpr HandleKind kind = HandleKind::controller;
};
template <>
struct KindOf<ehs::c::Plant> {
  static constexpr HandleKind kind = HandleKind::plant;
};
template <>
struct KindOf<ehs::c::Trajectory> {
  static constexpr HandleKind kind = HandleKind::trajectory;
};

void bad_handle(const char* function, const char* argument, Handle h, HandleKind kind) noexcept {
  const char* expected = ehs::c::handle_type_name(kind);
  if (h == 0) {
    fail("{}: {} is NULL", function, argument);
  } else if (const char* other = ehs::c::live_handle_type(h)) {
    fail("{}: {} = {:#x} is an {}, not an {}", function, argument, h, other, expected);
  } else {
    fail("{}: {} = {:#x} is not a live {} (freed already, or never returned by a create function)", function,
         argument, h, expected);
  }
}

/// The object of `handle`, or nullptr with the message.
template <class T, class H>
T* lookup(H* handle, const char* function, const char* argument) noexcept {
  const auto h = reinterpret_cast<Handle>(handle);
  if (void* p = ehs::c::find_handle(h, KindOf<T>::kind)) [[likely]] {
    return static_cast<T*>(p);
  }
  bad_handle(function, argument, h, KindOf<T>::kind);
  return nullptr;
}

/// A new handle for `object` (taking it), or nullptr when the table is full.
template <class H, class T>
H* publish(std::unique_ptr<T> object, const char* function) noexcept {
  if (object == nullptr) return nullptr;
  const Handle h = ehs::c::register_handle(object.get(), KindOf<T>::kind);
  if (h == 0) {
    fail("{}: no handle left (every slot of the handle table is live, or no memory)", function);
    return nullptr;
  }
  object.release();
  return reinterpret_cast<H*>(h);
}

/// Frees `handle`'s object; NULL does nothing, anything else that is not live is refused.
template <class T, class H>
void release(H* handle, const char* function, const char* argument) noexcept {
  const auto h = reinterpret_cast<Handle>(handle);
  if (h == 0) return;
  if (void* p = ehs::c::release_handle(h, KindOf<T>::kind)) {
    delete static_cast<T*>(p);
    return;
  }
  bad_handle(function, argument, h, KindOf<T>::kind);
}

/// Reads and validates a scenario: from `text` ("" or NULL: the built-in one) or from `path`,
/// and makes the object of type T from it.
template <class T, class H>
H* create(const char* text, const char* path, ehs_error** error, const char* function) noexcept {
  if (error != nullptr) *error = nullptr;
  std::unique_ptr<ehs::c::Error> problems;
  try {
    ehs::Scenario s;
    if (path != nullptr) {
      s = ehs::io::load_scenario(std::filesystem::path(path));
    } else if (text == nullptr || *text == '\0') {
      s = ehs::io::builtin_scenario();
    } else {
      s = ehs::io::parse_scenario(text, "scenario", {}, /*allow_empty=*/true);
    }
    return publish<H>(std::make_unique<T>(s), function);
  } catch (...) {
    problems = ehs::c::error_from_current_exception();
  }
  if (problems == nullptr) {
    fail("{}: the scenario was refused (out of memory while reporting why)", function);
    return nullptr;
  }
  fail("{}: the scenario was refused: {}", function, problems->messages.empty() ? "" : problems->messages.front());
  if (error != nullptr) *error = publish<ehs_error>(std::move(problems), function);
  return nullptr;
}

template <class T, class H>
H* create_from_file(const char* path, ehs_error** error, const char* function) noexcept {
  if (path == nullptr) {
    if (error != nullptr) *error = publish<ehs_error>(ehs::c::make_error("", "the scenario file's path is NULL"), function);
    fail("{}: path is NULL", function);
    return nullptr;
  }
  return create<T, H>(nullptr, path, error, function);
}

bool finite_measurement(const ehs_measurement& m) noexcept {
  return std::isfinite(m.y_m) && std::isfinite(m.y_dot_m_s) && std::isfinite(m.p_L_pa);
}

/// The message of a held sample: the first input that is not finite, or the law's result.
void held(const char* function, const ehs_measurement& m, const ehs_reference_sample& r) noexcept {
  const std::pair<const char*, double> inputs[] = {
      {"measurement->y_m", m.y_m},           {"measurement->y_dot_m_s", m.y_dot_m_s},
      {"measurement->p_L_pa", m.p_L_pa},     {"reference->y_d_m", r.y_d_m},
      {"reference->y_d_dot_m_s", r.y_d_dot_m_s}, {"reference->y_d_ddot_m_s2", r.y_d_ddot_m_s2},
      {"reference->y_d_dddot_m_s3", r.y_d_dddot_m_s3}};
  for (const auto& [name, value] : inputs) {
    if (!std::isfinite(value)) {
      fail("{}: {} = {}: must be finite; u is held at its last valid value (EHS_HELD)", function, name, value);
      return;
    }
  }
  fail("{}: the law's result (u, or the states advanced over the period) is not finite for these inputs; u is "
       "held at its last valid value (EHS_HELD)",
       function);
}

using ehs::c::Controller;
using ehs::c::Error;
using ehs::c::Plant;
using ehs::c::Trajectory;

}  // namespace

// ------------------------------------------------------------------ version

const char* ehs_version(void) noexcept { return EHS_VERSION; }
unsigned ehs_version_number(void) noexcept {
  return EHS_VERSION_MAJOR * 10000U + EHS_VERSION_MINOR * 100U + EHS_VERSION_PATCH;
}

// ------------------------------------------------------------------ errors

const char* ehs_last_error(void) noexcept { return t_last_error; }

size_t ehs_error_count(const ehs_error* error) noexcept {
  const Error* e = lookup<Error>(error, "ehs_error_count", "error");
  return e != nullptr ? e->messages.size() : 0;
}
const char* ehs_error_message(const ehs_error* error, size_t i) noexcept {
  const Error* e = lookup<Error>(error, "ehs_error_message", "error");
  if (e == nullptr) return nullptr;
  if (i >= e->messages.size()) {
    fail("ehs_error_message: i = {}: the error has {} messages", i, e->messages.size());
    return nullptr;
  }
  return e->messages[i].c_str();
}
const char* ehs_error_key(const ehs_error* error, size_t i) noexcept {
  const Error* e = lookup<Error>(error, "ehs_error_key", "error");
  if (e == nullptr) return nullptr;
  if (i >= e->keys.size()) {
    fail("ehs_error_key: i = {}: the error has {} messages", i, e->keys.size());
    return nullptr;
  }
  return e->keys[i].c_str();
}
const char* ehs_error_text(const ehs_error* error) noexcept {
  const Error* e = lookup<Error>(error, "ehs_error_text", "error");
  return e != nullptr ? e->text.c_str() : "";
}
void ehs_error_free(ehs_error* error) noexcept { release<Error>(error, "ehs_error_free", "error"); }

// ------------------------------------------------------------------ controller

ehs_controller* ehs_controller_create(const char* scenario_toml, ehs_error** error) noexcept {
  return create<Controller, ehs_controller>(scenario_toml, nullptr, error, "ehs_controller_create");
}
ehs_controller* ehs_controller_create_from_file(const char* path, ehs_error** error) noexcept {
  return create_from_file<Controller, ehs_controller>(path, error, "ehs_controller_create_from_file");
}
void ehs_controller_free(ehs_controller* controller) noexcept {
  release<Controller>(controller, "ehs_controller_free", "controller");
}

const char* ehs_controller_type(const ehs_controller* controller) noexcept {
  const Controller* c = lookup<const Controller>(controller, "ehs_controller_type", "controller");
  // The registry's names are string literals: NUL-terminated.
  return c != nullptr ? c->scenario.controller_type.name().data() : nullptr;
}
const char* ehs_controller_warning(const ehs_controller* controller) noexcept {
  const Controller* c = lookup<const Controller>(controller, "ehs_controller_warning", "controller");
  return c != nullptr ? c->warning.c_str() : nullptr;
}
double ehs_controller_sample_time(const ehs_controller* controller) noexcept {
  const Controller* c = lookup<const Controller>(controller, "ehs_controller_sample_time", "controller");
  return c != nullptr ? c->scenario.sim.sample_time_s : std::nan("");
}

ehs_status ehs_controller_update(ehs_controller* controller, const ehs_measurement* measurement,
                                 const ehs_reference_sample* reference, double dt_s, double* u_m,
                                 ehs_signals* signals) noexcept {
  constexpr const char* kFunction = "ehs_controller_update";
  Controller* c = lookup<Controller>(controller, kFunction, "controller");
  if (c == nullptr) return EHS_INVALID_ARGUMENT;
  if (measurement == nullptr || reference == nullptr || u_m == nullptr) {
    fail("{}: {} is NULL", kFunction, measurement == nullptr ? "measurement" : (reference == nullptr ? "reference" : "u_m"));
    return EHS_INVALID_ARGUMENT;
  }
  if (!std::isfinite(dt_s) || dt_s < 0.0 || dt_s > ehs::c::kMaxControllerStepS) [[unlikely]] {
    fail("{}: dt_s = {}: must be finite, >= 0 and <= {} s (EHS_CONTROLLER_MAX_DT_S)", kFunction, dt_s,
         ehs::c::kMaxControllerStepS);
    return EHS_INVALID_ARGUMENT;
  }
  const ehs_status st = ehs::c::controller_update(*c, *measurement, *reference, dt_s, *u_m, signals);
  if (st == EHS_HELD) [[unlikely]] {
    held(kFunction, *measurement, *reference);
  }
  return st;
}

ehs_status ehs_controller_output(const ehs_controller* controller, const ehs_measurement* measurement,
                                 const ehs_reference_sample* reference, double* u_m, ehs_signals* signals) noexcept {
  constexpr const char* kFunction = "ehs_controller_output";
  const Controller* c = lookup<const Controller>(controller, kFunction, "controller");
  if (c == nullptr) return EHS_INVALID_ARGUMENT;
  if (measurement == nullptr || reference == nullptr || u_m == nullptr) {
    fail("{}: {} is NULL", kFunction, measurement == nullptr ? "measurement" : (reference == nullptr ? "reference" : "u_m"));
    return EHS_INVALID_ARGUMENT;
  }
  const ehs_status st = ehs::c::controller_output(*c, *measurement, *reference, *u_m, signals);
  if (st == EHS_HELD) [[unlikely]] {
    held(kFunction, *measurement, *reference);
  }
  return st;
}

void ehs_controller_reset(ehs_controller* controller) noexcept {
  Controller* c = lookup<Controller>(controller, "ehs_controller_reset", "controller");
  if (c == nullptr) return;
  std::visit([](auto& law) noexcept { law.reset(); }, c->law);
}

size_t ehs_controller_state_count(const ehs_controller* controller) noexcept {
  const Controller* c = lookup<const Controller>(controller, "ehs_controller_state_count", "controller");
  if (c == nullptr) return 0;
  return std::visit([](const auto& law) noexcept { return std::decay_t<decltype(law)>::kNumStates; }, c->law);
}

namespace {
// A text of item i of what a law declares (its states, its own signals): `items(law)` is the
// list, `field(item)` the text; NULL, with the message, when i is out of range.
template <class Items, class Field>
const char* law_text(const ehs_controller* controller, size_t i, Items items, Field field, const char* function,
                     const char* what) noexcept {
  const Controller* c = lookup<const Controller>(controller, function, "controller");
  if (c == nullptr) return nullptr;
  return std::visit(
      [&](const auto& law) noexcept -> const char* {
        const auto list = items(law);
        if (i >= list.size()) {
          fail("{}: i = {}: the controller has {} {}", function, i, list.size(), what);
          return nullptr;
        }
        return field(list[i]).data();  // string literals: NUL-terminated
      },
      c->law);
}
constexpr auto kStatesOf = [](const auto& law) noexcept {
  return std::span<const ehs::StateInfo>(std::decay_t<decltype(law)>::kStates);
};
constexpr auto kSignalsOf = [](const auto& law) noexcept { return ehs::law_signals<std::decay_t<decltype(law)>>(); };
}  // namespace

const char* ehs_controller_state_name(const ehs_controller* controller, size_t i) noexcept {
  return law_text(controller, i, kStatesOf, [](const ehs::StateInfo& s) { return s.name; },
                  "ehs_controller_state_name", "states");
}
const char* ehs_controller_state_unit(const ehs_controller* controller, size_t i) noexcept {
  return law_text(controller, i, kStatesOf, [](const ehs::StateInfo& s) { return s.unit; },
                  "ehs_controller_state_unit", "states");
}

namespace {
// Copies the n values of what a law declares (its states, its own signals) into x: `items(law)`
// is the list, `value(law, i)` the value; refused unless n is the list's length.
template <class Items, class Value>
ehs_status copy_law_values(const ehs_controller* controller, double* x, size_t n, Items items, Value value,
                           const char* function, const char* what) noexcept {
  const Controller* c = lookup<const Controller>(controller, function, "controller");
  if (c == nullptr) return EHS_INVALID_ARGUMENT;
  if (x == nullptr && n > 0) {
    fail("{}: x is NULL (n = {})", function, n);
    return EHS_INVALID_ARGUMENT;
  }
  return std::visit(
      [&](const auto& law) noexcept {
        const size_t count = items(law).size();
        if (n != count) {
          fail("{}: n = {}: the controller has {} {}", function, n, count, what);
          return EHS_INVALID_ARGUMENT;
        }
        for (size_t i = 0; i < n; ++i) x[i] = value(law, i);
        return EHS_OK;
      },
      c->law);
}
}  // namespace

ehs_status ehs_controller_get_state(const ehs_controller* controller, double* x, size_t n) noexcept {
  return copy_law_values(
      controller, x, n, kStatesOf, [](const auto& law, size_t i) noexcept { return law.states()[i]; },
      "ehs_controller_get_state", "states (ehs_controller_state_count)");
}

size_t ehs_controller_signal_count(const ehs_controller* controller) noexcept {
  const Controller* c = lookup<const Controller>(controller, "ehs_controller_signal_count", "controller");
  if (c == nullptr) return 0;
  return std::visit([](const auto& law) noexcept { return kSignalsOf(law).size(); }, c->law);
}

const char* ehs_controller_signal_name(const ehs_controller* controller, size_t i) noexcept {
  return law_text(controller, i, kSignalsOf, [](const ehs::LawSignal& s) { return s.name; },
                  "ehs_controller_signal_name", "signals of its own");
}
const char* ehs_controller_signal_unit(const ehs_controller* controller, size_t i) noexcept {
  return law_text(controller, i, kSignalsOf, [](const ehs::LawSignal& s) { return s.unit; },
                  "ehs_controller_signal_unit", "signals of its own");
}

ehs_status ehs_controller_get_signals(const ehs_controller* controller, double* x, size_t n) noexcept {
  return copy_law_values(
      controller, x, n, kSignalsOf, [](const auto& law, size_t i) noexcept { return law.signals().own[i]; },
      "ehs_controller_get_signals", "signals of its own (ehs_controller_signal_count)");
}

ehs_status ehs_controller_set_state(ehs_controller* controller, const double* x, size_t n) noexcept {
  static constexpr const char* kFunction = "ehs_controller_set_state";
  Controller* c = lookup<Controller>(controller, kFunction, "controller");
  if (c == nullptr) return EHS_INVALID_ARGUMENT;
  if (x == nullptr && n > 0) {
    fail("{}: x is NULL (n = {})", kFunction, n);
    return EHS_INVALID_ARGUMENT;
  }
  return std::visit(
      [x, n](auto& law) noexcept {
        using Law = std::decay_t<decltype(law)>;
        if (n != Law::kNumStates) {
          fail("{}: n = {}: the controller has {} states (ehs_controller_state_count)", kFunction, n, Law::kNumStates);
          return EHS_INVALID_ARGUMENT;
        }
        typename Law::StateVector v{};
        for (size_t i = 0; i < n; ++i) {
          if (!std::isfinite(x[i])) {
            fail("{}: x[{}] = {}: must be finite", kFunction, i, x[i]);
            return EHS_INVALID_ARGUMENT;
          }
          v[i] = x[i];
        }
        law.set_states(v);
        return EHS_OK;
      },
      c->law);
}

size_t ehs_controller_fault_count(const ehs_controller* controller) noexcept {
  const Controller* c = lookup<const Controller>(controller, "ehs_controller_fault_count", "controller");
  if (c == nullptr) return 0;
  return std::visit([](const auto& law) noexcept { return law.fault_count(); }, c->law);
}

// ------------------------------------------------------------------ plant

ehs_plant* ehs_plant_create(const char* scenario_toml, ehs_error** error) noexcept {
  return create<Plant, ehs_plant>(scenario_toml, nullptr, error, "ehs_plant_create");
}
ehs_plant* ehs_plant_create_from_file(const char* path, ehs_error** error) noexcept {
  return create_from_file<Plant, ehs_plant>(path, error, "ehs_plant_create_from_file");
}
void ehs_plant_free(ehs_plant* plant) noexcept { release<Plant>(plant, "ehs_plant_free", "plant"); }

ehs_status ehs_plant_step(ehs_plant* plant, double u_m, double h_s) noexcept {
  constexpr const char* kFunction = "ehs_plant_step";
  Plant* p = lookup<Plant>(plant, kFunction, "plant");
  if (p == nullptr) return EHS_INVALID_ARGUMENT;
  const ehs_status st = ehs::c::plant_step(*p, u_m, h_s);
  if (st == EHS_OK) [[likely]] {
    return st;
  }
  if (st == EHS_DIVERGED) {
    fail("{}: at t = {} s the plant's state left the finite numbers over h_s = {} s (a diverged loop); the state is "
         "kept as it was (EHS_DIVERGED)",
         kFunction, p->t_s, h_s);
  } else if (std::isnan(u_m)) {
    fail("{}: u_m = nan: must not be NaN (an infinite command saturates)", kFunction);
  } else if (!std::isfinite(h_s) || !(h_s > 0.0)) {
    fail("{}: h_s = {}: must be finite and > 0", kFunction, h_s);
  } else if (const ehs::c::SubSteps sub = ehs::c::plant_substeps(*p, h_s); !(sub.count <= ehs::c::kMaxPlantSubSteps)) {
    fail("{}: h_s = {}: takes {} RK4 sub-steps of simulation.dt_s = {} s; at most {} (EHS_PLANT_MAX_SUBSTEPS)",
         kFunction, h_s, sub.count, p->scenario.sim.dt_s, static_cast<long>(ehs::c::kMaxPlantSubSteps));
  } else {
    fail("{}: h_s = {}: does not move the plant's time t = {} s (below its resolution, or past the largest double)",
         kFunction, h_s, p->t_s);
  }
  return st;
}
ehs_status ehs_plant_set_external_force(ehs_plant* plant, double force_n) noexcept {
  Plant* p = lookup<Plant>(plant, "ehs_plant_set_external_force", "plant");
  if (p == nullptr) return EHS_INVALID_ARGUMENT;
  if (!std::isfinite(force_n)) {
    fail("ehs_plant_set_external_force: force_n = {}: must be finite", force_n);
    return EHS_INVALID_ARGUMENT;
  }
  p->external_force_n = force_n;
  return EHS_OK;
}
ehs_status ehs_plant_measure(const ehs_plant* plant, ehs_measurement* measurement) noexcept {
  const Plant* p = lookup<const Plant>(plant, "ehs_plant_measure", "plant");
  if (p == nullptr) return EHS_INVALID_ARGUMENT;
  if (measurement == nullptr) {
    fail("ehs_plant_measure: measurement is NULL");
    return EHS_INVALID_ARGUMENT;
  }
  const ehs::Measurement m = ehs::c::plant_measurement(*p);
  const ehs_measurement out{m.y_m, m.v_m_s, m.p_L_pa};
  if (!finite_measurement(out)) {
    fail("ehs_plant_measure: the measurement of the plant's state is not finite (y = {}, y' = {}, p_L = {})", out.y_m,
         out.y_dot_m_s, out.p_L_pa);
    return EHS_DIVERGED;
  }
  *measurement = out;
  return EHS_OK;
}
double ehs_plant_saturate(const ehs_plant* plant, double u_m) noexcept {
  const Plant* p = lookup<const Plant>(plant, "ehs_plant_saturate", "plant");
  if (p == nullptr) return std::nan("");
  if (std::isnan(u_m)) {
    fail("ehs_plant_saturate: u_m = nan: must not be NaN");
    return std::nan("");
  }
  return ehs::sat(u_m, p->scenario.plant.spool);
}
double ehs_plant_time(const ehs_plant* plant) noexcept {
  const Plant* p = lookup<const Plant>(plant, "ehs_plant_time", "plant");
  return p != nullptr ? p->t_s : std::nan("");
}
void ehs_plant_reset(ehs_plant* plant) noexcept {
  Plant* p = lookup<Plant>(plant, "ehs_plant_reset", "plant");
  if (p == nullptr) return;
  ehs::c::set_plant_state(*p, p->scenario.sim.initial_state);
  p->t_s = 0.0;
  p->external_force_n = 0.0;
}
ehs_status ehs_plant_set_state(ehs_plant* plant, const ehs_measurement* state) noexcept {
  Plant* p = lookup<Plant>(plant, "ehs_plant_set_state", "plant");
  if (p == nullptr) return EHS_INVALID_ARGUMENT;
  if (state == nullptr) {
    fail("ehs_plant_set_state: state is NULL");
    return EHS_INVALID_ARGUMENT;
  }
  if (!finite_measurement(*state)) {
    fail("ehs_plant_set_state: state = (y_m {}, y_dot_m_s {}, p_L_pa {}): each must be finite", state->y_m,
         state->y_dot_m_s, state->p_L_pa);
    return EHS_INVALID_ARGUMENT;
  }
  ehs::c::set_plant_state(*p, {state->y_m, state->y_dot_m_s, state->p_L_pa});
  return EHS_OK;
}

size_t ehs_plant_state_count(const ehs_plant* plant) noexcept {
  const Plant* p = lookup<const Plant>(plant, "ehs_plant_state_count", "plant");
  if (p == nullptr) return 0;
  return std::visit([](const auto& a) noexcept { return a.used_states().size(); }, p->actuator);
}

namespace {
// A text of the plant's state i (ehs_plant_state_count's numbering); NULL when out of range.
template <class Field>
const char* plant_state_text(const ehs_plant* plant, size_t i, Field field, const char* function) noexcept {
  const Plant* p = lookup<const Plant>(plant, function, "plant");
  if (p == nullptr) return nullptr;
  return std::visit(
      [&](const auto& a) noexcept -> const char* {
        const ehs::UsedStates used = a.used_states();
        if (i >= used.size()) {
          fail("{}: i = {}: the plant has {} states", function, i, used.size());
          return nullptr;
        }
        return field(a.state(used[i])).data();  // string literals: NUL-terminated
      },
      p->actuator);
}
}  // namespace

const char* ehs_plant_state_name(const ehs_plant* plant, size_t i) noexcept {
  return plant_state_text(plant, i, [](const ehs::StateInfo& s) { return s.name; }, "ehs_plant_state_name");
}
const char* ehs_plant_state_unit(const ehs_plant* plant, size_t i) noexcept {
  return plant_state_text(plant, i, [](const ehs::StateInfo& s) { return s.unit; }, "ehs_plant_state_unit");
}

ehs_status ehs_plant_get_state(const ehs_plant* plant, double* x, size_t n) noexcept {
  const Plant* p = lookup<const Plant>(plant, "ehs_plant_get_state", "plant");
  if (p == nullptr) return EHS_INVALID_ARGUMENT;
  if (x == nullptr && n > 0) {
    fail("ehs_plant_get_state: x is NULL (n = {})", n);
    return EHS_INVALID_ARGUMENT;
  }
  const ehs::UsedStates used = std::visit([](const auto& a) noexcept { return a.used_states(); }, p->actuator);
  if (n != used.size()) {
    fail("ehs_plant_get_state: n = {}: the plant has {} states", n, used.size());
    return EHS_INVALID_ARGUMENT;
  }
  for (size_t i = 0; i < n; ++i) x[i] = p->x[used[i]];
  return EHS_OK;
}

// ------------------------------------------------------------------ reference

ehs_trajectory* ehs_trajectory_create(const char* scenario_toml, ehs_error** error) noexcept {
  return create<Trajectory, ehs_trajectory>(scenario_toml, nullptr, error, "ehs_trajectory_create");
}
ehs_trajectory* ehs_trajectory_create_from_file(const char* path, ehs_error** error) noexcept {
  return create_from_file<Trajectory, ehs_trajectory>(path, error, "ehs_trajectory_create_from_file");
}
void ehs_trajectory_free(ehs_trajectory* trajectory) noexcept {
  release<Trajectory>(trajectory, "ehs_trajectory_free", "trajectory");
}
ehs_status ehs_trajectory_sample(const ehs_trajectory* trajectory, double t_s, ehs_reference_sample* sample) noexcept {
  const Trajectory* r = lookup<const Trajectory>(trajectory, "ehs_trajectory_sample", "trajectory");
  if (r == nullptr) return EHS_INVALID_ARGUMENT;
  if (sample == nullptr) {
    fail("ehs_trajectory_sample: sample is NULL");
    return EHS_INVALID_ARGUMENT;
  }
  const ehs_status st = ehs::c::trajectory_sample(*r, t_s, *sample);
  if (st != EHS_OK) [[unlikely]] {
    if (!std::isfinite(t_s)) {
      fail("ehs_trajectory_sample: t_s = {}: must be finite", t_s);
    } else {
      fail("ehs_trajectory_sample: t_s = {}: y_d or a derivative is not finite there", t_s);
    }
  }
  return st;
}
double ehs_trajectory_duration(const ehs_trajectory* trajectory) noexcept {
  const Trajectory* r = lookup<const Trajectory>(trajectory, "ehs_trajectory_duration", "trajectory");
  return r != nullptr ? r->scenario.sim.duration_s : std::nan("");
}
