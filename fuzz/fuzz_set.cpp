// libFuzzer target: one `--set` override over the built-in scenario (ehs/io/scenario_file.hpp).
//
// The input is the text after "--set ", as a shell would pass it: any bytes, line breaks
// included. Properties checked on every input:
//  - builtin_scenario either returns a scenario or throws ScenarioError; nothing else escapes;
//  - a refused override's every diagnostic has a location and a text, and a message of
//    bounded length (a 100 KB value is not echoed whole);
//  - an accepted override changed at most the one key it names, and the result validates
//    and round-trips through to_toml().
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "ehs/io/scenario_file.hpp"
#include "ehs/io/scenario_schema.hpp"

namespace {

[[noreturn]] void fail(const char* what, std::string_view detail) {
  std::fprintf(stderr, "fuzz_set: %s\n%.*s\n", what, static_cast<int>(detail.size()), detail.data());
  std::abort();
}

std::vector<std::string_view> all_sections() {
  std::vector<std::string_view> v{""};
  for (const auto s : ehs::io::scenario_sections()) v.push_back(s);
  return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::vector<ehs::io::Override> overrides{ehs::io::Override(text)};
  ehs::Scenario s;
  try {
    s = ehs::io::builtin_scenario(overrides);
  } catch (const ehs::io::ScenarioError& e) {
    if (e.diagnostics().empty()) fail("ScenarioError without diagnostics", text);
    for (const auto& d : e.diagnostics()) {
      if (d.location.empty() || d.text.empty()) fail("diagnostic without location or text", e.what());
      if (d.message().size() > 4096) fail("a diagnostic of more than 4 KB", d.message().substr(0, 300));
    }
    return 0;
  }
  // Accepted: one line, one key.
  if (text.find('\n') != std::string::npos) fail("an override with a line break was accepted", text);
  try {
    s.validate();
  } catch (const std::exception& e) {
    fail("accepted override does not validate", e.what());
  }
  const ehs::Scenario base = ehs::io::builtin_scenario();
  std::size_t changed = 0;
  for (const auto& f : ehs::io::scenario_fields()) {
    if (!(f.get(base) == f.get(s))) ++changed;
  }
  // The controller's p_s and valve law follow the plant's: one key may move those two too.
  if (changed > 3) fail("one override changed more than one key", text);
  const std::string round = ehs::io::to_toml(s);
  ehs::Scenario back;
  try {
    back = ehs::io::parse_scenario(round, "round-trip.toml");
  } catch (const std::exception& e) {
    fail("to_toml output does not parse", std::string(e.what()) + "\n" + round);
  }
  if (!ehs::io::same_values(s, back, all_sections())) fail("to_toml does not round-trip", round);
  return 0;
}
