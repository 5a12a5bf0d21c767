#pragma once
// A small FMI 2.0 Co-Simulation importer for the tests: unzips an .fmu, reads the GUID, the
// model identifier and the variables' value references from modelDescription.xml, dlopens
// binaries/linux64/<model>.so and calls it in the standard sequence. It knows nothing of
// ehsctl's code: what it sees is what any importer sees.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "ehs/fmi/fmi2/fmi2FunctionTypes.h"

namespace ehs_test {

class Fmu {
 public:
  /// Unzips `fmu` into `dir` and loads its binary. Throws std::runtime_error.
  Fmu(const std::filesystem::path& fmu, const std::filesystem::path& dir);
  Fmu(const Fmu&) = delete;
  Fmu& operator=(const Fmu&) = delete;
  ~Fmu();

  [[nodiscard]] const std::string& guid() const { return guid_; }
  [[nodiscard]] const std::string& model_identifier() const { return model_identifier_; }
  [[nodiscard]] const std::string& xml() const { return xml_; }
  [[nodiscard]] std::string resource_uri() const;
  /// The value reference of a variable; throws when there is none of that name.
  [[nodiscard]] fmi2ValueReference vr(const std::string& name) const;
  [[nodiscard]] bool has(const std::string& name) const { return vrs_.count(name) > 0; }

  // The binary's functions.
  fmi2InstantiateTYPE* instantiate = nullptr;
  fmi2FreeInstanceTYPE* free_instance = nullptr;
  fmi2SetupExperimentTYPE* setup_experiment = nullptr;
  fmi2EnterInitializationModeTYPE* enter_initialization_mode = nullptr;
  fmi2ExitInitializationModeTYPE* exit_initialization_mode = nullptr;
  fmi2TerminateTYPE* terminate = nullptr;
  fmi2ResetTYPE* reset = nullptr;
  fmi2GetRealTYPE* get_real = nullptr;
  fmi2SetRealTYPE* set_real = nullptr;
  fmi2GetIntegerTYPE* get_integer = nullptr;
  fmi2SetIntegerTYPE* set_integer = nullptr;
  fmi2GetBooleanTYPE* get_boolean = nullptr;
  fmi2SetBooleanTYPE* set_boolean = nullptr;
  fmi2DoStepTYPE* do_step = nullptr;
  fmi2GetFMUstateTYPE* get_fmu_state = nullptr;
  fmi2SetFMUstateTYPE* set_fmu_state = nullptr;
  fmi2FreeFMUstateTYPE* free_fmu_state = nullptr;
  fmi2SerializedFMUstateSizeTYPE* serialized_size = nullptr;
  fmi2SerializeFMUstateTYPE* serialize = nullptr;
  fmi2DeSerializeFMUstateTYPE* deserialize = nullptr;
  fmi2GetVersionTYPE* get_version = nullptr;
  fmi2GetTypesPlatformTYPE* get_types_platform = nullptr;
  fmi2SetDebugLoggingTYPE* set_debug_logging = nullptr;
  fmi2CancelStepTYPE* cancel_step = nullptr;
  fmi2GetDirectionalDerivativeTYPE* get_directional_derivative = nullptr;
  fmi2GetRealStatusTYPE* get_real_status = nullptr;

 private:
  std::filesystem::path dir_;
  std::string xml_;
  std::string guid_;
  std::string model_identifier_;
  std::map<std::string, fmi2ValueReference> vrs_;
  void* handle_ = nullptr;
};

/// What the FMU logged through the callbacks, for assertions on error messages.
struct Log {
  std::vector<std::string> messages;
  std::vector<fmi2Status> statuses;
  [[nodiscard]] bool contains(const std::string& text) const;
  [[nodiscard]] std::string all() const;
};

/// Callbacks whose logger appends to `log` (kept alive by the caller).
fmi2CallbackFunctions callbacks(Log& log);

}  // namespace ehs_test
