#include "ehs/core/sim/run.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <stdexcept>
#include <variant>

#include "ehs/core/sim/closed_loop.hpp"
#include "ehs/core/sim/integrator_choice.hpp"
#include "ehs/core/sim/integrator_registry.hpp"

namespace ehs {

namespace {
std::string text(double v) { return check::format_value(v); }  // shortest round-trip
}  // namespace

void check_run_invariants(const SimConfig& cfg, const SimResult& res, std::size_t rows,
                          std::size_t recorded_non_finite) {
  const double horizon = cfg.duration_s;
  const double slack = 1e-9 * std::max(1.0, horizon);
  if (recorded_non_finite > 0) {
    throw InvariantError("run invariant broken: " + std::to_string(recorded_non_finite) +
                         " recorded samples hold a non-finite value, yet the loop did not stop");
  }
  switch (res.status) {
    case SimStatus::ok: {
      if (!(std::abs(res.t_end_s - horizon) <= slack)) {
        throw InvariantError("run invariant broken: the run says \"ok\" but ended at t = " + text(res.t_end_s) +
                             " s, not at simulation.duration_s = " + text(horizon) + " s");
      }
      const std::size_t want = cfg.output_count() + 1;
      if (rows != want) {
        throw InvariantError("run invariant broken: the run recorded " + std::to_string(rows) + " rows, but " +
                             "simulation.duration_s = " + text(horizon) + " s at simulation.output_interval_s = " +
                             text(cfg.output_interval_s) + " s gives " + std::to_string(want));
      }
      if (res.fault_signal != nullptr) {
        throw InvariantError("run invariant broken: an \"ok\" run names a faulty signal");
      }
      break;
    }
    case SimStatus::fault:
      if (res.fault_signal == nullptr) {
        throw InvariantError("run invariant broken: a fault that names no signal");
      }
      [[fallthrough]];
    case SimStatus::diverged:
    case SimStatus::unresolved:
      if (!(res.t_end_s >= 0.0 && res.t_end_s <= horizon + slack)) {
        throw InvariantError("run invariant broken: the run stopped at t = " + text(res.t_end_s) +
                             " s, outside [0, simulation.duration_s = " + text(horizon) + " s]");
      }
      if (rows > cfg.output_count() + 1) {
        throw InvariantError("run invariant broken: a run that stopped early recorded " + std::to_string(rows) +
                             " rows, more than the horizon holds");
      }
      break;
  }
}

namespace {

// What every run does with each sample: the metrics see every integration step, the sink
// the output samples, and the rows and their non-finite values are counted for the
// invariants.
struct Observer {
  MetricsAccumulator& metrics;
  StepMetricsAccumulator& steps;
  Recorder<SampleSinkRef> recorder;
  std::size_t rows = 0;
  std::size_t non_finite = 0;

  void operator()(const Sample& s) {
    metrics.add(s.t_s, s.signals.e_m, s.u_sat_m, s.saturated, s.at_output);
    if (s.at_output) {
      steps.add(s.t_s, s.x.y_m);
      ++rows;
      if (detail::non_finite_signal(s) != nullptr || !std::isfinite(s.x.y_m) || !std::isfinite(s.x.v_m_s) ||
          !std::isfinite(s.x.p_L_pa) || !std::isfinite(s.u_sat_m)) {
        ++non_finite;
      }
    }
    recorder(s);
  }
};

}  // namespace

SimResult ScenarioRunner::run_to(SampleSinkRef sink) {
  Observer observer{metrics_, steps_, Recorder<SampleSinkRef>(sink)};
  auto observe = [&observer](const Sample& s) { observer(s); };
  const SimResult res = std::visit(
      [&](const auto& plant, auto& controller) {
        const SimConfig& cfg = scenario_.sim;
        if (cfg.mode == SimMode::sampled) {
          return simulate_sampled(plant, controller, reference_, cfg, observe,
                                  scenario_.sensor.any() ? &sensor_ : nullptr);
        }
        // The method is chosen once per run; inside the loop every call is static.
        return visit_integrator(resolve_integrator(cfg.integrator, scenario_.plant, scenario_.controller_type),
                                [&](auto method) {
                                  using Method = typename decltype(method)::type;
                                  return Method::simulate(plant, controller, reference_, cfg, observe);
                                });
      },
      plant_, controller_);
  check_run_invariants(scenario_.sim, res, observer.rows, observer.non_finite);
  return res;
}

SimResult ScenarioRunner::run_with(ExternalController& controller, SampleSinkRef sink) {
  if (scenario_.sim.mode != SimMode::sampled) {
    throw std::invalid_argument("simulation.mode = \"continuous\": a controller of one's own runs in sampled mode, "
                                "every simulation.sample_time_s; set simulation.mode = \"sampled\"");
  }
  Observer observer{metrics_, steps_, Recorder<SampleSinkRef>(sink)};
  auto observe = [&observer](const Sample& s) { observer(s); };
  ExternalControllerAdapter adapter(controller);
  const SimResult res = std::visit(
      [&](const auto& plant) {
        return simulate_sampled(plant, adapter, reference_, scenario_.sim, observe,
                                scenario_.sensor.any() ? &sensor_ : nullptr);
      },
      plant_);
  check_run_invariants(scenario_.sim, res, observer.rows, observer.non_finite);
  return res;
}

}  // namespace ehs
