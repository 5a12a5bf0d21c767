#pragma once
/// \file A loop policy for a method that is wasted at the floor step: where no step meets the
/// tolerance (the sliding stretches of the robust terms, z held within ε_z at the velocity
/// reversals), the loop takes forced steps at the floor dt, and a linearisation there is of no
/// use (the chatter of z spans far more than the 1e-6 Pa layer where a Jacobian sees the
/// term's slope). So after the first forced step, the steps are the cheaper Fallback's, as
/// rk4's fixed dt would be: until one meets the tolerance, a rejection asks for a longer
/// step, or kProbe of them have been taken, after which the Primary is tried again. An attempt
/// that the Primary declines (a singular W) is the Fallback's too.

#include <array>
#include <cstddef>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/reference/trajectory.hpp"

namespace ehs::detail {

/// Primary's attempt(...) returns false when it declines the step; Fallback's is void.
/// kProbe = 0: no fallback at the floor, the Fallback only for a declined attempt. That is the
/// policy for a loop whose right-hand side is Lipschitz at the floor (sliding_system.hpp),
/// where the Primary's L-stable step damps the fast poles and an explicit one would chatter.
template <class Primary, class Fallback, int kProbe>
class FloorFallback {
 public:
  static constexpr std::size_t kStates = Primary::kStates;
  using X = std::array<double, kStates>;
  static constexpr double kErrorOrder = Primary::kErrorOrder;
  static constexpr double kPiBeta = Primary::kPiBeta;
  static constexpr bool kDenseOutput = Primary::kDenseOutput;
  /// Forced floor steps taken by the Fallback before the Primary is tried again.
  static constexpr int kFloorProbe = kProbe;

  void start(const X& scale) noexcept {
    primary_.start(scale);
    fallback_.start(scale);
  }

  void accepted(bool forced) noexcept {
    primary_.accepted(forced);
    fallback_.accepted(forced);
    if constexpr (kProbe > 0) {
      if (!in_fallback_) {
        in_fallback_ = forced;
        floor_steps_ = 0;
      } else if (!forced || ++floor_steps_ >= kProbe) {
        in_fallback_ = false;
      }
    }
  }

  /// A rejection asks for a longer step than the floor: the Primary takes it.
  void rejected() noexcept {
    in_fallback_ = false;
    primary_.rejected();
    fallback_.rejected();
  }

  template <class Sys, class Controller>
  void attempt(const Sys& sys, const Controller& controller, const X& x, const X& k1, double t, double h,
               double t_new, X& xn, X& k_new, ControlSignals& sig_new, ReferenceSample& ref_new,
               X& err) noexcept {
    if (!in_fallback_ && primary_.attempt(sys, controller, x, k1, t, h, t_new, xn, k_new, sig_new, ref_new, err)) {
      return;
    }
    fallback_.attempt(sys, controller, x, k1, t, h, t_new, xn, k_new, sig_new, ref_new, err);
  }

  [[nodiscard]] bool in_fallback() const noexcept { return in_fallback_; }
  [[nodiscard]] const Primary& primary() const noexcept { return primary_; }

 private:
  Primary primary_;
  Fallback fallback_;
  bool in_fallback_ = false;
  int floor_steps_ = 0;
};

}  // namespace ehs::detail
