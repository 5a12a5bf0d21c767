#include "ehs/io/scenario_file.hpp"

#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/io/scenario_schema.hpp"
#include "temp_dir.hpp"

namespace ehs::io {
namespace {

const std::vector<std::string_view>& all_sections() {
  static const std::vector<std::string_view> s = [] {
    std::vector<std::string_view> v{""};
    for (const auto x : scenario_sections()) v.push_back(x);
    return v;
  }();
  return s;
}

bool identical(const Scenario& a, const Scenario& b) { return same_values(a, b, all_sections()); }

std::vector<Diagnostic> diagnostics_of(std::string_view toml, std::vector<Override> sets = {}) {
  try {
    (void)parse_scenario(toml, "s.toml", sets);
  } catch (const ScenarioError& e) {
    return e.diagnostics();
  }
  return {};
}

void write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

TEST(ScenarioFile, PaperTomlIsTheBuiltInScenarioExactly) {
  const Scenario file = load_scenario(EHS_SOURCE_DIR "/scenarios/paper.toml");
  EXPECT_TRUE(identical(file, builtin_scenario()));
  // And the built-in is the core's paper scenario (names aside: "paper" vs "proposed").
  Scenario core = paper_scenario(true);
  core.name = file.name;
  EXPECT_TRUE(identical(file, core));
}

TEST(ScenarioFile, MissingKeysTakeThePapersValues) {
  const Scenario s = parse_scenario("[plant]\nmass_kg = 4.5\n", "s.toml");
  EXPECT_EQ(s.plant.mass_kg, 4.5);
  Scenario expected = builtin_scenario();
  expected.plant.mass_kg = 4.5;
  EXPECT_TRUE(identical(s, expected));
}

TEST(ScenarioFile, IntegersAreAcceptedForNumbers) {
  const Scenario s = parse_scenario("[plant]\ndamping_n_s_m = 1800\n[metrics]\nwindows_s = [[1, 2], [3, 4.5]]\n", "s");
  EXPECT_EQ(s.plant.damping_n_s_m, 1800.0);
  ASSERT_EQ(s.windows.size(), 2u);
  EXPECT_EQ(s.windows[1].t1_s, 4.5);
}

TEST(ScenarioFile, ControllerAssumptionsFollowThePlantUnlessSet) {
  const Scenario s = parse_scenario("[plant]\nsupply_pressure_pa = 1e7\n[valve]\nlaw = \"unsigned\"\n", "s");
  EXPECT_FALSE(s.config<RobustNnConfig>().supply_pressure_pa.has_value());  // unset: the plant's
  EXPECT_FALSE(s.config<RobustNnConfig>().valve_law.has_value());
  const RobustNnBackstepping law(s.config<RobustNnConfig>(), s.nominal());
  EXPECT_EQ(law.supply_pressure_pa(), 1e7);
  EXPECT_EQ(law.valve_law(), ValveLaw::unsigned_load_pressure);
  // The resolved scenario shows the value in force.
  const std::string toml = to_toml(s);
  const auto controller = toml.find("[controller]");
  ASSERT_NE(controller, std::string::npos);
  EXPECT_NE(toml.find("supply_pressure_pa = 1e+07", controller), std::string::npos) << toml;
  const Scenario t = parse_scenario("[plant]\nsupply_pressure_pa = 1e7\n[controller]\nsupply_pressure_pa = 9e6\n", "s");
  EXPECT_EQ(t.plant.supply_pressure_pa, 1e7);
  EXPECT_EQ(t.config<RobustNnConfig>().supply_pressure_pa, 9e6);
  EXPECT_EQ(RobustNnBackstepping(t.config<RobustNnConfig>(), t.nominal()).supply_pressure_pa(), 9e6);
}

// The [reference] keys are one flat set, while each kind keeps its own parameters: a key
// that several kinds read must have one default in all of them and set all of them.
TEST(ScenarioFile, SharedReferenceKeysHaveOneDefaultAndSetEveryKind) {
  const ReferenceSpec d;
  const auto& sin = d.params_of<Sinusoid>();
  const auto& chirp = d.params_of<Chirp>();
  EXPECT_EQ(d.params_of<MultiSine>().offset_m, sin.offset_m);
  EXPECT_EQ(chirp.offset_m, sin.offset_m);
  EXPECT_EQ(chirp.amplitude_m, sin.amplitude_m);
  EXPECT_EQ(chirp.start_frequency_hz, sin.frequency_hz);
  EXPECT_EQ(chirp.phase_rad, sin.phase_rad);
  EXPECT_EQ(d.params_of<SCurve>().waypoints_m, d.params_of<PrefilteredStep>().waypoints_m);
  EXPECT_EQ(d.params_of<SCurve>().dwell_s, d.params_of<PrefilteredStep>().dwell_s);
  const Scenario s = parse_scenario(
      "[reference]\noffset_m = 0.03\nfrequency_hz = 0.2\ndwell_s = 3.0\nwaypoints_m = [0.02, 0.04]\n", "s");
  EXPECT_EQ(s.reference.params_of<Sinusoid>().offset_m, 0.03);
  EXPECT_EQ(s.reference.params_of<MultiSine>().offset_m, 0.03);
  EXPECT_EQ(s.reference.params_of<Chirp>().offset_m, 0.03);
  EXPECT_EQ(s.reference.params_of<Chirp>().start_frequency_hz, 0.2);
  EXPECT_EQ(s.reference.params_of<SCurve>().dwell_s, 3.0);
  EXPECT_EQ(s.reference.params_of<PrefilteredStep>().dwell_s, 3.0);
  EXPECT_EQ(s.reference.params_of<PrefilteredStep>().waypoints_m, (std::vector<double>{0.02, 0.04}));
}

// sensor.delay_samples and sensor.seed are integers: a fraction or a value out of range is
// refused by the parser, with the range.
TEST(ScenarioFile, IntegerKeysRefuseFractionsAndRanges) {
  const Scenario s = parse_scenario("[sensor]\nseed = 12345\n", "s");
  EXPECT_EQ(s.sensor.seed, 12345u);
  EXPECT_EQ(parse_scenario("[sensor]\nseed = 7.0\n", "s").sensor.seed, 7u);  // integral float
  for (const char* bad : {"seed = 1.5", "seed = -1", "delay_samples = 2", "delay_samples = 0.5"}) {
    try {
      (void)parse_scenario(std::string("[sensor]\n") + bad + "\n", "s");
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(std::string(bad).substr(0, 4) == "seed" ? "must be an integer in [0, 2^53]" : "must be 0 or 1"),
                std::string::npos)
          << what;
    }
  }
}

TEST(ScenarioFile, ToTomlRoundTripsExactly) {
  Scenario s = builtin_scenario();
  s.name = "odd-values.1";
  s.plant.mass_kg = 1.0 / 3.0;
  s.plant.leakage_m3_s_pa = 2.5e-11;
  s.config<RobustNnConfig>().weight_bound = 12.5;
  s.config<RobustNnConfig>().nn_enabled = false;
  s.sim.mode = SimMode::sampled;
  s.windows = {{1.0, 2.0}, {0.1, 0.30000000000000004}};
  const Scenario back = parse_scenario(to_toml(s), "round-trip");
  EXPECT_TRUE(identical(s, back)) << to_toml(s);
  EXPECT_EQ(back.plant.mass_kg, 1.0 / 3.0);  // bit for bit
}

TEST(ScenarioFile, EveryProblemIsReportedWithItsLine) {
  const auto d = diagnostics_of(
      "[plant]\n"
      "mass_kg = -3\n"              // line 2: range
      "mas_kg = 1\n"                // line 3: unknown key, a typo
      "damping_n_s_m = \"x\"\n"     // line 4: type
      "[simulation]\n"
      "mode = \"fast\"\n"           // line 6: not a choice
      "[metrics]\n"
      "windows_s = [[22, 50]]\n");  // line 8: outside the 40 s horizon
  ASSERT_EQ(d.size(), 5u);
  EXPECT_EQ(d[0].location, "s.toml:2:1");
  EXPECT_EQ(d[0].key, "plant.mass_kg");
  EXPECT_EQ(d[0].text, "plant.mass_kg = -3: must be finite and > 0");
  EXPECT_EQ(d[1].location, "s.toml:3:1");
  EXPECT_NE(d[1].text.find("did you mean plant.mass_kg?"), std::string::npos) << d[1].text;
  EXPECT_EQ(d[2].location, "s.toml:4:1");
  EXPECT_EQ(d[2].text, "plant.damping_n_s_m = \"x\": must be a number in N·s/m");
  EXPECT_EQ(d[3].location, "s.toml:6:1");
  EXPECT_NE(d[3].text.find("must be one of \"continuous\", \"sampled\""), std::string::npos);
  EXPECT_EQ(d[4].location, "s.toml:8:1");
  EXPECT_NE(d[4].text.find("t1 <= simulation.duration_s = 40"), std::string::npos) << d[4].text;
}

TEST(ScenarioFile, AKeyInTheWrongSectionIsPointedToItsSection) {
  const auto d = diagnostics_of("[simulation]\nmass_kg = 2\n");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NE(d[0].text.find("did you mean plant.mass_kg?"), std::string::npos) << d[0].text;
  const auto top = diagnostics_of("dt_s = 1e-5\n");
  ASSERT_EQ(top.size(), 1u);
  EXPECT_NE(top[0].text.find("simulation.dt_s"), std::string::npos) << top[0].text;
}

TEST(ScenarioFile, UnknownSectionsAndChoicesGetSuggestions) {
  const auto d = diagnostics_of("[simulaton]\ndt_s = 1e-5\n[simulation]\nmode = \"sampeld\"\n");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NE(d[0].text.find("did you mean [simulation]?"), std::string::npos) << d[0].text;
  EXPECT_NE(d[1].text.find("did you mean \"sampled\"?"), std::string::npos) << d[1].text;
  // Far from every key: no guess, but the list of keys.
  const auto far = diagnostics_of("[plant]\nzzzzzzzz = 1\n");
  ASSERT_EQ(far.size(), 1u);
  EXPECT_EQ(far[0].text.find("did you mean"), std::string::npos);
  EXPECT_NE(far[0].text.find("the keys of [plant] are: mass_kg"), std::string::npos);
}

TEST(ScenarioFile, CrossFieldProblemsNameTheDefaultTheyClashWith) {
  // dt = 3e-5 does not divide the default 40 s horizon nor the 1 ms output interval.
  const auto d = diagnostics_of("[simulation]\ndt_s = 3e-5\n");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].key, "simulation.duration_s");
  EXPECT_EQ(d[0].location, "s.toml");
  EXPECT_NE(d[0].text.find("(the default value)"), std::string::npos);
  EXPECT_EQ(d[1].key, "simulation.output_interval_s");
}

TEST(ScenarioFile, NonTomlInputIsABadInputNotACrash) {
  const std::vector<std::string> texts{"[plant\n", "mass_kg = \n", "a = 1\na = 2\n", std::string("\x00\xff\xfe", 3),
                                      "[plant]\nmass_kg = 3.", "[[plant]]\nmass_kg = 3\n", "plant = 3\n"};
  for (const auto& text : texts) {
    const auto d = diagnostics_of(text);
    EXPECT_FALSE(d.empty()) << "accepted: " << text;
  }
  const auto syntax = diagnostics_of("[plant]\nmass_kg = = 3\n");
  ASSERT_EQ(syntax.size(), 1u);
  EXPECT_EQ(syntax[0].location.rfind("s.toml:2:", 0), 0u) << syntax[0].location;
  EXPECT_NE(syntax[0].text.find("not a valid TOML file"), std::string::npos);
}

TEST(ScenarioFile, AnEmptyFileIsAnError) {
  for (const char* text : {"", "   \n\n", "# only a comment\n"}) {
    const auto d = diagnostics_of(text);
    ASSERT_EQ(d.size(), 1u) << "text: '" << text << "'";
    EXPECT_NE(d[0].text.find("holds no settings"), std::string::npos);
  }
}

TEST(ScenarioFile, NamesAreKeptToASafeAlphabet) {
  EXPECT_EQ(diagnostics_of("name = \"../etc\"\n").size(), 1u);
  EXPECT_EQ(diagnostics_of("name = \"\"\n").size(), 1u);
  EXPECT_EQ(diagnostics_of("name = \"fast_sine-2.v1\"\n").size(), 0u);
}

TEST(ScenarioFile, OverridesAreValidatedLikeTheFile) {
  const Scenario s = parse_scenario("[plant]\nmass_kg = 4.0\n", "s",
                                    std::vector<Override>{"plant.mass_kg=5", "simulation.mode=sampled",
                                                             "controller.nn_enabled=false",
                                                             "metrics.windows_s=[[1,2]]", "name=\"x\""});
  EXPECT_EQ(s.plant.mass_kg, 5.0);  // the override wins over the file
  EXPECT_EQ(s.sim.mode, SimMode::sampled);
  EXPECT_FALSE(s.config<RobustNnConfig>().nn_enabled);
  EXPECT_EQ(s.windows.at(0).t1_s, 2.0);
  EXPECT_EQ(s.name, "x");
  const auto d = diagnostics_of("[plant]\nmass_kg = 4.0\n", {"plant.mass_kg=-1", "plant.mas_kg=1", "nodot", "=3"});
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(d[0].location, "--set plant.mass_kg=-1");
  EXPECT_EQ(d[0].text, "plant.mass_kg = -1: must be finite and > 0");
  EXPECT_NE(d[1].text.find("did you mean plant.mass_kg?"), std::string::npos);
  EXPECT_NE(d[3].text.find("section.key=value"), std::string::npos);
}

// Regressions from fuzzing (scripts/fuzz.sh): toml++ 3.3.0 reaches __builtin_unreachable()
// on some non-ASCII code points, so they are refused before it sees them.
TEST(ScenarioFile, NonAsciiOutsideStringsIsRefusedBeforeTheTomlParser) {
  const auto after_value = diagnostics_of("[plant]\nmass_kg = 3 \xc2\xa7\n");
  ASSERT_EQ(after_value.size(), 1u);
  EXPECT_EQ(after_value[0].location, "s.toml:2:13");
  EXPECT_NE(after_value[0].text.find("U+00A7"), std::string::npos) << after_value[0].text;
  EXPECT_EQ(diagnostics_of("name = \"\"\"\\\n\xc2\xa7\"\"\"\n").size(), 1u);  // issue #190's input
  EXPECT_EQ(diagnostics_of("\xcc\xaa").size(), 1u);                               // issue #295's input
  // Comments may hold any text, also after a string holding a '#'.
  EXPECT_TRUE(diagnostics_of("# β_e, ρ, √Pa\n[plant] # § \nmass_kg = 3.0\n").empty());
  const auto hash_in_string = diagnostics_of("name = \"a#\" # ß\n");
  ASSERT_EQ(hash_in_string.size(), 1u);
  EXPECT_EQ(hash_in_string[0].key, "name");  // judged as a name, not refused as text
  EXPECT_EQ(diagnostics_of("name = \"\xc2\xa7\"\n").size(), 1u);
  EXPECT_EQ(diagnostics_of("name = \"a\\\"#\xc2\xa7\"\n").size(), 1u);  // \" does not end the string
  // toml++ scans a value's characters ahead past a quote that opens no string (fuzzing).
  EXPECT_EQ(diagnostics_of("[plant]\nmass_kg = 5'x\xc6\xbe'\n").size(), 1u);
  // An override is read the same way: not TOML, so a bare word, then judged by its key.
  const auto o = diagnostics_of("[plant]\nmass_kg = 3.0\n", {"plant.mass_kg=3 \xc2\xa7", "name=\xc2\xa7"});
  ASSERT_EQ(o.size(), 2u);
  EXPECT_NE(o[0].text.find("must be a number"), std::string::npos) << o[0].text;
  EXPECT_EQ(o[1].key, "name");
}

TEST(ScenarioFile, FilesThatCannotBeReadSayWhy) {
  testing::TempDir dir;
  auto message = [](const std::filesystem::path& p) {
    try {
      (void)load_scenario(p);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(dir.path() / "absent.toml").find("no such file"), std::string::npos);
  EXPECT_NE(message(dir.path()).find("is a directory"), std::string::npos);
  write(dir.path() / "big.toml", std::string(2u << 20, '#'));
  EXPECT_NE(message(dir.path() / "big.toml").find("at most"), std::string::npos);
  write(dir.path() / "ok.toml", "[plant]\nmass_kg = 2\n");
  EXPECT_EQ(message(dir.path() / "ok.toml"), "");
}

TEST(ScenarioSchema, ClosestMatchTakesOnlyLikelyTypos) {
  const std::vector<std::string_view> c{"mass_kg", "damping_n_s_m", "mode"};
  EXPECT_EQ(closest_match("mas_kg", c), "mass_kg");
  EXPECT_EQ(closest_match("mdoe", c), "mode");
  EXPECT_EQ(closest_match("frequency", c), "");
}

TEST(ScenarioSchema, KeysAreUniqueAndEveryNumberHasAUnit) {
  std::vector<std::string> seen;
  for (const auto& f : scenario_fields()) {
    const std::string k = f.full_key();
    EXPECT_EQ(std::count(seen.begin(), seen.end(), k), 0) << k;
    seen.push_back(k);
    EXPECT_FALSE(f.unit.empty()) << k;
    EXPECT_FALSE(f.doc.empty()) << k;
  }
}

}  // namespace
}  // namespace ehs::io

namespace ehs::io {
namespace {

TEST(ScenarioFile, CsvReferenceIsReadRelativeToTheFileAndRoundTrips) {
  const std::string file = std::string(EHS_SOURCE_DIR) + "/tests/data/reference/good_reference.toml";
  const Scenario s = load_scenario(file);
  ASSERT_EQ(s.reference.type, ReferenceType::of<TableTrajectory>());
  // good.csv: a header, then (0, 10 mm), (1, 10 mm), (2, 30 mm), (3, 30 mm)
  ASSERT_EQ(s.reference.params_of<TableTrajectory>().t_s.size(), 4u);
  EXPECT_EQ(s.reference.params_of<TableTrajectory>().y_m[2], 0.03);
  EXPECT_NE(s.reference.params_of<TableTrajectory>().file.find("tests/data/reference/good.csv"), std::string::npos);
  const Scenario again = parse_scenario(to_toml(s), "round trip");
  EXPECT_EQ(again.reference.params_of<TableTrajectory>().t_s, s.reference.params_of<TableTrajectory>().t_s);
  EXPECT_EQ(again.reference.params_of<TableTrajectory>().y_m, s.reference.params_of<TableTrajectory>().y_m);
}

TEST(ScenarioFile, NewSectionsParse) {
  const Scenario s = parse_scenario(
      "[controller]\ntype = \"aux_backstepping\"\n[pid]\nanti_windup = \"clamping\"\n"
      "[reference]\ntype = \"multisine\"\namplitudes_m = [0.01, 2e-3]\nfrequencies_hz = [0.2, 1]\n"
      "[load]\ntype = \"step\"\nstep_n = 150\nstep_time_s = 10\n"
      "[simulation]\nmode = \"sampled\"\n[sensor]\nquantum_y_m = 1e-6\ndelay_samples = 1\n",
      "new.toml");
  EXPECT_EQ(s.controller_type, ControllerType::of<AuxBackstepping>());
  EXPECT_EQ(s.config<PidConfig>().anti_windup, AntiWindup::clamping);
  EXPECT_EQ(s.reference.params_of<MultiSine>().frequencies_hz, (std::vector<double>{0.2, 1.0}));  // the integer 1 is read as 1.0
  EXPECT_EQ(s.load.step_n, 150.0);
  EXPECT_EQ(s.sensor.delay_samples, 1u);
  const Scenario again = parse_scenario(to_toml(s), "round trip");
  EXPECT_EQ(to_toml(again), to_toml(s));
}

}  // namespace
}  // namespace ehs::io

namespace ehs::io {
namespace {

// reference.type = "csv" with reference.file = `file` (relative to the scenario), over a 3 s
// horizon: the diagnostics of loading it, or none, with the scenario in `out`.
std::vector<Diagnostic> load_csv_scenario(const std::filesystem::path& dir, const std::string& file,
                                          Scenario* out = nullptr, const std::string& more = "") {
  write(dir / "s.toml", "[reference]\ntype = \"csv\"\nfile = \"" + file + "\"\n" + more +
                            "[simulation]\nduration_s = 3.0\n[metrics]\nwindows_s = []\n");
  try {
    const Scenario s = load_scenario(dir / "s.toml");
    if (out != nullptr) *out = s;
  } catch (const ScenarioError& e) {
    return e.diagnostics();
  }
  return {};
}

// The same with the table's text written to ref.csv beside it.
std::vector<Diagnostic> csv_diagnostics(const std::string& csv, Scenario* out = nullptr) {
  testing::TempDir dir;
  write(dir.path() / "ref.csv", csv);
  return load_csv_scenario(dir.path(), "ref.csv", out);
}

Scenario csv_scenario(const std::string& csv) {
  Scenario s;
  const auto d = csv_diagnostics(csv, &s);
  EXPECT_TRUE(d.empty()) << "refused: " << (d.empty() ? "" : d[0].message()) << "\nfile:\n" << csv;
  return s;
}

// The one diagnostic of a refused table; it must name the key and the file.
std::string csv_problem(const std::string& csv) {
  const auto d = csv_diagnostics(csv);
  EXPECT_EQ(d.size(), 1u) << "file:\n" << csv;
  if (d.empty()) return {};
  EXPECT_EQ(d[0].key, "reference.file");
  EXPECT_NE(d[0].text.find("ref.csv\": "), std::string::npos) << d[0].text;
  return d[0].text;
}

bool has(const std::string& text, std::string_view part) { return text.find(part) != std::string::npos; }

TEST(CsvReference, AFirstRowThatFailsToParseIsRefusedNotTakenForAHeader) {
  // Before: any first row that did not parse was skipped as a header, so a typo in it, or a
  // semicolon-separated export, silently lost the first sample.
  const std::string typo = csv_problem("0.0,0.0x\n1,0.01\n3,0.01\n");
  EXPECT_TRUE(has(typo, "line 1 (8 bytes) is not a row of two numbers")) << typo;
  EXPECT_TRUE(has(typo, "y_d (field 2) (4 bytes) is not a decimal number: its byte 4 is not a digit")) << typo;
  const std::string semicolon = csv_problem("1e-3;0.02\n1;0.02\n3;0.02\n");
  EXPECT_TRUE(has(semicolon, "line 1 (9 bytes)")) << semicolon;
  EXPECT_TRUE(has(semicolon, "it holds a ';'")) << semicolon;
  // nan and inf start with a letter but are numbers to some parsers: not a header either.
  EXPECT_TRUE(has(csv_problem("nan,0.01\n1,0.01\n3,0.01\n"), "line 1 "));
  EXPECT_TRUE(has(csv_problem("Inf,0.01\n1,0.01\n3,0.01\n"), "line 1 "));
}

TEST(CsvReference, AHeaderStartsWithALetterAndComesFirst) {
  for (const char* header : {"t,y_d", "t_s, y_m", "  time [s] ,\tposition [m]", "\"t\",\"y_d\"", "t"}) {
    const Scenario s = csv_scenario(std::string(header) + "\n0,0.01\n3,0.02\n");
    EXPECT_EQ(s.reference.params_of<TableTrajectory>().t_s, (std::vector<double>{0.0, 3.0})) << header;
  }
  // Only the first line that is not a comment or blank may be a header.
  const std::string second = csv_problem("0,0.01\nt,y_d\n3,0.02\n");
  EXPECT_TRUE(has(second, "line 2 (5 bytes) is not a row of two numbers")) << second;
  EXPECT_TRUE(has(csv_problem("t,y_d\nt,y_d\n0,0.01\n3,0.02\n"), "line 2 "));
}

TEST(CsvReference, CommentsAndBlankLinesMayComeBeforeTheHeader) {
  // Before: a comment or a blank line first made the header the second line, and refused it.
  const Scenario s = csv_scenario(
      "# exported by the test rig\n"
      "\n"
      "  \t\n"
      "# units: s, m\n"
      "t_s,y_m   # the header\n"
      "0,0.01\n"
      "# a comment between rows\n"
      "\n"
      "1.5,0.02 # and after one\n"
      "3,0.02\n");
  EXPECT_EQ(s.reference.params_of<TableTrajectory>().t_s, (std::vector<double>{0.0, 1.5, 3.0}));
  EXPECT_EQ(s.reference.params_of<TableTrajectory>().y_m, (std::vector<double>{0.01, 0.02, 0.02}));
}

TEST(CsvReference, AUtf8ByteOrderMarkIsSkipped) {
  // Spreadsheets write one; before, it made the header fail to parse only by chance, and a
  // first data row after it was dropped as a "header".
  const Scenario header = csv_scenario("\xEF\xBB\xBFt,y_d\r\n0,0.01\r\n3,0.02\r\n");
  EXPECT_EQ(header.reference.params_of<TableTrajectory>().t_s.size(), 2u);
  const Scenario data = csv_scenario("\xEF\xBB\xBF" "0,0.01\n3,0.02\n");
  EXPECT_EQ(data.reference.params_of<TableTrajectory>().t_s, (std::vector<double>{0.0, 3.0}));
  EXPECT_TRUE(has(csv_problem(std::string("\xFF\xFEt\0,\0y\0\n\0", 10)), "UTF-16"));
}

TEST(CsvReference, NumbersAreDecimalOnly) {
  // Subnormals are numbers (std::stod threw on them), with spaces, tabs and CRLF around.
  const Scenario s = csv_scenario(" \t0 \t, \t1e-320 \t\r\n+1.5,.02\r\n3.,2E-2\r\n");
  EXPECT_EQ(s.reference.params_of<TableTrajectory>().y_m[0], 1e-320);
  EXPECT_EQ(s.reference.params_of<TableTrajectory>().t_s, (std::vector<double>{0.0, 1.5, 3.0}));
  EXPECT_EQ(s.reference.params_of<TableTrajectory>().y_m[1], 0.02);
  EXPECT_EQ(s.reference.params_of<TableTrajectory>().y_m[2], 0.02);
  // Hexadecimal (std::stod read 0x10 as 16), inf, nan, out of range, empty: refused.
  EXPECT_TRUE(has(csv_problem("0,0.01\n0x10,0.01\n"), "line 2 (9 bytes) is not a row of two numbers t [s], "
                                                       "y_d [m]: t (field 1) (4 bytes) is not a decimal number: "
                                                       "its byte 2 is not a digit"));
  EXPECT_TRUE(has(csv_problem("0,0.01\n3,inf\n"), "y_d (field 2) (3 bytes) is not a decimal number"));
  EXPECT_TRUE(has(csv_problem("0,0.01\n3,-nan\n"), "y_d (field 2) (4 bytes) is not a decimal number"));
  EXPECT_TRUE(has(csv_problem("0,0.01\n3,1e400\n"), "y_d (field 2) (5 bytes) is out of the range of a double"));
  EXPECT_TRUE(has(csv_problem("0,0.01\n3,1e-400\n"), "out of the range"));
  EXPECT_TRUE(has(csv_problem("0,0.01\n3,\n"), "y_d (field 2) is empty"));
  EXPECT_TRUE(has(csv_problem("0,0.01\n3,1 2\n"), "y_d (field 2) (3 bytes) is not a decimal number"));
  EXPECT_TRUE(has(csv_problem("0,0.01\n3,+-1\n"), "is not a decimal number"));
  EXPECT_TRUE(has(csv_problem("0,0.01\n3\n"), "line 2 (1 bytes) is not a row of two numbers t [s], y_d [m] "
                                               "separated by a comma"));
}

TEST(CsvReference, ARowHasExactlyTwoFields) {
  const std::string third = csv_problem("t,y,v\n0,0.01,0\n3,0.02,0\n");
  EXPECT_TRUE(has(third, "line 2 (8 bytes) has 3 fields; a row is exactly two numbers")) << third;
}

// A scenario names its table file, so the file may be any the user can read (a key file, a
// password file): a problem says where and what kind, and quotes none of the file's text.
TEST(CsvReference, AProblemQuotesNothingOfTheFile) {
  for (const char* text : {"root:$6$s3cr3thash:19000:0:99999:7:::\ndaemon:*:19000:0:99999:7:::\n",
                           "t,y_d\n0,0\n1,s3cr3thash\n", "t,y_d\n0,0\ns3cr3thash\n", "0,0\n1,2,s3cr3thash\n"}) {
    const std::string problem = csv_problem(text);
    EXPECT_FALSE(has(problem, "s3cr3t")) << problem;
    EXPECT_FALSE(has(problem, "daemon")) << problem;
  }
}

TEST(CsvReference, WhatIsNotATextFileIsRefusedNamingThePath) {
  testing::TempDir dir;
  auto problem = [&](const std::string& file) {
    const auto d = load_csv_scenario(dir.path(), file);
    EXPECT_EQ(d.size(), 1u) << file;
    return d.empty() ? std::string() : d[0].text;
  };
  // Before: a directory or /dev/zero read as "0 samples", naming no file.
  std::filesystem::create_directory(dir.path() / "tables");
  const std::string directory = problem("tables");
  EXPECT_TRUE(has(directory, (dir.path() / "tables").string() + "\": is a directory")) << directory;
  const std::string device = problem("/dev/zero");
  EXPECT_TRUE(has(device, "reference.file = \"/dev/zero\": is not a regular file")) << device;
  EXPECT_TRUE(has(problem("absent.csv"), "absent.csv\": cannot read it: no such file"));
  // Larger than 64 MiB (a sparse file: nothing is written).
  {
    std::ofstream(dir.path() / "huge.csv");
  }
  std::filesystem::resize_file(dir.path() / "huge.csv", (64u << 20) + 1);
  EXPECT_TRUE(has(problem("huge.csv"), "huge.csv\": is 67108865 bytes; a table file may be at most"));
  // Binary content: a NUL byte, a control byte, a bare carriage return; the line is named.
  EXPECT_TRUE(has(csv_problem(std::string("0,0.01\n3,0.02\0\n", 15)), "line 2: holds a NUL byte"));
  EXPECT_TRUE(has(csv_problem("0,0.01\n# \x1b[1m\n3,0.02\n"), "line 2: holds the control byte 0x1B"));
  EXPECT_TRUE(has(csv_problem("0,0.01\r3,0.02\r"), "line 1: holds a carriage return inside the line"));
  // Non-ASCII text in a row is not shown: the message names the line and the character.
  EXPECT_TRUE(has(csv_problem("0,0.01\n3,0.02\xb5m\n"), "line 2 (8 bytes) is not a row of two numbers"));
  EXPECT_TRUE(has(csv_problem("0,0.01\n3,0.02 \xc2\xb5m\n"), "its byte 5 is not a digit"));
}

TEST(CsvReference, ValidationNamesTheFileLineNotASampleIndex) {
  // Before: "reference.file: t[3] = 0.2: times must be finite and strictly increasing", a
  // 0-based index into the samples, which is neither the line nor the row of the file.
  const std::string back = csv_problem("# a comment\nt,y_d\n0,0.01\n\n0.3,0.02\n# between\n0.2,0.02\n3,0.02\n");
  EXPECT_TRUE(has(back, "ref.csv\": line 7: t = 0.2 is not after the previous row's t = 0.3 (line 5); times must "
                        "strictly increase")) << back;
  EXPECT_TRUE(has(csv_problem("0,0.01\n0,0.02\n3,0.02\n"), "line 2: t = 0 is not after the previous row's t = 0"));
  EXPECT_TRUE(has(csv_problem("t,y_d\n# no rows\n"), "ref.csv\": holds 0 rows of t, y_d; a reference table needs "
                                                       "at least 2"));
  EXPECT_TRUE(has(csv_problem("t,y_d\n0,0.01\n"), "holds 1 row of t, y_d"));
  // The shipped bad file, through load_scenario as `ehsctl check` reads it.
  const auto d = [] {
    try {
      (void)load_scenario(EHS_SOURCE_DIR "/tests/data/bad_scenarios/csv_not_increasing.toml");
    } catch (const ScenarioError& e) {
      return e.diagnostics();
    }
    return std::vector<Diagnostic>{};
  }();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].location.substr(d[0].location.size() - 4), ":4:1");  // where reference.file is set
  EXPECT_TRUE(has(d[0].text, "not_increasing.csv\": line 4: t = 1 is not after the previous row's t = 2 (line 3)"))
      << d[0].text;
}

TEST(CsvReference, TheTableMustCoverTheHorizon) {
  // Before: y_d held the last sample, with zero derivatives, for the rest of the run.
  const std::string short_table = csv_problem("t,y_d\n0,0.01\n2,0.02\n");
  EXPECT_TRUE(has(short_table, "ref.csv\": covers [0, 2] s but simulation.duration_s = 3; extend the table or "
                               "shorten the run")) << short_table;
  const std::string late = csv_problem("t,y_d\n0.5,0.01\n3,0.02\n");
  EXPECT_TRUE(has(late, "ref.csv\": line 2: the table starts at t = 0.5 s, but y_d must be defined from t = 0"))
      << late;
  // Within 1e-9 of the horizon (3 s here), and from before t = 0: accepted.
  EXPECT_EQ(csv_scenario("0,0.01\n2.9999999999,0.02\n").reference.params_of<TableTrajectory>().t_s.size(), 2u);
  EXPECT_EQ(csv_scenario("1e-10,0.01\n3,0.02\n").reference.params_of<TableTrajectory>().t_s.size(), 2u);
  EXPECT_EQ(csv_scenario("-1,0.01\n3,0.02\n").reference.params_of<TableTrajectory>().t_s.size(), 2u);
  // A longer run of the shipped table is refused, the override named in the message.
  const std::string file = std::string(EHS_SOURCE_DIR) + "/tests/data/reference/good_reference.toml";
  try {
    (void)load_scenario(file, std::vector<Override>{"simulation.duration_s=4"});
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    EXPECT_TRUE(has(e.diagnostics()[0].text, "good.csv\": covers [0, 3] s but simulation.duration_s = 4;"))
        << e.what();
  }
}

TEST(CsvReference, InterpolationIsPchipUnlessSetAndRoundTrips) {
  testing::TempDir dir;
  write(dir.path() / "ref.csv", "t,y_d\n0,0.02\n1,0.02\n2,0.03\n3,0.03\n");
  Scenario s;
  ASSERT_TRUE(load_csv_scenario(dir.path(), "ref.csv", &s).empty());
  EXPECT_EQ(s.reference.params_of<TableTrajectory>().interpolation, TableInterpolation::pchip);
  for (const auto how : {TableInterpolation::cubic, TableInterpolation::linear, TableInterpolation::pchip}) {
    const std::string name(to_string(how));
    ASSERT_TRUE(load_csv_scenario(dir.path(), "ref.csv", &s, "interpolation = \"" + name + "\"\n").empty()) << name;
    EXPECT_EQ(s.reference.params_of<TableTrajectory>().interpolation, how);
    const std::string text = to_toml(s);
    EXPECT_TRUE(has(text, "\ninterpolation = \"" + name + "\"")) << text;
    const Scenario back = parse_scenario(text, "round trip");
    EXPECT_EQ(back.reference.params_of<TableTrajectory>().interpolation, how);
    EXPECT_EQ(back.reference.params_of<TableTrajectory>().y_m, s.reference.params_of<TableTrajectory>().y_m);
  }
  const auto bad = load_csv_scenario(dir.path(), "ref.csv", nullptr, "interpolation = \"spline\"\n");
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(bad[0].key, "reference.interpolation");
  EXPECT_TRUE(has(bad[0].text, "must be one of \"pchip\", \"cubic\", \"linear\"")) << bad[0].text;
  // The interpolation is the trajectory's: pchip stays inside the move, the spline does not.
  EXPECT_LE(Reference(s.reference).sample(2.5).y_m, 0.03);
  ASSERT_TRUE(load_csv_scenario(dir.path(), "ref.csv", &s, "interpolation = \"cubic\"\n").empty());
  EXPECT_GT(Reference(s.reference).sample(2.5).y_m, 0.031);
}

TEST(CsvReference, AMillionRowsAtMost) {
  std::string rows;
  rows.reserve(4'000'004);
  for (int i = 0; i <= 1'000'000; ++i) rows += "0,0\n";
  EXPECT_TRUE(has(csv_problem(rows), "line 1000001: more than 1000000 rows"));
}

}  // namespace
}  // namespace ehs::io

namespace ehs::io {
namespace {

// load.type = "csv": load.file is read as reference.file is, relative to the scenario, and its
// problems name load.file and F_L.
std::vector<Diagnostic> load_table_scenario(const std::string& csv, Scenario* out = nullptr,
                                            const std::string& more = "", const testing::TempDir* keep = nullptr) {
  testing::TempDir own;
  const testing::TempDir& dir = keep != nullptr ? *keep : own;
  write(dir.path() / "force.csv", csv);
  write(dir.path() / "s.toml", "[load]\ntype = \"csv\"\nfile = \"force.csv\"\n" + more +
                                   "[simulation]\nduration_s = 3.0\n[metrics]\nwindows_s = []\n");
  try {
    const Scenario s = load_scenario(dir.path() / "s.toml");
    if (out != nullptr) *out = s;
  } catch (const ScenarioError& e) {
    return e.diagnostics();
  }
  return {};
}

TEST(CsvLoad, IsReadRelativeToTheFileInterpolatedAndRoundTrips) {
  const testing::TempDir dir;  // kept: the round trip reads the file again
  Scenario s;
  ASSERT_TRUE(load_table_scenario("t,F_L\n0,0\n1,100\n3,-100\n", &s, "interpolation = \"linear\"\n", &dir).empty());
  ASSERT_EQ(s.load.type, LoadType::csv);
  ASSERT_TRUE(s.load.table);
  EXPECT_NE(s.load.file.find("force.csv"), std::string::npos);
  EXPECT_DOUBLE_EQ(s.load.force_n(0.5, 0.0), 50.0);  // halfway from 0 to 100 N
  EXPECT_DOUBLE_EQ(s.load.force_n(2.0, 5.0), 5.0);   // 5 + halfway from 100 to −100 N
  // The TOML names the file (resolved) and the interpolation; read back, it is the same load.
  const std::string toml = to_toml(s);
  EXPECT_NE(toml.find("interpolation = \"linear\""), std::string::npos);
  const Scenario again = parse_scenario(toml, "round trip");
  ASSERT_TRUE(again.load.table);
  EXPECT_EQ(again.load.table->curve.times(), s.load.table->curve.times());
  EXPECT_EQ(again.load.table->curve.values(), s.load.table->curve.values());
  EXPECT_EQ(again.load.table->lines, (std::vector<std::size_t>{2, 3, 4}));
  EXPECT_EQ(again.load.force_n(0.25, 0.0), 25.0);
}

TEST(CsvLoad, BadTablesNameLoadFileAndTheLine) {
  const auto one = [](const std::string& csv, const std::string& more = "") {
    const auto d = load_table_scenario(csv, nullptr, more);
    EXPECT_EQ(d.size(), 1u) << csv;
    if (d.empty()) return std::string();
    EXPECT_EQ(d[0].key, "load.file") << d[0].message();
    EXPECT_NE(d[0].text.find("force.csv\""), std::string::npos) << d[0].text;
    return d[0].text;
  };
  const std::string order = one("t,F_L\n0,1\n2,1\n1,1\n3,1\n");
  EXPECT_TRUE(has(order, "line 4: t = 1 is not after the previous row's t = 2 (line 3)")) << order;
  const std::string word = one("0,1\n3,1 N\n");
  EXPECT_TRUE(has(word, "line 2 (5 bytes) is not a row of two numbers t [s], F_L [N]")) << word;
  const std::string short_table = one("0,1\n2,1\n");
  EXPECT_TRUE(has(short_table, "covers [0, 2] s but simulation.duration_s = 3")) << short_table;
  const std::string late = one("0.5,1\n3,1\n");
  EXPECT_TRUE(has(late, "the table starts at t = 0.5 s, but F_L must be defined from t = 0")) << late;
  // No file at all: the key is named.
  const auto d = [] {
    try {
      (void)parse_scenario("[load]\ntype = \"csv\"\n", "s.toml");
    } catch (const ScenarioError& e) {
      return e.diagnostics();
    }
    return std::vector<Diagnostic>{};
  }();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].key, "load.file");
  EXPECT_TRUE(has(d[0].text, "load.type = \"csv\" needs the CSV file of t, F_L")) << d[0].text;
}

}  // namespace
}  // namespace ehs::io
