#pragma once
/// \file The cylinder's end stops at y = 0 and y = L: a stiff one-sided spring-damper.
///
/// Past an end by δ > 0 the stop pushes back with max(0, k_c δ + c_c δ̇), which never pulls
/// (a piston leaving the stop is not held by its damper). Inside [0, L] it is 0. A reference
/// or a controller that drives the piston into its end so gets the physical answer: the
/// piston stops there (within δ = F/k_c, a few µm), the chamber pressure rises, and the
/// tracking error is what it is; not a position beyond the stroke.

#include <algorithm>
#include <string_view>

#include "ehs/core/parameters.hpp"

namespace ehs {

/// The [end_stops] keys: a force law on the piston switched by its `enabled` flag.
struct EndStopsParameters {
  bool end_stops = false;                ///< [end_stops] enabled
  double contact_stiffness_n_m = 1e8;    ///< k_c [N/m]
  double contact_damping_n_s_m = 2e4;    ///< c_c [N·s/m]

  template <class P, class V>
  static constexpr void describe(V& v, std::string_view section) {
    if (section != "end_stops") return;
    using S = EndStopsParameters;
    constexpr ParameterTags rig{.rig_only = true};
    v.flag("enabled", "A stiff one-sided spring-damper at y = 0 and y = plant.stroke_m.", member_of<P>(&S::end_stops),
           rig);
    v.number("contact_stiffness_n_m", "N/m", "> 0", "Stiffness k_c of the stops.", rig,
             member_of<P>(&S::contact_stiffness_n_m));
    v.number("contact_damping_n_s_m", "N·s/m", ">= 0", "Damping c_c of the stops.", rig,
             member_of<P>(&S::contact_damping_n_s_m));
  }
};

struct EndStops {
  using Parameters = EndStopsParameters;
  double stroke_m = 0.0;          ///< L [m]
  double stiffness_n_m = 0.0;     ///< k_c [N/m]
  double damping_n_s_m = 0.0;     ///< c_c [N·s/m]

  /// The stops' force on the piston at y [m], ẏ [m/s]: > 0 at the lower stop, < 0 at the
  /// upper one, 0 between [N].
  /// On any scalar T with < and > against double (a dual number, for identification).
  template <class T>
  [[nodiscard]] constexpr T force_n(const T& y_m, const T& v_m_s) const noexcept {
    if (y_m < 0.0) {
      const T push = -stiffness_n_m * y_m - damping_n_s_m * v_m_s;
      return push > 0.0 ? push : T(0.0);
    }
    if (y_m > stroke_m) {
      const T push = stiffness_n_m * (y_m - stroke_m) + damping_n_s_m * v_m_s;
      return push > 0.0 ? T(-push) : T(0.0);
    }
    return T(0.0);
  }
};

}  // namespace ehs
