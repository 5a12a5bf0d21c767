#include "ehs/core/control/controller_type.hpp"

#include <stdexcept>
#include <string>

namespace ehs {

ControllerType parse_controller_type(std::string_view name) {
  std::string names;
  for (const auto t : kAllControllers) {
    if (t.name() == name) return t;
    names.append(names.empty() ? "" : ", ").append(t.name());
  }
  throw std::invalid_argument("controller \"" + std::string(name) + "\": must be one of " + names);
}

namespace {

template <class... Es>
AnyController make_controller_by_index(std::size_t index, const ControllerSetup& setup, TypeList<Es...> /*registry*/) {
  using Maker = AnyController (*)(const ControllerSetup&);
  static constexpr Maker kMakers[] = {
      [](const ControllerSetup& s) { return AnyController(std::in_place_type<LawOf<Es>>, Es::make(s)); }...};
  return kMakers[index](setup);
}

template <class Entry>
concept ChecksSampleTime = requires(const ControllerSetup& s, check::Problems& p) {
  Entry::check_sample_time(s, 1.0, p);
};

template <class... Es>
void check_sample_time_by_index(std::size_t index, const ControllerSetup& setup, double sample_time_s,
                                check::Problems& problems, TypeList<Es...> /*registry*/) {
  using Check = void (*)(const ControllerSetup&, double, check::Problems&);
  static constexpr Check kChecks[] = {[](const ControllerSetup& s, double ts, check::Problems& p) {
    if constexpr (ChecksSampleTime<Es>) Es::check_sample_time(s, ts, p);
  }...};
  kChecks[index](setup, sample_time_s, problems);
}

}  // namespace

AnyController make_controller(ControllerType type, const ControllerConfigs& configs, const ActuatorParams& nominal) {
  return make_controller_by_index(type.index(), ControllerSetup{configs, nominal}, ControllerRegistry{});
}

void validate_controller(ControllerType type, const ControllerConfigs& configs, const ActuatorParams& nominal,
                         double sample_time_s, check::Problems& problems) {
  configs.for_each([&problems](const auto& c) { c.validate(problems); });
  if (sample_time_s > 0.0) {
    check_sample_time_by_index(type.index(), ControllerSetup{configs, nominal}, sample_time_s, problems,
                               ControllerRegistry{});
  }
}

}  // namespace ehs
