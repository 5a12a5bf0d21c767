// ehsctl.fmu(): FMI 2.0 Co-Simulation FMUs of the scenario's controller, plant and reference,
// packed from the FMU binaries, or their interfaces only.
#include <filesystem>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "ehs/fmi/fmu_model.hpp"
#include "ehs/fmi/fmu_package.hpp"

namespace ehs::bindings {

namespace {

// Where the FMU binaries are: beside the module (a wheel: ehsctl_fmu/) or in the build tree it
// was built in (build/<preset>/lib/ehsctl/fmu, the module being build/<preset>/python/).
std::filesystem::path default_fmu_binaries() {
  namespace fs = std::filesystem;
  const fs::path here = fs::path(py::module_::import("ehsctl").attr("__file__").cast<std::string>()).parent_path();
  for (const fs::path& dir : {here / "ehsctl_fmu", here.parent_path() / "lib" / "ehsctl" / "fmu"}) {
    std::error_code ec;
    if (fs::is_regular_file(dir / "ehs_controller.so", ec)) return dir;
  }
  raise(PyExc_FileNotFoundError, "the FMU binaries (ehs_controller.so, ehs_plant.so, ehs_reference.so) are neither in " +
                                     (here / "ehsctl_fmu").string() + " nor in " +
                                     (here.parent_path() / "lib/ehsctl/fmu").string() +
                                     "; name their folder with binaries=DIR");
  return {};
}

}  // namespace

py::dict fmu(py::handle scenario_obj, py::handle overrides, py::handle out_dir, const std::string& model,
             py::handle binaries_obj) {
  namespace fs = std::filesystem;
  const Scenario s = to_scenario(scenario_obj, overrides).scenario();
  std::vector<fmi::FmuKind> kinds;
  for (const auto kind : fmi::kAllFmuKinds) {
    if (model == "all" || "ehs_" + model == fmi::model_identifier(kind)) kinds.push_back(kind);
  }
  if (kinds.empty()) {
    raise(PyExc_ValueError, "model must be 'controller', 'plant', 'reference' or 'all', got '" + model + "'");
  }
  const auto variables = [&](fmi::FmuKind kind) {
    const fmi::ModelInfo mi = fmi::model_info(kind, s);
    py::list vars;
    for (const auto& v : mi.variables) {
      py::dict d;
      d["name"] = v.name;
      d["value_reference"] = v.vr;
      d["causality"] = v.causality == fmi::Causality::parameter ? "parameter"
                       : v.causality == fmi::Causality::input   ? "input"
                                                                : "output";
      d["type"] = v.type == fmi::VarType::real ? "Real" : v.type == fmi::VarType::integer ? "Integer" : "Boolean";
      d["unit"] = v.unit;
      d["start"] = v.start;
      d["description"] = v.description;
      vars.append(d);
    }
    return std::pair(mi.guid, vars);
  };
  py::dict out;
  if (out_dir.is_none()) {  // the interfaces only, as `ehsctl fmu --variables`
    for (const auto kind : kinds) {
      auto [guid, vars] = variables(kind);
      py::dict d;
      d["path"] = py::none();
      d["guid"] = guid;
      d["variables"] = vars;
      out[py::str(std::string(fmi::model_identifier(kind)))] = d;
    }
    return out;
  }
  const fs::path binaries = binaries_obj.is_none() ? default_fmu_binaries() : fs::path(path_text(binaries_obj));
  for (const auto kind : kinds) {
    const fs::path bin = binaries / (std::string(fmi::model_identifier(kind)) + ".so");
    std::error_code ec;
    if (!fs::is_regular_file(bin, ec)) {
      raise(PyExc_FileNotFoundError, "binaries=" + binaries.string() + ": no " + bin.filename().string() + " there");
    }
  }
  const std::string dir = path_text(out_dir);
  write_staged(dir, [&](const fs::path& stage) {
    for (const auto kind : kinds) {
      const std::string id(fmi::model_identifier(kind));
      fmi::write_fmu(kind, s, binaries / (id + ".so"), stage / (id + ".fmu"));
    }
  });
  for (const auto kind : kinds) {
    const std::string id(fmi::model_identifier(kind));
    auto [guid, vars] = variables(kind);
    py::dict d;
    d["path"] = (fs::path(dir) / (id + ".fmu")).string();
    d["guid"] = guid;
    d["variables"] = vars;
    out[py::str(id)] = d;
  }
  return out;
}

}  // namespace ehs::bindings
