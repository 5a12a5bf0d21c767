// The C API (ehs.h) through libehs.so: creation with every problem returned, update() equal
// to the C++ law it wraps, output() equal to update() without advancing, states, faults, the
// plant's step against the sampled loop's RK4, and NULL or non-finite arguments refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>

#include "ehs/c/ehs.h"
#include "ehs/core/control/robust_nn_backstepping.hpp"
#include "ehs/core/sim/run.hpp"
#include "ehs/io/scenario_file.hpp"

namespace {

// The header promises noexcept to C++ callers.
static_assert(noexcept(ehs_controller_update(nullptr, nullptr, nullptr, 0.0, nullptr, nullptr)));
static_assert(noexcept(ehs_controller_create(nullptr, nullptr)));
static_assert(noexcept(ehs_plant_step(nullptr, 0.0, 0.0)));

struct ControllerPtr {
  explicit ControllerPtr(ehs_controller* c) : p(c) {}
  ~ControllerPtr() { ehs_controller_free(p); }
  ehs_controller* p;
};

TEST(CApi, VersionMatchesTheHeader) {
  EXPECT_EQ(ehs_version_number(), EHS_VERSION_MAJOR * 10000U + EHS_VERSION_MINOR * 100U + EHS_VERSION_PATCH);
  EXPECT_EQ(std::string(ehs_version()),
            std::to_string(EHS_VERSION_MAJOR) + "." + std::to_string(EHS_VERSION_MINOR) + "." +
                std::to_string(EHS_VERSION_PATCH));
}

TEST(CApi, ARefusedScenarioReturnsEveryProblem) {
  ehs_error* error = nullptr;
  ehs_controller* c = ehs_controller_create("[plant]\nmass_kg = -3\n[controller]\nk_e = 0\n", &error);
  ASSERT_EQ(c, nullptr);
  ASSERT_NE(error, nullptr);
  ASSERT_EQ(ehs_error_count(error), 2U) << ehs_error_text(error);
  EXPECT_STREQ(ehs_error_key(error, 0), "plant.mass_kg");
  EXPECT_NE(std::string(ehs_error_message(error, 0)).find("scenario:2:1: plant.mass_kg = -3: must be finite and > 0"),
            std::string::npos)
      << ehs_error_message(error, 0);
  EXPECT_STREQ(ehs_error_key(error, 1), "controller.k_e");
  EXPECT_EQ(ehs_error_message(error, 2), nullptr);
  EXPECT_NE(std::string(ehs_error_text(error)).find('\n'), std::string::npos);
  ehs_error_free(error);
  // A syntax error, a missing file, and a NULL error pointer (the caller does not want it).
  error = nullptr;
  EXPECT_EQ(ehs_plant_create("[plant\n", &error), nullptr);
  ASSERT_NE(error, nullptr);
  EXPECT_STREQ(ehs_error_key(error, 0), "");
  ehs_error_free(error);
  error = nullptr;
  EXPECT_EQ(ehs_trajectory_create_from_file("/no/such/scenario.toml", &error), nullptr);
  ASSERT_NE(error, nullptr);
  EXPECT_NE(std::string(ehs_error_text(error)).find("/no/such/scenario.toml"), std::string::npos);
  ehs_error_free(error);
  EXPECT_EQ(ehs_controller_create("[plant]\nmass_kg = -3\n", nullptr), nullptr);
  EXPECT_EQ(ehs_controller_create_from_file(nullptr, nullptr), nullptr);
}

// A controller made from a scenario in continuous mode warns that it runs its law sampled
// (gains tuned continuously can saturate nearly all the time so); a sampled scenario does not.
TEST(CApi, AContinuousScenarioWarnsThatTheControllerIsSampled) {
  ControllerPtr continuous(ehs_controller_create("", nullptr));  // the paper's: continuous
  ASSERT_NE(continuous.p, nullptr);
  const std::string w = ehs_controller_warning(continuous.p);
  EXPECT_NE(w.find("simulation.mode = \"continuous\""), std::string::npos) << w;
  EXPECT_NE(w.find("sample_time_s = 0.0001 s"), std::string::npos) << w;
  ControllerPtr sampled(ehs_controller_create("[simulation]\nmode = \"sampled\"\n", nullptr));
  ASSERT_NE(sampled.p, nullptr);
  EXPECT_STREQ(ehs_controller_warning(sampled.p), "");
  EXPECT_EQ(ehs_controller_warning(nullptr), nullptr);
}

// update() is the law's own SampledController::update: the same u, signals and states.
TEST(CApi, UpdateIsTheLawsUpdate) {
  ControllerPtr c(ehs_controller_create("", nullptr));
  ASSERT_NE(c.p, nullptr);
  EXPECT_STREQ(ehs_controller_type(c.p), "robust_nn_backstepping");
  EXPECT_EQ(ehs_controller_sample_time(c.p), 1e-4);
  const ehs::Scenario s = ehs::paper_scenario();
  ehs::RobustNnBackstepping law(s.config<ehs::RobustNnConfig>(), s.plant);
  law.reset();
  for (int k = 0; k < 200; ++k) {
    const double t = k * 1e-4;
    const ehs_measurement m{1e-3 * std::sin(t), 1e-3 * std::cos(t), 1e5 * std::sin(3 * t)};
    const ehs_reference_sample r{3.5e-3 + 1e-3 * t, 1e-3, 0.0, 0.0};
    double u = 0;
    ehs_signals sig{};
    double u_peek = 0;
    ASSERT_EQ(ehs_controller_output(c.p, &m, &r, &u_peek, nullptr), EHS_OK);
    ASSERT_EQ(ehs_controller_update(c.p, &m, &r, 1e-4, &u, &sig), EHS_OK);
    const double u_law = law.update({m.y_m, m.y_dot_m_s, m.p_L_pa}, {r.y_d_m, r.y_d_dot_m_s, 0, 0}, 1e-4);
    ASSERT_EQ(u, u_law) << k;
    ASSERT_EQ(u_peek, u) << k;
    ASSERT_EQ(sig.w_hat, law.signals().w_hat);
    ASSERT_EQ(sig.z_pa, law.signals().z_pa);
    ASSERT_EQ(sig.saturation, u > 7.9e-3 ? 1 : (u < -7.9e-3 ? -1 : 0));
    double w = 0;
    ASSERT_EQ(ehs_controller_get_state(c.p, &w, 1), EHS_OK);
    ASSERT_EQ(w, law.states()[0]);
  }
}

TEST(CApi, StatesCanBeReadSetAndReset) {
  ControllerPtr c(ehs_controller_create("", nullptr));
  ASSERT_EQ(ehs_controller_state_count(c.p), 1U);
  EXPECT_STREQ(ehs_controller_state_name(c.p, 0), "w_hat");
  EXPECT_EQ(ehs_controller_state_name(c.p, 1), nullptr);
  const double w = 0.25;
  ASSERT_EQ(ehs_controller_set_state(c.p, &w, 1), EHS_OK);
  double got = 0;
  ASSERT_EQ(ehs_controller_get_state(c.p, &got, 1), EHS_OK);
  EXPECT_EQ(got, 0.25);
  // A warm start changes u: δ̂ = ŵσ enters eq. (25).
  const ehs_measurement m{0, 0, 0};
  const ehs_reference_sample r{3.5e-3, 0, 0, 0};
  double u_warm = 0, u_cold = 0;
  ASSERT_EQ(ehs_controller_output(c.p, &m, &r, &u_warm, nullptr), EHS_OK);
  ehs_controller_reset(c.p);
  ASSERT_EQ(ehs_controller_get_state(c.p, &got, 1), EHS_OK);
  EXPECT_EQ(got, 0.0);
  ASSERT_EQ(ehs_controller_output(c.p, &m, &r, &u_cold, nullptr), EHS_OK);
  EXPECT_NE(u_warm, u_cold);
  // Wrong length, non-finite values: refused, nothing changed.
  const double two[2] = {1, 2};
  EXPECT_EQ(ehs_controller_set_state(c.p, two, 2), EHS_INVALID_ARGUMENT);
  const double nan = std::nan("");
  EXPECT_EQ(ehs_controller_set_state(c.p, &nan, 1), EHS_INVALID_ARGUMENT);
  EXPECT_EQ(ehs_controller_get_state(c.p, &got, 0), EHS_INVALID_ARGUMENT);
  // The PID has two states, the plain backstepping none.
  ControllerPtr pid(ehs_controller_create("[controller]\ntype = \"pid\"\n", nullptr));
  ASSERT_NE(pid.p, nullptr);
  EXPECT_EQ(ehs_controller_state_count(pid.p), 2U);
  EXPECT_STREQ(ehs_controller_state_name(pid.p, 1), "x_f");
  ControllerPtr bs(ehs_controller_create("[controller]\ntype = \"backstepping\"\n", nullptr));
  ASSERT_NE(bs.p, nullptr);
  EXPECT_EQ(ehs_controller_state_count(bs.p), 0U);
  EXPECT_EQ(ehs_controller_get_state(bs.p, nullptr, 0), EHS_OK);
}

// A law's own signals by index: the PID's four terms, whose sum is the u update() returned
// (v = K_p e + x_I + D + K_ff ẏ_d, pid.hpp); the paper's law has none.
TEST(CApi, ALawsOwnSignalsAreReadByIndexAndAddUpToItsCommand) {
  ControllerPtr pid(ehs_controller_create("[controller]\ntype = \"pid\"\n", nullptr));
  ASSERT_NE(pid.p, nullptr);
  ASSERT_EQ(ehs_controller_signal_count(pid.p), 4U);
  EXPECT_STREQ(ehs_controller_signal_name(pid.p, 0), "pid_p");
  EXPECT_STREQ(ehs_controller_signal_name(pid.p, 3), "pid_ff");
  EXPECT_STREQ(ehs_controller_signal_unit(pid.p, 1), "m");
  EXPECT_EQ(ehs_controller_signal_name(pid.p, 4), nullptr);
  // e = 20 µm: v ≈ 75·2e-5 + 0.55·0.004 = 3.7 mm, inside the spool's ±7.9 mm, so x_I integrates K_i e.
  const ehs_measurement m{0.01198, 0.001, 2e5};
  const ehs_reference_sample r{0.012, 0.004, 0, 0};
  double u = 0;
  double x[4] = {};
  for (int k = 0; k < 3; ++k) ASSERT_EQ(ehs_controller_update(pid.p, &m, &r, 1e-3, &u, nullptr), EHS_OK);
  ASSERT_EQ(ehs_controller_get_signals(pid.p, x, 4), EHS_OK);
  EXPECT_NEAR(x[0] + x[1] + x[2] + x[3], u, 1e-15);
  EXPECT_NEAR(x[0], 75.0 * 2e-5, 1e-15);  // K_p e with the default K_p = 75
  EXPECT_DOUBLE_EQ(x[3], 0.55 * 0.004);  // K_ff ẏ_d with the default K_ff = 0.55 s
  EXPECT_GT(x[1], 0.0);                  // x_I has integrated a positive error
  EXPECT_LT(u, 7.9e-3);
  EXPECT_EQ(ehs_controller_get_signals(pid.p, x, 3), EHS_INVALID_ARGUMENT);
  ControllerPtr paper(ehs_controller_create("", nullptr));
  EXPECT_EQ(ehs_controller_signal_count(paper.p), 0U);
  EXPECT_EQ(ehs_controller_get_signals(paper.p, nullptr, 0), EHS_OK);
}

TEST(CApi, NonFiniteInputsHoldUAndNullsAreRefused) {
  ControllerPtr c(ehs_controller_create("", nullptr));
  const ehs_measurement m{0, 0, 0};
  const ehs_reference_sample r{3.5e-3, 0, 0, 0};
  double u = 0;
  ehs_signals sig{};
  ASSERT_EQ(ehs_controller_update(c.p, &m, &r, 1e-4, &u, &sig), EHS_OK);
  const double u_good = u;
  for (const double bad : {std::nan(""), HUGE_VAL, 1e308}) {
    const ehs_measurement mb{bad, 0, 0};
    EXPECT_EQ(ehs_controller_update(c.p, &mb, &r, 1e-4, &u, &sig), EHS_HELD) << bad;
    EXPECT_EQ(u, u_good);
    EXPECT_EQ(sig.fault, 1);
  }
  EXPECT_EQ(ehs_controller_fault_count(c.p), 3U);
  EXPECT_EQ(ehs_controller_update(nullptr, &m, &r, 1e-4, &u, nullptr), EHS_INVALID_ARGUMENT);
  EXPECT_EQ(ehs_controller_update(c.p, nullptr, &r, 1e-4, &u, nullptr), EHS_INVALID_ARGUMENT);
  EXPECT_EQ(ehs_controller_update(c.p, &m, nullptr, 1e-4, &u, nullptr), EHS_INVALID_ARGUMENT);
  EXPECT_EQ(ehs_controller_update(c.p, &m, &r, 1e-4, nullptr, nullptr), EHS_INVALID_ARGUMENT);
  EXPECT_EQ(ehs_controller_update(c.p, &m, &r, -1e-4, &u, nullptr), EHS_INVALID_ARGUMENT);
  EXPECT_EQ(ehs_controller_update(c.p, &m, &r, std::nan(""), &u, nullptr), EHS_INVALID_ARGUMENT);
  EXPECT_EQ(ehs_controller_type(nullptr), nullptr);
  EXPECT_TRUE(std::isnan(ehs_controller_sample_time(nullptr)));
  ehs_controller_free(nullptr);
  ehs_controller_reset(nullptr);
}

// The plant's step is sampled mode's: RK4 sub-steps of dt with u held. Against the sampled
// run of the same scenario with the controller replaced by its recorded u (first 50 ms).
TEST(CApi, PlantStepIsTheSampledLoopsIntegration) {
  ehs::Scenario s = ehs::io::builtin_scenario(std::vector<ehs::io::Override>{"simulation.mode=sampled"});
  s.sim.duration_s = 0.05;
  s.sim.output_interval_s = 1e-4;
  s.windows = {{0.0, 0.05}};
  std::vector<ehs::Sample> rows;
  auto sink = [&rows](const ehs::Sample& x) { rows.push_back(x); };
  ASSERT_EQ(ehs::run_scenario(s, sink).sim.status, ehs::SimStatus::ok);
  ehs_plant* p = ehs_plant_create("", nullptr);
  ASSERT_NE(p, nullptr);
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    ehs_measurement m{};
    ASSERT_EQ(ehs_plant_measure(p, &m), EHS_OK);
    ASSERT_EQ(m.y_m, rows[k].x.y_m) << k;
    ASSERT_EQ(m.p_L_pa, rows[k].x.p_L_pa) << k;
    ASSERT_EQ(ehs_plant_saturate(p, rows[k].signals.u_m), rows[k].u_sat_m);
    ASSERT_EQ(ehs_plant_step(p, rows[k].signals.u_m, 1e-4), EHS_OK);
  }
  EXPECT_NEAR(ehs_plant_time(p), 0.05, 1e-12);
  // A step that is not a multiple of dt takes equal sub-steps: 2.5e-5 s = 3 of 8.33e-6 s.
  ehs_plant_reset(p);
  ASSERT_EQ(ehs_plant_step(p, 1e-3, 2.5e-5), EHS_OK);
  EXPECT_NEAR(ehs_plant_time(p), 2.5e-5, 1e-18);
  ehs_measurement m{};
  ehs_plant_measure(p, &m);
  EXPECT_GT(m.p_L_pa, 0.0);  // a positive spool opening pressurises chamber 1: p_L rises
  // An external force against the piston decelerates it.
  ehs_plant_reset(p);
  ASSERT_EQ(ehs_plant_set_external_force(p, 500.0), EHS_OK);
  ASSERT_EQ(ehs_plant_step(p, 0.0, 1e-3), EHS_OK);
  ehs_plant_measure(p, &m);
  EXPECT_LT(m.y_dot_m_s, 0.0);  // eq. (1): m ÿ = ... − F_L
  EXPECT_EQ(ehs_plant_step(p, 0.0, 0.0), EHS_INVALID_ARGUMENT);
  EXPECT_EQ(ehs_plant_step(p, std::nan(""), 1e-4), EHS_INVALID_ARGUMENT);
  EXPECT_EQ(ehs_plant_set_external_force(p, HUGE_VAL), EHS_INVALID_ARGUMENT);
  const ehs_measurement bad{std::nan(""), 0, 0};
  EXPECT_EQ(ehs_plant_set_state(p, &bad), EHS_INVALID_ARGUMENT);
  ehs_plant_free(p);
}

TEST(CApi, ThePlantNamesItsComponentsStates) {
  // The paper's plant: y, y_dot, p_L, and get_state gives what set_state put.
  ehs_plant* paper = ehs_plant_create("", nullptr);
  ASSERT_NE(paper, nullptr);
  ASSERT_EQ(ehs_plant_state_count(paper), 3U);
  EXPECT_STREQ(ehs_plant_state_name(paper, 2), "p_L");
  EXPECT_STREQ(ehs_plant_state_unit(paper, 2), "Pa");
  EXPECT_EQ(ehs_plant_state_name(paper, 3), nullptr);
  const ehs_measurement at{0.02, 0.01, 12e5};
  ASSERT_EQ(ehs_plant_set_state(paper, &at), EHS_OK);
  double x3[3] = {};
  ASSERT_EQ(ehs_plant_get_state(paper, x3, 3), EHS_OK);
  EXPECT_EQ(x3[0], 0.02);
  EXPECT_EQ(x3[1], 0.01);
  EXPECT_EQ(x3[2], 12e5);
  EXPECT_EQ(ehs_plant_get_state(paper, x3, 2), EHS_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ehs_last_error()).find("the plant has 3 states"), std::string::npos) << ehs_last_error();
  EXPECT_EQ(ehs_plant_get_state(paper, nullptr, 3), EHS_INVALID_ARGUMENT);
  ehs_plant_free(paper);

  // Two chambers and a second-order spool: y, y_dot, p_A, p_B, void_A, void_B, x_v, x_v_dot
  // (a chamber's void: the oil it lost at the cavitation floor, 0 at rest). At rest with
  // p_L = 12 bar and α = A_B/A_A = 1/2, p_T = 0, p_s = 40 bar, chamber_pressures_at_rest gives
  // by hand p_A = (p_L + α³ p_s)/(1 + α³) = (12 + 5)/(9/8) bar = 136/9 bar, p_B = (p_A − p_L)/α.
  ehs_plant* rig = ehs_plant_create(
      "[plant]\nmodel = \"two_chamber\"\narea_b_m2 = 1.005e-4\n[valve]\ndynamics = \"second_order\"\n", nullptr);
  ASSERT_NE(rig, nullptr) << ehs_last_error();
  ASSERT_EQ(ehs_plant_state_count(rig), 8U);
  const char* names[] = {"y", "y_dot", "p_A", "p_B", "void_A", "void_B", "x_v", "x_v_dot"};
  for (size_t i = 0; i < 8; ++i) EXPECT_STREQ(ehs_plant_state_name(rig, i), names[i]) << i;
  EXPECT_STREQ(ehs_plant_state_unit(rig, 4), "m³");
  EXPECT_STREQ(ehs_plant_state_unit(rig, 7), "m/s");
  ASSERT_EQ(ehs_plant_set_state(rig, &at), EHS_OK);
  double x8[8] = {};
  ASSERT_EQ(ehs_plant_get_state(rig, x8, 8), EHS_OK);
  const double p_A = 136e5 / 9.0;
  EXPECT_NEAR(x8[2], p_A, 1e-9 * p_A);
  EXPECT_NEAR(x8[3], (p_A - 12e5) / 0.5, 1e-9 * p_A);
  for (size_t i = 4; i < 8; ++i) EXPECT_EQ(x8[i], 0.0) << i;
  ehs_plant_free(rig);

  // The paper's cylinder with a first-order spool: y, y_dot, p_L, x_v (the unused places of
  // the rig's state are not states).
  ehs_plant* first = ehs_plant_create("[valve]\ndynamics = \"first_order\"\n", nullptr);
  ASSERT_NE(first, nullptr) << ehs_last_error();
  ASSERT_EQ(ehs_plant_state_count(first), 4U);
  EXPECT_STREQ(ehs_plant_state_name(first, 2), "p_L");
  EXPECT_STREQ(ehs_plant_state_name(first, 3), "x_v");
  ASSERT_EQ(ehs_plant_step(first, 2e-3, 1e-3), EHS_OK);
  double x4[4] = {};
  ASSERT_EQ(ehs_plant_get_state(first, x4, 4), EHS_OK);
  // τ ẋ_v = u − x_v from 0 with u = 2 mm held: x_v(1 ms) = 2 mm (1 − e^(−1/1.6)); RK4's error
  // at dt = 1e-5 s is far below 1e-9 relative.
  EXPECT_NEAR(x4[3], 2e-3 * (1.0 - std::exp(-1e-3 / 1.6e-3)), 1e-9 * 2e-3);
  EXPECT_EQ(ehs_plant_state_count(nullptr), 0U);
  ehs_plant_free(first);
}

TEST(CApi, TrajectoryIsTheScenariosReference) {
  ehs_trajectory* r = ehs_trajectory_create("", nullptr);
  ASSERT_NE(r, nullptr);
  const ehs::Reference ref(ehs::paper_scenario().reference);
  for (const double t : {0.0, 1.3, 22.5, 40.0}) {
    ehs_reference_sample x{};
    ASSERT_EQ(ehs_trajectory_sample(r, t, &x), EHS_OK);
    EXPECT_EQ(x.y_d_m, ref.sample(t).y_m);
    EXPECT_EQ(x.y_d_dddot_m_s3, ref.sample(t).dddy_m_s3);
  }
  EXPECT_EQ(ehs_trajectory_duration(r), 40.0);
  ehs_reference_sample x{};
  EXPECT_EQ(ehs_trajectory_sample(r, std::nan(""), &x), EHS_INVALID_ARGUMENT);
  ehs_trajectory_free(r);
}

}  // namespace

namespace {

bool last_error_has(const std::string& text) { return std::string(ehs_last_error()).find(text) != std::string::npos; }

// Handles are values of the library's table, checked on entry: NULL, freed (a second free
// included), another kind's and never-issued values are refused with a message, and none of
// these reads freed memory (this test runs under AddressSanitizer too). Regressions: a second
// ehs_controller_free or ehs_error_free aborted in glibc, ehs_controller_update on a freed
// handle returned EHS_OK, and a plant passed as a controller crashed.
TEST(CApiHandles, FreedForeignAndWrongKindHandlesAreRefused) {
  const ehs_measurement m{0, 0, 0};
  const ehs_reference_sample r{3.5e-3, 0, 0, 0};
  double u = 0;
  ehs_controller* c = ehs_controller_create("", nullptr);
  ASSERT_NE(c, nullptr);
  ASSERT_EQ(ehs_controller_update(c, &m, &r, 1e-4, &u, nullptr), EHS_OK);
  ehs_controller_free(c);
  EXPECT_EQ(ehs_controller_update(c, &m, &r, 1e-4, &u, nullptr), EHS_INVALID_ARGUMENT);
  EXPECT_TRUE(last_error_has("ehs_controller_update: controller = 0x")) << ehs_last_error();
  EXPECT_TRUE(last_error_has("is not a live ehs_controller (freed already")) << ehs_last_error();
  ehs_controller_free(c);  // a second free: refused, nothing happens
  EXPECT_TRUE(last_error_has("ehs_controller_free: controller = 0x")) << ehs_last_error();
  // Every function refuses it, each in its own way.
  EXPECT_EQ(ehs_controller_type(c), nullptr);
  EXPECT_TRUE(std::isnan(ehs_controller_sample_time(c)));
  EXPECT_EQ(ehs_controller_state_count(c), 0U);
  EXPECT_EQ(ehs_controller_state_name(c, 0), nullptr);
  EXPECT_EQ(ehs_controller_fault_count(c), 0U);
  EXPECT_EQ(ehs_controller_output(c, &m, &r, &u, nullptr), EHS_INVALID_ARGUMENT);
  double w = 0;
  EXPECT_EQ(ehs_controller_get_state(c, &w, 1), EHS_INVALID_ARGUMENT);
  EXPECT_EQ(ehs_controller_set_state(c, &w, 1), EHS_INVALID_ARGUMENT);
  ehs_controller_reset(c);
  EXPECT_TRUE(last_error_has("ehs_controller_reset")) << ehs_last_error();

  // The slot comes back for the next create, under a new generation: the old handle stays
  // refused while the new one works.
  ehs_controller* again = ehs_controller_create("", nullptr);
  ASSERT_NE(again, nullptr);
  EXPECT_NE(again, c);
  EXPECT_EQ(ehs_controller_update(c, &m, &r, 1e-4, &u, nullptr), EHS_INVALID_ARGUMENT);
  EXPECT_EQ(ehs_controller_update(again, &m, &r, 1e-4, &u, nullptr), EHS_OK);

  // A plant passed as a controller, and a controller as a plant or a trajectory.
  ehs_plant* p = ehs_plant_create("", nullptr);
  ASSERT_NE(p, nullptr);
  auto* p_as_c = reinterpret_cast<ehs_controller*>(p);
  EXPECT_EQ(ehs_controller_update(p_as_c, &m, &r, 1e-4, &u, nullptr), EHS_INVALID_ARGUMENT);
  EXPECT_TRUE(last_error_has("is an ehs_plant, not an ehs_controller")) << ehs_last_error();
  ehs_controller_free(p_as_c);  // refused: the plant is still there
  EXPECT_EQ(ehs_plant_step(p, 0.0, 1e-4), EHS_OK);
  EXPECT_EQ(ehs_plant_step(reinterpret_cast<ehs_plant*>(again), 0.0, 1e-4), EHS_INVALID_ARGUMENT);
  EXPECT_TRUE(last_error_has("is an ehs_controller, not an ehs_plant")) << ehs_last_error();
  ehs_reference_sample x{};
  EXPECT_EQ(ehs_trajectory_sample(reinterpret_cast<ehs_trajectory*>(p), 0.0, &x), EHS_INVALID_ARGUMENT);

  // Values the library never returned: an address of the caller's and a small integer.
  double local = 0;
  auto* stack = reinterpret_cast<ehs_controller*>(&local);
  EXPECT_EQ(ehs_controller_update(stack, &m, &r, 1e-4, &u, nullptr), EHS_INVALID_ARGUMENT);
  EXPECT_EQ(ehs_controller_update(reinterpret_cast<ehs_controller*>(std::uintptr_t{0x1234}), &m, &r, 1e-4, &u, nullptr),
            EHS_INVALID_ARGUMENT);
  ehs_controller_free(stack);
  EXPECT_EQ(ehs_controller_update(nullptr, &m, &r, 1e-4, &u, nullptr), EHS_INVALID_ARGUMENT);
  EXPECT_TRUE(last_error_has("ehs_controller_update: controller is NULL")) << ehs_last_error();

  // An error freed twice.
  ehs_error* e = nullptr;
  EXPECT_EQ(ehs_controller_create("[plant]\nmass_kg = -3\n", &e), nullptr);
  ASSERT_NE(e, nullptr);
  EXPECT_TRUE(last_error_has("ehs_controller_create: the scenario was refused: scenario:2:1: plant.mass_kg = -3"))
      << ehs_last_error();
  EXPECT_EQ(ehs_error_count(e), 1U);
  ehs_error_free(e);
  EXPECT_EQ(ehs_error_count(e), 0U);
  EXPECT_STREQ(ehs_error_text(e), "");
  ehs_error_free(e);
  EXPECT_TRUE(last_error_has("ehs_error_free: error = 0x")) << ehs_last_error();

  ehs_plant_free(p);
  ehs_controller_free(again);
}

// Finite but huge steps: the work is bounded and the state is left as it was (regressions:
// ehs_plant_step(p, u, 1e9) ran without bound; ehs_controller_update with dt_s = 1e300
// returned EHS_OK with ŵ = −6.4e300, and then inf).
TEST(CApiSteps, HugeStepsAreRefusedAndChangeNothing) {
  ehs_plant* p = ehs_plant_create("", nullptr);
  ASSERT_NE(p, nullptr);
  ASSERT_EQ(ehs_plant_step(p, 1e-3, 1e-3), EHS_OK);
  ehs_measurement before{};
  ASSERT_EQ(ehs_plant_measure(p, &before), EHS_OK);
  for (const double h : {1e9, 1e6, 100.000001, 1e300}) {
    EXPECT_EQ(ehs_plant_step(p, 1e-3, h), EHS_INVALID_ARGUMENT) << h;
    EXPECT_TRUE(last_error_has("RK4 sub-steps of simulation.dt_s = 1e-05 s; at most 10000000 (EHS_PLANT_MAX_SUBSTEPS)"))
        << ehs_last_error();
  }
  EXPECT_EQ(ehs_plant_time(p), 1e-3);
  ehs_measurement after{};
  ASSERT_EQ(ehs_plant_measure(p, &after), EHS_OK);
  EXPECT_EQ(after.y_m, before.y_m);
  EXPECT_EQ(after.p_L_pa, before.p_L_pa);
  // A long step within the limit is taken (1e5 sub-steps of dt).
  ehs_plant_reset(p);
  ASSERT_EQ(ehs_plant_step(p, 0.0, 1.0), EHS_OK);
  // A step that does not move the time is refused too.
  EXPECT_EQ(ehs_plant_step(p, 0.0, 1e-300), EHS_INVALID_ARGUMENT);
  EXPECT_TRUE(last_error_has("does not move the plant's time")) << ehs_last_error();
  EXPECT_EQ(ehs_plant_time(p), 1.0);
  ehs_plant_free(p);

  ehs_controller* c = ehs_controller_create("", nullptr);
  ASSERT_NE(c, nullptr);
  const ehs_measurement m{1e-3, 1e-3, 1e5};
  const ehs_reference_sample r{3.5e-3, 1e-3, 0, 0};
  double u = 0;
  ASSERT_EQ(ehs_controller_update(c, &m, &r, 1e-4, &u, nullptr), EHS_OK);
  double w_before = 0;
  ASSERT_EQ(ehs_controller_get_state(c, &w_before, 1), EHS_OK);
  const double u_before = u;
  for (const double dt : {1e300, 1.0000001, 1e3}) {
    EXPECT_EQ(ehs_controller_update(c, &m, &r, dt, &u, nullptr), EHS_INVALID_ARGUMENT) << dt;
    EXPECT_TRUE(last_error_has("must be finite, >= 0 and <= 1 s (EHS_CONTROLLER_MAX_DT_S)")) << ehs_last_error();
  }
  EXPECT_EQ(u, u_before);
  double w = 0;
  ASSERT_EQ(ehs_controller_get_state(c, &w, 1), EHS_OK);
  EXPECT_EQ(w, w_before);
  EXPECT_EQ(ehs_controller_fault_count(c), 0U);
  EXPECT_EQ(ehs_controller_update(c, &m, &r, 1.0, &u, nullptr), EHS_OK);  // the limit itself
  ASSERT_EQ(ehs_controller_get_state(c, &w, 1), EHS_OK);
  EXPECT_TRUE(std::isfinite(w));
  ehs_controller_free(c);
}

// Every refusal says which function, which argument, its value and what is allowed.
TEST(CApiMessages, EachRefusalNamesTheFunctionTheArgumentAndTheValue) {
  ehs_controller* c = ehs_controller_create("", nullptr);
  ASSERT_NE(c, nullptr);
  const ehs_measurement m{0, 0, 0};
  const ehs_reference_sample r{3.5e-3, 0, 0, 0};
  double u = 0;
  EXPECT_EQ(ehs_controller_update(c, &m, &r, -1e-4, &u, nullptr), EHS_INVALID_ARGUMENT);
  EXPECT_TRUE(last_error_has("ehs_controller_update: dt_s = -1e-04: must be finite, >= 0")) << ehs_last_error();
  EXPECT_EQ(ehs_controller_update(c, nullptr, &r, 1e-4, &u, nullptr), EHS_INVALID_ARGUMENT);
  EXPECT_TRUE(last_error_has("ehs_controller_update: measurement is NULL")) << ehs_last_error();
  const ehs_measurement bad{0, std::nan(""), 0};
  EXPECT_EQ(ehs_controller_update(c, &bad, &r, 1e-4, &u, nullptr), EHS_HELD);
  EXPECT_TRUE(last_error_has("ehs_controller_update: measurement->y_dot_m_s = nan: must be finite; u is held"))
      << ehs_last_error();
  const double two[2] = {0, 0};
  EXPECT_EQ(ehs_controller_set_state(c, two, 2), EHS_INVALID_ARGUMENT);
  EXPECT_TRUE(last_error_has("ehs_controller_set_state: n = 2: the controller has 1 states")) << ehs_last_error();
  const double inf = HUGE_VAL;
  EXPECT_EQ(ehs_controller_set_state(c, &inf, 1), EHS_INVALID_ARGUMENT);
  EXPECT_TRUE(last_error_has("ehs_controller_set_state: x[0] = inf: must be finite")) << ehs_last_error();
  EXPECT_EQ(ehs_controller_state_name(c, 3), nullptr);
  EXPECT_TRUE(last_error_has("ehs_controller_state_name: i = 3")) << ehs_last_error();
  ehs_controller_free(c);
  ehs_plant* p = ehs_plant_create("", nullptr);
  EXPECT_EQ(ehs_plant_step(p, std::nan(""), 1e-4), EHS_INVALID_ARGUMENT);
  EXPECT_TRUE(last_error_has("ehs_plant_step: u_m = nan")) << ehs_last_error();
  EXPECT_EQ(ehs_plant_step(p, 0.0, -1.0), EHS_INVALID_ARGUMENT);
  EXPECT_TRUE(last_error_has("ehs_plant_step: h_s = -1: must be finite and > 0")) << ehs_last_error();
  EXPECT_EQ(ehs_plant_set_external_force(p, -HUGE_VAL), EHS_INVALID_ARGUMENT);
  EXPECT_TRUE(last_error_has("ehs_plant_set_external_force: force_n = -inf: must be finite")) << ehs_last_error();
  EXPECT_TRUE(std::isnan(ehs_plant_saturate(p, std::nan(""))));
  EXPECT_TRUE(last_error_has("ehs_plant_saturate: u_m = nan")) << ehs_last_error();
  ehs_plant_free(p);
  EXPECT_EQ(ehs_controller_create_from_file(nullptr, nullptr), nullptr);
  EXPECT_TRUE(last_error_has("ehs_controller_create_from_file: path is NULL")) << ehs_last_error();
}

}  // namespace
