#pragma once
/// \file The stateful, sampled-data side of a controller, written once for every law.
///
/// A control law (the Derived class) is pure: `evaluate()` maps a measurement, a reference
/// sample and the law's continuous states x_c to u and dx_c/dt, and `project()` keeps x_c in
/// its admissible set. SampledController adds what a real valve loop needs: the states
/// themselves, advanced by explicit Euler over each control period,
///   x_c ← Proj(x_c + T_s · dx_c/dt),
/// a held output, and fault handling. update() is noexcept and allocates nothing.
/// (CRTP, as Eigen and Drake's leaf systems use it: no virtual call in the loop.)

#include <cmath>
#include <cstddef>

#include "ehs/core/control/controller.hpp"

namespace ehs {

/// Scalar is the law's arithmetic, and its states' (double; float for a single-precision law on
/// a chip, docs/embedded.md); update() takes and returns doubles either way.
template <class Derived, std::size_t N, class Scalar = double>
class SampledController {
 public:
  static constexpr std::size_t kNumStates = N;
  using StateVector = std::array<Scalar, N>;

  /// One control period: computes u from the measurement, then advances the law's states by
  /// explicit Euler over dt_s. A non-finite measurement, reference or dt, or a non-finite
  /// result (u, the states' rates or the advanced states): the last valid u is held, the
  /// states are frozen, and fault() becomes true until the next valid update.
  double update(const Measurement& m, const ReferenceSample& ref, double dt_s) noexcept {
    const Derived& law = derived();
    StateVector rate{};
    // Evaluated into the spare buffer, which becomes the current one only if valid: no copy.
    ControlSignals& s = signals_[1 - current_];
    law.evaluate(m, ref, state_, rate, s);
    // Finite inputs can still give a non-finite law (e.g. |ẏ| near the double's range): the
    // output is checked too, so update() never returns NaN.
    bool ok = s.measurement_ok && std::isfinite(s.u_m) && std::isfinite(dt_s) && dt_s >= 0.0;
    for (std::size_t i = 0; i < N; ++i) ok = ok && std::isfinite(rate[i]);
    StateVector next = state_;
    for (std::size_t i = 0; i < N; ++i) next[i] += static_cast<Scalar>(dt_s) * rate[i];
    next = law.project(next);
    // A finite rate over a long period can still overflow the states: they stay as they were.
    for (std::size_t i = 0; i < N; ++i) ok = ok && std::isfinite(next[i]);
    if (!ok) {
      fault_ = true;
      ++fault_count_;
      signals_[current_].measurement_ok = false;
      return held_u_m_;
    }
    state_ = next;
    current_ = 1 - current_;
    held_u_m_ = s.u_m;
    fault_ = false;
    return held_u_m_;
  }

  /// What update() would return now, without changing anything: u and the signals in `out`.
  /// false when update() would hold u (non-finite inputs or result); `out` is then the last
  /// valid update's signals with the held u.
  [[nodiscard]] bool peek(const Measurement& m, const ReferenceSample& ref, ControlSignals& out) const noexcept {
    StateVector rate{};
    derived().evaluate(m, ref, state_, rate, out);
    bool ok = out.measurement_ok && std::isfinite(out.u_m);
    for (std::size_t i = 0; i < N; ++i) ok = ok && std::isfinite(rate[i]);
    if (!ok) {
      out = signals_[current_];
      out.u_m = held_u_m_;
      out.measurement_ok = false;
    }
    return ok;
  }

  /// Sets the law's states x_c, projected as update() projects them (a warm start).
  void set_states(const StateVector& x) noexcept { state_ = derived().project(x); }

  /// Back to the initial states, u = 0, no fault.
  void reset() noexcept {
    state_ = derived().initial_state();
    signals_[0] = ControlSignals{};
    signals_[1] = ControlSignals{};
    current_ = 0;
    held_u_m_ = 0.0;
    fault_ = false;
    fault_count_ = 0;
  }

  /// Everything update() changes: what a saved controller (an FMU state) holds.
  struct Memory {
    StateVector states{};
    ControlSignals signals{};  ///< The last valid update's.
    double held_u_m = 0.0;
    bool fault = false;
    std::size_t fault_count = 0;
  };
  [[nodiscard]] Memory memory() const noexcept { return {state_, signals_[current_], held_u_m_, fault_, fault_count_}; }
  /// Back to what memory() returned; the states projected as set_states() projects them.
  void restore(const Memory& m) noexcept {
    state_ = derived().project(m.states);
    signals_[0] = m.signals;
    signals_[1] = m.signals;
    current_ = 0;
    held_u_m_ = m.held_u_m;
    fault_ = m.fault;
    fault_count_ = m.fault_count;
  }

  /// The law's states x_c after the last update.
  [[nodiscard]] const StateVector& states() const noexcept { return state_; }
  /// The signals of the last valid update.
  [[nodiscard]] const ControlSignals& signals() const noexcept { return signals_[current_]; }
  [[nodiscard]] bool fault() const noexcept { return fault_; }
  [[nodiscard]] std::size_t fault_count() const noexcept { return fault_count_; }

 protected:
  SampledController() = default;

 private:
  [[nodiscard]] const Derived& derived() const noexcept { return static_cast<const Derived&>(*this); }
  StateVector state_{};
  ControlSignals signals_[2]{};  // [current_]: the last valid update's; the other: scratch
  int current_ = 0;
  double held_u_m_ = 0.0;
  bool fault_ = false;
  std::size_t fault_count_ = 0;
};

}  // namespace ehs
