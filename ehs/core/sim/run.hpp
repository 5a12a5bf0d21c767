#pragma once
/// \file One scenario, start to finish: build the plant, controller and reference from a
/// validated Scenario, run the loop of its mode, stream samples to a sink at the output
/// interval and accumulate the metrics at every step.

#include "ehs/core/analysis/metrics.hpp"
#include "ehs/core/control/robust_nn_backstepping.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/reference/sinusoid.hpp"
#include "ehs/core/sim/closed_loop.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/sim/recorder.hpp"

namespace ehs {

struct RunOutcome {
  SimResult sim;
  Metrics metrics;
};

/// A validated scenario made into its plant, controller, reference and metric accumulator
/// (all allocation happens here), ready to run once. run() itself allocates nothing beyond
/// what the sink does.
class ScenarioRunner {
 public:
  /// Validates `scenario` (std::invalid_argument on bad input) and builds its parts.
  explicit ScenarioRunner(const Scenario& scenario)
      : scenario_(validated(scenario)),
        plant_(scenario_.plant),
        controller_(scenario_.controller),
        reference_(scenario_.reference),
        metrics_(scenario_.windows) {}

  /// Runs the loop of the scenario's mode; every output-interval sample goes to `sink`, and
  /// every integration step to the metrics.
  template <SampleSink Sink>
  SimResult run(Sink& sink) {
    Recorder<Sink> recorder(sink);
    auto observe = [this, &recorder](const Sample& s) {
      metrics_.add(s.t_s, s.signals.e_m, s.saturated);
      recorder(s);
    };
    if (scenario_.sim.mode == SimMode::sampled) {
      return simulate_sampled(plant_, controller_, reference_, scenario_.sim, observe);
    }
    return scenario_.sim.integrator == Integrator::dopri5
               ? simulate_continuous_dopri5(plant_, controller_, reference_, scenario_.sim, observe)
               : simulate_continuous(plant_, controller_, reference_, scenario_.sim, observe);
  }

  [[nodiscard]] Metrics metrics() const { return metrics_.result(); }

 private:
  static const Scenario& validated(const Scenario& s) {
    s.validate();
    return s;
  }
  Scenario scenario_;
  Actuator plant_;
  RobustNnBackstepping controller_;
  Sinusoid reference_;
  MetricsAccumulator metrics_;
};

/// Runs `scenario` (validated first: std::invalid_argument on bad input) and streams every
/// output-interval sample to `sink`. Metrics use every integration step.
template <SampleSink Sink>
RunOutcome run_scenario(const Scenario& scenario, Sink& sink) {
  ScenarioRunner runner(scenario);
  RunOutcome out;
  out.sim = runner.run(sink);
  out.metrics = runner.metrics();
  return out;
}

}  // namespace ehs
