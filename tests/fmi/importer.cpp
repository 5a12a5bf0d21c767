#include "importer.hpp"

#include <dlfcn.h>

#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <zip.h>

namespace ehs_test {
namespace {

void unzip(const std::filesystem::path& fmu, const std::filesystem::path& dir) {
  int err = 0;
  zip_t* z = zip_open(fmu.c_str(), ZIP_RDONLY, &err);
  if (z == nullptr) throw std::runtime_error("cannot open " + fmu.string());
  const zip_int64_t n = zip_get_num_entries(z, 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    const std::string name = zip_get_name(z, static_cast<zip_uint64_t>(i), 0);
    const std::filesystem::path path = dir / name;
    if (!name.empty() && name.back() == '/') {
      std::filesystem::create_directories(path);
      continue;
    }
    std::filesystem::create_directories(path.parent_path());
    zip_file_t* f = zip_fopen_index(z, static_cast<zip_uint64_t>(i), 0);
    if (f == nullptr) throw std::runtime_error("cannot read " + name + " in " + fmu.string());
    std::ofstream out(path, std::ios::binary);
    char buf[65536];
    zip_int64_t got = 0;
    while ((got = zip_fread(f, buf, sizeof buf)) > 0) out.write(buf, static_cast<std::streamsize>(got));
    zip_fclose(f);
  }
  zip_close(z);
}

// The value of name="..." in an element's text ("" when absent). Plain string search: the XML
// that ehsctl writes puts each attribute in double quotes.
std::string attribute(const std::string& element, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const auto at = element.find(key);
  if (at == std::string::npos) return "";
  const auto begin = at + key.size();
  return element.substr(begin, element.find('"', begin) - begin);
}

template <class F>
void bind(void* handle, F*& f, const char* name) {
  f = reinterpret_cast<F*>(dlsym(handle, name));
  if (f == nullptr) throw std::runtime_error(std::string("the FMU does not export ") + name);
}

}  // namespace

Fmu::Fmu(const std::filesystem::path& fmu, const std::filesystem::path& dir) : dir_(dir) {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  unzip(fmu, dir);
  std::ifstream in(dir / "modelDescription.xml");
  std::stringstream ss;
  ss << in.rdbuf();
  xml_ = ss.str();
  const auto root = xml_.find("<fmiModelDescription");
  const auto cs = xml_.find("<CoSimulation");
  if (root == std::string::npos || cs == std::string::npos) throw std::runtime_error("not a Co-Simulation FMU");
  guid_ = attribute(xml_.substr(root, xml_.find('>', root) - root), "guid");
  model_identifier_ = attribute(xml_.substr(cs, xml_.find('>', cs) - cs), "modelIdentifier");
  for (auto at = xml_.find("<ScalarVariable"); at != std::string::npos; at = xml_.find("<ScalarVariable", at + 1)) {
    const std::string e = xml_.substr(at, xml_.find('>', at) - at);
    vrs_[attribute(e, "name")] = static_cast<fmi2ValueReference>(std::stoul(attribute(e, "valueReference")));
  }
  const std::filesystem::path so = dir / "binaries" / "linux64" / (model_identifier_ + ".so");
  handle_ = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle_ == nullptr) throw std::runtime_error(std::string("dlopen: ") + dlerror());
  bind(handle_, instantiate, "fmi2Instantiate");
  bind(handle_, free_instance, "fmi2FreeInstance");
  bind(handle_, setup_experiment, "fmi2SetupExperiment");
  bind(handle_, enter_initialization_mode, "fmi2EnterInitializationMode");
  bind(handle_, exit_initialization_mode, "fmi2ExitInitializationMode");
  bind(handle_, terminate, "fmi2Terminate");
  bind(handle_, reset, "fmi2Reset");
  bind(handle_, get_real, "fmi2GetReal");
  bind(handle_, set_real, "fmi2SetReal");
  bind(handle_, get_integer, "fmi2GetInteger");
  bind(handle_, set_integer, "fmi2SetInteger");
  bind(handle_, get_boolean, "fmi2GetBoolean");
  bind(handle_, set_boolean, "fmi2SetBoolean");
  bind(handle_, do_step, "fmi2DoStep");
  bind(handle_, get_fmu_state, "fmi2GetFMUstate");
  bind(handle_, set_fmu_state, "fmi2SetFMUstate");
  bind(handle_, free_fmu_state, "fmi2FreeFMUstate");
  bind(handle_, serialized_size, "fmi2SerializedFMUstateSize");
  bind(handle_, serialize, "fmi2SerializeFMUstate");
  bind(handle_, deserialize, "fmi2DeSerializeFMUstate");
  bind(handle_, get_version, "fmi2GetVersion");
  bind(handle_, get_types_platform, "fmi2GetTypesPlatform");
  bind(handle_, set_debug_logging, "fmi2SetDebugLogging");
  bind(handle_, cancel_step, "fmi2CancelStep");
  bind(handle_, get_directional_derivative, "fmi2GetDirectionalDerivative");
  bind(handle_, get_real_status, "fmi2GetRealStatus");
}

Fmu::~Fmu() {
  if (handle_ != nullptr) dlclose(handle_);
}

std::string Fmu::resource_uri() const { return "file://" + (dir_ / "resources").string(); }

fmi2ValueReference Fmu::vr(const std::string& name) const {
  const auto it = vrs_.find(name);
  if (it == vrs_.end()) throw std::runtime_error("no variable " + name);
  return it->second;
}

bool Log::contains(const std::string& text) const {
  for (const auto& m : messages) {
    if (m.find(text) != std::string::npos) return true;
  }
  return false;
}

std::string Log::all() const {
  std::string s;
  for (const auto& m : messages) s += m + "\n";
  return s;
}

namespace {
void logger(fmi2ComponentEnvironment env, fmi2String /*instance*/, fmi2Status status, fmi2String /*category*/,
            fmi2String message, ...) {
  auto* log = static_cast<Log*>(env);
  va_list args;
  va_start(args, message);
  char buf[4096];
  std::vsnprintf(buf, sizeof buf, message, args);
  va_end(args);
  log->messages.emplace_back(buf);
  log->statuses.push_back(status);
}
}  // namespace

fmi2CallbackFunctions callbacks(Log& log) {
  return fmi2CallbackFunctions{logger, nullptr, nullptr, nullptr, &log};
}

}  // namespace ehs_test
