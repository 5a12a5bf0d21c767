#pragma once
/// \file One scenario, start to finish: build the plant, controller and reference from a
/// validated Scenario, run the loop of its mode, stream samples to a sink at the output
/// interval and accumulate the metrics at every step.
///
/// The controller is one of the registry's laws (controller_type.hpp) and the plant the paper's
/// or the rig's (plant.hpp), each held in a std::variant: the loop is instantiated once per
/// pair, so inside it every call is static.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "ehs/core/analysis/metrics.hpp"
#include "ehs/core/control/controller_type.hpp"
#include "ehs/core/control/external_controller.hpp"
#include "ehs/core/model/plant.hpp"
#include "ehs/core/reference/reference.hpp"
#include "ehs/core/sim/recorder.hpp"
#include "ehs/core/sim/sim_result.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/sim/sensor.hpp"

namespace ehs {

struct RunOutcome {
  SimResult sim;
  Metrics metrics;
};

/// A run that broke one of the invariants every run must keep (ScenarioRunner::run): an
/// internal error of ehsctl, never a result. The program exits 1 with its message.
class InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// Checks what every finished run must satisfy, whatever its mode, integrator and
/// controller: an "ok" run reached the horizon and recorded one row per output time
/// (SimConfig::output_count() + 1); a run that stopped early stopped inside the horizon and
/// says why; every recorded sample was finite (`recorded_non_finite` counts those that were
/// not). Throws InvariantError saying which invariant broke.
void check_run_invariants(const SimConfig& cfg, const SimResult& res, std::size_t rows,
                          std::size_t recorded_non_finite);

/// The controller `scenario.controller_type` names, with its gains from the scenario and the
/// nominal plant (Scenario::nominal). Throws std::invalid_argument for invalid gains.
[[nodiscard]] inline AnyController make_controller(const Scenario& scenario) {
  return make_controller(scenario.controller_type, scenario.controllers, scenario.nominal());
}

/// A non-owning reference to any SampleSink, called through one function pointer, so that a
/// loop compiled once serves every sink. The sink must outlive the reference.
class SampleSinkRef {
 public:
  template <SampleSink Sink>
    requires(!std::is_same_v<std::remove_const_t<Sink>, SampleSinkRef>)
  explicit SampleSinkRef(Sink& sink) noexcept
      : obj_(const_cast<void*>(static_cast<const void*>(std::addressof(sink)))), call_(&invoke<Sink>) {}

  void operator()(const Sample& s) const { call_(obj_, s); }

 private:
  template <class Sink>
  static void invoke(void* obj, const Sample& s) {
    (*static_cast<Sink*>(obj))(s);
  }
  void* obj_;
  void (*call_)(void*, const Sample&);
};

/// A validated scenario made into its plant, controller, reference and metric accumulator
/// (all allocation happens here), ready to run once. run() itself allocates nothing beyond
/// what the sink does.
class ScenarioRunner {
 public:
  /// Validates `scenario` (std::invalid_argument on bad input) and builds its parts.
  /// `run_index` picks the sensor's noise stream (a Monte Carlo run's index), which
  /// `batch_seed` seeds unless the scenario sets sensor.seed.
  explicit ScenarioRunner(const Scenario& scenario, std::uint64_t run_index = 0, std::uint64_t batch_seed = 1)
      : scenario_(validated(scenario)),
        plant_(make_plant(scenario_.plant, scenario_.load)),
        controller_(make_controller(scenario_)),
        reference_(scenario_.reference),
        sensor_(scenario_.sensor, run_index, batch_seed),
        metrics_(scenario_.windows, scenario_.final_cycle_window(reference_), scenario_.sim.output_interval_s),
        steps_(reference_.moves(), scenario_.settling_band) {}

  /// Runs the loop of the scenario's mode; every output-interval sample goes to `sink`, and
  /// every integration step to the metrics.
  template <SampleSink Sink>
  SimResult run(Sink& sink) {
    return run_to(SampleSinkRef(sink));
  }

  /// Runs in sampled mode with `controller` in place of the scenario's law (the user's own;
  /// external_controller.hpp): the same plant, reference, sensor, metrics and invariants.
  /// std::invalid_argument unless simulation.mode is "sampled".
  template <SampleSink Sink>
  SimResult run_with(ExternalController& controller, Sink& sink) {
    return run_with(controller, SampleSinkRef(sink));
  }
  SimResult run_with(ExternalController& controller, SampleSinkRef sink);

  [[nodiscard]] Metrics metrics() const {
    Metrics m = metrics_.result();
    m.moves = steps_.result();
    return m;
  }
  [[nodiscard]] const Reference& reference() const noexcept { return reference_; }

 private:
  /// The loops for every (plant, controller, integrator) are compiled here once (run.cpp),
  /// whatever the sink: it is called through one pointer, at output times only.
  SimResult run_to(SampleSinkRef sink);

  static const Scenario& validated(const Scenario& s) {
    s.validate();
    return s;
  }
  Scenario scenario_;
  AnyPlant plant_;
  AnyController controller_;
  Reference reference_;
  Sensor sensor_;
  MetricsAccumulator metrics_;
  StepMetricsAccumulator steps_;
};

/// Runs `scenario` (validated first: std::invalid_argument on bad input) and streams every
/// output-interval sample to `sink`. Metrics use every integration step.
template <SampleSink Sink>
RunOutcome run_scenario(const Scenario& scenario, Sink& sink, std::uint64_t run_index = 0,
                        std::uint64_t batch_seed = 1) {
  ScenarioRunner runner(scenario, run_index, batch_seed);
  RunOutcome out;
  out.sim = runner.run(sink);
  out.metrics = runner.metrics();
  return out;
}

}  // namespace ehs
