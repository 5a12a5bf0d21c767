// Sensor realism (sampled mode) and the load profile F_L(t).
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/model/actuator.hpp"
#include "ehs/core/model/load.hpp"
#include "ehs/core/sim/run.hpp"
#include "ehs/core/sim/sensor.hpp"

namespace ehs {
namespace {

TEST(Sensor, QuantisationAndDelayByHand) {
  SensorSpec s;
  s.quantum_y_m = 1e-5;
  s.quantum_p_L_pa = 1e3;
  s.delay_samples = 1;
  Sensor sensor(s);
  // 1.234567 mm → 123 steps of 10 µm = 1.23 mm; 2.6e5 + 499 Pa → 260 kPa; ẏ untouched.
  const Measurement first = sensor.read({1.234567e-3, 0.5, 2.60499e5});
  EXPECT_DOUBLE_EQ(first.y_m, 1.23e-3);  // k = 0: the first reading itself
  EXPECT_DOUBLE_EQ(first.p_L_pa, 2.6e5);
  EXPECT_EQ(first.v_m_s, 0.5);
  const Measurement second = sensor.read({2e-3, 0.7, 0.0});
  EXPECT_DOUBLE_EQ(second.y_m, 1.23e-3);  // one sample late
  EXPECT_EQ(second.v_m_s, 0.5);
  EXPECT_DOUBLE_EQ(sensor.read({0.0, 0.0, 0.0}).y_m, 2e-3);
}

TEST(Sensor, NoiseHasItsStandardDeviationAndIsSeeded) {
  SensorSpec s;
  s.noise_y_m = 1e-5;
  s.seed = 42;
  Sensor a(s), b(s), other_run(s, 1);
  double sum = 0, sum2 = 0;
  bool same = true, differs = false;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double x = a.read({0.0, 0.0, 0.0}).y_m;
    same = same && x == b.read({0.0, 0.0, 0.0}).y_m;
    differs = differs || x != other_run.read({0.0, 0.0, 0.0}).y_m;
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  // The sample σ of 20000 normals is within 3 % of σ with probability > 0.999 (its relative
  // standard error is 1/√(2n) = 0.5 %); the mean within 5σ/√n.
  EXPECT_NEAR(sd, 1e-5, 3e-7);
  EXPECT_NEAR(mean, 0.0, 5e-5 / std::sqrt(n));
  EXPECT_TRUE(same);
  EXPECT_TRUE(differs);
}

TEST(Sensor, RejectsBadSettings) {
  SensorSpec s;
  s.delay_samples = 2;
  s.noise_v_m_s = -1;
  check::Problems p;
  s.validate(p);
  ASSERT_EQ(p.items().size(), 2u);
  EXPECT_EQ(p.items()[0].field, "sensor.noise_v_m_s");
  EXPECT_EQ(p.items()[1].message(), "sensor.delay_samples = 2: must be 0 or 1");
}

TEST(LoadProfile, ForceByHand) {
  LoadProfile step{.type = LoadType::step, .step_n = 150.0, .step_time_s = 2.0};
  EXPECT_EQ(step.force_n(1.999, 10.0), 10.0);
  EXPECT_EQ(step.force_n(2.0, 10.0), 160.0);
  LoadProfile sine{.type = LoadType::sinusoid, .amplitude_n = 50.0, .frequency_hz = 0.5};
  EXPECT_NEAR(sine.force_n(0.5, 0.0), 50.0, 1e-12);  // sin(2π·0.5·0.5) = sin(π/2)
  // eq. (1): m ÿ = −b ẏ − k y + A_p p_L − F_L, at rest with p_L = 0: ÿ = −F_L/m
  ActuatorParams p;
  const Actuator plant(p, step);
  StateDerivative d;
  plant.derivatives(3.0, State{}, 0.0, d);
  EXPECT_NEAR(d.dv_m_s2, -150.0 / p.mass_kg, 1e-12);
  plant.derivatives(1.0, State{}, 0.0, d);
  EXPECT_EQ(d.dv_m_s2, 0.0);
}

// A table load: F₀ + ΔF(t), ΔF interpolated between the samples as a csv reference's y_d.
TEST(LoadProfile, TableByHand) {
  LoadProfile load;
  load.interpolation = TableInterpolation::linear;
  const std::vector<double> t_s = {0.0, 1.0, 3.0};
  const std::vector<double> force_n = {0.0, 100.0, -100.0};  // ΔF
  load.set_table(t_s, force_n);
  EXPECT_EQ(load.type, LoadType::csv);
  EXPECT_DOUBLE_EQ(load.force_n(0.5, 10.0), 60.0);   // 10 + 100·0.5
  EXPECT_DOUBLE_EQ(load.force_n(2.0, 10.0), 10.0);   // 10 + (100 − 200·0.5)
  EXPECT_DOUBLE_EQ(load.force_n(5.0, 10.0), -90.0);  // held at the last sample
  // eq. (1) at rest with p_L = 0: ÿ = −F_L/m, F_L = ΔF(0.5 s) = 50 N
  ActuatorParams p;
  const Actuator plant(p, load);
  StateDerivative d;
  plant.derivatives(0.5, State{}, 0.0, d);
  EXPECT_NEAR(d.dv_m_s2, -50.0 / p.mass_kg, 1e-12);
  // pchip through the same samples: ΔF(0.5) stays within [0, 100] and differs from linear
  load.interpolation = TableInterpolation::pchip;
  check::Problems stale;
  load.validate(stale);  // the interpolant was built as linear
  ASSERT_EQ(stale.items().size(), 1u);
  EXPECT_EQ(stale.items()[0].field, "load.interpolation");
  load.set_table(t_s, force_n);
  EXPECT_GT(load.force_n(0.5, 0.0), 0.0);
  EXPECT_LT(load.force_n(0.5, 0.0), 100.0);
  EXPECT_NE(load.force_n(0.5, 0.0), 50.0);
  // bad samples are refused under load.file
  try {
    load.set_table({0.0, 0.0, 3.0}, force_n);
    ADD_FAILURE() << "times that do not increase were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("load.file"), std::string::npos) << e.what();
  }
  LoadProfile none{.type = LoadType::csv};
  check::Problems missing;
  none.validate(missing);
  ASSERT_EQ(missing.items().size(), 1u);
  EXPECT_NE(missing.items()[0].message().find("needs the CSV file of t, F_L"), std::string::npos)
      << missing.items()[0].message();
}

// A noisy, quantised, delayed sensor changes the run, deterministically, and the controller
// never sees NaN; continuous mode refuses sensor settings.
TEST(Sensor, SampledRunIsReproducibleAndContinuousModeRefusesIt) {
  Scenario s = paper_scenario(true);
  s.sim.mode = SimMode::sampled;
  s.sim.duration_s = 2.0;
  s.windows = {{1.0, 2.0}};
  s.controller_type = ControllerType::of<Pid>();
  NullSink sink;
  const auto clean = run_scenario(s, sink);
  s.sensor.noise_y_m = 2e-6;
  s.sensor.quantum_y_m = 1e-6;
  s.sensor.delay_samples = 1;
  const auto noisy1 = run_scenario(s, sink);
  const auto noisy2 = run_scenario(s, sink);
  EXPECT_EQ(noisy1.metrics.rms_error_m, noisy2.metrics.rms_error_m);
  EXPECT_NE(noisy1.metrics.rms_error_m, clean.metrics.rms_error_m);
  EXPECT_GT(noisy1.metrics.chattering_index, clean.metrics.chattering_index);
  EXPECT_EQ(noisy1.sim.status, SimStatus::ok);
  s.sim.mode = SimMode::continuous;
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace ehs
