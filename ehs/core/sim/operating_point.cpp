#include "ehs/core/sim/operating_point.hpp"

#include <cmath>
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
  std::visit(
      [&](const auto& p, const auto& c) {
        using Sys = detail::AugmentedSystem<std::decay_t<decltype(p)>, std::decay_t<decltype(c)>, Reference>;
        using X = typename Sys::X;
        const Sys sys{&p, &c, &reference};
        boost::numeric::odeint::runge_kutta4<X> stepper;
        X x = Sys::initial(p.initial(scenario.sim.initial_state), c);
        for (std::size_t n = 0; n < n_steps; ++n) {
          stepper.do_step(sys, x, static_cast<double>(n) * dt, dt);
          Sys::project(x, c);
          for (const double v : x) {
            if (!std::isfinite(v) || std::abs(x[0]) > scenario.sim.divergence_position_m) {
              throw ArgumentError(kAtArgument, "t=" + check::format_value(t_s),
                                  "the closed loop diverged at t = " +
                                      check::format_value(static_cast<double>(n + 1) * dt) + " s");
            }
          }
        }
        pt.x.assign(x.begin(), x.end());
      },
      plant, controller);
  pt.t_s = static_cast<double>(n_steps) * dt;
  pt.ref = reference.sample(pt.t_s);
  closed_loop_rates(plant, controller, pt.x, pt.ref, pt.t_s, pt.rates, pt.u_m);
  pt.equilibrium = false;
  pt.held = "the state the closed loop reaches at t = " + check::format_value(pt.t_s) +
            " s (rk4 at dt = " + check::format_value(dt) + " s from the scenario's initial state)";
  return pt;
}

Linearization linearize_scenario(const Scenario& scenario, const LinearizeAt& at) {
  scenario.validate();
  const AnyPlant plant = make_plant(scenario.plant, scenario.load);
  const AnyController controller = make_controller(scenario);
  const OperatingPoint pt = at.kind == LinearizeAt::Kind::time ? operating_point_at_time(scenario, at.value)
                                                               : equilibrium_point(plant, controller, at.value);
  return linearize_at(plant, controller, pt);
}

}  // namespace ehs
