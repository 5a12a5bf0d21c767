// Library integrators beside ehsctl's own on the paper run (a hand-written integrator is kept
// only where it measures faster; docs/performance.md): Boost.Odeint's rosenbrock4 (controlled,
// dense output), SUNDIALS CVODE (BDF, dense direct linear solver) and SUNDIALS ARKODE (ARKStep:
// its default implicit table, SDIRK_5_3_4, or another by name; or an ARK-IMEX split), and, in the
// same harness, ehsctl's ros34pw2, bs3, dopri5 and rk4. bench/integrator_libraries.sh runs them.
//
// The problem is the closed loop of `ehsctl run` on the paper scenario (proposed controller, 40 s):
// AugmentedSystem<Actuator, RobustNnBackstepping, Reference>, state X = [y, ẏ, p_L, ŵ], built as
// ScenarioRunner builds it (plant with the scenario's load, controller on the nominal plant,
// Reference from the scenario's spec). The paper preset has no projection of ŵ (weight_bound = inf,
// checked below), so the library integrators integrate the plain ODE.
//
// Tolerances are ehsctl's: relative rel_tol, absolute rel_tol × each state's scale
// (AugmentedSystem::scales(): y 0.01 m, ẏ 0.01 m/s, p_L 1e5 Pa, ŵ 1 m·√Pa). The library
// integrators measure the error in their own norms (CVODE, ARKODE and rosenbrock4: the weighted RMS
// norm; ehsctl: the max norm). Jacobians are forward differences with ehsctl's increments
// (difference_jacobian.hpp): δ_j = √ε·max(|x_j|, scale_j), and for rosenbrock4's ∂f/∂t
// δ_t = √ε·max(|t|, 1 s).
//
// y is recorded at every output time k·1 ms, k = 0 … 40 000: by dense output (rosenbrock4's
// calc_state, CVODE's CV_NORMAL and ARKODE's ARK_NORMAL interpolate inside the step that passes the
// output time); ehsctl's loops land on each output time.
//
// Usage: ehs_integrator_libraries METHOD [--rtol R] [--repeat N] [--csv PATH] [--time-limit S]
//            [--table ARKODE_TABLE] [--jac fd|internal] [--jac-increment-factor F]
//            [--max-order Q] [--max-err-fails N] [--max-conv-fails N]
//   METHOD: rosenbrock4 | cvode | arkode | arkode-imex | ros34pw2 | bs3 | dopri5 | rk4
//   --time-limit: a library run is stopped after S s of wall time (default 600), and reports how
//   far it got; --jac internal: SUNDIALS' own difference quotients; --jac-increment-factor: our
//   increments times F (an experiment); --max-*: the SUNDIALS options of those names.
//   --csv: t, y, ẏ, p_L, ŵ and the accepted steps so far, at each output time.
// Prints one JSON object: the counts (from one run; they do not vary) and the wall time of each
// of the N runs (default 3) and their best. The counts of ehsctl's own methods are taken in an
// extra, untimed run whose controller counts its evaluations; the timed runs use the plain one.
//
// Two parts, one file. Odeint's rosenbrock4 works on Boost.uBLAS vectors and matrices, and the
// uBLAS of Boost 1.74 (Debian 12) does not compile as C++20 (its unbounded_array calls
// std::allocator::construct, removed in C++20). So the rosenbrock4 driver at the end of this file
// is compiled a second time, as C++17 with EHS_ROSENBROCK4_PART defined (bench/CMakeLists.txt), and
// reaches the loop through a plain function pointer (rosenbrock4_part below); everything else is
// the C++20 part.

#include <cstddef>

/// The interface between the two parts: plain types only, so that it means the same in both.
namespace rosenbrock4_part {

/// dξ/dt = f(ξ, t), through the caller's context.
using Rhs = void (*)(void* context, const double* xi, double* dxi_dt, double t);

struct Problem {
  Rhs rhs;
  void* context;
  std::size_t n;          ///< number of states, at most kMaxStates
  const double* xi0;      ///< ξ(t_out[0])
  double tol;             ///< absolute and relative tolerance on ξ
  double dt0;             ///< the first step
  double increment_factor;  ///< multiplies the Jacobian's increments (1: ehsctl's)
  const double* t_out;    ///< the output times, t_out[0] the start
  std::size_t n_out;      ///< how many
  double* xi_out;         ///< ξ at each output time, n_out × n (written)
  std::size_t* steps_out; ///< accepted steps up to each output time (written)
};

struct Counts {
  std::size_t steps = 0;            ///< accepted steps
  std::size_t attempts = 0;         ///< attempted steps (each differentiates once)
  std::size_t outputs_written = 0;
  double t_end = 0.0;
  int failed = 0;
  char message[200] = {};
};

constexpr std::size_t kMaxStates = 16;

/// Integrates with make_dense_output(tol, tol, rosenbrock4<double>()), J and ∂f/∂t by forward
/// differences (N + 1 evaluations beside f at the step's start), y by calc_state at each t_out.
Counts integrate(const Problem& p);

}  // namespace rosenbrock4_part

#ifndef EHS_ROSENBROCK4_PART  // ============================================== the C++20 part

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "ehs/core/control/robust_nn_backstepping.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/reference/reference.hpp"
#include "ehs/core/sim/closed_loop.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace {

using Controller = ehs::RobustNnBackstepping;
using Sys = ehs::detail::AugmentedSystem<ehs::Actuator, Controller, ehs::Reference>;
using X = Sys::X;
constexpr std::size_t kN = Sys::kN;
constexpr X kScale = Sys::scales();
using Matrix = std::array<std::array<double, kN>, kN>;

// ------------------------------------------------------------------ the problem

/// The paper run's plant, controller and reference, built as ScenarioRunner builds them. Not
/// copyable: `sys` points at the members.
struct PaperLoop {
  ehs::Scenario scenario = ehs::paper_scenario(true);
  ehs::Actuator plant{scenario.plant, scenario.load};
  Controller controller{scenario.config<ehs::RobustNnConfig>(), scenario.nominal()};
  ehs::Reference reference{scenario.reference};
  Sys sys{&plant, &controller, &reference};

  PaperLoop() {
    if (std::isfinite(scenario.config<ehs::RobustNnConfig>().weight_bound)) {
      throw std::logic_error("the paper preset projects ŵ; the library runs here do not apply project()");
    }
  }
  PaperLoop(const PaperLoop&) = delete;
  PaperLoop& operator=(const PaperLoop&) = delete;

  [[nodiscard]] X initial() const { return Sys::initial(plant.initial(scenario.sim.initial_state), controller); }
  [[nodiscard]] const ehs::SimConfig& cfg() const noexcept { return scenario.sim; }
};

/// f(x, t) with a count of its evaluations and a one-entry memory: a solver that asks for f twice
/// at the same (x, t) (rosenbrock4 before its Jacobian, ARKODE's split parts) gets it once.
/// A run that outlives `deadline` (the --time-limit) is stopped: expired() turns true, and the
/// solver is told (an unrecoverable error of f, or an exception for rosenbrock4).
class CountedRhs {
 public:
  using Clock = std::chrono::steady_clock;
  CountedRhs(const Sys& sys, Clock::time_point deadline) : sys_(&sys), deadline_(deadline) {}

  const X& operator()(const X& x, double t) {
    if (!(t == last_t_ && x == last_x_)) {
      ++evaluations_;
      (*sys_)(x, last_f_, t);
      last_x_ = x;
      last_t_ = t;
      if (evaluations_ % 4096 == 0 && Clock::now() > deadline_) expired_ = true;
    }
    return last_f_;
  }
  [[nodiscard]] std::size_t evaluations() const noexcept { return evaluations_; }
  [[nodiscard]] bool expired() const noexcept { return expired_; }

 private:
  const Sys* sys_;
  Clock::time_point deadline_;
  bool expired_ = false;
  std::size_t evaluations_ = 0;
  X last_x_{};
  double last_t_ = std::numeric_limits<double>::quiet_NaN();
  X last_f_{};
};

/// factor·√ε·max(|v|, scale), rounded to what v + δ holds (with factor 1, difference_jacobian.hpp's
/// increment).
double increment(double v, double scale, double factor) noexcept {
  const double root_eps = std::sqrt(std::numeric_limits<double>::epsilon());
  const double v_plus = v + factor * root_eps * std::max(std::abs(v), scale);
  return v_plus - v;
}

/// J = ∂f/∂x at (x, t) by forward differences, fx = f(x, t): N evaluations.
void forward_jacobian(CountedRhs& f, const X& x, const X& fx, double t, double factor, Matrix& jac) {
  for (std::size_t j = 0; j < kN; ++j) {
    X xs = x;
    const double dj = increment(x[j], kScale[j], factor);
    xs[j] = x[j] + dj;
    const X& fs = f(xs, t);
    for (std::size_t i = 0; i < kN; ++i) jac[i][j] = (fs[i] - fx[i]) / dj;
  }
}

bool all_finite(const X& v) noexcept {
  return std::all_of(v.begin(), v.end(), [](double e) { return std::isfinite(e); });
}

/// What one run gives: y at each output time and the counts.
struct RunResult {
  std::string status = "ok";
  double t_end = 0.0;             ///< how far it got [s]
  std::vector<X> x;               ///< X = [y, ẏ, p_L, ŵ] at k·Δ, k = 0 … output_count()
  std::vector<std::size_t> steps_at;  ///< accepted steps up to each of those times
  std::size_t steps = 0;          ///< accepted steps
  std::size_t rejected = 0;       ///< steps rejected by the error test (or, rosenbrock4, attempts − steps)
  std::size_t evaluations = 0;    ///< every evaluation of f, the Jacobian's included
  std::size_t jacobians = 0;      ///< Jacobian evaluations (0: the method has none)
  // SUNDIALS only: what the solver itself reports.
  long solver_rhs = -1;           ///< its count of f evaluations (ARKODE: f_i's, + f_e's for IMEX)
  long newton_iterations = -1;
  long newton_failures = -1;      ///< nonlinear convergence failures
  long lu_setups = -1;            ///< linear-solver setups (factorisations of I − γhJ)
};

/// The command line (the usage text in main's file header).
struct Options {
  std::string method;
  double rel_tol = 1e-7;
  int repeat = 3;
  std::string csv;
  std::string table;               ///< ARKODE's Butcher table by name; empty: ARKStep's default
  bool internal_jacobian = false;  ///< SUNDIALS' own difference quotients instead of ours
  double jac_increment_factor = 1.0;  ///< multiplies the Jacobian's increments (an experiment)
  double time_limit_s = 600.0;     ///< a run is stopped after this much wall time
  // SUNDIALS' options, 0: its default (CVODE: order 5, 7 error-test and 10 convergence failures
  // per step; ARKODE: the table's order, 7 and 10).
  int max_order = 0;
  int max_err_fails = 0;
  int max_conv_fails = 0;
};

// ------------------------------------------------------------------ Boost.Odeint rosenbrock4

/// The loop in scaled variables ξ_i = x_i / scale_i, for rosenbrock4 (the part at the end of this
/// file): Odeint's rosenbrock4_controller takes one absolute tolerance for every component; in ξ,
/// atol = rel_tol is ehsctl's rel_tol × scale_i, and the relative part rel_tol·|ξ_i| is
/// rel_tol·|x_i| / scale_i, as ehsctl's.
void scaled_rhs(void* context, const double* xi, double* dxi_dt, double t) {
  auto& f = *static_cast<CountedRhs*>(context);
  if (f.expired()) throw std::runtime_error("stopped at the time limit");
  X x;
  for (std::size_t i = 0; i < kN; ++i) x[i] = xi[i] * kScale[i];
  const X& d = f(x, t);
  for (std::size_t i = 0; i < kN; ++i) dxi_dt[i] = d[i] / kScale[i];
}

/// The deadline of a run that starts now.
CountedRhs::Clock::time_point deadline(const Options& o) {
  return CountedRhs::Clock::now() + std::chrono::duration_cast<CountedRhs::Clock::duration>(
                                        std::chrono::duration<double>(o.time_limit_s));
}

RunResult run_rosenbrock4(const PaperLoop& loop, const Options& o) {
  const ehs::SimConfig& cfg = loop.cfg();
  CountedRhs f(loop.sys, deadline(o));
  const std::size_t n_times = cfg.output_count() + 1;
  std::vector<double> t_out(n_times), xi_out(n_times * kN);
  std::vector<std::size_t> steps_out(n_times);
  for (std::size_t k = 0; k < n_times; ++k) t_out[k] = cfg.output_time(k);
  const X x0 = loop.initial();
  X xi0;
  for (std::size_t i = 0; i < kN; ++i) xi0[i] = x0[i] / kScale[i];

  const rosenbrock4_part::Problem problem{scaled_rhs,    &f,       kN,         xi0.data(),
                                          o.rel_tol,     cfg.dt_s, o.jac_increment_factor,
                                          t_out.data(),  n_times,  xi_out.data(), steps_out.data()};
  const rosenbrock4_part::Counts c = rosenbrock4_part::integrate(problem);
  RunResult res;
  if (c.failed != 0) res.status = c.message;
  res.t_end = c.t_end;
  res.x.resize(c.outputs_written);
  res.steps_at.assign(steps_out.begin(), steps_out.begin() + static_cast<std::ptrdiff_t>(c.outputs_written));
  for (std::size_t k = 0; k < c.outputs_written; ++k) {
    for (std::size_t i = 0; i < kN; ++i) res.x[k][i] = xi_out[k * kN + i] * kScale[i];
  }
  res.steps = c.steps;
  res.rejected = c.attempts - c.steps;
  res.jacobians = c.attempts;  // rosenbrock4 differentiates at every attempt
  res.evaluations = f.evaluations();
  return res;
}

// ------------------------------------------------------------------ SUNDIALS (CVODE, ARKODE)

/// The user data of the SUNDIALS callbacks.
struct SunProblem {
  CountedRhs f;
  double increment_factor = 1.0;
  bool imex = false;  // ARKODE's split: f_i = ṗ_L's row, f_e = the rest
};

X to_array(N_Vector v) {
  const double* p = N_VGetArrayPointer(v);
  X x;
  std::copy_n(p, kN, x.begin());
  return x;
}
void from_array(const X& x, N_Vector v) { std::copy_n(x.begin(), kN, N_VGetArrayPointer(v)); }

/// The row of ṗ_L, the implicit part of the IMEX split.
constexpr std::size_t kPressureRow = 2;

/// f (CVODE; ARKODE's f_i when not split). A non-finite f is a recoverable error: the solver
/// retries with a smaller step.
int rhs_full(double t, N_Vector y, N_Vector ydot, void* user) {
  auto& p = *static_cast<SunProblem*>(user);
  if (p.f.expired()) return -1;  // unrecoverable: the solver returns
  const X& d = p.f(to_array(y), t);
  from_array(d, ydot);
  return all_finite(d) ? 0 : 1;
}

/// ARKODE's IMEX split: f_i(x) = [0, 0, ṗ_L, 0], f_e(x) = [ẏ, ÿ, 0, dŵ/dt].
int rhs_implicit_part(double t, N_Vector y, N_Vector ydot, void* user) {
  auto& p = *static_cast<SunProblem*>(user);
  if (p.f.expired()) return -1;
  X d = p.f(to_array(y), t);
  for (std::size_t i = 0; i < kN; ++i) {
    if (i != kPressureRow) d[i] = 0.0;
  }
  from_array(d, ydot);
  return all_finite(d) ? 0 : 1;
}
int rhs_explicit_part(double t, N_Vector y, N_Vector ydot, void* user) {
  auto& p = *static_cast<SunProblem*>(user);
  if (p.f.expired()) return -1;
  X d = p.f(to_array(y), t);
  d[kPressureRow] = 0.0;
  from_array(d, ydot);
  return all_finite(d) ? 0 : 1;
}

/// ∂f/∂x (or ∂f_i/∂x) by forward differences with ehsctl's increments, from fy = f(t, y) (or
/// f_i, whose row of ṗ_L is f's) as the solver passes it: N evaluations.
int jacobian_fd(double t, N_Vector y, N_Vector fy, SUNMatrix jac, void* user, N_Vector /*tmp1*/,
                N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
  auto& p = *static_cast<SunProblem*>(user);
  const X x = to_array(y);
  const X fx = to_array(fy);
  Matrix j{};
  forward_jacobian(p.f, x, fx, t, p.increment_factor, j);
  for (std::size_t c = 0; c < kN; ++c) {
    double* col = SUNDenseMatrix_Column(jac, static_cast<sunindextype>(c));  // column-major
    for (std::size_t r = 0; r < kN; ++r) col[r] = (p.imex && r != kPressureRow) ? 0.0 : j[r][c];
  }
  for (std::size_t r = 0; r < kN; ++r) {
    for (std::size_t c = 0; c < kN; ++c) {
      if (!std::isfinite(j[r][c])) return 1;
    }
  }
  return 0;
}

/// The SUNDIALS objects of one run, freed in reverse order.
class SunObjects {
 public:
  explicit SunObjects(const X& x0, double rel_tol) {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
    y_ = N_VNew_Serial(static_cast<sunindextype>(kN), ctx_);
    atol_ = N_VNew_Serial(static_cast<sunindextype>(kN), ctx_);
    a_ = SUNDenseMatrix(static_cast<sunindextype>(kN), static_cast<sunindextype>(kN), ctx_);
    if (y_ == nullptr || atol_ == nullptr || a_ == nullptr) throw std::runtime_error("SUNDIALS allocation failed");
    ls_ = SUNLinSol_Dense(y_, a_, ctx_);
    if (ls_ == nullptr) throw std::runtime_error("SUNLinSol_Dense failed");
    from_array(x0, y_);
    X atol;
    for (std::size_t i = 0; i < kN; ++i) atol[i] = rel_tol * kScale[i];
    from_array(atol, atol_);
  }
  SunObjects(const SunObjects&) = delete;
  SunObjects& operator=(const SunObjects&) = delete;
  ~SunObjects() {
    if (ls_ != nullptr) SUNLinSolFree(ls_);
    if (a_ != nullptr) SUNMatDestroy(a_);
    if (atol_ != nullptr) N_VDestroy(atol_);
    if (y_ != nullptr) N_VDestroy(y_);
    SUNContext_Free(&ctx_);
  }
  [[nodiscard]] SUNContext ctx() const noexcept { return ctx_; }
  [[nodiscard]] N_Vector y() const noexcept { return y_; }
  [[nodiscard]] N_Vector atol() const noexcept { return atol_; }
  [[nodiscard]] SUNMatrix matrix() const noexcept { return a_; }
  [[nodiscard]] SUNLinearSolver solver() const noexcept { return ls_; }

 private:
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  N_Vector atol_ = nullptr;
  SUNMatrix a_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
};

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string(what) + " failed, flag " + std::to_string(flag));
}

constexpr long kMaxStepsPerOutput = 100'000'000;  // no limit in practice (the default is 500)

RunResult run_cvode(const PaperLoop& loop, const Options& o) {
  const ehs::SimConfig& cfg = loop.cfg();
  const double rel_tol = o.rel_tol;
  SunProblem prob{CountedRhs(loop.sys, deadline(o)), o.jac_increment_factor};
  RunResult res;
  const std::size_t n_out = cfg.output_count();
  res.x.reserve(n_out + 1);
  res.steps_at.reserve(n_out + 1);
  const X x0 = loop.initial();
  res.x.push_back(x0);
  res.steps_at.push_back(0);

  SunObjects so(x0, rel_tol);
  void* mem = CVodeCreate(CV_BDF, so.ctx());
  if (mem == nullptr) throw std::runtime_error("CVodeCreate failed");
  std::unique_ptr<void*, void (*)(void**)> guard(&mem, CVodeFree);
  check(CVodeInit(mem, rhs_full, 0.0, so.y()), "CVodeInit");
  check(CVodeSVtolerances(mem, rel_tol, so.atol()), "CVodeSVtolerances");
  check(CVodeSetUserData(mem, &prob), "CVodeSetUserData");
  check(CVodeSetLinearSolver(mem, so.solver(), so.matrix()), "CVodeSetLinearSolver");
  if (!o.internal_jacobian) check(CVodeSetJacFn(mem, jacobian_fd), "CVodeSetJacFn");
  check(CVodeSetMaxNumSteps(mem, kMaxStepsPerOutput), "CVodeSetMaxNumSteps");
  if (o.max_order > 0) check(CVodeSetMaxOrd(mem, o.max_order), "CVodeSetMaxOrd");
  if (o.max_err_fails > 0) check(CVodeSetMaxErrTestFails(mem, o.max_err_fails), "CVodeSetMaxErrTestFails");
  if (o.max_conv_fails > 0) check(CVodeSetMaxConvFails(mem, o.max_conv_fails), "CVodeSetMaxConvFails");

  for (std::size_t k = 1; k <= n_out; ++k) {
    const double t_out = cfg.output_time(k);
    double t_ret = 0.0;
    const int flag = CVode(mem, t_out, so.y(), &t_ret, CV_NORMAL);  // interpolated at t_out
    if (flag < 0) {
      res.status = prob.f.expired() ? "stopped at the time limit"
                                    : "CVode failed, flag " + std::to_string(flag) + " (" + CVodeGetReturnFlagName(flag) + ")";
      break;
    }
    res.x.push_back(to_array(so.y()));
    long n_steps = 0;
    CVodeGetNumSteps(mem, &n_steps);
    res.steps_at.push_back(static_cast<std::size_t>(n_steps));
  }
  long nst = 0, netf = 0, nfe = 0, nje = 0, nni = 0, nncf = 0, nsetups = 0;
  CVodeGetCurrentTime(mem, &res.t_end);
  CVodeGetNumSteps(mem, &nst);
  CVodeGetNumErrTestFails(mem, &netf);
  CVodeGetNumRhsEvals(mem, &nfe);
  CVodeGetNumJacEvals(mem, &nje);
  CVodeGetNumNonlinSolvIters(mem, &nni);
  CVodeGetNumNonlinSolvConvFails(mem, &nncf);
  CVodeGetNumLinSolvSetups(mem, &nsetups);
  res.steps = static_cast<std::size_t>(nst);
  res.rejected = static_cast<std::size_t>(netf);
  res.evaluations = prob.f.evaluations();
  res.jacobians = static_cast<std::size_t>(nje);
  res.solver_rhs = nfe;
  res.newton_iterations = nni;
  res.newton_failures = nncf;
  res.lu_setups = nsetups;
  return res;
}

RunResult run_arkode(const PaperLoop& loop, const Options& o, bool imex) {
  const ehs::SimConfig& cfg = loop.cfg();
  const double rel_tol = o.rel_tol;
  const std::string& table = o.table;
  SunProblem prob{CountedRhs(loop.sys, deadline(o)), o.jac_increment_factor, imex};
  RunResult res;
  const std::size_t n_out = cfg.output_count();
  res.x.reserve(n_out + 1);
  res.steps_at.reserve(n_out + 1);
  const X x0 = loop.initial();
  res.x.push_back(x0);
  res.steps_at.push_back(0);

  SunObjects so(x0, rel_tol);
  void* mem = imex ? ARKStepCreate(rhs_explicit_part, rhs_implicit_part, 0.0, so.y(), so.ctx())
                   : ARKStepCreate(nullptr, rhs_full, 0.0, so.y(), so.ctx());
  if (mem == nullptr) throw std::runtime_error("ARKStepCreate failed");
  std::unique_ptr<void*, void (*)(void**)> guard(&mem, ARKStepFree);
  check(ARKStepSVtolerances(mem, rel_tol, so.atol()), "ARKStepSVtolerances");
  check(ARKStepSetUserData(mem, &prob), "ARKStepSetUserData");
  check(ARKStepSetLinearSolver(mem, so.solver(), so.matrix()), "ARKStepSetLinearSolver");
  if (!o.internal_jacobian) check(ARKStepSetJacFn(mem, jacobian_fd), "ARKStepSetJacFn");
  check(ARKStepSetMaxNumSteps(mem, kMaxStepsPerOutput), "ARKStepSetMaxNumSteps");
  if (o.max_order > 0) check(ARKStepSetOrder(mem, o.max_order), "ARKStepSetOrder");
  if (o.max_err_fails > 0) check(ARKStepSetMaxErrTestFails(mem, o.max_err_fails), "ARKStepSetMaxErrTestFails");
  if (o.max_conv_fails > 0) check(ARKStepSetMaxConvFails(mem, o.max_conv_fails), "ARKStepSetMaxConvFails");
  if (!table.empty()) {
    // IMEX: the implicit table with its explicit partner (ARK324L2SA_DIRK_4_2_3 ↔ ARK324L2SA_ERK_4_2_3).
    std::string erk = "ARKODE_ERK_NONE";
    if (imex) {
      erk = table;
      const auto pos = erk.find("DIRK");
      if (pos == std::string::npos) throw std::invalid_argument("an IMEX table is an ARK pair's DIRK half");
      erk.replace(pos, 4, "ERK");
    }
    check(ARKStepSetTableName(mem, table.c_str(), erk.c_str()), "ARKStepSetTableName");
  }

  for (std::size_t k = 1; k <= n_out; ++k) {
    const double t_out = cfg.output_time(k);
    double t_ret = 0.0;
    const int flag = ARKStepEvolve(mem, t_out, so.y(), &t_ret, ARK_NORMAL);  // interpolated at t_out
    if (flag < 0) {
      res.status = prob.f.expired() ? "stopped at the time limit"
                                    : "ARKStepEvolve failed, flag " + std::to_string(flag) + " (" +
                                          ARKStepGetReturnFlagName(flag) + ")";
      break;
    }
    res.x.push_back(to_array(so.y()));
    long n_steps = 0;
    ARKStepGetNumSteps(mem, &n_steps);
    res.steps_at.push_back(static_cast<std::size_t>(n_steps));
  }
  long nst = 0, netf = 0, nfe = 0, nfi = 0, nje = 0, nni = 0, nncf = 0, nsetups = 0;
  ARKStepGetCurrentTime(mem, &res.t_end);
  ARKStepGetNumSteps(mem, &nst);
  ARKStepGetNumErrTestFails(mem, &netf);
  ARKStepGetNumRhsEvals(mem, &nfe, &nfi);
  ARKStepGetNumJacEvals(mem, &nje);
  ARKStepGetNumNonlinSolvIters(mem, &nni);
  ARKStepGetNumNonlinSolvConvFails(mem, &nncf);
  ARKStepGetNumLinSolvSetups(mem, &nsetups);
  res.steps = static_cast<std::size_t>(nst);
  res.rejected = static_cast<std::size_t>(netf);
  res.evaluations = prob.f.evaluations();
  res.jacobians = static_cast<std::size_t>(nje);
  res.solver_rhs = nfe + nfi;
  res.newton_iterations = nni;
  res.newton_failures = nncf;
  res.lu_setups = nsetups;
  return res;
}

// ------------------------------------------------------------------ ehsctl's own integrators

/// The paper's controller counting its evaluations: every evaluation of f evaluates the law once
/// (AugmentedSystem::compute), the Jacobian's included. Used for the untimed counting run only.
class CountingController : public Controller {
 public:
  CountingController(const Controller& c, std::size_t* count) : Controller(c), count_(count) {}
  void evaluate(const ehs::Measurement& m, const ehs::ReferenceSample& ref, const StateVector& xc,
                StateVector& dxc, ehs::ControlSignals& out) const noexcept {
    ++*count_;
    Controller::evaluate(m, ref, xc, dxc, out);
  }

 private:
  std::size_t* count_;
};

/// ros34pw2 as the loop runs it on the paper's law (closed_loop.hpp: the relay's equivalent
/// control, sliding_system.hpp), counting its Jacobians: Ros34pw2Step differentiates at the
/// first attempt after an accepted step and keeps J through the rejections.
std::size_t g_ros_jacobians = 0;
template <std::size_t N>
class CountingRos34pw2 : public ehs::detail::Ros34pw2SlidingMethod<N> {
  using Base = ehs::detail::Ros34pw2SlidingMethod<N>;

 public:
  void accepted(bool forced) noexcept {
    Base::accepted(forced);
    fresh_ = true;
  }
  template <class S, class C>
  void attempt(const S& sys, const C& controller, const typename Base::X& x, const typename Base::X& k1, double t,
               double h, double t_new, typename Base::X& xn, typename Base::X& k_new, ehs::ControlSignals& sig_new,
               ehs::ReferenceSample& ref_new, typename Base::X& err) noexcept {
    if (fresh_) {
      ++g_ros_jacobians;
      fresh_ = false;
    }
    Base::attempt(sys, controller, x, k1, t, h, t_new, xn, k_new, sig_new, ref_new, err);
  }

 private:
  bool fresh_ = true;
};

enum class Own { ros34pw2, bs3, dopri5, rk4 };

template <class Ctrl, class Observer>
ehs::SimResult simulate_own(Own m, const PaperLoop& loop, const Ctrl& c, const ehs::SimConfig& cfg, Observer&& obs,
                            bool count_jacobians) {
  switch (m) {
    case Own::ros34pw2:
      if (count_jacobians) {
        return ehs::detail::simulate_continuous_embedded<CountingRos34pw2, ehs::detail::SlidingSystem>(
            loop.plant, c, loop.reference, cfg, obs);
      }
      return ehs::simulate_continuous_ros34pw2(loop.plant, c, loop.reference, cfg, obs);
    case Own::bs3:
      return ehs::simulate_continuous_bs3(loop.plant, c, loop.reference, cfg, obs);
    case Own::dopri5:
      return ehs::simulate_continuous_dopri5(loop.plant, c, loop.reference, cfg, obs);
    case Own::rk4:
      break;
  }
  return ehs::simulate_continuous(loop.plant, c, loop.reference, cfg, obs);
}

/// One run of an ehsctl integrator; with `count`, through the counting controller (untimed).
RunResult run_own(Own m, const PaperLoop& loop, double rel_tol, bool count) {
  ehs::SimConfig cfg = loop.cfg();
  cfg.rel_tol = rel_tol;
  RunResult res;
  res.x.reserve(cfg.output_count() + 1);
  res.steps_at.reserve(cfg.output_count() + 1);
  auto observer = [&res](const ehs::Sample& s) {
    if (!s.at_output) return;
    res.x.push_back({s.x.y_m, s.x.v_m_s, s.x.p_L_pa, s.signals.w_hat});
    res.steps_at.push_back(s.step);
  };
  ehs::SimResult r;
  std::size_t evaluations = 0;
  if (count) {
    const CountingController cc(loop.controller, &evaluations);
    g_ros_jacobians = 0;
    r = simulate_own(m, loop, cc, cfg, observer, true);
  } else {
    r = simulate_own(m, loop, loop.controller, cfg, observer, false);
  }
  if (r.status != ehs::SimStatus::ok) res.status = "ehsctl run not ok";
  res.t_end = r.t_end_s;
  res.steps = r.steps;
  res.rejected = r.rejected_steps;
  res.evaluations = evaluations;
  res.jacobians = m == Own::ros34pw2 ? g_ros_jacobians : 0;
  return res;
}

// ------------------------------------------------------------------ the program


[[noreturn]] void usage(const char* msg) {
  std::fprintf(stderr,
               "ehs_integrator_libraries: %s\n"
               "usage: ehs_integrator_libraries METHOD [--rtol R] [--repeat N] [--csv PATH] [--table NAME] "
               "[--jac fd|internal] [--jac-increment-factor F] [--time-limit S] [--max-order Q] [--max-err-fails N] "
               "[--max-conv-fails N]\n"
               "  METHOD: rosenbrock4 | cvode | arkode | arkode-imex | ros34pw2 | bs3 | dopri5 | rk4\n",
               msg);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  if (argc < 2) usage("no method");
  o.method = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage("an option without its value");
      return argv[++i];
    };
    if (a == "--rtol") {
      o.rel_tol = std::stod(value());
    } else if (a == "--repeat") {
      o.repeat = std::stoi(value());
    } else if (a == "--csv") {
      o.csv = value();
    } else if (a == "--table") {
      o.table = value();
    } else if (a == "--jac-increment-factor") {
      o.jac_increment_factor = std::stod(value());
    } else if (a == "--max-order") {
      o.max_order = std::stoi(value());
    } else if (a == "--max-err-fails") {
      o.max_err_fails = std::stoi(value());
    } else if (a == "--max-conv-fails") {
      o.max_conv_fails = std::stoi(value());
    } else if (a == "--time-limit") {
      o.time_limit_s = std::stod(value());
    } else if (a == "--jac") {
      const std::string v = value();
      if (v != "fd" && v != "internal") usage("--jac is fd or internal");
      o.internal_jacobian = v == "internal";
    } else {
      usage("unknown option");
    }
  }
  if (!(o.rel_tol > 0.0) || o.repeat < 1) usage("--rtol > 0 and --repeat >= 1");
  return o;
}

RunResult run_once(const Options& o, const PaperLoop& loop, bool count) {
  const std::string& m = o.method;
  if (m == "rosenbrock4") return run_rosenbrock4(loop, o);
  if (m == "cvode") return run_cvode(loop, o);
  if (m == "arkode") return run_arkode(loop, o, false);
  if (m == "arkode-imex") return run_arkode(loop, o, true);
  if (m == "ros34pw2") return run_own(Own::ros34pw2, loop, o.rel_tol, count);
  if (m == "bs3") return run_own(Own::bs3, loop, o.rel_tol, count);
  if (m == "dopri5") return run_own(Own::dopri5, loop, o.rel_tol, count);
  if (m == "rk4") return run_own(Own::rk4, loop, o.rel_tol, count);
  usage("unknown method");
}

bool is_own(const std::string& m) { return m == "ros34pw2" || m == "bs3" || m == "dopri5" || m == "rk4"; }

/// t and the state at each output time, in timeseries.csv's column names, and the accepted steps
/// up to that time.
void write_csv(const std::string& path, const ehs::SimConfig& cfg, const RunResult& res) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path);
  std::fprintf(f, "t,y,y_dot,p_L,w_hat,steps\n");
  for (std::size_t k = 0; k < res.x.size(); ++k) {
    const X& x = res.x[k];
    std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%zu\n", cfg.output_time(k), x[0], x[1], x[2], x[3],
                 res.steps_at[k]);
  }
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    const PaperLoop loop;
    std::vector<double> wall_ms;
    RunResult res;
    for (int r = 0; r < o.repeat; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      res = run_once(o, loop, false);
      const auto t1 = std::chrono::steady_clock::now();
      wall_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    if (is_own(o.method)) {  // the counts, from one more run with the counting controller
      const RunResult counted = run_once(o, loop, true);
      if (counted.steps != res.steps || counted.x != res.x) throw std::logic_error("the counting run differs");
      res.evaluations = counted.evaluations;
      res.jacobians = counted.jacobians;
    }
    if (!o.csv.empty()) write_csv(o.csv, loop.cfg(), res);

    std::printf("{\"method\": \"%s\", \"table\": \"%s\", \"jacobian\": \"%s\", \"jac_increment_factor\": %g, "
                "\"max_order\": %d, \"max_err_fails\": %d, \"rel_tol\": %.3g, \"status\": \"%s\", \"t_end\": %.9g, "
                "\"outputs\": %zu, \"steps\": %zu, \"rejected\": %zu, \"rhs_evaluations\": %zu, \"jacobians\": %zu, "
                "\"solver_rhs\": %ld, \"newton_iterations\": %ld, \"newton_failures\": %ld, \"lu_setups\": %ld, "
                "\"wall_ms\": [",
                o.method.c_str(), o.table.c_str(), o.internal_jacobian ? "internal" : "fd", o.jac_increment_factor,
                o.max_order, o.max_err_fails, o.rel_tol, res.status.c_str(), res.t_end, res.x.size(), res.steps, res.rejected, res.evaluations, res.jacobians,
                res.solver_rhs, res.newton_iterations, res.newton_failures, res.lu_setups);
    for (std::size_t i = 0; i < wall_ms.size(); ++i) std::printf("%s%.2f", i == 0 ? "" : ", ", wall_ms[i]);
    std::printf("], \"best_ms\": %.2f}\n", *std::min_element(wall_ms.begin(), wall_ms.end()));
    return res.status == "ok" ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ehs_integrator_libraries: %s\n", e.what());
    return 1;
  }
}

#else  // ========================================================== the C++17 part: rosenbrock4

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <utility>

#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4_controller.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4_dense_output.hpp>

namespace rosenbrock4_part {
namespace {

namespace odeint = boost::numeric::odeint;
using Vec = boost::numeric::ublas::vector<double>;
using Mat = boost::numeric::ublas::matrix<double>;

/// Odeint's system: dξ/dt.
struct Deriv {
  const Problem* p;
  void operator()(const Vec& xi, Vec& dxi, double t) const {
    double in[kMaxStates], out[kMaxStates];
    for (std::size_t i = 0; i < p->n; ++i) in[i] = xi[i];
    p->rhs(p->context, in, out, t);
    for (std::size_t i = 0; i < p->n; ++i) dxi[i] = out[i];
  }
};

/// factor·√ε·max(|v|, 1), rounded to what v + δ holds (difference_jacobian.hpp's increment; in ξ
/// the scale is 1, and for t it is 1 s).
double increment(double v, double factor) {
  const double root_eps = std::sqrt(std::numeric_limits<double>::epsilon());
  const double v_plus = v + factor * root_eps * std::max(std::abs(v), 1.0);
  return v_plus - v;
}

/// Odeint's Jacobian: ∂(dξ/dt)/∂ξ and ∂(dξ/dt)/∂t by forward differences. rosenbrock4 calls it
/// right after f at the same (ξ, t), which the caller's memory returns without evaluating again.
struct Jacobi {
  const Problem* p;
  std::size_t* calls;
  void operator()(const Vec& xi, Mat& jac, double t, Vec& dfdt) const {
    ++*calls;
    const std::size_t n = p->n;
    double x[kMaxStates], f0[kMaxStates], fj[kMaxStates];
    for (std::size_t i = 0; i < n; ++i) x[i] = xi[i];
    p->rhs(p->context, x, f0, t);
    for (std::size_t j = 0; j < n; ++j) {
      const double xj = x[j];
      const double dj = increment(xj, p->increment_factor);
      x[j] = xj + dj;
      p->rhs(p->context, x, fj, t);
      x[j] = xj;
      for (std::size_t i = 0; i < n; ++i) jac(i, j) = (fj[i] - f0[i]) / dj;
    }
    const double dt = increment(t, 1.0);
    p->rhs(p->context, x, fj, t + dt);
    for (std::size_t i = 0; i < n; ++i) dfdt[i] = (fj[i] - f0[i]) / dt;
  }
};

}  // namespace

Counts integrate(const Problem& p) {
  Counts c;
  if (p.n > kMaxStates || p.n_out == 0) {
    c.failed = 1;
    std::snprintf(c.message, sizeof c.message, "bad problem");
    return c;
  }
  Vec xi(p.n), out(p.n);
  for (std::size_t i = 0; i < p.n; ++i) xi[i] = p.xi0[i];
  for (std::size_t i = 0; i < p.n; ++i) p.xi_out[i] = xi[i];
  p.steps_out[0] = 0;
  c.outputs_written = 1;

  auto stepper = odeint::make_dense_output(p.tol, p.tol, odeint::rosenbrock4<double>());
  stepper.initialize(xi, p.t_out[0], p.dt0);
  const auto system = std::make_pair(Deriv{&p}, Jacobi{&p, &c.attempts});
  try {
    for (std::size_t k = 1; k < p.n_out; ++k) {
      while (stepper.current_time() < p.t_out[k]) {
        stepper.do_step(system);
        ++c.steps;
      }
      stepper.calc_state(p.t_out[k], out);  // the step's dense output
      if (!std::isfinite(out[0])) {
        c.failed = 1;
        std::snprintf(c.message, sizeof c.message, "non-finite y at t = %g s", p.t_out[k]);
        break;
      }
      for (std::size_t i = 0; i < p.n; ++i) p.xi_out[k * p.n + i] = out[i];
      p.steps_out[k] = c.steps;
      c.outputs_written = k + 1;
    }
  } catch (const std::exception& e) {  // odeint's step_adjustment_error: 500 rejections in a row
    c.failed = 1;
    std::snprintf(c.message, sizeof c.message, "rosenbrock4: %s", e.what());
  }
  c.t_end = stepper.current_time();
  return c;
}

}  // namespace rosenbrock4_part

#endif  // EHS_ROSENBROCK4_PART
