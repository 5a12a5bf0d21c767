// libFuzzer target: scenario parsing and validation (ehs/io/scenario_file.hpp).
//
// The input is TOML text, optionally followed by a line "--set" and one override per line.
// Properties checked on every input:
//  - parse_scenario either returns a scenario or throws ScenarioError; nothing else escapes,
//    nothing crashes (ASan/UBSan are on);
//  - every diagnostic has a location and a text;
//  - an accepted scenario validates, and to_toml() of it parses back to the same values.
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "ehs/io/scenario_file.hpp"
#include "ehs/io/scenario_schema.hpp"

namespace {

std::vector<std::string_view> all_sections() {
  std::vector<std::string_view> v{""};
  for (const auto s : ehs::io::scenario_sections()) v.push_back(s);
  return v;
}

[[noreturn]] void fail(const char* what, std::string_view detail) {
  std::fprintf(stderr, "fuzz_scenario: %s\n%.*s\n", what, static_cast<int>(detail.size()), detail.data());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  std::string_view toml = input;
  std::vector<ehs::io::Override> overrides;
  if (const auto sep = input.find("\n--set\n"); sep != std::string_view::npos) {
    toml = input.substr(0, sep);
    std::string_view rest = input.substr(sep + 7);
    while (!rest.empty() && overrides.size() < 16) {
      const auto nl = rest.find('\n');
      overrides.emplace_back(std::string(rest.substr(0, nl)));
      rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
    }
  }
  ehs::Scenario s;
  try {
    s = ehs::io::parse_scenario(toml, "fuzz.toml", overrides);
  } catch (const ehs::io::ScenarioError& e) {
    if (e.diagnostics().empty()) fail("ScenarioError without diagnostics", input);
    for (const auto& d : e.diagnostics()) {
      if (d.location.empty() || d.text.empty()) fail("diagnostic without location or text", e.what());
    }
    return 0;
  }
  try {
    s.validate();
  } catch (const std::exception& e) {
    fail("accepted scenario does not validate", e.what());
  }
  const std::string text = ehs::io::to_toml(s);
  ehs::Scenario back;
  try {
    back = ehs::io::parse_scenario(text, "round-trip.toml");
  } catch (const std::exception& e) {
    fail("to_toml output does not parse", std::string(e.what()) + "\n" + text);
  }
  if (!ehs::io::same_values(s, back, all_sections())) fail("to_toml does not round-trip", text);
  return 0;
}
