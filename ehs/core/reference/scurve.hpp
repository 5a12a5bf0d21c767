#pragma once
/// \file Smooth point-to-point moves: a jerk-limited ("S-curve", seven-segment) profile through
/// a list of waypoints, holding each for a dwell time (Biagiotti & Melchiorri, "Trajectory
/// Planning for Automatic Machines and Robots", Springer 2008, §3.4).
///
/// The position holds w₀ for dwell_s, moves to w₁, holds it for dwell_s, and so on; it holds
/// the last waypoint to the end. Each move of distance D has a jerk of ±j_max in its four
/// ramps, |ÿ_d| ≤ a_max and |ẏ_d| ≤ v_max:
///   T_j = a_max/j_max and T_a = T_j + v_max/a_max     if v_max j_max ≥ a_max²,
///   T_j = √(v_max/j_max) and T_a = 2 T_j              otherwise,
///   cruise T_v = (D − v_max T_a)/v_max                 when D ≥ v_max T_a,
/// and when the move is too short to reach v_max, the peak speed v' < v_max with v' T_a(v') = D
/// (a quadratic in v' when v' ≥ a_max²/j_max, else v' = (D √j_max / 2)^(2/3)) and T_v = 0.
/// The jerk is then piecewise constant, +j, 0, −j, 0, −j, 0, +j, and y_d, ẏ_d, ÿ_d are its
/// exact integrals: ÿ_d is continuous and y_d⁽³⁾ is the jerk.

#include <array>
#include <vector>

#include "ehs/core/reference/trajectory.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

struct SCurveParams {
  std::vector<double> waypoints_m{10e-3, 50e-3, 10e-3};  ///< w₀, w₁, … [m], finite; at least 1.
  double dwell_s = 2.0;                 ///< Hold before each move [s], ≥ 0.
  double max_velocity_m_s = 0.01;       ///< v_max [m/s], > 0.
  double max_acceleration_m_s2 = 0.05;  ///< a_max [m/s²], > 0.
  double max_jerk_m_s3 = 0.5;           ///< j_max [m/s³], > 0.

  /// The scenario keys, parameters.hpp.
  template <class V>
  static void describe(V& v) {
    using P = SCurveParams;
    v.section("reference");
    v.numbers("waypoints_m", "m", "at least 1 finite value",
              "scurve, step: the positions visited in turn, the first held from t = 0.", &P::waypoints_m);
    v.number("dwell_s", "s", ">= 0 (scurve), > 0 (step)", "scurve: hold before each move; step: time between steps.",
             &P::dwell_s);
    v.number("max_velocity_m_s", "m/s", "> 0", "scurve: v_max.", &P::max_velocity_m_s);
    v.number("max_acceleration_m_s2", "m/s²", "> 0", "scurve: a_max.", &P::max_acceleration_m_s2);
    v.number("max_jerk_m_s3", "m/s³", "> 0", "scurve: j_max.", &P::max_jerk_m_s3);
  }

  void validate(check::Problems& problems) const;
  void validate() const;
};

class SCurve {
 public:
  static constexpr std::string_view kName = "scurve";  ///< reference.type (registry.hpp)
  static constexpr std::string_view kDescription = "jerk-limited moves through waypoints_m";
  using Params = SCurveParams;

  explicit SCurve(const SCurveParams& params);
  [[nodiscard]] ReferenceSample sample(double t_s) const noexcept;
  /// The last move and the dwell before it [s].
  [[nodiscard]] double cycle_s() const noexcept;
  /// Duration of each move [s].
  [[nodiscard]] std::vector<double> move_durations_s() const;
  /// Every move of nonzero distance, in time order.
  [[nodiscard]] std::vector<ehs::Move> moves() const;

 private:
  struct Move {
    double t0_s = 0.0;       // start
    double y0_m = 0.0;       // start position
    double direction = 1.0;  // sign of the move
    std::array<double, 8> t_s{};   // segment boundaries, relative to t0
    std::array<double, 7> jerk{};  // per segment, for a positive move
    std::array<double, 8> p{}, v{}, a{};  // state at each boundary, for a positive move
    double distance_m = 0.0;
  };
  SCurveParams p_;
  std::vector<Move> moves_;
};

}  // namespace ehs
