// ehsctl on a microcontroller (ehs_mcu.h): the law export-c chose, built in the caller's
// storage from the generated parameters, and its sampled-data update.
//
// Freestanding: compiled with -fno-exceptions -fno-rtti; it uses the law's own sources (the
// same code the host runs: each law's .cpp and header), header-only parts of the standard
// library and libm, and never allocates. Only one law is compiled in: EHS_PARAMS_LAW, from the
// generated ehs_params.h.

#include "ehs_mcu.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <new>
#include <tuple>
#include <type_traits>
#include <utility>

#include "ehs/core/control/controller_type.hpp"
#include "ehs/embedded/param_layout.hpp"

namespace {

using Entry = std::tuple_element_t<EHS_PARAMS_LAW, ehs::RebindTypes<std::tuple, ehs::ControllerRegistry>>;

/// What make() is given on the chip: the configurations export-c validated, so each law is
/// built by its constructor that trusts them.
struct ChipSetup {
  /// The law's arithmetic: float where ehs_params.h asks for it (export-c --precision single).
  using Scalar = std::conditional_t<EHS_PARAMS_SINGLE != 0, float, double>;
  const ehs::mcu::ControllerInputs<Entry>& in;
  template <class C>
  [[nodiscard]] const C& config() const noexcept {
    return in.template config<C>();
  }
  [[nodiscard]] const ehs::ActuatorParams& nominal() const noexcept { return in.nominal; }
  template <class L, class... Args>
  [[nodiscard]] L build(const Args&... args) const noexcept {
    return L(args..., ehs::kPrevalidated);
  }
};

using Law = decltype(Entry::make(std::declval<const ChipSetup&>()));
static_assert(std::is_same_v<typename Law::StateVector::value_type, ChipSetup::Scalar>,
              "this law has no single-precision version: export it in double");

/// The storage's contents, after a mark that init built them (its first 8 bytes): the law and
/// its period.
struct Controller {
  Law law;
  double sample_time_s;
};
constexpr std::uint32_t kBuilt = 0x45485321u;  // "EHS!"
constexpr std::size_t kMarkBytes = sizeof(double);  // the mark's place, keeping the law 8-aligned
static_assert(Law::kNumStates == EHS_STATE_COUNT, "ehs_params.h's EHS_STATE_COUNT is another law's");

static_assert(kMarkBytes + sizeof(Controller) <= EHS_CONTROLLER_BYTES, "ehs_params.h's EHS_CONTROLLER_BYTES is too small");
static_assert(alignof(Controller) <= alignof(double), "the storage is aligned as a double");
static_assert(std::is_trivially_destructible_v<Controller>, "a law holds no resource: init may overwrite one");
static_assert(sizeof(ehs_params) == EHS_PARAMS_COUNT * sizeof(double), "ehs_params is its doubles, in order");
// The generated header is of this build's layout: the same law, the same keys in the same order
// (param_layout.hpp). Checked here, where it costs nothing on the chip.
constexpr auto kLayout = ehs::mcu::layout_summary<Entry>();
static_assert(kLayout.count == EHS_PARAMS_COUNT && kLayout.hash == EHS_PARAMS_LAYOUT,
              "ehs_params.h is of another ehsctl, or of another law: write it again with `ehsctl export-c`");

std::size_t g_bad_param = 0;

// The law in `c`, or null when init has not built one there. The mark is read through the
// storage's bytes, which are there whether or not a Controller is.
bool is_built(const ehs_mcu_controller* c) noexcept {
  if (c == nullptr) return false;
  std::uint32_t mark = 0;
  std::memcpy(&mark, c->storage.bytes, sizeof(mark));
  return mark == kBuilt;
}
Controller* held(ehs_mcu_controller* c) noexcept {
  return is_built(c) ? std::launder(reinterpret_cast<Controller*>(c->storage.bytes + kMarkBytes)) : nullptr;
}
const Controller* held(const ehs_mcu_controller* c) noexcept {
  return is_built(c) ? std::launder(reinterpret_cast<const Controller*>(c->storage.bytes + kMarkBytes)) : nullptr;
}

}  // namespace

extern "C" {

ehs_mcu_status ehs_mcu_init(ehs_mcu_controller* c, const ehs_params* params) {
  if (c == nullptr || params == nullptr) return EHS_MCU_NULL;
  std::memset(c->storage.bytes, 0, kMarkBytes);  // unbuilt until the law is
  // On the stack only while init runs (the configurations and the plant, a few hundred bytes).
  ehs::mcu::ControllerInputs<Entry> in;
  const std::size_t read = ehs::mcu::read_slots<Entry>(params, EHS_PARAMS_COUNT, in);
  if (read != EHS_PARAMS_COUNT) {
    g_bad_param = read;
    return EHS_MCU_BAD_CODE;
  }
  const double ts = in.sample_time_s;
  if (!(std::isfinite(ts) && ts > 0.0)) return EHS_MCU_BAD_PERIOD;
  const ChipSetup setup{in};
  ::new (static_cast<void*>(c->storage.bytes + kMarkBytes)) Controller{Entry::make(setup), ts};
  std::memcpy(c->storage.bytes, &kBuilt, sizeof(kBuilt));
  return EHS_MCU_OK;
}

size_t ehs_mcu_bad_param(void) { return g_bad_param; }

double ehs_mcu_update(ehs_mcu_controller* c, const ehs_mcu_sensors* s, const ehs_mcu_reference* r) {
  Controller* k = held(c);
  if (k == nullptr) return 0.0;  // no law built: the valve stays closed
  if (s == nullptr || r == nullptr) {
    // A fault like a non-finite reading: the law holds its u.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return k->law.update(ehs::Measurement{nan, nan, nan}, ehs::ReferenceSample{}, k->sample_time_s);
  }
  const ehs::Measurement m{s->y_m, s->v_m_s, s->p_L_pa};
  const ehs::ReferenceSample ref{r->y_m, r->dy_m_s, r->ddy_m_s2, r->dddy_m_s3};
  return k->law.update(m, ref, k->sample_time_s);
}

void ehs_mcu_reset(ehs_mcu_controller* c) {
  if (Controller* k = held(c)) k->law.reset();
}
int ehs_mcu_fault(const ehs_mcu_controller* c) {
  const Controller* k = held(c);
  return k == nullptr || k->law.fault() ? 1 : 0;
}
size_t ehs_mcu_fault_count(const ehs_mcu_controller* c) {
  const Controller* k = held(c);
  return k == nullptr ? 0 : k->law.fault_count();
}
size_t ehs_mcu_state_count(void) { return Law::kNumStates; }
void ehs_mcu_get_states(const ehs_mcu_controller* c, double* x) {
  const Controller* k = held(c);
  if (k == nullptr || x == nullptr) return;
  const auto& st = k->law.states();
  for (std::size_t i = 0; i < st.size(); ++i) x[i] = st[i];
}
size_t ehs_mcu_storage_bytes(void) { return kMarkBytes + sizeof(Controller); }

}  // extern "C"
