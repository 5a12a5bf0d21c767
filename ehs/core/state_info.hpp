#pragma once
/// \file The name, unit and error scale of one state of a plant or a controller.

#include <array>
#include <cstddef>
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
  /// 0 at every equilibrium, and not a free unknown of one: a chamber's void, which the oil
  /// refills whenever the chamber is at rest (two_chamber.hpp). Equilibria hold it at 0.
  bool zero_at_rest = false;
};

/// Which places of a plant's state vector hold its states, in order (no allocation: the C API
/// asks it in noexcept functions).
class UsedStates {
 public:
  static constexpr std::size_t kCapacity = 8;
  constexpr void push_back(std::size_t i) noexcept { index_[count_++] = i; }
  [[nodiscard]] constexpr std::size_t size() const noexcept { return count_; }
  [[nodiscard]] constexpr std::size_t operator[](std::size_t k) const noexcept { return index_[k]; }
  [[nodiscard]] constexpr const std::size_t* begin() const noexcept { return index_.data(); }
  [[nodiscard]] constexpr const std::size_t* end() const noexcept { return index_.data() + count_; }

 private:
  std::array<std::size_t, kCapacity> index_{};
  std::size_t count_ = 0;
};

}  // namespace ehs
