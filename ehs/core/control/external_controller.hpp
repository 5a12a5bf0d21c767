#pragma once
/// \file A controller from outside the registry: the user's own update(), run in sampled mode
/// in place of the scenario's law (ScenarioRunner::run_with; the Python module's
/// `ehsctl.run(scenario, controller=f)`). It gets what a registered law gets at each sample
/// t_k = k·T_s: the measurement (through the sensor, when there is one) and the reference, and
/// returns the spool command u_k, held over the period. A non-finite u ends the run as a fault
/// naming u, as for a registered law.

#include <cmath>
#include <cstddef>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/model/measurement.hpp"
#include "ehs/core/reference/trajectory.hpp"

namespace ehs {

class ExternalController {
 public:
  virtual ~ExternalController() = default;
  /// u_k [m] for sample k at t_k [s]. May throw: the run stops and the exception propagates.
  virtual double control(double t_s, const Measurement& m, const ReferenceSample& ref) = 0;
  /// Called once before the run.
  virtual void start() {}
  /// The signals of the last control() (z, p_Ld, ŵ, ...), for a controller that computes them;
  /// true when it wrote them to `out`. The default computes none: a run records u and e.
  [[nodiscard]] virtual bool signals(ControlSignals& /*out*/) const { return false; }
  /// Whether the last control() held its output (a law's fault: a non-finite input or result);
  /// a non-finite u is one too.
  [[nodiscard]] virtual bool fault() const { return false; }
};

/// The sampled loop's view of an ExternalController (update, reset, signals, fault).
class ExternalControllerAdapter {
 public:
  explicit ExternalControllerAdapter(ExternalController& c) noexcept : c_(c) {}

  double update(const Measurement& m, const ReferenceSample& ref, double ts) {
    const double t = static_cast<double>(k_++) * ts;  // the loop's clock: t_k = k·T_s
    const double u = c_.control(t, m, ref);
    fault_ = !std::isfinite(u) || c_.fault();
    signals_ = ControlSignals{};
    if (!c_.signals(signals_)) signals_ = ControlSignals{};
    signals_.u_m = u;
    signals_.e_m = ref.y_m - m.y_m;
    signals_.measurement_ok = !fault_;
    return u;
  }
  void reset() {
    k_ = 0;
    fault_ = false;
    signals_ = ControlSignals{};
    c_.start();
  }
  [[nodiscard]] const ControlSignals& signals() const noexcept { return signals_; }
  [[nodiscard]] bool fault() const noexcept { return fault_; }

 private:
  ExternalController& c_;
  std::size_t k_ = 0;
  ControlSignals signals_{};
  bool fault_ = false;
};

}  // namespace ehs
