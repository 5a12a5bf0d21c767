// An FMU is a zip archive (FMI 2.0, section 2.4): written here with libzip.
#include "ehs/fmi/fmu_package.hpp"

#include <stdexcept>
#include <string>

#include <fmt/core.h>
#include <zip.h>

#include "ehs/core/reference/registry.hpp"
#include "ehs/io/scenario_file.hpp"

namespace ehs::fmi {
namespace {

class Archive {
 public:
  explicit Archive(const std::filesystem::path& file) : file_(file) {
    int err = 0;
    zip_ = zip_open(file.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
    if (zip_ == nullptr) {
      zip_error_t ze;
      zip_error_init_with_code(&ze, err);
      const std::string text = zip_error_strerror(&ze);
      zip_error_fini(&ze);
      throw std::runtime_error(fmt::format("cannot create {}: {}", file.string(), text));
    }
  }
  Archive(const Archive&) = delete;
  Archive& operator=(const Archive&) = delete;
  ~Archive() {
    if (zip_ != nullptr) zip_discard(zip_);
  }

  void add_text(const std::string& name, const std::string& text) {
    // The buffer must outlive zip_close: keep it.
    texts_.push_back(text);
    const std::string& kept = texts_.back();
    zip_source_t* src = zip_source_buffer(zip_, kept.data(), kept.size(), 0);
    add(name, src, 0100644);
  }
  void add_file(const std::string& name, const std::filesystem::path& path) {
    zip_source_t* src = zip_source_file(zip_, path.c_str(), 0, -1);
    if (src == nullptr) throw std::runtime_error(fmt::format("cannot read {}: {}", path.string(), zip_strerror(zip_)));
    add(name, src, 0100755);
  }
  void close() {
    if (zip_close(zip_) != 0) throw std::runtime_error(fmt::format("cannot write {}: {}", file_.string(), zip_strerror(zip_)));
    zip_ = nullptr;
  }

 private:
  void add(const std::string& name, zip_source_t* src, unsigned mode) {
    if (src == nullptr) throw std::runtime_error(fmt::format("{}: {}", file_.string(), zip_strerror(zip_)));
    const zip_int64_t index = zip_file_add(zip_, name.c_str(), src, ZIP_FL_ENC_UTF_8 | ZIP_FL_OVERWRITE);
    if (index < 0) {
      zip_source_free(src);
      throw std::runtime_error(fmt::format("{}: cannot add {}: {}", file_.string(), name, zip_strerror(zip_)));
    }
    zip_file_set_external_attributes(zip_, static_cast<zip_uint64_t>(index), 0, ZIP_OPSYS_UNIX,
                                      static_cast<zip_uint32_t>(mode) << 16);
  }
  std::filesystem::path file_;
  zip_t* zip_ = nullptr;
  std::vector<std::string> texts_;
};

}  // namespace

Scenario scenario_for_fmu(const Scenario& scenario) {
  Scenario s = scenario;
  if (s.reference.type.is<TableTrajectory>()) s.reference = ReferenceSpec{};
  if (s.load.type == LoadType::csv) {
    s.load.type = LoadType::constant;
    s.load.file.clear();
    s.load.table.reset();
  }
  return s;
}

void write_fmu(FmuKind kind, const Scenario& scenario, const std::filesystem::path& binary,
               const std::filesystem::path& fmu_file) {
  const Scenario s = scenario_for_fmu(scenario);
  if (!std::filesystem::is_regular_file(binary)) {
    throw std::runtime_error(fmt::format("the FMU binary {} does not exist (build the target {})", binary.string(),
                                         model_identifier(kind)));
  }
  const std::string id(model_identifier(kind));
  Archive zip(fmu_file);
  zip.add_text("modelDescription.xml", model_description_xml(kind, s));
  zip.add_file(fmt::format("binaries/linux64/{}.so", id), binary);
  zip.add_text("resources/scenario.toml",
               fmt::format("# The scenario of this FMU (written by ehsctl {}): its values are the parameters'\n"
                           "# start values, and the binary reads this file when it is instantiated.\n\n{}",
                           EHS_VERSION, io::to_toml(s)));
  zip.close();
}

}  // namespace ehs::fmi
