// The FMUs through a small importer of the tests' own (importer.hpp): the standard calling
// sequence, the co-simulation of controller + plant against ehsctl's sampled-data run, and
// every bad call refused with fmi2Error and a message.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include "ehs/core/reference/reference.hpp"
#include "ehs/fmi/fmu_model.hpp"
#include "ehs/fmi/fmu_package.hpp"
#include "ehs/fmi/fmu_state.hpp"
#include "ehs/core/sim/run.hpp"
#include "ehs/io/scenario_file.hpp"
#include "importer.hpp"

namespace {

namespace fs = std::filesystem;
using ehs_test::Fmu;
using ehs_test::Log;

fs::path work_dir(const std::string& name) {
  return fs::temp_directory_path() / ("ehs_fmu_test_" + std::to_string(::getpid()) + "_" + name);
}

struct Loaded {
  explicit Loaded(const std::string& model, const std::string& tag = "")
      : fmu(fs::path(EHS_FMU_DIR) / (model + ".fmu"), work_dir(model + tag)), cb(ehs_test::callbacks(log)) {}
  /// An FMU file of another scenario's (write_fmu).
  Loaded(const fs::path& file, const std::string& model) : fmu(file, work_dir(model)), cb(ehs_test::callbacks(log)) {}
  ~Loaded() {
    if (c != nullptr) fmu.free_instance(c);
    std::error_code ec;
    fs::remove_all(work_dir(fmu.model_identifier()), ec);
  }
  fmi2Component make(const std::string& name = "instance") {
    const std::string uri = fmu.resource_uri();
    c = fmu.instantiate(name.c_str(), fmi2CoSimulation, fmu.guid().c_str(), uri.c_str(), &cb, fmi2False, fmi2False);
    return c;
  }
  fmi2Status init(double start = 0.0, double stop = 40.0) {
    if (fmu.setup_experiment(c, fmi2False, 0.0, start, fmi2True, stop) != fmi2OK) return fmi2Error;
    if (fmu.enter_initialization_mode(c) != fmi2OK) return fmi2Error;
    return fmu.exit_initialization_mode(c);
  }
  double get(const std::string& name) {
    const fmi2ValueReference vr = fmu.vr(name);
    double v = std::nan("");
    EXPECT_EQ(fmu.get_real(c, &vr, 1, &v), fmi2OK) << name << "\n" << log.all();
    return v;
  }
  fmi2Status set(const std::string& name, double v) {
    const fmi2ValueReference vr = fmu.vr(name);
    return fmu.set_real(c, &vr, 1, &v);
  }
  Log log;
  Fmu fmu;
  fmi2CallbackFunctions cb;
  fmi2Component c = nullptr;
};

// The master loop of a sampled-data co-simulation: at t_k the plant's outputs and the
// reference go into the controller, its u into the plant, then both step by T_s.
struct CoSim {
  CoSim() : ctrl("ehs_controller"), plant("ehs_plant") {}
  void start() {
    ASSERT_NE(ctrl.make("controller"), nullptr) << ctrl.log.all();
    ASSERT_NE(plant.make("plant"), nullptr) << plant.log.all();
    ASSERT_EQ(ctrl.init(), fmi2OK) << ctrl.log.all();
    ASSERT_EQ(plant.init(), fmi2OK) << plant.log.all();
    const auto& f = ctrl.fmu;
    in_vr = {f.vr("y"), f.vr("y_dot"), f.vr("p_L"), f.vr("y_d"), f.vr("y_d_dot"), f.vr("y_d_ddot"), f.vr("y_d_dddot")};
    out_vr = {plant.fmu.vr("y"), plant.fmu.vr("y_dot"), plant.fmu.vr("p_L")};
    u_vr = f.vr("u");
    plant_u_vr = plant.fmu.vr("u");
  }
  // One sample: returns y(t_k).
  double sample(double t, double ts, const ehs::Reference& ref) {
    double y[3];
    EXPECT_EQ(plant.fmu.get_real(plant.c, out_vr.data(), 3, y), fmi2OK);
    const ehs::ReferenceSample r = ref.sample(t);
    const double in[7] = {y[0], y[1], y[2], r.y_m, r.dy_m_s, r.ddy_m_s2, r.dddy_m_s3};
    EXPECT_EQ(ctrl.fmu.set_real(ctrl.c, in_vr.data(), 7, in), fmi2OK);
    double u = 0;
    EXPECT_EQ(ctrl.fmu.get_real(ctrl.c, &u_vr, 1, &u), fmi2OK);
    EXPECT_EQ(plant.fmu.set_real(plant.c, &plant_u_vr, 1, &u), fmi2OK);
    EXPECT_EQ(ctrl.fmu.do_step(ctrl.c, t, ts, fmi2True), fmi2OK) << ctrl.log.all();
    EXPECT_EQ(plant.fmu.do_step(plant.c, t, ts, fmi2True), fmi2OK) << plant.log.all();
    return y[0];
  }
  Loaded ctrl;
  Loaded plant;
  std::vector<fmi2ValueReference> in_vr, out_vr;
  fmi2ValueReference u_vr = 0, plant_u_vr = 0;
};

// y at every output time (1 ms) of `ehsctl run --mode sampled --sample-time 1e-4`: the runner
// ehsctl run calls, in this process.
std::vector<double> sampled_run_y(double duration_s) {
  ehs::Scenario s = ehs::io::builtin_scenario(
      std::vector<ehs::io::Override>{"simulation.mode=\"sampled\"", "simulation.sample_time_s=1e-4"});
  s.sim.duration_s = duration_s;
  std::vector<double> y;
  auto sink = [&y](const ehs::Sample& smp) { y.push_back(smp.x.y_m); };
  const ehs::RunOutcome out = ehs::run_scenario(s, sink);
  EXPECT_EQ(out.sim.status, ehs::SimStatus::ok);
  return y;
}

// A PID scenario's controller FMU has the law's own signals (pid.hpp's kSignals) as outputs,
// after the fixed ports; their sum is its u, as in timeseries.csv.
TEST(Fmu, ALawsOwnSignalsAreOutputsOfItsControllerFmu) {
  const ehs::Scenario s = ehs::io::builtin_scenario(std::vector<ehs::io::Override>{"controller.type=\"pid\""});
  const fs::path dir = work_dir("pid_package");
  fs::create_directories(dir);
  ehs::fmi::write_fmu(ehs::fmi::FmuKind::controller, s, EHS_FMU_CONTROLLER_BINARY, dir / "ehs_controller.fmu");
  {
    Loaded c(dir / "ehs_controller.fmu", "ehs_controller");
    for (const char* name : {"pid_p", "pid_i", "pid_d", "pid_ff"}) {
      EXPECT_NE(c.fmu.xml().find(std::string("name=\"") + name + "\""), std::string::npos) << name;
    }
    EXPECT_EQ(c.fmu.vr("pid_p"), ehs::fmi::kFirstLawSignalVr);
    ASSERT_NE(c.make(), nullptr);
    ASSERT_EQ(c.init(), fmi2OK);
    // e = 20 µm, ẏ_d = 4 mm/s: inside the spool's limits (tests/c/capi_test.cpp does the same).
    ASSERT_EQ(c.set("y", 0.01198), fmi2OK);
    ASSERT_EQ(c.set("y_d", 0.012), fmi2OK);
    ASSERT_EQ(c.set("y_d_dot", 0.004), fmi2OK);
    for (int k = 0; k < 3; ++k) ASSERT_EQ(c.fmu.do_step(c.c, 1e-4 * k, 1e-4, fmi2True), fmi2OK) << c.log.all();
    const double sum = c.get("pid_p") + c.get("pid_i") + c.get("pid_d") + c.get("pid_ff");
    EXPECT_NEAR(sum, c.get("u"), 1e-15);
    EXPECT_NEAR(c.get("pid_p"), 75.0 * 2e-5, 1e-15);  // K_p e, the default K_p
    EXPECT_GT(c.get("pid_i"), 0.0);                    // x_I has integrated e > 0
    // A state taken and restored gives the same outputs (they are computed again).
    fmi2FMUstate st = nullptr;
    ASSERT_EQ(c.fmu.get_fmu_state(c.c, &st), fmi2OK);
    const double u_before = c.get("u");
    ASSERT_EQ(c.fmu.do_step(c.c, 3e-4, 1e-4, fmi2True), fmi2OK);
    ASSERT_EQ(c.fmu.set_fmu_state(c.c, st), fmi2OK);
    EXPECT_EQ(c.get("u"), u_before);
    EXPECT_NEAR(c.get("pid_p") + c.get("pid_i") + c.get("pid_d") + c.get("pid_ff"), u_before, 1e-15);
    ASSERT_EQ(c.fmu.free_fmu_state(c.c, &st), fmi2OK);
  }
  // The paper's law declares none: its controller FMU has no such output.
  Loaded paper("ehs_controller");
  EXPECT_EQ(paper.fmu.xml().find("name=\"pid_p\""), std::string::npos);
  std::error_code ec;
  fs::remove_all(dir, ec);
}

// The fuzz target's seeds (fuzz/corpus_fmu_state: byte 0 the FMU, byte 1 a flag, then a saved
// state) are states each FMU accepts as they are, so that a change of the state's layout that
// leaves them stale fails here rather than silently thinning the fuzzing.
TEST(FmuStates, TheFuzzSeedsAreStatesTheFmusAccept) {
  std::size_t seeds = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(EHS_SOURCE_DIR) / "fuzz" / "corpus_fmu_state")) {
    std::ifstream f(entry.path(), std::ios::binary);
    std::vector<fmi2Byte> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    ASSERT_GE(bytes.size(), 2u) << entry.path();
    const std::string models[] = {"ehs_controller", "ehs_plant", "ehs_reference"};
    Loaded l(models[static_cast<unsigned char>(bytes[0]) % 3], "seed");
    ASSERT_NE(l.make(), nullptr);
    ASSERT_EQ(l.init(), fmi2OK);
    fmi2FMUstate st = nullptr;
    EXPECT_EQ(l.fmu.deserialize(l.c, bytes.data() + 2, bytes.size() - 2, &st), fmi2OK)
        << entry.path().filename() << "\n" << l.log.all();
    if (st != nullptr) {
      EXPECT_EQ(l.fmu.set_fmu_state(l.c, st), fmi2OK) << entry.path().filename();
      EXPECT_EQ(l.fmu.free_fmu_state(l.c, &st), fmi2OK);
    }
    ++seeds;
  }
  EXPECT_EQ(seeds, 12u);
}

TEST(Fmu, ModelDescriptionNamesParametersByScenarioKeyWithUnits) {
  Loaded c("ehs_controller");
  EXPECT_TRUE(c.fmu.has("plant.mass_kg"));
  EXPECT_TRUE(c.fmu.has("controller.k_e"));
  EXPECT_FALSE(c.fmu.has("pid.k_p"));  // the paper's controller's sections only
  EXPECT_NE(c.fmu.xml().find("variableNamingConvention=\"structured\""), std::string::npos);
  // Pa = kg·m⁻¹·s⁻², written as SI base-unit exponents.
  EXPECT_NE(c.fmu.xml().find("<Unit name=\"Pa\">\n      <BaseUnit kg=\"1\" m=\"-1\" s=\"-2\"/>"), std::string::npos);
  EXPECT_NE(c.fmu.xml().find("<DefaultExperiment startTime=\"0.0\" stopTime=\"40\" stepSize=\"0.0001\"/>"),
            std::string::npos);
  Loaded r("ehs_reference");
  EXPECT_TRUE(r.fmu.has("reference.amplitude_m"));
  EXPECT_TRUE(r.fmu.has("y_d_dddot"));
  Loaded p("ehs_plant");
  EXPECT_TRUE(p.fmu.has("initial_state.y_m"));
  EXPECT_TRUE(p.fmu.has("simulation.dt_s"));
  EXPECT_FALSE(p.fmu.has("controller.k_e"));
  EXPECT_NE(c.fmu.guid(), p.fmu.guid());
  EXPECT_STREQ(c.fmu.get_version(), "2.0");
  EXPECT_STREQ(c.fmu.get_types_platform(), "default");
}

TEST(Fmu, ParametersStartAtTheScenarioValues) {
  Loaded c("ehs_controller");
  ASSERT_NE(c.make(), nullptr);
  ASSERT_EQ(c.fmu.setup_experiment(c.c, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
  ASSERT_EQ(c.fmu.enter_initialization_mode(c.c), fmi2OK);
  EXPECT_EQ(c.get("plant.mass_kg"), 3.0);  // Table I
  EXPECT_EQ(c.get("valve.spool_upper_m"), 7.9e-3);
  EXPECT_EQ(c.get("controller.k_e"), 1.0);
}

// The acceptance test: controller FMU + plant FMU, co-simulated at T_s = 1e-4 s for the
// paper's 40 s, equal to ehsctl's sampled-data run to 1e-9 m in y.
TEST(Fmu, CoSimulationEqualsTheSampledRun) {
  const double ts = 1e-4;
  const double duration = 40.0;
  const std::vector<double> expected = sampled_run_y(duration);
  ASSERT_EQ(expected.size(), 40001U);
  CoSim sim;
  sim.start();
  const ehs::Reference ref(ehs::paper_scenario().reference);
  const long n = std::lround(duration / ts);
  double worst = 0.0;
  std::size_t row = 0;
  for (long k = 0; k < n; ++k) {
    const double y = sim.sample(static_cast<double>(k) * ts, ts, ref);
    if (k % 10 == 0) worst = std::max(worst, std::abs(y - expected[row++]));
  }
  const fmi2ValueReference vr = sim.plant.fmu.vr("y");
  double y_end = 0;
  ASSERT_EQ(sim.plant.fmu.get_real(sim.plant.c, &vr, 1, &y_end), fmi2OK);
  worst = std::max(worst, std::abs(y_end - expected[row++]));
  EXPECT_EQ(row, expected.size());
  EXPECT_LE(worst, 1e-9) << "max |y_fmu - y_ehsctl| over 40 s";
  // The loop tracked: the paper's y_d spans 3.5-52.5 mm, so y at the end is in the stroke.
  EXPECT_GT(y_end, 0.0);
  EXPECT_EQ(sim.ctrl.fmu.terminate(sim.ctrl.c), fmi2OK);
  EXPECT_EQ(sim.plant.fmu.terminate(sim.plant.c), fmi2OK);
}

// The same with the reference from ehs_reference.fmu and a master that adds up its steps
// (t += T_s, which drifts from k·T_s in the last bits): the reference FMU samples y_d on the
// controller's clock, so the loop still equals ehsctl's run exactly.
TEST(Fmu, ThreeFmusWithAnAccumulatingMasterEqualTheSampledRun) {
  const double ts = 1e-4;
  const double duration = 40.0;
  const std::vector<double> expected = sampled_run_y(duration);
  CoSim sim;
  sim.start();
  Loaded ref("ehs_reference");
  ASSERT_NE(ref.make("reference"), nullptr) << ref.log.all();
  ASSERT_EQ(ref.init(), fmi2OK) << ref.log.all();
  const std::vector<fmi2ValueReference> ref_out = {ref.fmu.vr("y_d"), ref.fmu.vr("y_d_dot"), ref.fmu.vr("y_d_ddot"),
                                                   ref.fmu.vr("y_d_dddot")};
  double t = 0.0;
  double worst = 0.0;
  std::size_t row = 0;
  const long n = std::lround(duration / ts);
  for (long k = 0; k < n; ++k) {
    double y[3];
    double r[4];
    ASSERT_EQ(sim.plant.fmu.get_real(sim.plant.c, sim.out_vr.data(), 3, y), fmi2OK);
    ASSERT_EQ(ref.fmu.get_real(ref.c, ref_out.data(), 4, r), fmi2OK);
    const double in[7] = {y[0], y[1], y[2], r[0], r[1], r[2], r[3]};
    ASSERT_EQ(sim.ctrl.fmu.set_real(sim.ctrl.c, sim.in_vr.data(), 7, in), fmi2OK);
    double u = 0;
    ASSERT_EQ(sim.ctrl.fmu.get_real(sim.ctrl.c, &sim.u_vr, 1, &u), fmi2OK);
    ASSERT_EQ(sim.plant.fmu.set_real(sim.plant.c, &sim.plant_u_vr, 1, &u), fmi2OK);
    for (Loaded* l : {&sim.ctrl, &sim.plant, &ref}) ASSERT_EQ(l->fmu.do_step(l->c, t, ts, fmi2True), fmi2OK);
    if (k % 10 == 0) worst = std::max(worst, std::abs(y[0] - expected[row++]));
    t += ts;
  }
  EXPECT_NE(t, static_cast<double>(n) * ts) << "the master's time drifted from k·T_s, as intended";
  EXPECT_LE(worst, 1e-9);
}

// The plant FMU's inputs: u is saturated inside (eq. 5: u_sat = sat(u) at once), and F_L is a
// force against the piston (eq. 1: m ÿ = A_p p_L − b ẏ − F_L), so at rest with the valve shut
// it drives y back.
TEST(Fmu, PlantSaturatesUAndTakesTheExternalForce) {
  Loaded p("ehs_plant");
  ASSERT_NE(p.make(), nullptr);
  ASSERT_EQ(p.init(), fmi2OK);
  ASSERT_EQ(p.set("u", 0.02), fmi2OK);
  EXPECT_EQ(p.get("u_sat"), 7.9e-3);  // valve.spool_upper_m
  ASSERT_EQ(p.set("u", -0.02), fmi2OK);
  EXPECT_EQ(p.get("u_sat"), -7.9e-3);
  ASSERT_EQ(p.set("u", 0.0), fmi2OK);
  ASSERT_EQ(p.set("F_L", 500.0), fmi2OK);
  for (int k = 0; k < 10; ++k) ASSERT_EQ(p.fmu.do_step(p.c, k * 1e-4, 1e-4, fmi2True), fmi2OK);
  EXPECT_LT(p.get("y_dot"), 0.0);
  EXPECT_LT(p.get("y"), 0.0);
}

// Rollback: a state saved at 0.5 s and restored gives the same trajectory again, and so does
// one serialized to bytes and back.
TEST(Fmu, StateRollbackRepeatsTheTrajectory) {
  const double ts = 1e-4;
  CoSim sim;
  sim.start();
  const ehs::Reference ref(ehs::paper_scenario().reference);
  long k = 0;
  for (; k < 5000; ++k) sim.sample(static_cast<double>(k) * ts, ts, ref);
  fmi2FMUstate cs = nullptr;
  fmi2FMUstate ps = nullptr;
  ASSERT_EQ(sim.ctrl.fmu.get_fmu_state(sim.ctrl.c, &cs), fmi2OK);
  ASSERT_EQ(sim.plant.fmu.get_fmu_state(sim.plant.c, &ps), fmi2OK);
  std::vector<double> first;
  for (long j = k; j < k + 2000; ++j) first.push_back(sim.sample(static_cast<double>(j) * ts, ts, ref));
  ASSERT_EQ(sim.ctrl.fmu.set_fmu_state(sim.ctrl.c, cs), fmi2OK);
  // The plant's state through bytes: serialize, deserialize into a new state, restore that.
  std::size_t size = 0;
  ASSERT_EQ(sim.plant.fmu.serialized_size(sim.plant.c, ps, &size), fmi2OK);
  std::vector<fmi2Byte> bytes(size);
  ASSERT_EQ(sim.plant.fmu.serialize(sim.plant.c, ps, bytes.data(), size), fmi2OK);
  fmi2FMUstate ps2 = nullptr;
  ASSERT_EQ(sim.plant.fmu.deserialize(sim.plant.c, bytes.data(), size, &ps2), fmi2OK);
  ASSERT_EQ(sim.plant.fmu.set_fmu_state(sim.plant.c, ps2), fmi2OK);
  for (long j = k; j < k + 2000; ++j) {
    ASSERT_EQ(sim.sample(static_cast<double>(j) * ts, ts, ref), first[static_cast<std::size_t>(j - k)]) << j;
  }
  // A truncated byte string is refused.
  fmi2FMUstate bad = nullptr;
  EXPECT_EQ(sim.plant.fmu.deserialize(sim.plant.c, bytes.data(), size - 1, &bad), fmi2Error);
  EXPECT_TRUE(sim.plant.log.contains("bytes"));
  sim.ctrl.fmu.free_fmu_state(sim.ctrl.c, &cs);
  sim.plant.fmu.free_fmu_state(sim.plant.c, &ps);
  sim.plant.fmu.free_fmu_state(sim.plant.c, &ps2);
  EXPECT_EQ(cs, nullptr);
}

// fmi2GetFMUstate and fmi2DeSerializeFMUstate into a state that exists already overwrite it in
// place (FMI 2.0: the same pointer comes back): restored, it gives the later point, not the one
// it held before.
TEST(FmuStates, AStateTakenAgainHoldsTheNewPoint) {
  const double ts = 1e-4;
  CoSim sim;
  sim.start();
  const ehs::Reference ref(ehs::paper_scenario().reference);
  long k = 0;
  for (; k < 1000; ++k) sim.sample(static_cast<double>(k) * ts, ts, ref);
  fmi2FMUstate cs = nullptr;
  fmi2FMUstate ps = nullptr;
  fmi2FMUstate ps_old = nullptr;
  ASSERT_EQ(sim.ctrl.fmu.get_fmu_state(sim.ctrl.c, &cs), fmi2OK);
  ASSERT_EQ(sim.plant.fmu.get_fmu_state(sim.plant.c, &ps), fmi2OK);
  ASSERT_EQ(sim.plant.fmu.get_fmu_state(sim.plant.c, &ps_old), fmi2OK);
  for (; k < 2000; ++k) sim.sample(static_cast<double>(k) * ts, ts, ref);
  const fmi2FMUstate cs_before = cs;
  ASSERT_EQ(sim.ctrl.fmu.get_fmu_state(sim.ctrl.c, &cs), fmi2OK);
  ASSERT_EQ(sim.plant.fmu.get_fmu_state(sim.plant.c, &ps), fmi2OK);
  EXPECT_EQ(cs, cs_before);
  std::vector<double> second;
  for (long j = k; j < k + 500; ++j) second.push_back(sim.sample(static_cast<double>(j) * ts, ts, ref));
  // The plant's state of t = 0.2 s into the state that held t = 0.1 s, through bytes.
  std::size_t size = 0;
  ASSERT_EQ(sim.plant.fmu.serialized_size(sim.plant.c, ps, &size), fmi2OK);
  std::vector<fmi2Byte> bytes(size);
  ASSERT_EQ(sim.plant.fmu.serialize(sim.plant.c, ps, bytes.data(), size), fmi2OK);
  const fmi2FMUstate old_before = ps_old;
  ASSERT_EQ(sim.plant.fmu.deserialize(sim.plant.c, bytes.data(), size, &ps_old), fmi2OK);
  EXPECT_EQ(ps_old, old_before);
  for (const fmi2FMUstate plant_state : {ps, ps_old}) {
    ASSERT_EQ(sim.ctrl.fmu.set_fmu_state(sim.ctrl.c, cs), fmi2OK);
    ASSERT_EQ(sim.plant.fmu.set_fmu_state(sim.plant.c, plant_state), fmi2OK);
    for (long j = k; j < k + 500; ++j) {
      ASSERT_EQ(sim.sample(static_cast<double>(j) * ts, ts, ref), second[static_cast<std::size_t>(j - k)]) << j;
    }
  }
  sim.ctrl.fmu.free_fmu_state(sim.ctrl.c, &cs);
  sim.plant.fmu.free_fmu_state(sim.plant.c, &ps);
  sim.plant.fmu.free_fmu_state(sim.plant.c, &ps_old);
}

TEST(Fmu, ResetStartsOver) {
  const double ts = 1e-4;
  const ehs::Reference ref(ehs::paper_scenario().reference);
  CoSim sim;
  sim.start();
  std::vector<double> first;
  for (long k = 0; k < 3000; ++k) first.push_back(sim.sample(static_cast<double>(k) * ts, ts, ref));
  for (Loaded* l : {&sim.ctrl, &sim.plant}) {
    ASSERT_EQ(l->fmu.reset(l->c), fmi2OK);
    ASSERT_EQ(l->init(), fmi2OK) << l->log.all();
  }
  for (long k = 0; k < 3000; ++k) ASSERT_EQ(sim.sample(static_cast<double>(k) * ts, ts, ref), first[static_cast<std::size_t>(k)]);
}

// ---- bad use: fmi2Error and a message, never a crash

TEST(FmuErrors, InstantiateRefusesAWrongGuidTypeOrResourceLocation) {
  Loaded c("ehs_controller");
  const std::string uri = c.fmu.resource_uri();
  EXPECT_EQ(c.fmu.instantiate("x", fmi2CoSimulation, "{00000000-0000-0000-0000-000000000000}", uri.c_str(), &c.cb,
                              fmi2False, fmi2False),
            nullptr);
  EXPECT_TRUE(c.log.contains("does not match")) << c.log.all();
  EXPECT_EQ(c.fmu.instantiate("x", fmi2ModelExchange, c.fmu.guid().c_str(), uri.c_str(), &c.cb, fmi2False, fmi2False),
            nullptr);
  EXPECT_TRUE(c.log.contains("Model Exchange")) << c.log.all();
  EXPECT_EQ(c.fmu.instantiate("x", fmi2CoSimulation, c.fmu.guid().c_str(), "file:///no/such/place", &c.cb, fmi2False,
                              fmi2False),
            nullptr);
  EXPECT_TRUE(c.log.contains("/no/such/place/scenario.toml")) << c.log.all();
  EXPECT_EQ(c.fmu.instantiate("x", fmi2CoSimulation, c.fmu.guid().c_str(), nullptr, &c.cb, fmi2False, fmi2False),
            nullptr);
  EXPECT_EQ(c.fmu.instantiate("", fmi2CoSimulation, c.fmu.guid().c_str(), uri.c_str(), &c.cb, fmi2False, fmi2False),
            nullptr);
  EXPECT_TRUE(c.log.contains("instance name")) << c.log.all();
}

TEST(FmuErrors, CallsOutOfOrderAreRefused) {
  Loaded c("ehs_controller");
  ASSERT_NE(c.make(), nullptr);
  EXPECT_EQ(c.fmu.do_step(c.c, 0.0, 1e-4, fmi2True), fmi2Error);
  EXPECT_TRUE(c.log.contains("fmi2DoStep: not allowed in instantiated")) << c.log.all();
  EXPECT_EQ(c.fmu.exit_initialization_mode(c.c), fmi2Error);
  double u = 0;
  const fmi2ValueReference vr = c.fmu.vr("u");
  EXPECT_EQ(c.fmu.get_real(c.c, &vr, 1, &u), fmi2Error);
  EXPECT_EQ(c.fmu.terminate(c.c), fmi2Error);
  ASSERT_EQ(c.init(), fmi2OK);
  EXPECT_EQ(c.fmu.setup_experiment(c.c, fmi2False, 0, 0, fmi2False, 0), fmi2Error);
  EXPECT_EQ(c.fmu.enter_initialization_mode(c.c), fmi2Error);
  ASSERT_EQ(c.fmu.terminate(c.c), fmi2OK);
  EXPECT_EQ(c.fmu.do_step(c.c, 0.0, 1e-4, fmi2True), fmi2Error);
  EXPECT_TRUE(c.log.contains("not allowed in terminated")) << c.log.all();
  // A NULL instance: an error, not a crash.
  EXPECT_EQ(c.fmu.do_step(nullptr, 0.0, 1e-4, fmi2True), fmi2Error);
  EXPECT_EQ(c.fmu.get_real(nullptr, &vr, 1, &u), fmi2Error);
}

TEST(FmuErrors, NonFiniteInputsAreRefusedAndChangeNothing) {
  Loaded c("ehs_controller");
  ASSERT_NE(c.make(), nullptr);
  ASSERT_EQ(c.init(), fmi2OK);
  ASSERT_EQ(c.set("y_d", 0.01), fmi2OK);
  const double u_before = c.get("u");
  for (const double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
    EXPECT_EQ(c.set("y", bad), fmi2Error);
  }
  EXPECT_TRUE(c.log.contains("fmi2SetReal: y = nan: must be finite")) << c.log.all();
  EXPECT_TRUE(c.log.contains("y = inf")) << c.log.all();
  EXPECT_EQ(c.get("u"), u_before);
  // Several at once: the bad one refuses them all.
  const fmi2ValueReference vrs[2] = {c.fmu.vr("y_d"), c.fmu.vr("p_L")};
  const double values[2] = {0.02, std::nan("")};
  EXPECT_EQ(c.fmu.set_real(c.c, vrs, 2, values), fmi2Error);
  EXPECT_EQ(c.get("y_d"), 0.01);
  // Unknown references and outputs.
  const fmi2ValueReference nowhere = 99999;
  double v = 1.0;
  EXPECT_EQ(c.fmu.set_real(c.c, &nowhere, 1, &v), fmi2Error);
  EXPECT_TRUE(c.log.contains("value reference 99999")) << c.log.all();
  EXPECT_EQ(c.set("u", 0.0), fmi2Error);
  EXPECT_TRUE(c.log.contains("u is an output")) << c.log.all();
}

TEST(FmuErrors, ParametersOutOfRangeAreRefusedAsEhsctlCheckSaysIt) {
  Loaded c("ehs_controller");
  ASSERT_NE(c.make(), nullptr);
  EXPECT_EQ(c.set("plant.mass_kg", -1.0), fmi2Error);
  // The words of `ehsctl check --set plant.mass_kg=-1`.
  EXPECT_TRUE(c.log.contains("plant.mass_kg = -1: must be finite and > 0")) << c.log.all();
  EXPECT_EQ(c.set("controller.k_e", 0.0), fmi2Error);
  EXPECT_TRUE(c.log.contains("controller.k_e = 0: must be finite and > 0")) << c.log.all();
  EXPECT_EQ(c.set("valve.spool_upper_m", -0.001), fmi2Error);
  // A good value is taken, and changes the law: doubling k_r doubles the k_r r term of p_Ld
  // (eq. 18), so u changes.
  ASSERT_EQ(c.init(), fmi2OK);
  ASSERT_EQ(c.set("y_d", 0.01), fmi2OK);
  const double u_paper = c.get("u");
  EXPECT_EQ(c.fmu.reset(c.c), fmi2OK);
  ASSERT_EQ(c.fmu.setup_experiment(c.c, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
  ASSERT_EQ(c.fmu.enter_initialization_mode(c.c), fmi2OK);
  const double k_r = c.get("controller.k_r");
  ASSERT_EQ(c.set("controller.k_r", 2.0 * k_r), fmi2OK);
  EXPECT_EQ(c.get("controller.k_r"), 2.0 * k_r);
  ASSERT_EQ(c.fmu.exit_initialization_mode(c.c), fmi2OK);
  ASSERT_EQ(c.set("y_d", 0.01), fmi2OK);
  EXPECT_NE(c.get("u"), u_paper);
  // Fixed parameters cannot change in step mode.
  EXPECT_EQ(c.set("plant.mass_kg", 4.0), fmi2Error);
  EXPECT_TRUE(c.log.contains("fixed parameter")) << c.log.all();
  // Booleans too.
  const fmi2ValueReference nn = c.fmu.vr("controller.nn_enabled");
  fmi2Boolean on = fmi2False;
  EXPECT_EQ(c.fmu.get_boolean(c.c, &nn, 1, &on), fmi2OK);
  EXPECT_EQ(on, fmi2True);
}

TEST(FmuErrors, StepsThatAreNotPositiveOrNotAtTheFmusTimeAreRefused) {
  Loaded p("ehs_plant");
  ASSERT_NE(p.make(), nullptr);
  ASSERT_EQ(p.init(), fmi2OK);
  EXPECT_EQ(p.fmu.do_step(p.c, 0.0, 0.0, fmi2True), fmi2Error);
  EXPECT_EQ(p.fmu.do_step(p.c, 0.0, -1e-4, fmi2True), fmi2Error);
  EXPECT_EQ(p.fmu.do_step(p.c, 0.0, std::nan(""), fmi2True), fmi2Error);
  EXPECT_TRUE(p.log.contains("communicationStepSize = -1e-04: must be finite and > 0")) << p.log.all();
  EXPECT_EQ(p.fmu.do_step(p.c, 1.0, 1e-4, fmi2True), fmi2Error);
  EXPECT_TRUE(p.log.contains("the FMU is at t = 0")) << p.log.all();
  EXPECT_EQ(p.fmu.do_step(p.c, 0.0, 1e-4, fmi2True), fmi2OK);
  EXPECT_EQ(p.fmu.cancel_step(p.c), fmi2Error);
  EXPECT_EQ(p.fmu.get_directional_derivative(p.c, nullptr, 0, nullptr, 0, nullptr, nullptr), fmi2Error);
  const fmi2String bogus[1] = {"noSuchCategory"};
  EXPECT_EQ(p.fmu.set_debug_logging(p.c, fmi2True, 1, bogus), fmi2Error);
}

// A diverging plant (RK4 with a step far past its stability limit) is an error, and the state
// machine then accepts only a restore or a reset.
TEST(FmuErrors, ADivergedPlantIsAnErrorState) {
  Loaded p("ehs_plant");
  ASSERT_NE(p.make(), nullptr);
  ASSERT_EQ(p.set("simulation.dt_s", 1e-2), fmi2OK);
  ASSERT_EQ(p.init(0.0, 1e3), fmi2OK) << p.log.all();
  ASSERT_EQ(p.set("u", 7.9e-3), fmi2OK);
  fmi2Status s = fmi2OK;
  double t = 0.0;
  for (int i = 0; i < 100 && s == fmi2OK; ++i, t += 1.0) s = p.fmu.do_step(p.c, t, 1.0, fmi2True);
  ASSERT_EQ(s, fmi2Error);
  EXPECT_TRUE(p.log.contains("left the finite numbers")) << p.log.all();
  EXPECT_EQ(p.fmu.do_step(p.c, t, 1.0, fmi2True), fmi2Error);
  EXPECT_TRUE(p.log.contains("not allowed in error")) << p.log.all();
  EXPECT_EQ(p.fmu.reset(p.c), fmi2OK);
  EXPECT_EQ(p.init(), fmi2OK);
}


// ---- saved states: every byte checked (regressions: a state with one byte flipped crashed
// the importer with a segfault or an uncaught std::bad_variant_access, and the plant FMU took
// a NaN state and then returned NaN with fmi2OK)

std::vector<fmi2Byte> serialized(Loaded& l, fmi2FMUstate s) {
  std::size_t size = 0;
  EXPECT_EQ(l.fmu.serialized_size(l.c, s, &size), fmi2OK);
  std::vector<fmi2Byte> bytes(size);
  EXPECT_EQ(l.fmu.serialize(l.c, s, bytes.data(), size), fmi2OK);
  return bytes;
}

// A state's bytes with the checksum made right again, as an attacker (or a fuzzer) would.
std::vector<fmi2Byte> resealed(std::vector<fmi2Byte> bytes) {
  auto* p = reinterpret_cast<unsigned char*>(bytes.data());
  ehs::fmi::state::store_u64(p + ehs::fmi::state::kChecksumOffset, ehs::fmi::state::checksum(p, bytes.size()));
  return bytes;
}

void put_f64(std::vector<fmi2Byte>& bytes, std::size_t at, double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, 8);
  ehs::fmi::state::store_u64(reinterpret_cast<unsigned char*>(bytes.data()) + at, bits);
}

std::size_t parameter_count(const Fmu& f) {
  std::size_t n = 0;
  for (auto at = f.xml().find("causality=\"parameter\""); at != std::string::npos;
       at = f.xml().find("causality=\"parameter\"", at + 1)) {
    ++n;
  }
  return n;
}

TEST(FmuStates, EveryFlippedByteIsRefusedAndChangesNothing) {
  for (const std::string model : {"ehs_controller", "ehs_plant", "ehs_reference"}) {
    Loaded l(model);
    ASSERT_NE(l.make(), nullptr);
    ASSERT_EQ(l.init(), fmi2OK);
    for (int k = 0; k < 10; ++k) ASSERT_EQ(l.fmu.do_step(l.c, k * 1e-4, 1e-4, fmi2True), fmi2OK);
    fmi2FMUstate s = nullptr;
    ASSERT_EQ(l.fmu.get_fmu_state(l.c, &s), fmi2OK);
    const std::vector<fmi2Byte> good = serialized(l, s);
    const fmi2ValueReference vr = 0;
    double before = 0;
    ASSERT_EQ(l.fmu.get_real(l.c, &vr, 1, &before), fmi2OK);
    for (std::size_t i = 0; i < good.size(); ++i) {
      for (const int bit : {0, 7}) {
        std::vector<fmi2Byte> bad = good;
        bad[i] = static_cast<fmi2Byte>(bad[i] ^ (1 << bit));
        fmi2FMUstate out = nullptr;
        ASSERT_EQ(l.fmu.deserialize(l.c, bad.data(), bad.size(), &out), fmi2Error) << model << " byte " << i;
        ASSERT_EQ(out, nullptr);
      }
    }
    EXPECT_TRUE(l.log.contains("fmi2DeSerializeFMUstate: the checksum does not match the bytes")) << l.log.all();
    EXPECT_TRUE(l.log.contains("fmi2DeSerializeFMUstate: the bytes are not an ehsctl FMU state")) << l.log.all();
    double after = 0;
    ASSERT_EQ(l.fmu.get_real(l.c, &vr, 1, &after), fmi2OK);
    EXPECT_EQ(after, before);
    // Truncated, extended, empty.
    fmi2FMUstate out = nullptr;
    EXPECT_EQ(l.fmu.deserialize(l.c, good.data(), good.size() - 1, &out), fmi2Error);
    std::vector<fmi2Byte> longer = good;
    longer.push_back(0);
    EXPECT_EQ(l.fmu.deserialize(l.c, longer.data(), longer.size(), &out), fmi2Error);
    EXPECT_EQ(l.fmu.deserialize(l.c, good.data(), 0, &out), fmi2Error);
    EXPECT_EQ(out, nullptr);
    // The good bytes still restore.
    ASSERT_EQ(l.fmu.deserialize(l.c, good.data(), good.size(), &out), fmi2OK) << l.log.all();
    EXPECT_EQ(l.fmu.set_fmu_state(l.c, out), fmi2OK);
    EXPECT_EQ(l.fmu.free_fmu_state(l.c, &out), fmi2OK);
    EXPECT_EQ(l.fmu.free_fmu_state(l.c, &s), fmi2OK);
  }
}

// Behind a valid checksum every field is checked still: finiteness, every enum and index in
// range, the parameters as `ehsctl check` checks them.
TEST(FmuStates, FieldsOutOfRangeAreRefusedBehindAValidChecksum) {
  Loaded p("ehs_plant");
  ASSERT_NE(p.make(), nullptr);
  ASSERT_EQ(p.init(), fmi2OK);
  ASSERT_EQ(p.fmu.do_step(p.c, 0.0, 1e-4, fmi2True), fmi2OK);
  fmi2FMUstate s = nullptr;
  ASSERT_EQ(p.fmu.get_fmu_state(p.c, &s), fmi2OK);
  const std::vector<fmi2Byte> good = serialized(p, s);
  // The layout (ehs/fmi/fmu.cpp): header 40, phase 1, has_model 1, time 8, 4 + 6 ports,
  // 4 + parameters, 4 + 8 plant states (the rig's places: y, ẏ, four of the cylinder's, two of
  // the spool's), plant time.
  const std::size_t params_at = 40 + 1 + 1 + 8 + 4 + 6 * 8 + 4;
  const std::size_t x_at = params_at + 8 * parameter_count(p.fmu) + 4;
  ASSERT_EQ(good.size(), x_at + 8 * 8 + 8);
  const auto refused = [&](std::vector<fmi2Byte> bytes, const std::string& message) {
    fmi2FMUstate out = nullptr;
    bytes = resealed(std::move(bytes));
    EXPECT_EQ(p.fmu.deserialize(p.c, bytes.data(), bytes.size(), &out), fmi2Error) << message;
    EXPECT_TRUE(p.log.contains(message)) << p.log.all();
    EXPECT_EQ(out, nullptr);
  };
  std::vector<fmi2Byte> b = good;
  put_f64(b, x_at, std::nan(""));
  refused(b, "fmi2DeSerializeFMUstate: byte " + std::to_string(x_at) + ": a plant state: nan: must be finite");
  b = good;
  put_f64(b, x_at + 8 * 5, 1.0);  // the paper's plant has 3 states
  refused(b, "this plant has 3 states; the others are 0");
  b = good;
  b[40] = 9;
  refused(b, "byte 40: the phase: 9: must be 1 (initialization mode), 2 (step mode) or 3 (terminated)");
  b = good;
  b[41] = 2;
  refused(b, "byte 41: has_model: 2: must be 0 or 1");
  b = good;
  b[41] = 0;
  refused(b, "a state in step mode has its model");
  b = good;
  put_f64(b, 42, HUGE_VAL);
  refused(b, "byte 42: the time: inf: must be finite");
  b = good;
  put_f64(b, params_at, -1.0);  // plant.mass_kg, the first parameter
  refused(b, "the state's parameters: plant.mass_kg = -1: must be finite and > 0");
  b = good;
  b.push_back(0);
  ehs::fmi::state::store_u64(reinterpret_cast<unsigned char*>(b.data()) + 16, b.size());
  refused(b, "1 bytes follow the last field");
  // The controller: the law's index.
  Loaded c("ehs_controller");
  ASSERT_NE(c.make(), nullptr);
  ASSERT_EQ(c.init(), fmi2OK);
  fmi2FMUstate cs = nullptr;
  ASSERT_EQ(c.fmu.get_fmu_state(c.c, &cs), fmi2OK);
  std::vector<fmi2Byte> cb = serialized(c, cs);
  // 18 fixed ports and the kMaxLawSignals = 6 slots of a law's own signals.
  const std::size_t law_at = 40 + 1 + 1 + 8 + 4 + (18 + 6) * 8 + 4 + 8 * parameter_count(c.fmu);
  cb[law_at] = 7;
  cb = resealed(cb);
  fmi2FMUstate out = nullptr;
  EXPECT_EQ(c.fmu.deserialize(c.c, cb.data(), cb.size(), &out), fmi2Error);
  EXPECT_TRUE(c.log.contains("the law's index: 7: this FMU's controller (robust_nn_backstepping) is law 0")) << c.log.all();
  // A plant's state given to the controller.
  EXPECT_EQ(c.fmu.deserialize(c.c, good.data(), good.size(), &out), fmi2Error);
  EXPECT_TRUE(c.log.contains("the state is of FMU kind 1, this FMU is kind 0")) << c.log.all();
  p.fmu.free_fmu_state(p.c, &s);
  c.fmu.free_fmu_state(c.c, &cs);
}

// The state holds the parameters: restored, they come back with the dynamic state (a state of
// the initialization mode restored after a reset gives back the k_r set before it).
TEST(FmuStates, AStateRestoresTheParametersToo) {
  Loaded c("ehs_controller");
  ASSERT_NE(c.make(), nullptr);
  ASSERT_EQ(c.fmu.setup_experiment(c.c, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
  ASSERT_EQ(c.fmu.enter_initialization_mode(c.c), fmi2OK);
  const double k_r = c.get("controller.k_r");
  ASSERT_EQ(c.set("controller.k_r", 2.0 * k_r), fmi2OK);
  fmi2FMUstate s = nullptr;
  ASSERT_EQ(c.fmu.get_fmu_state(c.c, &s), fmi2OK);
  ASSERT_EQ(c.fmu.reset(c.c), fmi2OK);
  ASSERT_EQ(c.fmu.set_fmu_state(c.c, s), fmi2OK) << c.log.all();
  EXPECT_EQ(c.get("controller.k_r"), 2.0 * k_r);
  ASSERT_EQ(c.fmu.exit_initialization_mode(c.c), fmi2OK) << c.log.all();
  ASSERT_EQ(c.set("y_d", 0.01), fmi2OK);
  const double u_doubled = c.get("u");
  EXPECT_TRUE(std::isfinite(u_doubled));
  c.fmu.free_fmu_state(c.c, &s);
}

// fmi2Component and fmi2FMUstate are handles: freed twice, freed then used, or of the wrong
// kind, they are refused (regression: fmi2FreeInstance twice aborted in glibc).
TEST(FmuStates, FreedAndForeignHandlesAreRefused) {
  Loaded p("ehs_plant");
  ASSERT_NE(p.make(), nullptr);
  ASSERT_EQ(p.init(), fmi2OK);
  fmi2FMUstate s = nullptr;
  ASSERT_EQ(p.fmu.get_fmu_state(p.c, &s), fmi2OK);
  fmi2FMUstate copy = s;
  ASSERT_EQ(p.fmu.free_fmu_state(p.c, &s), fmi2OK);
  EXPECT_EQ(s, nullptr);
  EXPECT_EQ(p.fmu.free_fmu_state(p.c, &copy), fmi2Error);
  EXPECT_TRUE(p.log.contains("fmi2FreeFMUstate: FMUstate = 0x")) << p.log.all();
  EXPECT_TRUE(p.log.contains("is not a live fmi2FMUstate (freed already")) << p.log.all();
  EXPECT_EQ(p.fmu.set_fmu_state(p.c, copy), fmi2Error);
  std::size_t size = 0;
  EXPECT_EQ(p.fmu.serialized_size(p.c, copy, &size), fmi2Error);
  // A component passed as a state, a state as a component.
  EXPECT_EQ(p.fmu.set_fmu_state(p.c, reinterpret_cast<fmi2FMUstate>(p.c)), fmi2Error);
  EXPECT_TRUE(p.log.contains("is an fmi2Component, not an fmi2FMUstate")) << p.log.all();
  ASSERT_EQ(p.fmu.get_fmu_state(p.c, &s), fmi2OK);
  EXPECT_EQ(p.fmu.do_step(reinterpret_cast<fmi2Component>(s), 0.0, 1e-4, fmi2True), fmi2Error);
  // A state left unfreed goes with its instance; the instance freed twice, then used.
  fmi2Component c = p.c;
  p.fmu.free_instance(c);
  p.c = nullptr;
  p.fmu.free_instance(c);
  EXPECT_EQ(p.fmu.do_step(c, 0.0, 1e-4, fmi2True), fmi2Error);
  const fmi2ValueReference vr = 0;
  double v = 0;
  EXPECT_EQ(p.fmu.get_real(c, &vr, 1, &v), fmi2Error);
  EXPECT_EQ(p.fmu.free_fmu_state(c, &s), fmi2Error);
  // A pointer the FMU never returned.
  double local = 0;
  EXPECT_EQ(p.fmu.do_step(reinterpret_cast<fmi2Component>(&local), 0.0, 1e-4, fmi2True), fmi2Error);
  p.fmu.free_instance(reinterpret_cast<fmi2Component>(&local));
}

// Finite but huge steps are refused at once, naming the limit (regression: the plant FMU's
// fmi2DoStep(c, 0, 1e6) ran for hours).
TEST(FmuErrors, HugeStepsAreRefusedAndChangeNothing) {
  Loaded p("ehs_plant");
  ASSERT_NE(p.make(), nullptr);
  ASSERT_EQ(p.init(), fmi2OK);
  ASSERT_EQ(p.set("u", 1e-3), fmi2OK);
  ASSERT_EQ(p.fmu.do_step(p.c, 0.0, 1e-4, fmi2True), fmi2OK);
  const double y = p.get("y");
  for (const double h : {1e6, 1e300}) {
    EXPECT_EQ(p.fmu.do_step(p.c, 1e-4, h, fmi2True), fmi2Error) << h;
  }
  EXPECT_TRUE(p.log.contains("fmi2DoStep: communicationStepSize = 1e+06: takes 1e+11 RK4 sub-steps of simulation.dt_s "
                             "= 1e-05 s; a step takes at most 1e+07"))
      << p.log.all();
  EXPECT_EQ(p.get("y"), y);
  EXPECT_EQ(p.fmu.do_step(p.c, 1e-4, 1e-4, fmi2True), fmi2OK);  // still in step mode
  Loaded c("ehs_controller");
  ASSERT_NE(c.make(), nullptr);
  ASSERT_EQ(c.init(), fmi2OK);
  EXPECT_EQ(c.fmu.do_step(c.c, 0.0, 1e300, fmi2True), fmi2Error);
  EXPECT_TRUE(c.log.contains("fmi2DoStep: communicationStepSize = 1e+300: the controller's states advance by explicit "
                             "Euler over at most 1 s a step"))
      << c.log.all();
  Loaded r("ehs_reference");
  ASSERT_NE(r.make(), nullptr);
  ASSERT_EQ(r.fmu.setup_experiment(r.c, fmi2False, 0, 1e308, fmi2False, 0), fmi2OK);
  ASSERT_EQ(r.fmu.enter_initialization_mode(r.c), fmi2OK);
  ASSERT_EQ(r.fmu.exit_initialization_mode(r.c), fmi2OK);
  EXPECT_EQ(r.fmu.do_step(r.c, 1e308, 1e-4, fmi2True), fmi2Error);  // t + h == t
  EXPECT_TRUE(r.log.contains("does not move the time t = 1e+308")) << r.log.all();
  EXPECT_EQ(r.fmu.do_step(r.c, 1e308, 1e308, fmi2True), fmi2Error);  // t + h == inf
  double t = 0;
  ASSERT_EQ(r.fmu.get_real_status(r.c, fmi2LastSuccessfulTime, &t), fmi2OK);
  EXPECT_EQ(t, 1e308);
}

// controller.weight_bound = inf (the paper's: no projection) reads as DBL_MAX, the start value
// modelDescription.xml declares: fmi2GetReal gives nothing that is not finite with fmi2OK.
TEST(FmuErrors, NoValueThatIsNotFiniteComesWithFmi2OK) {
  Loaded c("ehs_controller");
  ASSERT_NE(c.make(), nullptr);
  ASSERT_EQ(c.fmu.setup_experiment(c.c, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
  ASSERT_EQ(c.fmu.enter_initialization_mode(c.c), fmi2OK);
  EXPECT_EQ(c.get("controller.weight_bound"), std::numeric_limits<double>::max());
}

}  // namespace
