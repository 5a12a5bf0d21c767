#pragma once
/// \file What a fit may find of a log's instruments rather than of the plant: the delay with
/// which the logged input reaches the valve, and each sensor's offset. They are estimated as
/// `log.*` keys beside the plant's (fit_parameters.hpp), reported with their intervals, and
/// applied when the identified plant is compared with a log (the fit, `--validate`); they are not
/// the plant's, so identified.toml names them in a comment, not as scenario keys.

#include <array>
#include <cstddef>
#include <string_view>

namespace ehs::fit {

/// The log's effects, each 0 unless estimated.
///  - input_delay_s: the valve gets at t the input the log holds for t − input_delay_s (a drive's
///    transport delay, a controller's computation, a log stamped when the command was computed);
///  - the offsets: the log holds the plant's value plus the offset (a sensor's zero).
struct LogEffects {
  double input_delay_s = 0.0;
  double y_offset_m = 0.0;
  double p_L_offset_pa = 0.0;
  double p_A_offset_pa = 0.0;
  double p_B_offset_pa = 0.0;
  double x_v_offset_m = 0.0;
  [[nodiscard]] bool any() const noexcept {
    return input_delay_s != 0.0 || y_offset_m != 0.0 || p_L_offset_pa != 0.0 || p_A_offset_pa != 0.0 ||
           p_B_offset_pa != 0.0 || x_v_offset_m != 0.0;
  }
};

/// One estimable effect: its key, unit and symbol, the channel it shifts ("" for the delay) and
/// its member.
struct LogQuantityInfo {
  std::string_view key;
  std::string_view unit;
  std::string_view symbol;
  std::string_view channel;
  double LogEffects::*member;
};

inline constexpr std::array<LogQuantityInfo, 6> kLogQuantities{{
    {"log.input_delay_s", "s", "τ_d", "", &LogEffects::input_delay_s},
    {"log.y_offset_m", "m", "o_y", "y", &LogEffects::y_offset_m},
    {"log.p_L_offset_pa", "Pa", "o_pL", "p_L", &LogEffects::p_L_offset_pa},
    {"log.p_A_offset_pa", "Pa", "o_pA", "p_A", &LogEffects::p_A_offset_pa},
    {"log.p_B_offset_pa", "Pa", "o_pB", "p_B", &LogEffects::p_B_offset_pa},
    {"log.x_v_offset_m", "m", "o_xv", "x_v", &LogEffects::x_v_offset_m},
}};
inline constexpr std::size_t kInputDelay = 0;  ///< the delay's index in kLogQuantities

/// The most whole samples of delay the fit searches (and the least: one sample ahead, so that a
/// log without a delay puts its estimate inside the search, not on its bound).
inline constexpr int kMaxDelaySamples = 20;
inline constexpr int kMinDelaySamples = -1;

}  // namespace ehs::fit
