#pragma once
/// \file The plant's components, one registry per slot: the spool (how x_v follows the
/// command), the cylinder (which pressures carry the piston's force) and the friction (a
/// stateless force on the piston). Each component is one
/// type with its own states (kStates: name, unit, error scale), its timeseries columns
/// (kColumns), its rates on a scalar T and its constructor from the plant's parameters; the rig
/// plant (rig_actuator.hpp) composes one of each. The scenario's valve.dynamics, plant.model
/// and friction.model name them (kName), in registry order; the first entry is the paper's.
///
/// A new component (a double-rod cylinder, a rotary actuator, a third-order valve) is its
/// header and its line here; its parameters are declared with the plant's
/// (ActuatorParams::describe).

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

#include "ehs/core/model/friction.hpp"
#include "ehs/core/model/lumped_cylinder.hpp"
#include "ehs/core/model/two_chamber.hpp"
#include "ehs/core/model/valve_dynamics.hpp"
#include "ehs/core/util/registry_index.hpp"
#include "ehs/core/util/type_list.hpp"

namespace ehs {

/// [valve] dynamics: valve_dynamics.hpp.
using SpoolRegistry = TypeList<DirectSpool<>, FirstOrderSpool<>, SecondOrderSpool<>>;
/// [plant] model: lumped_cylinder.hpp, two_chamber.hpp.
using CylinderRegistry = TypeList<LumpedCylinder<>, TwoChamberCylinder<>>;
/// [friction] model: friction.hpp.
using FrictionRegistry = TypeList<NoFriction<>, StribeckFriction<>>;

/// The most states a component of each slot has: the rig plant's state reserves that many.
template <class Registry>
struct MostStates;
template <class... Cs>
struct MostStates<TypeList<Cs...>> {
  static constexpr std::size_t value = std::max({Cs::kStates.size()...});
};

/// One component of a slot's registry, by name.
template <class Registry>
struct ComponentInfo {
  std::string_view name;
  std::string_view description;
  std::size_t num_states = 0;
  ComponentColumns columns = ComponentColumns::none;
};

namespace detail {
template <class Registry, class... Cs>
constexpr std::array<ComponentInfo<Registry>, sizeof...(Cs)> component_infos(TypeList<Cs...> /*registry*/) noexcept {
  return {ComponentInfo<Registry>{Cs::kName, Cs::kDescription, Cs::kStates.size(), Cs::kColumns}...};
}
template <class Registry, class... Cs>
constexpr std::array<std::string_view, sizeof...(Cs)> component_names(TypeList<Cs...> /*registry*/) noexcept {
  return {Cs::kName...};
}
/// "<what> '<name>' is not known; expected one of: a, b" (std::invalid_argument).
[[noreturn]] void throw_unknown_component(std::string_view what, std::string_view name,
                                          std::string_view names_joined);
}  // namespace detail

/// A component of `Registry`, by its place there; the default is the first (the paper's).
template <class Registry>
class ComponentType : public RegistryIndex<ComponentType<Registry>, Registry> {
 public:
  static constexpr std::array<ComponentInfo<Registry>, Registry::size> kInfos =
      detail::component_infos<Registry>(Registry{});
  /// Every name, in registry order (the scenario's choices).
  static constexpr std::array<std::string_view, Registry::size> kNames = detail::component_names<Registry>(Registry{});

  [[nodiscard]] constexpr const ComponentInfo<Registry>& info() const noexcept { return kInfos[this->index()]; }
  [[nodiscard]] constexpr std::string_view name() const noexcept { return info().name; }

  /// The component named `name`; `what` names the slot in the error ("valve dynamics").
  [[nodiscard]] static ComponentType parse(std::string_view what, std::string_view name) {
    for (const ComponentType t : ComponentType::all()) {
      if (t.name() == name) return t;
    }
    std::string joined;
    for (const std::string_view n : kNames) joined += (joined.empty() ? "" : ", ") + std::string(n);
    detail::throw_unknown_component(what, name, joined);
  }
};

/// [valve] dynamics.
using ValveDynamics = ComponentType<SpoolRegistry>;
/// [plant] model.
using CylinderModel = ComponentType<CylinderRegistry>;
/// [friction] model.
using FrictionModel = ComponentType<FrictionRegistry>;

[[nodiscard]] constexpr std::string_view to_string(ValveDynamics d) noexcept { return d.name(); }
[[nodiscard]] constexpr std::string_view to_string(CylinderModel m) noexcept { return m.name(); }
[[nodiscard]] constexpr std::string_view to_string(FrictionModel m) noexcept { return m.name(); }
/// Inverses of to_string(); throw std::invalid_argument listing the valid names.
[[nodiscard]] inline ValveDynamics parse_valve_dynamics(std::string_view name) {
  return ValveDynamics::parse("valve dynamics", name);
}
[[nodiscard]] inline CylinderModel parse_cylinder_model(std::string_view name) {
  return CylinderModel::parse("plant model", name);
}
[[nodiscard]] inline FrictionModel parse_friction_model(std::string_view name) {
  return FrictionModel::parse("friction model", name);
}

/// f(the component `v` holds), dispatched by a chain of index tests that the compiler inlines
/// (std::visit calls through a table, which on the plant's per-step path cost 2 % of a rig
/// run's instructions).
template <class F, class... Cs>
[[nodiscard]] decltype(auto) visit_component(const std::variant<Cs...>& v, F&& f) noexcept {
  using R = decltype(f(std::get<0>(v)));
  return [&]<std::size_t... I>(std::index_sequence<I...>) -> R {
    if constexpr (std::is_void_v<R>) {
      ((v.index() == I ? (f(*std::get_if<I>(&v)), true) : false) || ...);
    } else {
      R out{};
      ((v.index() == I ? (out = f(*std::get_if<I>(&v)), true) : false) || ...);
      return out;
    }
  }(std::index_sequence_for<Cs...>{});
}

/// The component `type` names, built from the plant's parameters, as the slot's variant.
template <class Registry, class Params>
[[nodiscard]] RebindTypes<std::variant, Registry> make_component(ComponentType<Registry> type, const Params& plant) {
  using V = RebindTypes<std::variant, Registry>;
  constexpr auto makers = []<std::size_t... I>(std::index_sequence<I...>) {
    return std::array<V (*)(const Params&), sizeof...(I)>{
        +[](const Params& p) { return V(std::in_place_index<I>, p); }...};
  }(std::make_index_sequence<Registry::size>{});
  return makers[type.index()](plant);
}

}  // namespace ehs
