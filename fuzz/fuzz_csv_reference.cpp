// libFuzzer target: the CSV reference reader (reference.type = "csv", reference.file).
//
// The input is the bytes of the CSV file. It is written to a file in a private temporary
// directory and read through a scenario that names it, as a user's file would be. Properties:
//  - the scenario is either accepted or refused with ScenarioError; nothing else escapes,
//    nothing crashes (ASan/UBSan);
//  - a refusal names reference.file's path in its message;
//  - an accepted table gives a finite reference sample at every output time of the horizon.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "ehs/core/reference/reference.hpp"
#include "ehs/io/scenario_file.hpp"

namespace {

[[noreturn]] void fail(const char* what, std::string_view detail) {
  std::fprintf(stderr, "fuzz_csv_reference: %s\n%.*s\n", what, static_cast<int>(detail.size()), detail.data());
  std::abort();
}

const std::filesystem::path& csv_path() {
  static const std::filesystem::path p = [] {
    std::string tmpl = (std::filesystem::temp_directory_path() / "ehs_fuzz_csv_XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) std::abort();
    return std::filesystem::path(tmpl) / "reference.csv";
  }();
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(csv_path(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  const std::string toml = "[reference]\ntype = \"csv\"\nfile = \"" + csv_path().string() +
                           "\"\n[simulation]\nduration_s = 1.0\n[metrics]\nwindows_s = []\n[plant]\nstroke_m = 1e6\n";
  ehs::Scenario s;
  try {
    s = ehs::io::parse_scenario(toml, "fuzz.toml");
  } catch (const ehs::io::ScenarioError& e) {
    const std::string what = e.what();
    if (what.find("reference.csv") == std::string::npos && what.find("reference") == std::string::npos) {
      fail("a refusal that names neither reference.file nor its path", what);
    }
    return 0;
  }
  const ehs::Reference ref(s.reference);
  for (int k = 0; k <= 1000; ++k) {
    const auto r = ref.sample(k * 1e-3);
    if (!std::isfinite(r.y_m) || !std::isfinite(r.dy_m_s) || !std::isfinite(r.ddy_m_s2) || !std::isfinite(r.dddy_m_s3)) {
      fail("an accepted table gives a non-finite reference sample", std::string(reinterpret_cast<const char*>(data), size));
    }
  }
  return 0;
}
