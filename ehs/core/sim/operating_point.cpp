#include "ehs/core/sim/operating_point.hpp"

#include <cmath>
#include <limits>
#include <exception>
#include <stdexcept>
#include <string>
#include <variant>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

#include "ehs/core/sim/augmented_system.hpp"
#include "ehs/core/sim/run.hpp"

namespace ehs {

LinearizeAt parse_linearize_at(const std::string& text) {
  const auto number = [](const std::string& s, double& v) {
    try {
      std::size_t used = 0;
      v = std::stod(s, &used);
      return used == s.size() && std::isfinite(v);
    } catch (const std::exception&) {
      return false;
    }
  };
  const std::string allowed = "allowed: t=T (seconds into the scenario's run) or y=Y,v=0 (an equilibrium at "
                              "position Y [m])";
  const std::string shown = text.size() > 60 ? text.substr(0, 57) + "..." : text;
  LinearizeAt at;
  if (text.rfind("t=", 0) == 0) {
    at.kind = LinearizeAt::Kind::time;
    if (number(text.substr(2), at.value)) return at;
  } else if (text.rfind("y=", 0) == 0) {
    at.kind = LinearizeAt::Kind::position;
    std::string y = text.substr(2);
    const auto comma = y.find(',');
    if (comma != std::string::npos) {
      const std::string rest = y.substr(comma + 1);
      y = y.substr(0, comma);
      double v = 0.0;
      if (rest.rfind("v=", 0) != 0 || !number(rest.substr(2), v)) {
        throw ArgumentError(kAtArgument, shown, "after y=Y only ',v=0' may follow; " + allowed);
      }
      if (v != 0.0) {
        throw ArgumentError(kAtArgument, shown,
                            "v = " + check::format_value(v) +
                                " m/s: an equilibrium has v = 0; for a point with the piston moving use t=T");
      }
    }
    if (number(y, at.value)) return at;
  }
  throw ArgumentError(kAtArgument, "'" + shown + "'", "not understood; " + allowed);
}

namespace {

// The closed loop integrated by rk4 at dt for n steps from the plant's state `initial` and the
// controller's initial states, with the projection after each step; the time of step k is
// k·dt, or 0 throughout when `frozen` (the load of t = 0). Empty when a value stops being
// finite or |y| passes `y_limit`; `stopped` is then the step it happened after.
std::vector<double> rk4_loop(const AnyPlant& plant, const AnyController& controller, const Reference& reference,
                             const State& initial, double dt, std::size_t n_steps, bool frozen, double y_limit,
                             std::size_t& stopped) {
  std::vector<double> out;
  std::visit(
      [&](const auto& p, const auto& c) {
        using Sys = detail::AugmentedSystem<std::decay_t<decltype(p)>, std::decay_t<decltype(c)>, Reference>;
        using X = typename Sys::X;
        const Sys sys{&p, &c, &reference};
        boost::numeric::odeint::runge_kutta4<X> stepper;
        X x = Sys::initial(p.initial(initial), c);
        for (std::size_t n = 0; n < n_steps; ++n) {
          stepper.do_step(sys, x, frozen ? 0.0 : static_cast<double>(n) * dt, dt);
          Sys::project(x, c);
          for (const double v : x) {
            if (!std::isfinite(v) || std::abs(x[0]) > y_limit) {
              stopped = n + 1;
              return;
            }
          }
        }
        out.assign(x.begin(), x.end());
      },
      plant, controller);
  return out;
}

}  // namespace

OperatingPoint operating_point_at_time(const Scenario& scenario, double t_s) {
  scenario.validate();
  const double dt = scenario.sim.dt_s;
  if (!(t_s >= 0.0 && t_s <= scenario.sim.duration_s)) {
    throw ArgumentError(kAtArgument, "t=" + check::format_value(t_s),
                        "T must be in [0, simulation.duration_s = " + check::format_value(scenario.sim.duration_s) +
                            "] s");
  }
  const auto n_steps = static_cast<std::size_t>(std::llround(t_s / dt));
  const AnyPlant plant = make_plant(scenario.plant, scenario.load);
  const AnyController controller = make_controller(scenario);
  const Reference reference(scenario.reference);
  OperatingPoint pt;
  std::size_t stopped = 0;
  pt.x = rk4_loop(plant, controller, reference, scenario.sim.initial_state, dt, n_steps, false,
                  scenario.sim.divergence_position_m, stopped);
  if (pt.x.empty()) {
    throw ArgumentError(kAtArgument, "t=" + check::format_value(t_s),
                        "the closed loop diverged at t = " + check::format_value(static_cast<double>(stopped) * dt) +
                            " s");
  }
  pt.t_s = static_cast<double>(n_steps) * dt;
  pt.ref = reference.sample(pt.t_s);
  closed_loop_rates(plant, controller, pt.x, pt.ref, pt.t_s, pt.rates, pt.u_m);
  pt.equilibrium = false;
  pt.held = "the state the closed loop reaches at t = " + check::format_value(pt.t_s) +
            " s (rk4 at dt = " + check::format_value(dt) + " s from the scenario's initial state)";
  return pt;
}

namespace {

// Where the closed loop settles with y_d held at Y from rest at y = Y: the scenario's loop
// (rk4 at its dt, the projection after each step) for up to kSettleS, the state and the
// held y_d as equilibrium_point's start. Newton from the static balance misses the
// equilibrium of a law whose states (an observer's, an adaptation's) start far from theirs.
constexpr double kSettleS = 2.0;

std::vector<double> settled_start(const Scenario& scenario, const AnyPlant& plant, const AnyController& controller,
                                  double y_m) {
  Scenario held = scenario;
  held.reference.type = ReferenceType::of<PrefilteredStep>();
  auto& step = held.reference.params_of<PrefilteredStep>();
  step.waypoints_m = {y_m};
  step.dwell_s = 1e9;
  const Reference reference(held.reference);
  const double dt = scenario.sim.dt_s;
  const ActuatorParams& q = scenario.plant;
  const double p_L = (q.stiffness_n_m * y_m + scenario.load.force_n(0.0, q.load_force_n)) / q.piston_area_m2;
  std::size_t stopped = 0;
  std::vector<double> out =
      rk4_loop(plant, controller, reference, State{y_m, 0.0, p_L}, dt,
               static_cast<std::size_t>(std::llround(kSettleS / dt)), true,
               std::numeric_limits<double>::infinity(), stopped);
  if (out.empty()) return out;
  out.push_back(y_m);
  return out;
}

}  // namespace

Linearization linearize_scenario(const Scenario& scenario, const LinearizeAt& at) {
  scenario.validate();
  const AnyPlant plant = make_plant(scenario.plant, scenario.load);
  const AnyController controller = make_controller(scenario);
  if (at.kind == LinearizeAt::Kind::time) {
    return linearize_at(plant, controller, operating_point_at_time(scenario, at.value));
  }
  const double y = at.value;
  // Newton from the static balance, else from where the loop settles with y_d held at Y.
  std::string how;
  const auto solve = [&](double y_m) {
    try {
      how.clear();
      return equilibrium_point(plant, controller, y_m);
    } catch (const std::invalid_argument&) {
      const std::vector<double> start = settled_start(scenario, plant, controller, y_m);
      if (start.empty()) throw;
      OperatingPoint pt = equilibrium_point(plant, controller, y_m, 0.0, &start);
      how = "; Newton started where the loop settles with y_d held (" + check::format_value(kSettleS) +
            " s of the scenario's loop from rest)";
      return pt;
    }
  };
  if (!std::isfinite(y)) throw std::invalid_argument("linearize_scenario: the position Y is not finite");
  std::exception_ptr first;
  try {
    OperatingPoint pt = solve(y);
    pt.held += how;
    return linearize_at(plant, controller, pt);
  } catch (const std::invalid_argument&) {
    first = std::current_exception();
  }
  {
    // Continuation in Y: an equilibrium found elsewhere on the stroke, carried to Y in
    // steps, each Newton starting from the last point's states.
    const double stroke = scenario.plant.stroke_m;
    OperatingPoint last;
    bool anchored = false;
    for (const double f : {0.5, 0.4, 0.6, 0.3, 0.7, 0.2, 0.8}) {
      try {
        last = solve(f * stroke);
        anchored = true;
        break;
      } catch (const std::invalid_argument&) {
      }
    }
    if (!anchored) std::rethrow_exception(first);
    const double anchor = last.x[0];
    double step = (y - anchor) / 8.0;
    const double min_step = std::abs(y - anchor) / 4096.0;
    double at_y = anchor;
    while (at_y != y) {
      const double next = std::abs(y - at_y) <= std::abs(step) ? y : at_y + step;
      std::vector<double> start = last.x;
      start[0] = next;
      start[1] = 0.0;
      start.push_back(last.ref.y_m + (next - at_y));
      try {
        last = equilibrium_point(plant, controller, next, 0.0, &start);
        at_y = next;
        step *= 1.5;
      } catch (const std::invalid_argument&) {
        step *= 0.5;
        if (std::abs(step) < min_step) std::rethrow_exception(first);
      }
    }
    last.held += "; Newton carried from the equilibrium at y = " + check::format_value(anchor) +
                 " m to Y in steps (continuation)";
    return linearize_at(plant, controller, last);
  }
}

}  // namespace ehs
