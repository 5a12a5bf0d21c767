// Micro-benchmarks of the hot path: plant derivatives, the controller's evaluate()/update(),
// and one closed-loop RK4 step, with Boost.Odeint's runge_kutta4 against a hand-written RK4
// on the same right-hand side (the measurement behind the choice of stepper).
#include <array>
#include <string>

#include <benchmark/benchmark.h>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>

#include "ehs/core/control/robust_nn_backstepping.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/model/rig_actuator.hpp"
#include "ehs/core/reference/sinusoid.hpp"
#include "ehs/core/sim/closed_loop.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace {

const ehs::Scenario kPaper = ehs::paper_scenario(true);

void BM_PlantDerivatives(benchmark::State& st) {
  const ehs::Actuator plant(kPaper.plant);
  ehs::State x{0.01, 0.01, 1e5};
  ehs::StateDerivative d;
  double u = 3e-3;
  for (auto _ : st) {
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(u);
    plant.derivatives(x, u, d);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_PlantDerivatives);

// The rig plant's right-hand side with one option of the real rig's physics at a time, then
// all of them, against the paper's plant above (the same u, a state in mid-stroke, moving).
enum RigOption { kRigValve2nd, kRigTwoChamber, kRigStribeck, kRigEndStops, kRigAll };

ehs::ActuatorParams rig_params(RigOption option) {
  ehs::ActuatorParams p = kPaper.plant;
  const bool all = option == kRigAll;
  if (all || option == kRigValve2nd) p.valve_dynamics = ehs::ValveDynamics::of<ehs::SecondOrderSpool<>>();
  if (all || option == kRigTwoChamber) p.cylinder = ehs::CylinderModel::of<ehs::TwoChamberCylinder<>>();
  if (all || option == kRigStribeck) p.friction = ehs::FrictionModel::of<ehs::StribeckFriction<>>();
  if (all || option == kRigEndStops) p.end_stops = true;
  if (all) p.pressure_limits = true;  // needs two chambers
  return p;
}

void BM_RigDerivatives(benchmark::State& st) {
  const auto option = static_cast<RigOption>(st.range(0));
  const ehs::RigActuator plant(rig_params(option));
  ehs::RigActuator::StateVector x = plant.initial({0.02, 0.01, 1e5});
  x[4] = 1e-3;  // the spool open, moving
  x[5] = 0.1;
  ehs::RigActuator::StateVector d{};
  double u = 3e-3;
  double t = 1.0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(u);
    plant.derivatives(t, x, u, d);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_RigDerivatives)
    ->ArgName("option")
    ->Arg(kRigValve2nd)
    ->Arg(kRigTwoChamber)
    ->Arg(kRigStribeck)
    ->Arg(kRigEndStops)
    ->Arg(kRigAll);

void BM_ControllerEvaluate(benchmark::State& st) {
  const ehs::RobustNnBackstepping c(kPaper.config<ehs::RobustNnConfig>(), kPaper.nominal());
  ehs::Measurement m{0.01, 0.001, 1e5};
  const ehs::ReferenceSample ref{0.012, 0.002, 0.0, 0.0};
  ehs::RobustNnBackstepping::StateVector xc{-2.0}, dxc{};
  ehs::ControlSignals s;
  for (auto _ : st) {
    benchmark::DoNotOptimize(m);
    c.evaluate(m, ref, xc, dxc, s);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_ControllerEvaluate);

void BM_ControllerUpdate(benchmark::State& st) {
  ehs::RobustNnBackstepping c(kPaper.config<ehs::RobustNnConfig>(), kPaper.nominal());
  ehs::Measurement m{0.01, 0.001, 1e5};
  const ehs::ReferenceSample ref{0.012, 0.002, 0.0, 0.0};
  for (auto _ : st) {
    benchmark::DoNotOptimize(m);
    benchmark::DoNotOptimize(c.update(m, ref, 1e-4));
  }
}
BENCHMARK(BM_ControllerUpdate);

using Sys = ehs::detail::AugmentedSystem<ehs::Actuator, ehs::RobustNnBackstepping, ehs::Sinusoid>;
using X = Sys::X;

struct Fixture {
  ehs::Actuator plant{kPaper.plant};
  ehs::RobustNnBackstepping ctrl{kPaper.config<ehs::RobustNnConfig>(), kPaper.nominal()};
  ehs::Sinusoid ref{kPaper.reference.params_of<ehs::Sinusoid>()};
  Sys sys{&plant, &ctrl, &ref};
};

void BM_StepOdeintRk4(benchmark::State& st) {
  Fixture f;
  boost::numeric::odeint::runge_kutta4<X> stepper;
  X x{0.0, 0.0, 0.0, 0.0}, k1;
  ehs::ControlSignals sig;
  ehs::ReferenceSample r;
  double t = 0.0;
  const double dt = 1e-5;
  for (auto _ : st) {
    f.sys.eval(x, k1, t, sig, r);
    stepper.do_step(f.sys, x, k1, t, dt);
    t += dt;
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_StepOdeintRk4);

void BM_StepPlainRk4(benchmark::State& st) {
  Fixture f;
  X x{0.0, 0.0, 0.0, 0.0}, k1, k2, k3, k4, tmp;
  ehs::ControlSignals sig;
  ehs::ReferenceSample r;
  double t = 0.0;
  const double dt = 1e-5, h2 = 0.5 * dt;
  for (auto _ : st) {
    f.sys.eval(x, k1, t, sig, r);
    for (std::size_t i = 0; i < x.size(); ++i) tmp[i] = x[i] + h2 * k1[i];
    f.sys(tmp, k2, t + h2);
    for (std::size_t i = 0; i < x.size(); ++i) tmp[i] = x[i] + h2 * k2[i];
    f.sys(tmp, k3, t + h2);
    for (std::size_t i = 0; i < x.size(); ++i) tmp[i] = x[i] + dt * k3[i];
    f.sys(tmp, k4, t + dt);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    t += dt;
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_StepPlainRk4);

// One attempted Dormand-Prince 5(4) step with its error estimate, ehsctl's (Dopri5Step,
// which also returns the signals and reference sample of the FSAL stage, i.e. the loop's
// sample at the new point) against Boost.Odeint's runge_kutta_dopri5 (FSAL do_step with the
// error) plus the evaluation that the loop would then need for that sample: the measurement
// behind keeping our own embedded pairs (docs/performance.md).
void BM_StepDopri5Ehsctl(benchmark::State& st) {
  Fixture f;
  ehs::detail::Dopri5Step<4> step;
  X x{0.01, 0.001, 1e5, -1.0}, k1{}, xn{}, kn{}, err{};
  ehs::ControlSignals sig;
  ehs::ReferenceSample r;
  f.sys.eval(x, k1, 1.0, sig, r);
  for (auto _ : st) {
    benchmark::DoNotOptimize(x);
    step.attempt(f.sys, f.ctrl, x, k1, 1.0, 1e-5, 1.0 + 1e-5, xn, kn, sig, r, err);
    benchmark::DoNotOptimize(xn);
    benchmark::DoNotOptimize(err);
    benchmark::DoNotOptimize(sig);
  }
}
BENCHMARK(BM_StepDopri5Ehsctl);

void BM_StepDopri5Odeint(benchmark::State& st) {
  Fixture f;
  boost::numeric::odeint::runge_kutta_dopri5<X> stepper;
  X x{0.01, 0.001, 1e5, -1.0}, k1{}, xn{}, kn{}, err{}, scratch{};
  ehs::ControlSignals sig;
  ehs::ReferenceSample r;
  f.sys.eval(x, k1, 1.0, sig, r);
  for (auto _ : st) {
    benchmark::DoNotOptimize(x);
    stepper.do_step(f.sys, x, k1, 1.0, xn, kn, 1e-5, err);
    Sys::project(xn, f.ctrl);
    f.sys.eval(xn, scratch, 1.0 + 1e-5, sig, r);  // the sample at the new point
    benchmark::DoNotOptimize(xn);
    benchmark::DoNotOptimize(err);
    benchmark::DoNotOptimize(sig);
  }
}
BENCHMARK(BM_StepDopri5Odeint);

// The whole loop (recorder to a null sink) over 1 s of the paper scenario: 1e5 steps.
void BM_ContinuousLoopOneSecond(benchmark::State& st) {
  Fixture f;
  ehs::SimConfig cfg = kPaper.sim;
  cfg.duration_s = 1.0;
  for (auto _ : st) {
    auto r = ehs::simulate_continuous(f.plant, f.ctrl, f.ref, cfg, ehs::NullSink{});
    benchmark::DoNotOptimize(r);
  }
  st.SetItemsProcessed(static_cast<long>(st.iterations()) * 100000);
}
BENCHMARK(BM_ContinuousLoopOneSecond)->Unit(benchmark::kMillisecond);

// The whole 40 s paper run without output, on the fixed-step reference path and on the fast
// paths (Dormand-Prince 5(4), Bogacki-Shampine 3(2) and Rosenbrock-W ROS34PW2, steps adapted;
// docs/performance.md).
template <class Method>
void BM_PaperRun40s(benchmark::State& st) {
  Fixture f;
  ehs::SimConfig cfg = kPaper.sim;
  cfg.integrator = ehs::integrator_of<Method>();
  std::size_t steps = 0;
  for (auto _ : st) {
    auto r = Method::simulate(f.plant, f.ctrl, f.ref, cfg, ehs::NullSink{});
    steps = r.steps;
    benchmark::DoNotOptimize(r);
  }
  st.counters["steps"] = static_cast<double>(steps);
}
// One per registered integrator, named BM_PaperRun40s/<name>.
[[maybe_unused]] const bool kPaperRunsRegistered = [] {
  ehs::for_each_type(ehs::IntegratorRegistry{}, [](auto method) {
    using Method = typename decltype(method)::type;
    benchmark::RegisterBenchmark(("BM_PaperRun40s/" + std::string(Method::kName)).c_str(), BM_PaperRun40s<Method>)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3);
  });
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
