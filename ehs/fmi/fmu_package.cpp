// An FMU is a zip archive (FMI 2.0, section 2.4): written here with libzip.
#include "ehs/fmi/fmu_package.hpp"

#include <cstdint>
#include <fstream>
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

namespace {

// ELF's header fields (the System V ABI, gABI 4.1), read by offset: no <elf.h>, whose layout
// structs would tie this to the host's word size.
constexpr unsigned char kElfClass64 = 2;
constexpr unsigned char kElfData2Lsb = 1;
constexpr std::uint16_t kEtRel = 1, kEtExec = 2, kEtDyn = 3, kEtCore = 4;
constexpr std::uint32_t kPtInterp = 3;
#if defined(__x86_64__)
constexpr std::uint16_t kMachine = 62;  // EM_X86_64
constexpr const char* kMachineName = "x86-64";
#elif defined(__aarch64__)
constexpr std::uint16_t kMachine = 183;  // EM_AARCH64
constexpr const char* kMachineName = "AArch64";
#else
#error "ehsctl fmu: name the ELF machine of this platform's FMU binaries"
#endif

std::string machine_name(std::uint16_t m) {
  switch (m) {
    case 3: return "i386";
    case 8: return "MIPS";
    case 20: return "PowerPC";
    case 21: return "PowerPC64";
    case 40: return "ARM";
    case 62: return "x86-64";
    case 183: return "AArch64";
    case 243: return "RISC-V";
    default: return "machine " + std::to_string(m);
  }
}

std::uint64_t le(const std::string& b, std::size_t at, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = n; i-- > 0;) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
  return v;
}

std::string printable_start(const std::string& b) {
  std::string s;
  for (std::size_t i = 0; i < b.size() && i < 4; ++i) {
    const auto c = static_cast<unsigned char>(b[i]);
    s += c >= 0x20 && c < 0x7f && c != '"' ? static_cast<char>(c) : '.';
  }
  return s;
}

}  // namespace

std::string check_fmu_binary(const std::filesystem::path& binary) {
  std::ifstream in(binary, std::ios::binary);
  if (!in) return "a file that cannot be read";
  std::string b(64, '\0');
  in.read(b.data(), 64);
  b.resize(static_cast<std::size_t>(in.gcount()));
  if (b.empty()) return "an empty file, not an ELF shared object";
  if (b.size() < 4 || b.compare(0, 4, "\x7f" "ELF") != 0) {
    return fmt::format("not an ELF file (it starts with \"{}\")", printable_start(b));
  }
  if (b.size() < 64) return fmt::format("a truncated ELF file ({} bytes)", b.size());
  if (static_cast<unsigned char>(b[4]) != kElfClass64) {
    return fmt::format("a {} ELF file, not 64-bit ({} is for 64-bit binaries)",
                       b[4] == 1 ? "32-bit" : "malformed (class " + std::to_string(static_cast<unsigned char>(b[4])) + ")",
                       kPlatformFolder);
  }
  if (static_cast<unsigned char>(b[5]) != kElfData2Lsb) return "a big-endian ELF file, not little-endian";
  const auto type = static_cast<std::uint16_t>(le(b, 16, 2));
  const auto machine = static_cast<std::uint16_t>(le(b, 18, 2));
  if (type != kEtDyn) {
    const char* what = type == kEtRel ? "relocatable object (.o)" : type == kEtExec ? "executable" : type == kEtCore ? "core dump" : "file of an unknown type";
    return fmt::format("an ELF {}, not a shared object", what);
  }
  if (machine != kMachine) {
    return fmt::format("an ELF shared object for {}, not {} ({} here)", machine_name(machine), kMachineName,
                       kPlatformFolder);
  }
  // A position-independent executable is ET_DYN too; it names a program interpreter.
  const std::uint64_t phoff = le(b, 32, 8);
  const auto phentsize = static_cast<std::size_t>(le(b, 54, 2));
  const auto phnum = static_cast<std::size_t>(le(b, 56, 2));
  if (phentsize < 4) return "a malformed ELF file (program headers of less than 4 bytes)";
  for (std::size_t i = 0; i < phnum; ++i) {
    char entry[4];
    in.clear();
    in.seekg(static_cast<std::streamoff>(phoff + i * phentsize));
    if (!in.read(entry, 4)) return "a truncated ELF file (its program headers are cut off)";
    if (le(std::string(entry, 4), 0, 4) == kPtInterp) {
      return "a position-independent executable (it has a program interpreter), not a shared object";
    }
  }
  return "";
}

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
  if (const std::string what = check_fmu_binary(binary); !what.empty()) {
    throw std::runtime_error(fmt::format("{} is {}: binaries/{} takes a 64-bit ELF shared object for {}",
                                         binary.string(), what, kPlatformFolder, kMachineName));
  }
  const std::string id(model_identifier(kind));
  Archive zip(fmu_file);
  zip.add_text("modelDescription.xml", model_description_xml(kind, s));
  zip.add_file(fmt::format("binaries/{}/{}.so", kPlatformFolder, id), binary);
  zip.add_text("resources/scenario.toml",
               fmt::format("# The scenario of this FMU (written by ehsctl {}): its values are the parameters'\n"
                           "# start values, and the binary reads this file when it is instantiated.\n\n{}",
                           EHS_VERSION, io::to_toml(s)));
  zip.close();
}

}  // namespace ehs::fmi
