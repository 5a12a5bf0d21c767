#pragma once
/// \file The name, unit and error scale of one state of a plant or a controller.

#include <string_view>

namespace ehs {

/// One continuous state, as the loops, the recorder and the C API see it.
struct StateInfo {
  std::string_view name;  ///< As a column or a log names it ("y", "p_L", "w_hat").
  std::string_view unit;  ///< SI unit ("m", "Pa", "m·√Pa").
  /// The state's typical size in its unit: the error-controlled integrators hold its local
  /// error to rel_tol times this (plus rel_tol times its magnitude), and the Rosenbrock
  /// step's difference increments start from it.
  double scale = 1.0;
};

}  // namespace ehs
