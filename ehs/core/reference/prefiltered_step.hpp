#pragma once
/// \file Steps through a prefilter: the position steps from waypoint to waypoint every dwell_s,
/// and y_d is the step train passed through a critically damped fourth-order filter
/// ω⁴/(s + ω)⁴, so that y_d and its first three derivatives are continuous. By linearity
/// y_d = w₀ + Σᵢ (wᵢ − wᵢ₋₁) S(t − i·dwell), with the filter's step response, x = ω τ:
///   S    = 1 − e^(−x) (1 + x + x²/2 + x³/6)
///   S'   = ω  e^(−x) x³/6
///   S''  = ω² e^(−x) (x²/2 − x³/6)
///   S''' = ω³ e^(−x) (x − x² + x³/6)        (and all zero for τ < 0).

#include <string_view>
#include <vector>

#include "ehs/core/reference/trajectory.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

struct PrefilteredStepParams {
  std::vector<double> waypoints_m{10e-3, 50e-3, 10e-3};  ///< w₀, w₁, … [m], finite; at least 1.
  double dwell_s = 2.0;                        ///< Time between steps; the first is at dwell_s [s], > 0.
  double prefilter_bandwidth_rad_s = 20.0;     ///< ω [rad/s], > 0.

  /// The scenario keys, parameters.hpp.
  template <class V>
  static void describe(V& v) {
    using P = PrefilteredStepParams;
    v.section("reference");
    v.numbers("waypoints_m", "m", "at least 1 finite value",
              "scurve, step: the positions visited in turn, the first held from t = 0.", &P::waypoints_m);
    v.number("dwell_s", "s", ">= 0 (scurve), > 0 (step)", "scurve: hold before each move; step: time between steps.",
             &P::dwell_s);
    v.number("prefilter_bandwidth_rad_s", "rad/s", "> 0", "step: ω of the prefilter ω⁴/(s + ω)⁴.",
             &P::prefilter_bandwidth_rad_s);
  }

  void validate(check::Problems& problems) const;
  void validate() const;
};

class PrefilteredStep {
 public:
  static constexpr std::string_view kName = "step";  ///< reference.type (registry.hpp)
  static constexpr std::string_view kDescription = "steps through waypoints_m every dwell_s, prefiltered";
  using Params = PrefilteredStepParams;

  explicit PrefilteredStep(const PrefilteredStepParams& params);
  [[nodiscard]] ReferenceSample sample(double t_s) const noexcept;
  /// One dwell, the time after the last step [s].
  [[nodiscard]] double cycle_s() const noexcept { return p_.dwell_s; }
  /// Every step of nonzero height: from w_{i−1} to w_i at i·dwell_s (the step itself, before
  /// the prefilter, as a step response is measured).
  [[nodiscard]] std::vector<Move> moves() const;

 private:
  PrefilteredStepParams p_;
};

}  // namespace ehs
