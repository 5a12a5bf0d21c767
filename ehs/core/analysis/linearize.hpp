#pragma once
/// \file Linearisation of the plant (eqs. 1-2, or the rig's plant) and of the closed loop
/// (plant + the controller's own states, e.g. ŵ of eq. 27) about an operating point, by
/// numerical differences of the same right-hand sides the loops integrate.
///
/// The method (difference_jacobian): for each column j, central differences
///   D_j(h) = (f(x + h e_j) − f(x − h e_j)) / (2h),
/// with the step h = 10^{−k}·max(|x_j|, s_j) for k = 3, 4, ..., 20 (s_j the state's error
/// scale, StateInfo), each refined by one Richardson step R = (4 D(h/2) − D(h))/3 (error
/// O(h⁴)) and judged by the step-halving disagreement |D(h/2) − D(h)|/3, in the scaled max
/// norm (row i divided by s_i, column j multiplied by s_j). The level whose disagreement is
/// smallest relative to the column is kept. The descent to small steps matters: the boundary
/// layers of eqs. (18) and (25) are ~2e-5 m/s and 1e-6 Pa wide, and a step wider than a layer
/// sees the relay saturated (docs/performance.md) and disagrees with its half.
///
/// Not linearisable pieces, and what is differentiated instead:
/// - the relay of eq. (25), ρ_z² z/(ρ_z|z| + ε_z): its smooth boundary-layer form, slope
///   ρ_z²/ε_z = 1e6 /Pa at z = 0 (a pole far beyond −1e6 /s);
/// - the robust part of eq. (18): its smooth form in |r|_ξ, slope k_r + ρ_r²/ε_r at r = 0;
/// - sgn(v) in θ_z0 (docs/design.md §2), sgn(x_v) in the valve law and |z| in eq. (27): at
///   their kink the central difference gives the mean of the two one-sided slopes;
/// - sat(u), eq. (8): slope 1 inside the limits, 0 beyond them (the spool column is then 0).
/// All plain std::vector: ehs/core does no linear algebra beyond this (eigenvalues and the
/// Bode are ehs::freq's, on Eigen).

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "ehs/core/control/controller_type.hpp"
#include "ehs/core/model/plant.hpp"
#include "ehs/core/reference/trajectory.hpp"
#include "ehs/core/state_info.hpp"

namespace ehs {

/// The step a column of a difference Jacobian was taken with.
struct DifferenceStep {
  double step = 0.0;            ///< h in the variable's own unit
  double error_estimate = 0.0;  ///< |D(h/2) − D(h)|/3 over the column, relative to it (scaled max norm)
};

/// A Jacobian J (rows × cols, row-major) and each column's step.
struct DifferenceJacobian {
  std::size_t rows = 0, cols = 0;
  std::vector<double> j;
  std::vector<DifferenceStep> columns;
  [[nodiscard]] double operator()(std::size_t i, std::size_t k) const noexcept { return j[i * cols + k]; }
};

/// The function differentiated: writes f(x) (size `rows`) for x.
using VectorFunction = std::function<void(const std::vector<double>& x, std::vector<double>& fx)>;

/// ∂f/∂x at x by the method of the file comment. `x_scales` (one per variable) and
/// `f_scales` (one per output row) set the step floor and the norm; all > 0.
[[nodiscard]] DifferenceJacobian difference_jacobian(const VectorFunction& f, const std::vector<double>& x,
                                                     const std::vector<double>& x_scales,
                                                     const std::vector<double>& f_scales, std::size_t rows);

/// A named signal of a linear model.
struct SignalInfo {
  std::string name;
  std::string unit;
  double scale = 1.0;  ///< Its typical size (the error scale), for steps and norms.
};

/// ẋ = A x + B u, y = C x + D u about the operating point (deviations), row-major. A
/// closed-loop model's inputs are y_d and its derivatives: input j enters as the j-th
/// derivative of one signal, so its frequency response is Σ_j (jω)^{order_j} G_j(jω).
struct LinearModel {
  std::vector<SignalInfo> states, inputs, outputs;
  std::vector<int> input_derivative_order;  ///< Per input: 0 for the signal itself, k for its k-th derivative.
  std::vector<double> a, b, c, d;
  std::vector<DifferenceStep> a_steps, b_steps;  ///< How each column of A and B was taken.
  [[nodiscard]] std::size_t n() const noexcept { return states.size(); }
  [[nodiscard]] std::size_t m() const noexcept { return inputs.size(); }
  [[nodiscard]] std::size_t p() const noexcept { return outputs.size(); }
  [[nodiscard]] double A(std::size_t i, std::size_t k) const noexcept { return a[i * n() + k]; }
  [[nodiscard]] double B(std::size_t i, std::size_t k) const noexcept { return b[i * m() + k]; }
};

/// Where to linearise: the closed loop's augmented state X = [x_p, x_c] (sim/augmented_system.hpp),
/// the reference sample and the time there.
struct OperatingPoint {
  double t_s = 0.0;
  std::vector<double> x;        ///< X: the plant's states, then the controller's
  ReferenceSample ref{};
  double u_m = 0.0;             ///< The controller's u at the point (before sat)
  std::vector<double> rates;    ///< Ẋ at the point (0 at an equilibrium)
  bool equilibrium = false;
  std::string held;             ///< What was held to find it (equilibrium_point), or how it was reached
};

/// Both models at one point.
struct Linearization {
  OperatingPoint point;
  /// The plant: x_p, input the commanded spool u [m], output y [m]. States an option of the
  /// rig does not use (their rates are identically 0) are left out.
  LinearModel plant;
  /// The closed loop: X, inputs y_d, ẏ_d, ÿ_d, y_d⁽³⁾ (the reference sample), output y.
  LinearModel closed_loop;
  /// The same closed loop with y_d alone as its input, the realisation
  /// B = Σ_k A^k B_k, D = Σ_{k≥1} C A^{k−1} B_k of Σ_k s^k C(sI − A)⁻¹ B_k (exact when
  /// C A^i B_k = 0 for i ≤ k − 2, which proper_realisation_exact says), for ss(A,B,C,D).
  LinearModel closed_loop_yd;
  /// The loop broken at the spool command (the plant's input): states X, input u_in (the
  /// spool the plant gets, a deviation from the point's u), output the law's u; the loop
  /// transfer L(s) = −C (sI − A)⁻¹ B (negative feedback: the loop closes with u_in = u), and
  /// closing it gives the closed loop's A, A + B C.
  LinearModel loop_u;
  bool proper_realisation_exact = true;
  std::vector<std::string> notes;  ///< How non-smooth pieces were treated at this point.
};

/// The closed loop's rates Ẋ = f(X, t) for the reference sample `ref`, exactly as
/// AugmentedSystem::compute (sim/augmented_system.hpp) forms them; `u_m` gets u.
void closed_loop_rates(const AnyPlant& plant, const AnyController& controller, const std::vector<double>& x,
                       const ReferenceSample& ref, double t_s, std::vector<double>& dxdt, double& u_m);

/// The closed loop's state names, units and scales: the plant's (rig: p_A is p_L without two
/// chambers), then the controller's.
[[nodiscard]] std::vector<SignalInfo> closed_loop_states(const AnyPlant& plant, const AnyController& controller);

/// An equilibrium with the piston held at y = Y, v = 0 and the reference at rest
/// (y_d constant, its derivatives 0), the load at t_s: Newton on every other state of the
/// plant and the controller, and on y_d, so that Ẋ = 0 (the pressures balance the load in
/// eq. 1, the spool the leakage in eq. 2). Directions with no effect at the point (ŵ at z = 0;
/// a rig state an option does not use) are held at their initial value. Throws
/// std::invalid_argument when Newton does not converge (naming the residual). `start`, when
/// given, is where Newton starts (a state of the closed loop near the point, y_d its last
/// entry past the states: e.g. where a simulation holding y_d settled) instead of the static
/// balance of eq. (1) and the controller's initial states.
[[nodiscard]] OperatingPoint equilibrium_point(const AnyPlant& plant, const AnyController& controller, double y_m,
                                               double t_s = 0.0, const std::vector<double>* start = nullptr);

/// The plant's and the closed loop's models at `point`.
[[nodiscard]] Linearization linearize_at(const AnyPlant& plant, const AnyController& controller,
                                         const OperatingPoint& point);

}  // namespace ehs
