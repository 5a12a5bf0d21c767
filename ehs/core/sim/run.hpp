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

/// Runs `scenario` (validated first: std::invalid_argument on bad input) and streams every
/// output-interval sample to `sink`. Metrics use every integration step.
template <SampleSink Sink>
RunOutcome run_scenario(const Scenario& scenario, Sink& sink) {
  scenario.validate();
  const Actuator plant(scenario.plant);
  RobustNnBackstepping controller(scenario.controller);
  const Sinusoid reference(scenario.reference);
  MetricsAccumulator metrics(scenario.windows);
  Recorder<Sink> recorder(scenario.sim.output_stride(), sink);
  auto observe = [&metrics, &recorder](const Sample& s) {
    metrics.add(s.t_s, s.signals.e_m, s.saturated);
    recorder(s);
  };
  RunOutcome out;
  out.sim = scenario.sim.mode == SimMode::continuous
                ? simulate_continuous(plant, controller, reference, scenario.sim, observe)
                : simulate_sampled(plant, controller, reference, scenario.sim, observe);
  out.metrics = metrics.result();
  return out;
}

}  // namespace ehs
