#pragma once
/// \file What the controller registry (registry.hpp) gives the rest of ehsctl: a controller
/// by name (ControllerType), what each is (ControllerInfo), the configurations of all of them
/// (ControllerConfigs, which a scenario holds), and the law itself (AnyController,
/// make_controller).

#include <array>
#include <cstddef>
#include <span>
#include <string_view>
#include <tuple>
#include <utility>
#include <variant>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/control/registry.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/state_info.hpp"
#include "ehs/core/util/registry_index.hpp"
#include "ehs/core/util/type_list.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

namespace detail {

template <class List>
struct RegistryTraits;
template <class... Es>
struct RegistryTraits<TypeList<Es...>> {
  using Configs = RebindTypes<UniqueTypes, ConcatTypes<typename Es::Configs...>>;
};

template <class List>
struct ConfigTuple;
template <class... Cs>
struct ConfigTuple<TypeList<Cs...>> {
  using type = std::tuple<Cs...>;
};

}  // namespace detail

/// Every configuration struct a registered controller reads, each once, in registry order.
using ControllerConfigList = typename detail::RegistryTraits<ControllerRegistry>::Configs;

/// One of each configuration struct: the scenario's [controller], [pid], ... sections.
class ControllerConfigs {
 public:
  template <class C>
  [[nodiscard]] C& get() noexcept {
    return std::get<C>(configs_);
  }
  template <class C>
  [[nodiscard]] const C& get() const noexcept {
    return std::get<C>(configs_);
  }
  /// f(config) for each, in registry order.
  template <class F>
  void for_each(F&& f) const {
    std::apply([&f](const auto&... c) { (f(c), ...); }, configs_);
  }

 private:
  typename detail::ConfigTuple<ControllerConfigList>::type configs_{};
};

/// What make() is given: the configurations and the plant the law may assume, and the
/// arithmetic to build the law in where it has a choice (SetupScalar: single_precision.hpp).
template <class S>
struct BasicControllerSetup {
  using Scalar = S;
  const ControllerConfigs& configs;
  const ActuatorParams& nominal_plant;

  template <class C>
  [[nodiscard]] const C& config() const noexcept {
    return configs.get<C>();
  }
  [[nodiscard]] const ActuatorParams& nominal() const noexcept { return nominal_plant; }
  /// The law from its constructor's arguments, validated: throws std::invalid_argument.
  template <class Law, class... Args>
  [[nodiscard]] Law build(const Args&... args) const {
    return Law(args...);
  }
};
/// The setup of every loop: the laws in double.
using ControllerSetup = BasicControllerSetup<double>;

/// The law a registry entry makes.
template <class Entry>
using LawOf = decltype(Entry::make(std::declval<const ControllerSetup&>()));

namespace detail {
template <class List>
struct LawVariant;
template <class... Es>
struct LawVariant<TypeList<Es...>> {
  using type = RebindTypes<std::variant, UniqueTypes<LawOf<Es>...>>;
};
}  // namespace detail

/// Any registered law, held by value: the loop is instantiated once per law, so inside it every
/// call is static.
using AnyController = typename detail::LawVariant<ControllerRegistry>::type;

/// One registered controller, as `ehsctl controllers`, the Python module and the C API show it.
struct ControllerInfo {
  std::string_view name;
  std::string_view description;
  std::span<const std::string_view> sections;  ///< The scenario sections of its gains.
  std::span<const StateInfo> states;           ///< Its law's continuous states.
  bool uses_nominal_plant = false;
  std::span<const LawSignal> signals;         ///< Its law's own signals (ControlSignals::own).
  std::span<const TuneRange> tune_ranges;     ///< What `ehsctl tune` searches by default.
};

namespace detail {
template <class Entry>
struct EntrySections {
  template <class... Cs>
  static constexpr std::array<std::string_view, sizeof...(Cs)> of(TypeList<Cs...> /*configs*/) noexcept {
    return {Cs::kSection...};
  }
  static constexpr auto value = of(typename Entry::Configs{});
};

template <class... Es>
constexpr std::array<ControllerInfo, sizeof...(Es)> make_infos(TypeList<Es...> /*registry*/) noexcept {
  return {ControllerInfo{Es::kName, Es::kDescription, std::span<const std::string_view>(EntrySections<Es>::value),
                         std::span<const StateInfo>(LawOf<Es>::kStates), Es::kUsesNominalPlant,
                         law_signals<LawOf<Es>>(), std::span<const TuneRange>(Es::kTuneRanges)}...};
}
}  // namespace detail

/// Every registered controller, in registry order.
inline constexpr std::array<ControllerInfo, ControllerRegistry::size> kControllerInfos =
    detail::make_infos(ControllerRegistry{});

/// A registered controller, by its place in the registry. The default is the first entry
/// (the paper's law).
class ControllerType : public RegistryIndex<ControllerType, ControllerRegistry> {
 public:
  [[nodiscard]] constexpr const ControllerInfo& info() const noexcept { return kControllerInfos[index()]; }
  [[nodiscard]] constexpr std::string_view name() const noexcept { return info().name; }
};

/// Every registered controller, in registry order.
inline constexpr std::array<ControllerType, ControllerRegistry::size> kAllControllers = ControllerType::all();

[[nodiscard]] constexpr std::string_view to_string(ControllerType type) noexcept { return type.name(); }
/// The controller of that name; throws std::invalid_argument listing the names.
[[nodiscard]] ControllerType parse_controller_type(std::string_view name);
/// One line on what the controller is, with its reference.
[[nodiscard]] constexpr std::string_view describe(ControllerType type) noexcept { return type.info().description; }

/// The law `type` names, with its configuration from `configs` and, for a law that uses it,
/// `nominal` as the plant it assumes. Throws std::invalid_argument for invalid gains.
[[nodiscard]] AnyController make_controller(ControllerType type, const ControllerConfigs& configs,
                                            const ActuatorParams& nominal);

/// Validates every configuration, and what the chosen controller requires of sampled mode's
/// period (sample_time_s > 0; 0 in continuous mode).
void validate_controller(ControllerType type, const ControllerConfigs& configs, const ActuatorParams& nominal,
                         double sample_time_s, check::Problems& problems);

}  // namespace ehs
