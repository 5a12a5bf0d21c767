#pragma once
/// \file The closed loop of a relay law (eq. (25)) with its relay integrated by its equivalent
/// control, for the fast path (ros34pw2, closed_loop.hpp).
///
/// The difficulty. Eq. (25)'s relay −ρ_z² z/(ρ_z|z| + ε_z) has a boundary layer of
/// ε_z/ρ_z = 1e-6 Pa. Where the loop slides (z held at 0 while the position loop of (18) asks
/// for more than the pressure loop's linear term gives), the exact solution sits inside that
/// layer, the relay taking whatever value in (−ρ_z, ρ_z) keeps ż = 0, on a pole near
/// −ρ_z²/ε_z times the valve's gain (≈ −1e13 /s). No step sees that layer: explicit steps
/// chatter across it at their stability limit, and a linearly-implicit step's stages, with a
/// Jacobian taken outside it (where the relay is flat), jump across it (the paper run spent
/// 140 026 of ros34pw2's 180 788 steps at the floor there, docs/performance.md).
///
/// What this system does instead (Utkin's equivalent control; Filippov's solution of the
/// relay's limit ε_z → 0). At every evaluation, with the law's signals at the state:
///   1. the plant's acceleration ÿ (independent of u) gives ṗ_Ld (the law's
///      evaluate_with_relay), and ṗ_L is affine in sat(u) on each side of u = 0 (eq. 2,
///      Actuator::spool_affine_rates), so the u_eq with ṗ_L(u_eq) = ṗ_Ld, i.e. ż = 0, is one
///      division;
///   2. φ = the relay value for which (25) without its linear term −k_z z gives u_eq (±∞
///      where no spool within its travel can), clamped to what the relay can give at this z:
///      all of [−ρ_z, ρ_z] on the surface, only its saturated value −ρ_z sgn z once |z| is
///      past the law's band (ρ_z/(2 k_z), where the relay stops dominating the linear term),
///      and a window narrowing linearly in between, so that u is continuous in z;
///   3. u = (25) with φ in place of the relay term.
/// On the surface, where |φ| < ρ_z, the relay holds z: ż = −k_z z ∂ṗ_L/∂v, the law's linear
/// term keeps z at 0 to round-off (the exact solution: within 1e-6 Pa). Where it cannot, φ is
/// ±ρ_z and the loop leaves the surface as the exact one does; away from it, φ is the relay's
/// own saturated value, as for |z| ≫ ε_z/ρ_z it is to ε_z/(ρ_z|z|). The right-hand side is
/// Lipschitz, its fast poles are the loop's own (the pressure loop, ≈ 2e4 /s, and (18)'s
/// layer in r, ≈ 1e6 /s), and an L-stable step takes them.
///
/// The price is inside the band: there the exact loop reaches z = 0 with the relay's whole
/// authority, and this one partly by the linear term. Against rk4 at dt = 1e-6 on the paper
/// run it moves y by 0.014 µm, and it averages the fine solution's chattering spool to 0.1 %
/// (docs/performance.md, "The sliding stretches"). The law evaluates (25) with the relay value
/// this system chooses from its z, ṗ_Ld, θ_z0 and δ̂; the plant declares that u enters only
/// p_L's rate (Actuator::kSpoolDrivesLoadPressureOnly).

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <utility>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/reference/trajectory.hpp"
#include "ehs/core/sim/augmented_system.hpp"

namespace ehs {

/// A law with eq. (25)'s relay structure (robust_nn_backstepping.hpp documents the calls:
/// relay_bound, surface_band_pa, and evaluate_with_relay with its RelayPoint).
template <class C>
concept RelayLaw = ContinuousController<C> &&
                   requires(const C& c) {
                     { c.relay_bound() } noexcept -> std::same_as<double>;
                     { c.surface_band_pa() } noexcept -> std::same_as<double>;
                     typename C::RelayPoint;
                   };

/// A plant whose spool drives p_L's rate alone (Actuator::kSpoolDrivesLoadPressureOnly).
template <class P>
concept SpoolDrivesLoadPressure = requires { requires P::kSpoolDrivesLoadPressureOnly; };

namespace detail {

template <class Plant, class Controller, class Traj>
struct SlidingSystem : AugmentedSystem<Plant, Controller, Traj> {
  using Base = AugmentedSystem<Plant, Controller, Traj>;
  using typename Base::X;
  using Base::kN;
  using Base::kPlantStates;
  static_assert(kPlantStates == 3, "the paper's plant: y, ẏ, p_L");

  [[gnu::flatten]] void eval(const X& x, X& dxdt, double t, ControlSignals& sig, ReferenceSample& ref) const noexcept {
    ref = this->reference->sample(t);
    compute(x, dxdt, t, ref, sig);
  }
  [[gnu::flatten]] void eval_with(const X& x, X& dxdt, double t, const ReferenceSample& ref,
                                  ControlSignals& sig) const noexcept {
    compute(x, dxdt, t, ref, sig);
  }
  void operator()(const X& x, X& dxdt, double t) const noexcept {
    ControlSignals sig;
    const ReferenceSample ref = this->reference->sample(t);
    compute(x, dxdt, t, ref, sig);
  }

 private:
  void compute(const X& x, X& dxdt, double t, const ReferenceSample& ref, ControlSignals& sig) const noexcept {
    const Plant& pl = *this->plant;
    const Controller& law = *this->controller;
    const typename Plant::StateVector xp{x[0], x[1], x[2]};
    const auto xc = Base::template slice<kPlantStates>(x, std::make_index_sequence<Controller::kNumStates>{});
    typename Controller::StateVector dxc{};
    // ṗ_L = f0 + gain·sat(u), eq. (2) as Actuator::spool_affine_rates splits it.
    typename Plant::StateVector dxp;
    double gain_pos = 0.0, gain_neg = 0.0;
    pl.spool_affine_rates(t, xp, dxp, gain_pos, gain_neg);
    const auto& spool = pl.params().spool;
    const double bound = law.relay_bound();
    const double band = law.surface_band_pa();
    const auto relay = [&](const typename Controller::RelayPoint& q) noexcept {
      // 1. u_eq with ṗ_L = ṗ_Ld (the gain of the side u opens); 2. its relay value (±∞ where
      //    no spool within its travel gives it) ...
      const double need = q.p_Ld_rate_pa_s - dxp[2];
      const double gain = need >= 0.0 ? gain_pos : gain_neg;
      double phi = need >= 0.0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
      if (gain > 0.0) {
        const double u_eq = need / gain;
        if (u_eq >= spool.lower_m && u_eq <= spool.upper_m) {
          phi = u_eq * (u_eq < 0.0 ? q.theta_neg : q.theta_pos) - q.delta_hat;
        }
      }
      // ... within what the relay can give at this z: all of [−ρ_z, ρ_z] on the surface, only
      // its saturated value −ρ_z sgn z once |z| ≥ the band, a window narrowing linearly between.
      const double closing = std::min(1.0, std::abs(q.z_pa) / band);
      const double lo = q.z_pa < 0.0 ? bound * (2.0 * closing - 1.0) : -bound;
      const double hi = q.z_pa > 0.0 ? bound * (1.0 - 2.0 * closing) : bound;
      return std::clamp(phi, lo, hi);
    };
    law.evaluate_with_relay(pl.measure(xp), ref, xc, dxc, sig, dxp[1], relay);  // 3.
    if (sig.measurement_ok) {
      const double x_v = pl.sat(sig.u_m);
      dxp[2] += (x_v < 0.0 ? gain_neg : gain_pos) * x_v;
    } else {
      pl.derivatives(t, xp, sig.u_m, dxp);  // the law's held u (loop_checks.hpp stops the run)
    }
    Base::template put<0>(dxdt, dxp, std::make_index_sequence<kPlantStates>{});
    Base::template put<kPlantStates>(dxdt, dxc, std::make_index_sequence<Controller::kNumStates>{});
  }
};

}  // namespace detail
}  // namespace ehs
