#pragma once
/// \file The two FMUs' interfaces, from the scenario schema: every variable with its value
/// reference, causality, type, unit and start value; the GUID; and modelDescription.xml. The
/// FMU binaries and `ehsctl fmu` both call these, so the XML an importer reads and the binary
/// that answers it cannot disagree.
///
/// Parameters are the scenario's keys (`plant.mass_kg`, `controller.k_e`), fixed after
/// initialization; inputs and outputs have short names (`y`, `u`).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/io/scenario_schema.hpp"

namespace ehs::fmi {

enum class FmuKind {
  controller,  ///< ehs_controller.fmu: the scenario's controller at its sample instants
  plant,       ///< ehs_plant.fmu: the actuator, eqs. (1)-(10), integrated inside fmi2DoStep
  reference,   ///< ehs_reference.fmu: y_d(t) and its derivatives, on the controller's clock
};
[[nodiscard]] std::string_view model_identifier(FmuKind kind) noexcept;  ///< "ehs_controller", ...
/// Every kind, in the order `ehsctl fmu` writes them.
inline constexpr FmuKind kAllFmuKinds[] = {FmuKind::controller, FmuKind::plant, FmuKind::reference};

enum class Causality { parameter, input, output };
enum class VarType { real, integer, boolean };

/// The ports of the controller FMU (value references 0-17), the plant FMU (0-5) and the
/// reference FMU (0-3).
namespace port {
enum Controller : unsigned {
  c_y, c_y_dot, c_p_L, c_y_d, c_y_d_dot, c_y_d_ddot, c_y_d_dddot,  // inputs
  c_u, c_e, c_r, c_p_Ld, c_z, c_w_hat, c_delta_hat, c_sigma, c_theta_z0, c_saturation, c_fault,  // outputs
  c_count
};
enum Plant : unsigned { p_u, p_F_L, p_y, p_y_dot, p_p_L, p_u_sat, p_count };
enum Reference : unsigned { r_y_d, r_y_d_dot, r_y_d_ddot, r_y_d_dddot, r_count };
}  // namespace port

/// The controller FMU's outputs after its fixed ports: the signals its law declares of its own
/// (kSignals, control/controller.hpp), signal k at value reference c_count + k.
inline constexpr unsigned kFirstLawSignalVr = port::c_count;

/// Value references of parameters start here, in the schema's order.
inline constexpr unsigned kFirstParameterVr = 100;

struct Variable {
  std::string name;
  unsigned vr = 0;
  Causality causality = Causality::parameter;
  VarType type = VarType::real;
  std::string unit;         ///< The schema's unit text ("kg", "m³/(s·Pa)"); "" when dimensionless
  std::string description;
  double start = 0.0;       ///< Parameters and inputs
  bool direct_feedthrough = false;  ///< Outputs: depends on the inputs at the same instant
  const io::FieldSpec* field = nullptr;  ///< Parameters: the scenario key
};

struct ModelInfo {
  FmuKind kind = FmuKind::controller;
  std::string guid;
  std::vector<Variable> variables;  ///< In modelDescription.xml order (index = position + 1)

  /// The variable of value reference `vr` and type `type`, or nullptr.
  [[nodiscard]] const Variable* find(unsigned vr, VarType type) const noexcept;
};

/// The FMU's interface for `scenario`. It depends on the scenario's controller type (which
/// sections are parameters) but not on its values, and so does the GUID.
[[nodiscard]] ModelInfo model_info(FmuKind kind, const Scenario& scenario);

/// modelDescription.xml (FMI 2.0 Co-Simulation) with the scenario's values as start values.
[[nodiscard]] std::string model_description_xml(FmuKind kind, const Scenario& scenario);

/// The variables as a Markdown table (name, causality, type, unit, start, description), headed
/// by the FMU's file name: what docs/embedding.md shows.
[[nodiscard]] std::string variables_markdown(FmuKind kind, const Scenario& scenario);

/// SI base-unit exponents (kg, m, s, rad) of a unit text, when they are integers.
struct BaseUnit {
  int kg = 0, m = 0, s = 0, rad = 0;
  bool ok = false;  ///< false: not expressible in integer exponents (m·√Pa), or not understood
};
[[nodiscard]] BaseUnit base_unit(std::string_view unit);

}  // namespace ehs::fmi
