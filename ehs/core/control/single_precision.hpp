#pragma once
/// \file The laws in single precision, for a chip whose FPU has single precision only (a
/// Cortex-M4F; docs/embedded.md). A registry entry has one where its make() builds its law in
/// the setup's arithmetic (SetupScalar, controller.hpp): the paper's law, with and without its
/// NN term. The same equations as in double, the same configuration; ehsctl runs them in the
/// sampled loop (`run --precision single`), on a recorded trajectory (`replay --precision
/// single`), and export-c builds them for the chip.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "ehs/core/control/controller_type.hpp"
#include "ehs/core/control/external_controller.hpp"

namespace ehs {

/// The host's setup of a law in float: validated as ControllerSetup's.
using SinglePrecisionSetup = BasicControllerSetup<float>;

/// Whether registry entry Entry builds its law in float for a float setup.
template <class Entry>
inline constexpr bool kHasSinglePrecision = std::is_same_v<
    typename decltype(Entry::make(std::declval<const SinglePrecisionSetup&>()))::StateVector::value_type, float>;

/// Whether the controller has a single-precision law.
[[nodiscard]] constexpr bool has_single_precision(ControllerType type) noexcept {
  return [&]<class... Es>(TypeList<Es...>) {
    return ((type.name() == Es::kName && kHasSinglePrecision<Es>) || ...);
  }(ControllerRegistry{});
}

/// The names of the controllers that have one, "a, b": for messages.
[[nodiscard]] inline std::string single_precision_names() {
  std::string out;
  [&]<class... Es>(TypeList<Es...>) {
    ((kHasSinglePrecision<Es> ? (void)(out += (out.empty() ? "" : ", ") + std::string(Es::kName)) : void()), ...);
  }(ControllerRegistry{});
  return out;
}

/// f(law) with `type`'s law in float, built from `configs` and `nominal` (validated: throws
/// std::invalid_argument for invalid gains, and for a controller without a single-precision law).
template <class F>
void with_single_precision_law(ControllerType type, const ControllerConfigs& configs, const ActuatorParams& nominal,
                               F&& f) {
  bool done = false;
  const SinglePrecisionSetup setup{configs, nominal};
  [&]<class... Es>(TypeList<Es...>) {
    const auto one = [&]<class E>(E* /*tag*/) {
      if constexpr (kHasSinglePrecision<E>) {
        if (!done && type.name() == E::kName) {
          auto law = E::make(setup);
          f(law);
          done = true;
        }
      }
    };
    (one(static_cast<Es*>(nullptr)), ...);
  }(ControllerRegistry{});
  if (!done) {
    throw std::invalid_argument("controller.type = \"" + std::string(type.name()) +
                                "\" has no single-precision law; these have: " + single_precision_names());
  }
}

/// Builds `type`'s law in float to check it (the configuration's bounds, and each gain within
/// float's range); throws std::invalid_argument as with_single_precision_law() does.
inline void validate_single_precision(ControllerType type, const ControllerConfigs& configs,
                                      const ActuatorParams& nominal) {
  with_single_precision_law(type, configs, nominal, [](auto& /*law*/) {});
}

/// A sampled law as the sampled loop's ExternalController (ScenarioRunner::run_with): its
/// update() every T_s and its signals, so that a run records them as for a registered law.
template <class Law>
class LawAsExternalController final : public ExternalController {
 public:
  LawAsExternalController(Law& law, double sample_time_s) noexcept : law_(law), ts_(sample_time_s) {}
  double control(double /*t_s*/, const Measurement& m, const ReferenceSample& ref) override {
    return law_.update(m, ref, ts_);
  }
  void start() override { law_.reset(); }
  [[nodiscard]] bool signals(ControlSignals& out) const override {
    out = law_.signals();  // the last valid update's, when this one held u
    return true;
  }
  [[nodiscard]] bool fault() const override { return law_.fault(); }

 private:
  Law& law_;
  double ts_;
};

}  // namespace ehs
