#pragma once
/// \file Which integrator continuous mode runs (simulation.integrator), and what a registered
/// integrator says about itself. The methods are listed once, in integrator_registry.hpp; this
/// header holds only the choice and what is read from the list, so that SimConfig, which holds
/// the choice, and the loops, which it configures, need not see the methods.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>

namespace ehs {

/// How a method takes its steps.
struct StepPolicy {
  /// Error control: steps sized to simulation.rel_tol, dt_s the smallest; else every step is dt_s.
  bool adaptive = false;
  /// Its steps cross output times and the samples there are interpolated; else the steps land
  /// on them.
  bool dense_output = false;
};

/// The plants "auto" tells apart: the paper's (Actuator) and the rig's (RigActuator, any rig
/// option on).
enum class PlantKind : unsigned char { paper, rig };
inline constexpr PlantKind kPlantKinds[] = {PlantKind::paper, PlantKind::rig};

/// One registered integrator, as the schema, the command line and the reports show it. Every
/// field is the entry's own declaration (integrator_registry.hpp).
struct IntegratorInfo {
  std::string_view name;         ///< simulation.integrator, --integrator, summary.json's "integrator"
  std::string_view description;  ///< One phrase on what it is
  StepPolicy policy;
  std::span<const PlantKind> auto_for;  ///< The plants "auto" runs it on
};

/// simulation.integrator: "auto" (the default) or one of the registered methods. Holds only an
/// index; integrator_registry.hpp makes one from a method's type (integrator_of<M>()).
class Integrator {
 public:
  constexpr Integrator() noexcept = default;
  /// "auto": the method integrator_choice.hpp picks for the plant.
  [[nodiscard]] static constexpr Integrator automatic() noexcept { return {}; }
  /// The i-th method of the registry.
  [[nodiscard]] static constexpr Integrator method_at(std::size_t i) noexcept {
    Integrator m;
    m.slot_ = i + 1;
    return m;
  }
  [[nodiscard]] constexpr bool is_automatic() const noexcept { return slot_ == 0; }
  /// The method's place in the registry; only for a choice that is not automatic.
  [[nodiscard]] constexpr std::size_t method_index() const noexcept { return slot_ - 1; }
  friend constexpr bool operator==(Integrator a, Integrator b) noexcept = default;

 private:
  std::size_t slot_ = 0;  // 0: auto; i + 1: the registry's i-th method
};

/// "auto".
inline constexpr std::string_view kAutoIntegratorName = "auto";

/// Every registered method, in registry order.
[[nodiscard]] std::span<const IntegratorInfo> integrator_infos() noexcept;
/// What a method is; `method` must not be automatic.
[[nodiscard]] const IntegratorInfo& info(Integrator method) noexcept;

/// "auto" or the method's name.
[[nodiscard]] std::string_view to_string(Integrator integrator) noexcept;
/// "auto" or a registered name; throws std::invalid_argument listing them.
[[nodiscard]] Integrator parse_integrator(std::string_view name);
/// "auto" and every registered name, in registry order.
[[nodiscard]] std::span<const std::string_view> integrator_names() noexcept;

/// The registered methods whose policy is adaptive, as text: "dopri5, bs3 and ros34pw2".
[[nodiscard]] std::string adaptive_integrator_names();

}  // namespace ehs
