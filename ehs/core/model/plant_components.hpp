#pragma once
/// \file The plant's components, one registry per slot: the spool (how x_v follows the
/// command), the cylinder (which pressures carry the piston's force) and the friction (a
/// stateless force on the piston). Each component is one
/// type with its own states (kStates: name, unit, error scale), its timeseries columns
/// (kColumns), its rates on a scalar T and its constructor from the plant's parameters; the rig
/// plant (rig_actuator.hpp) composes one of each. The scenario's valve.dynamics, plant.model
/// and friction.model name them (kName), in registry order; the first entry is the paper's.
///
/// A component's parameters are its own: a `Parameters` struct in its header, with the fields,
/// their describe() (key, unit, bound, doc, tags) and any check between them. ComponentParameters
/// below gathers every component's into one base of the plant's parameters (ActuatorParams), so
/// a new component (a double-rod cylinder, a rotary actuator, a third-order valve) is its header
/// and its line here, parameters included. The end stops and the pressure limits are parts
/// switched by a flag (end_stops.enabled, pressure_limits.enabled) with their own parameters.

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

#include "ehs/core/model/end_stops.hpp"
#include "ehs/core/model/friction.hpp"
#include "ehs/core/model/lumped_cylinder.hpp"
#include "ehs/core/model/two_chamber.hpp"
#include "ehs/core/model/valve_dynamics.hpp"
#include "ehs/core/util/registry_index.hpp"
#include "ehs/core/util/type_list.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

/// [valve] dynamics: valve_dynamics.hpp.
using SpoolRegistry = TypeList<DirectSpool<>, FirstOrderSpool<>, SecondOrderSpool<>>;
/// [plant] model: lumped_cylinder.hpp, two_chamber.hpp.
using CylinderRegistry = TypeList<LumpedCylinder<>, TwoChamberCylinder<>>;
/// [friction] model: friction.hpp.
using FrictionRegistry = TypeList<NoFriction<>, StribeckFriction<>>;

/// The parts switched by a flag: end_stops.hpp, two_chamber.hpp.
using PlantPartRegistry = TypeList<EndStops, PressureLimits>;

/// A component without parameters: an empty base of its own.
template <class C>
struct NoParameters {
  template <class P, class V>
  static constexpr void describe(V& /*v*/, std::string_view /*section*/) noexcept {}
};

namespace detail {
template <class C>
struct parameters_of {
  using type = NoParameters<C>;
};
template <class C>
  requires requires { typename C::Parameters; }
struct parameters_of<C> {
  using type = typename C::Parameters;
};
template <class... Ps>
struct AllParameters : Ps... {};
template <class... Slots>
struct FlattenParameters;
template <class... Cs>
struct FlattenParameters<TypeList<Cs...>> {
  using type = TypeList<typename parameters_of<Cs>::type...>;
};
template <class... As, class... Bs, class... Rest>
struct FlattenParameters<TypeList<As...>, TypeList<Bs...>, Rest...> {
  using type = typename FlattenParameters<TypeList<As..., Bs...>, Rest...>::type;
};
}  // namespace detail

/// The parameters of component C: its `Parameters`, or an empty NoParameters<C>.
template <class C>
using ParametersOf = typename detail::parameters_of<C>::type;

/// Every component's and part's parameters, slot by slot in registry order.
using ComponentParameterList =
    typename detail::FlattenParameters<SpoolRegistry, CylinderRegistry, FrictionRegistry, PlantPartRegistry>::type;

/// The fields of every component's parameters, as one struct (each a base): the base of the
/// plant's parameters (ActuatorParams).
struct ComponentParameters : RebindTypes<detail::AllParameters, ComponentParameterList> {
  /// The keys of `section` the components declare, in ComponentParameterList's order, as members
  /// of the plant's parameters P.
  template <class P, class V>
  static constexpr void describe(V& v, std::string_view section) {
    [&]<class... Ps>(TypeList<Ps...>) { (Ps::template describe<P>(v, section), ...); }(ComponentParameterList{});
  }
  /// Every check between keys that a component declares (validate(plant, problems)).
  template <class P>
  static void validate(const P& plant, check::Problems& problems) {
    [&]<class... Ps>(TypeList<Ps...>) {
      const auto one = [&]<class Q>(Q* /*tag*/) {
        if constexpr (requires { Q::validate(plant, problems); }) Q::validate(plant, problems);
      };
      (one(static_cast<Ps*>(nullptr)), ...);
    }(ComponentParameterList{});
  }
};

/// The most states a component of each slot has: the rig plant's state reserves that many.
template <class Registry>
struct MostStates;
template <class... Cs>
struct MostStates<TypeList<Cs...>> {
  static constexpr std::size_t value = std::max({Cs::kStates.size()...});
};

/// The states of component C that identification searches at the start of each stretch of a
/// log (C::kSearchedStates where declared; else all of them); the rest start at 0.
template <class C>
inline constexpr std::size_t kSearchedStatesOf = [] {
  if constexpr (requires { C::kSearchedStates; }) {
    return C::kSearchedStates;
  } else {
    return C::kStates.size();
  }
}();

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

namespace detail {
// The characters of Parts... one after the other.
template <const std::string_view&... Parts>
struct JoinedChars {
  static constexpr std::size_t size = (Parts.size() + ... + 0);
  static constexpr std::array<char, size> chars = [] {
    std::array<char, size> out{};
    std::size_t at = 0;
    ((std::copy(Parts.begin(), Parts.end(), out.begin() + static_cast<std::ptrdiff_t>(at)), at += Parts.size()), ...);
    return out;
  }();
};
// `"a" = what a is; "b" = what b is`, from a registry's names and descriptions.
template <class Registry>
struct ChoiceList {
  static constexpr auto& infos = ComponentType<Registry>::kInfos;
  static constexpr std::size_t size = [] {
    std::size_t n = 0;
    for (const auto& i : infos) n += i.name.size() + i.description.size() + 5;  // the quotes and " = "
    return n + 2 * (infos.size() - 1);                                           // the "; " between
  }();
  static constexpr std::array<char, size> chars = [] {
    std::array<char, size> out{};
    std::size_t at = 0;
    const auto put = [&](std::string_view s) {
      for (const char c : s) out[at++] = c;
    };
    for (std::size_t k = 0; k < infos.size(); ++k) {
      if (k > 0) put("; ");
      put("\"");
      put(infos[k].name);
      put("\" = ");
      put(infos[k].description);
    }
    return out;
  }();
  static constexpr std::string_view text{chars.data(), chars.size()};
};
}  // namespace detail

/// The doc of a slot's choice key: `head`, then each registered component's name and
/// description ("none" = x_v = sat(u) (the paper); ...), then `tail`, so that a new component
/// is described where the scenario's key is without another line.
template <class Registry, const std::string_view& Head, const std::string_view& Tail>
inline constexpr std::string_view kChoiceDoc{
    detail::JoinedChars<Head, detail::ChoiceList<Registry>::text, Tail>::chars.data(),
    detail::JoinedChars<Head, detail::ChoiceList<Registry>::text, Tail>::size};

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

namespace detail {
// C<double> → C<T>: a registry's components in another scalar.
template <class Component, class T>
struct WithScalar;
template <template <class> class C, class T>
struct WithScalar<C<double>, T> {
  using type = C<T>;
};
template <class Registry, class T>
struct RegistryWithScalar;
template <class... Cs, class T>
struct RegistryWithScalar<TypeList<Cs...>, T> {
  using type = std::variant<typename WithScalar<Cs, T>::type...>;
};
}  // namespace detail

/// The variant of a slot's components in the scalar T (double: the simulation's; a dual
/// number: identification's).
template <class Registry, class T = double>
using ComponentIn = typename detail::RegistryWithScalar<Registry, T>::type;

/// The component `type` names, built from the plant's parameters (or a source whose numbers
/// are T: read_number), as the slot's variant in T.
template <class Registry, class T = double, class Params>
[[nodiscard]] ComponentIn<Registry, T> make_component(ComponentType<Registry> type, const Params& plant) {
  using V = ComponentIn<Registry, T>;
  constexpr auto makers = []<std::size_t... I>(std::index_sequence<I...>) {
    return std::array<V (*)(const Params&), sizeof...(I)>{
        +[](const Params& p) { return V(std::in_place_index<I>, p); }...};
  }(std::make_index_sequence<Registry::size>{});
  return makers[type.index()](plant);
}

}  // namespace ehs
