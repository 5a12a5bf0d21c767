// The experiment signals of `ehsctl excite`: the PRBS is a maximum-length sequence for every
// register it may use, balanced, and repeated in whole periods; the multisine is zero-mean.
#include "ehs/fit/excitation.hpp"
#include "ehs/core/model/rig_actuator.hpp"
#include "ehs/fit/closed_loop_experiment.hpp"
#include "ehs/fit/dry_run.hpp"
#include "ehs/io/scenario_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <set>
#include <string>

#include <gtest/gtest.h>

namespace {

using ehs::fit::MaximumLengthSequence;

// Every register runs through all 2^n − 1 non-zero states before it repeats (so its
// polynomial is primitive), and a period holds 2^(n−1) ones and 2^(n−1) − 1 zeros.
TEST(Prbs, EveryRegisterIsMaximalAndBalanced) {
  for (int n = ehs::fit::kMinPrbsRegister; n <= ehs::fit::kMaxPrbsRegister; ++n) {
    MaximumLengthSequence m(n, 0);
    const std::uint32_t start = m.state();
    const std::uint64_t period = (std::uint64_t{1} << n) - 1u;
    std::uint64_t ones = 0;
    std::uint64_t steps = 0;
    do {
      ones += m.next() ? 1u : 0u;
      ++steps;
    } while (m.state() != start && steps <= period);
    EXPECT_EQ(steps, period) << "register of " << n << " bits";
    EXPECT_EQ(ones, std::uint64_t{1} << (n - 1)) << "register of " << n << " bits";
  }
}

// A register of 4 bits, x^4 + x^3 + 1, by hand: from state 0001 the feedback is bit 3 XOR
// bit 2 (x^4, x^3), so the states run 0001 0010 0100 1001 0011 0110 1101 1010 0101 1011 0111
// 1111 1110 1100 1000 and back: all 15.
TEST(Prbs, FourBitRegisterByHand) {
  MaximumLengthSequence m(4, 0);
  const std::uint32_t expected[] = {0b0010, 0b0100, 0b1001, 0b0011, 0b0110, 0b1101, 0b1010, 0b0101,
                                    0b1011, 0b0111, 0b1111, 0b1110, 0b1100, 0b1000, 0b0001};
  for (const std::uint32_t s : expected) {
    (void)m.next();
    EXPECT_EQ(m.state(), s);
  }
}

TEST(Prbs, RegisterIsTheLongestWholePeriod) {
  EXPECT_EQ(ehs::fit::prbs_register_length(7), 3);
  EXPECT_EQ(ehs::fit::prbs_register_length(14), 3);
  EXPECT_EQ(ehs::fit::prbs_register_length(15), 4);
  EXPECT_EQ(ehs::fit::prbs_register_length(4001), 11);  // 2047 ≤ 4001 < 4095
  EXPECT_EQ(ehs::fit::prbs_register_length(4095), 12);
  EXPECT_EQ(ehs::fit::prbs_register_length(1), 3);
  EXPECT_EQ(ehs::fit::prbs_register_length(std::uint64_t{1} << 40), 24);
  EXPECT_THROW((void)ehs::fit::primitive_taps(2), std::invalid_argument);
  EXPECT_THROW((void)ehs::fit::primitive_taps(25), std::invalid_argument);
}

// At the defaults (±2 mm, one bit every 2.5 ms for 10 s: 4001 bits, the 11-bit register's
// 2047-bit period and a part), the levels balance: each whole period has one more +2 mm bit,
// and the part is the first 1954 bits of a period, itself near balance.
TEST(Prbs, DefaultSignalIsBalancedAndPeriodic) {
  ehs::fit::ExcitationSpec spec;
  spec.kind = ehs::fit::ExcitationKind::prbs;
  const auto e = ehs::fit::make_excitation(spec);
  ASSERT_EQ(e.u_m.size(), 10001u);
  std::size_t plus = 0;
  std::size_t minus = 0;
  for (const double u : e.u_m) {
    ASSERT_TRUE(u == spec.amplitude_m || u == -spec.amplitude_m) << u;
    (u > 0.0 ? plus : minus) += 1;
  }
  // 10001 rows, 2.5 rows a bit: the mean level is within a few per cent of zero.
  const double mean = (static_cast<double>(plus) - static_cast<double>(minus)) / static_cast<double>(e.u_m.size());
  EXPECT_LT(std::abs(mean), 0.05) << plus << " rows at + against " << minus << " at −";
  // The sequence repeats after 2047 bits = 5.1175 s: rows 2.5 ms · 2047 / 1 ms apart agree.
  // 2047 bits are 5117.5 rows, so compare bit by bit at the bits' middles instead.
  const double bit_s = 1.0 / (2.0 * spec.f_max_hz);
  for (std::size_t b = 0; b + 2047 < 4000; b += 7) {
    const auto row = [&](std::size_t bit) {
      return static_cast<std::size_t>(std::floor((static_cast<double>(bit) + 0.5) * bit_s * spec.sample_rate_hz));
    };
    ASSERT_EQ(e.u_m[row(b)], e.u_m[row(b + 2047)]) << "bit " << b;
  }
}

// The valve experiment: ±amplitude, switching every 1/(2 f_max) = 25 ms at f_max = 20 Hz (25
// rows at 1 kHz), the first step up; every whole period sums to zero.
TEST(Steps, ASquareWaveOfTheAmplitude) {
  ehs::fit::ExcitationSpec spec;
  spec.kind = ehs::fit::ExcitationKind::steps;
  spec.amplitude_m = 5e-4;
  spec.f_max_hz = 20.0;
  spec.duration_s = 1.0;
  spec.validate({});
  const auto e = ehs::fit::make_excitation(spec);
  ASSERT_EQ(e.u_m.size(), 1001u);
  for (std::size_t i = 0; i < e.u_m.size(); ++i) {
    const double want = (i / 25) % 2 == 0 ? 5e-4 : -5e-4;
    ASSERT_EQ(e.u_m[i], want) << "row " << i;
  }
  EXPECT_NEAR(std::accumulate(e.u_m.begin(), e.u_m.begin() + 1000, 0.0), 0.0, 1e-15);
}

// The friction experiment: 8 openings 100^(1/7) apart from a/100 to a, each held 1/16 of the
// run one way, then as long the other: rows 0-62 at +a/100, 63-124 at −a/100 (16 holds of
// 62.5 rows at 1 kHz for 1 s), ..., the last hold at −a; each pair sums to (nearly) zero.
TEST(Friction, OpeningsTwoDecadesApartHeldBothWays) {
  ehs::fit::ExcitationSpec spec;
  spec.kind = ehs::fit::ExcitationKind::friction;
  spec.amplitude_m = 4e-3;
  spec.duration_s = 1.0;
  spec.validate({});
  const auto e = ehs::fit::make_excitation(spec);
  ASSERT_EQ(e.u_m.size(), 1001u);
  EXPECT_DOUBLE_EQ(e.u_m[0], 4e-5);
  EXPECT_DOUBLE_EQ(e.u_m[62], 4e-5);
  EXPECT_DOUBLE_EQ(e.u_m[63], -4e-5);
  EXPECT_DOUBLE_EQ(e.u_m[125], 4e-5 * std::pow(100.0, 1.0 / 7.0));
  EXPECT_DOUBLE_EQ(e.u_m[1000], -4e-3);
  double biggest = 0.0, net = 0.0;
  for (const double u : e.u_m) {
    biggest = std::max(biggest, std::abs(u));
    net += u;
  }
  EXPECT_DOUBLE_EQ(biggest, 4e-3);
  // The holds have 62 or 63 rows, so the net is at most one row of each level.
  EXPECT_LT(std::abs(net), 2.0 * 4e-3);
  // Too short for 16 holds of 10 rows: refused, naming both settings.
  spec.duration_s = 0.1;
  spec.sample_rate_hz = 1000.0;
  try {
    spec.validate({});
    ADD_FAILURE() << "a friction experiment of 6 rows a hold was accepted";
  } catch (const ehs::ArgumentError& err) {
    EXPECT_NE(std::string(err.what()).find("16 holds"), std::string::npos) << err.what();
  }
  EXPECT_EQ(ehs::fit::parse_excitation_kind("friction"), ehs::fit::ExcitationKind::friction);
  EXPECT_THROW((void)ehs::fit::parse_excitation_kind("ramp"), ehs::ArgumentError);
}

TEST(Multisine, ZeroMeanWithinThePeak) {
  ehs::fit::ExcitationSpec spec;
  const auto e = ehs::fit::make_excitation(spec);
  double peak = 0.0;
  for (const double u : e.u_m) peak = std::max(peak, std::abs(u));
  EXPECT_NEAR(peak, spec.amplitude_m, 1e-15);
  const double mean = std::accumulate(e.u_m.begin(), e.u_m.end() - 1, 0.0) / static_cast<double>(e.u_m.size() - 1);
  EXPECT_LT(std::abs(mean), 1e-6 * spec.amplitude_m);
}

}  // namespace

namespace ehs::fit {
namespace {

// excite --log on a scenario whose plant is beyond eqs. (1)-(2): its log is the scenario's own
// plant under the command, here checked against RK4 steps of the RigActuator written out in the
// test (the command held from row to row), and it differs from the paper's plant's log.
TEST(DryRun, ARigPlantIsSimulatedWhole) {
  const std::vector<io::Override> sets = {io::Override("valve.dynamics=\"first_order\"", "test"),
                                          io::Override("valve.time_constant_s=0.005", "test"),
                                          io::Override("friction.model=\"stribeck\"", "test"),
                                          io::Override("initial_state.y_m=0.029", "test")};
  const Scenario rig = io::builtin_scenario(sets);
  const std::vector<io::Override> paper_sets = {io::Override("initial_state.y_m=0.029", "test")};
  const Scenario paper = io::builtin_scenario(paper_sets);
  ExcitationSpec spec;
  spec.duration_s = 0.2;
  spec.f_min_hz = 5.0;
  spec.f_max_hz = 100.0;
  const Excitation e = make_excitation(spec);
  const DryRun d = dry_run(rig, e);
  ASSERT_EQ(d.response.y_m.size(), e.t_s.size());

  // The same plant by hand: RK4 at the scenario's dt, u held over each row.
  const RigActuator plant(rig.plant, rig.load);
  RigActuator::StateVector x = plant.initial(rig.sim.initial_state);
  const double dt = rig.sim.dt_s;
  const double period = e.t_s[1] - e.t_s[0];
  const auto steps = static_cast<int>(std::llround(period / dt));
  double worst = 0.0;
  double t = 0.0;
  for (std::size_t i = 0; i < e.t_s.size(); ++i) {
    worst = std::max(worst, std::abs(plant.outputs(x).y_m - d.response.y_m[i]));
    for (int j = 0; j < steps && i + 1 < e.t_s.size(); ++j) {
      RigActuator::StateVector k1, k2, k3, k4, tmp;
      const double u = e.u_m[i];
      plant.derivatives(t, x, u, k1);
      for (std::size_t c = 0; c < x.size(); ++c) tmp[c] = x[c] + 0.5 * dt * k1[c];
      plant.derivatives(t + 0.5 * dt, tmp, u, k2);
      for (std::size_t c = 0; c < x.size(); ++c) tmp[c] = x[c] + 0.5 * dt * k2[c];
      plant.derivatives(t + 0.5 * dt, tmp, u, k3);
      for (std::size_t c = 0; c < x.size(); ++c) tmp[c] = x[c] + dt * k3[c];
      plant.derivatives(t + dt, tmp, u, k4);
      for (std::size_t c = 0; c < x.size(); ++c) x[c] += dt / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
      t += dt;
    }
  }
  EXPECT_LT(worst, 1e-12) << "the dry run is not the rig plant under the held command";

  // The lag and the friction change the log: it is not eqs. (1)-(2)'s.
  const DryRun p = dry_run(paper, e);
  double diff = 0.0;
  for (std::size_t i = 0; i < e.t_s.size(); ++i) diff = std::max(diff, std::abs(p.response.y_m[i] - d.response.y_m[i]));
  EXPECT_GT(diff, 1e-6) << "a 5 ms spool lag and Stribeck friction left y within 1 µm of the paper plant's";
}

// The reference of excite --closed-loop: harmonics of 1/duration inside the band (all of
// them when few, 16 log-spaced when many), its peak excursion the asked amplitude, found
// here on a grid of 1e-5 s (400 points a period of the highest harmonic: a grid's extreme
// is within (π/400)²/2 ≈ 3e-5 of the true one), y_d(0) at the piston where it fits.
double excursion_peak(const MultiSineParams& p, double duration_s, double& lo, double& hi) {
  const MultiSine ref(p);
  lo = 1e300;
  hi = -1e300;
  for (int i = 0; i <= static_cast<int>(std::llround(duration_s / 1e-5)); ++i) {
    const double y = ref.sample(i * 1e-5).y_m;
    lo = std::min(lo, y);
    hi = std::max(hi, y);
  }
  return std::max(p.offset_m - lo, hi - p.offset_m);
}

TEST(ClosedLoopExperiment, TheReferenceHoldsHarmonicsOfTheBandAtTheAskedPeak) {
  ExcitationSpec spec;
  spec.duration_s = 4.0;
  spec.f_min_hz = 0.5;
  spec.f_max_hz = 10.0;
  spec.amplitude_m = 2e-3;
  const MultiSineParams p = closed_loop_reference(spec, 0.029, 0.058);
  ASSERT_EQ(p.frequencies_hz.size(), kMaxClosedLoopHarmonics);  // 39 harmonics in the band: 16 of them
  for (std::size_t j = 0; j < p.frequencies_hz.size(); ++j) {
    const double k = p.frequencies_hz[j] * spec.duration_s;
    EXPECT_NEAR(k, std::round(k), 1e-9) << "component " << j << " is not a harmonic of 1/duration";
    EXPECT_GE(p.frequencies_hz[j], spec.f_min_hz - 1e-12);
    EXPECT_LE(p.frequencies_hz[j], spec.f_max_hz + 1e-12);
    if (j > 0) {
      EXPECT_GT(p.frequencies_hz[j], p.frequencies_hz[j - 1]);
    }
    EXPECT_EQ(p.amplitudes_m[j], p.amplitudes_m[0]);
  }
  EXPECT_DOUBLE_EQ(p.frequencies_hz.front(), 0.5);
  EXPECT_DOUBLE_EQ(p.frequencies_hz.back(), 10.0);
  double lo = 0.0;
  double hi = 0.0;
  const double peak = excursion_peak(p, spec.duration_s, lo, hi);
  EXPECT_LE(peak, spec.amplitude_m * (1.0 + 1e-12));
  EXPECT_GE(peak, spec.amplitude_m * (1.0 - 1e-4));
  EXPECT_NEAR(MultiSine(p).sample(0.0).y_m, 0.029, 1e-15) << "y_d(0) is not where the piston starts";

  // From y = 0 the excursion cannot start there: it is moved up until it touches 0.
  const MultiSineParams low = closed_loop_reference(spec, 0.0, 0.058);
  (void)excursion_peak(low, spec.duration_s, lo, hi);
  EXPECT_GE(lo, -1e-15);
  EXPECT_LT(lo, 1e-4 * spec.amplitude_m);

  // Five harmonics in the band: all five, at 1/duration apart.
  spec.duration_s = 2.0;
  spec.f_min_hz = 1.0;
  spec.f_max_hz = 3.0;
  const MultiSineParams few = closed_loop_reference(spec, 0.029, 0.058);
  ASSERT_EQ(few.frequencies_hz.size(), 5u);
  for (std::size_t j = 0; j < 5; ++j) EXPECT_DOUBLE_EQ(few.frequencies_hz[j], 1.0 + 0.5 * static_cast<double>(j));
}

// The log of a closed-loop experiment is the plant under its logged command: the fit's own
// RK4 (simulate_response, not the loop's code) driven open loop by the logged u_sat, held
// from row to row, gives the logged y and p_L back. And the loop tracked its reference.
TEST(ClosedLoopExperiment, TheLogIsThePlantUnderTheLoggedCommand) {
  const std::vector<io::Override> sets = {io::Override("initial_state.y_m=0.029", "test"),
                                          io::Override("plant.mass_kg=3.9", "test")};
  const Scenario s = io::builtin_scenario(sets);
  ExcitationSpec spec;
  spec.duration_s = 1.0;
  spec.sample_rate_hz = 1e4;
  spec.f_min_hz = 1.0;
  spec.f_max_hz = 5.0;  // the paper's law follows ±1 mm to 5 Hz within 0.31 mm (measured)
  spec.amplitude_m = 1e-3;
  const ClosedLoopExperiment e = closed_loop_experiment(s, spec);
  ASSERT_EQ(e.t_s.size(), 10001u);
  ASSERT_EQ(e.u_sat_m.size(), e.t_s.size());
  const MultiSine ref(closed_loop_reference(spec, 0.029, s.plant.stroke_m));
  double u_span = 0.0;
  for (std::size_t i = 0; i < e.t_s.size(); ++i) {
    EXPECT_NEAR(e.t_s[i], 1e-4 * static_cast<double>(i), 1e-12);
    EXPECT_NEAR(e.reference[i].y_m, ref.sample(e.t_s[i]).y_m, 1e-15);
    u_span = std::max(u_span, std::abs(e.u_sat_m[i]));
  }
  EXPECT_GT(u_span, 1e-5) << "the controller did not move the spool";
  EXPECT_LT(e.max_abs_error_m, 0.5 * spec.amplitude_m) << "the loop did not follow its reference";

  const PlantResponse open = simulate_response(s.plant, s.load, s.sim.initial_state, e.t_s, e.u_sat_m,
                                               InputHold::zero_order, s.sim.dt_s);
  double worst_y = 0.0;
  double worst_p = 0.0;
  for (std::size_t i = 0; i < e.t_s.size(); ++i) {
    worst_y = std::max(worst_y, std::abs(open.y_m[i] - e.response.y_m[i]));
    worst_p = std::max(worst_p, std::abs(open.p_L_pa[i] - e.response.p_L_pa[i]));
  }
  EXPECT_LT(worst_y, 1e-12) << "the log's y is not the plant's under its u_sat";
  EXPECT_LT(worst_p, 1e-3) << "the log's p_L is not the plant's under its u_sat";
}

TEST(ClosedLoopExperiment, WhatCannotExciteTheLoopIsRefused) {
  const Scenario s = io::builtin_scenario({});
  ExcitationSpec spec;
  spec.kind = ExcitationKind::prbs;
  EXPECT_THROW(spec.validate_closed_loop(s.plant.stroke_m), ArgumentError);  // no derivatives for the law
  spec.kind = ExcitationKind::multisine;
  spec.amplitude_m = 0.03;  // more than half of the 58 mm stroke
  EXPECT_THROW(spec.validate_closed_loop(s.plant.stroke_m), ArgumentError);
  spec.amplitude_m = 0.01;  // beyond the spool's 7.9 mm, but a position here
  EXPECT_NO_THROW(spec.validate_closed_loop(s.plant.stroke_m));
  EXPECT_THROW(spec.validate(s.plant.spool), ArgumentError);
  spec.duration_s = 10.0;  // harmonics every 0.1 Hz: none in [0.15, 0.18] Hz
  spec.f_min_hz = 0.15;
  spec.f_max_hz = 0.18;
  EXPECT_THROW(spec.validate_closed_loop(s.plant.stroke_m), ArgumentError);
  spec.f_max_hz = 0.2;
  EXPECT_NO_THROW(spec.validate_closed_loop(s.plant.stroke_m));
}

}  // namespace
}  // namespace ehs::fit
