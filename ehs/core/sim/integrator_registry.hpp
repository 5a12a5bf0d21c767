#pragma once
/// \file The integrators continuous mode offers: one line each, in the order the schema and
/// `--integrator` list them. Everything else (the names simulation.integrator takes and their
/// parser, the schema's text, the command line's choices and help, what "auto" picks, the
/// dispatch in run.cpp, summary.json's "integrator") is derived from this list and from each
/// entry's own declarations, beside its step:
///
///   kName, kDescription   the name simulation.integrator takes, and one phrase on what it is
///   kPolicy               StepPolicy: fixed or adaptive steps, dense output
///   kAutoFor              the plants (PlantKind) "auto" runs it on: every kind exactly one entry
///   simulate(plant, controller, reference, cfg, observer)
///                         the loop, as simulate_continuous (fixed_step_loop.hpp) is one
///
/// Adding an integrator: its file (the step and the entry), and one line here.

#include <array>
#include <cstddef>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "ehs/core/sim/explicit_pairs.hpp"
#include "ehs/core/sim/fixed_step_loop.hpp"
#include "ehs/core/sim/integrator.hpp"
#include "ehs/core/sim/rosenbrock_step.hpp"
#include "ehs/core/util/type_list.hpp"

namespace ehs {

using IntegratorRegistry = TypeList<
    Rk4Integrator,  // the reference
    Dopri5Integrator,
    Bs3Integrator,
    Ros34pw2Integrator>;

/// The registered method M as a simulation.integrator value.
template <class M>
[[nodiscard]] constexpr Integrator integrator_of() noexcept {
  constexpr std::size_t i = IndexOf<M, IntegratorRegistry>::value;
  static_assert(i < IntegratorRegistry::size, "not in the integrator registry");
  return Integrator::method_at(i);
}

namespace detail {
template <class... Ms>
constexpr std::array<IntegratorInfo, sizeof...(Ms)> make_integrator_infos(TypeList<Ms...> /*registry*/) noexcept {
  return {IntegratorInfo{Ms::kName, Ms::kDescription, Ms::kPolicy, std::span<const PlantKind>(Ms::kAutoFor)}...};
}

template <class F, class M, class... Ms>
decltype(auto) visit_method(std::size_t i, F& f, TypeList<M, Ms...> /*rest*/) {
  if constexpr (sizeof...(Ms) == 0) {
    return f(std::type_identity<M>{});
  } else {
    if (i == 0) return f(std::type_identity<M>{});
    return visit_method(i - 1, f, TypeList<Ms...>{});
  }
}
}  // namespace detail

/// Every registered method, in registry order.
inline constexpr auto kIntegratorInfos = detail::make_integrator_infos(IntegratorRegistry{});

/// f(std::type_identity<M>{}) for the method `method` names (not automatic: resolve it first,
/// integrator_choice.hpp). Chosen once per run; inside f every call is static.
template <class F>
decltype(auto) visit_integrator(Integrator method, F&& f) {
  if (method.is_automatic() || method.method_index() >= IntegratorRegistry::size) {
    throw std::logic_error("visit_integrator: \"auto\" is resolved before a run");
  }
  return detail::visit_method(method.method_index(), f, IntegratorRegistry{});
}

}  // namespace ehs
