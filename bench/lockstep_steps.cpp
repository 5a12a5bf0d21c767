// Would Monte Carlo runs pay batched across SIMD lanes? The measurement behind the answer in
// docs/performance.md ("Batching runs across SIMD lanes").
//
// Lanes in lock-step share one step sequence: every lane takes the step that the lane in the
// hardest stretch can take, and the error test is the worst lane's. This program runs the
// 7-parameter ±20 % study (seed 2026) on the default path (ros34pw2 with the relay's
// equivalent control), one run at a time, records the accepted steps of each run, and for
// groups of B consecutive runs counts the steps a shared sequence would need at the least:
//
//   N_lock = ∫ dt / min_i h_i(t),
//
// with h_i(t) the length of run i's step containing t (for one run the integral is its own
// step count). It is a lower bound: a shared step must also grow back after each lane's
// short stretch at the step rule's limited rate, and a shared step is rejected when any lane
// rejects it. The evaluations then follow: 9 per step (J, ∂f/∂t, 3 stages, the new point) and
// one per output row, which every lane shares. Whatever a B-lane evaluation costs (at least a
// scalar one), a batch of B runs cannot beat B scalar runs by more than
//
//   B · (9 N_mean + R) / (9 N_lock + R),  R = the output rows.
//
// Usage: ehs_lockstep_steps [runs = 64]. Prints the mean step count, then one line per B.
#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "ehs/core/control/robust_nn_backstepping.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/reference/sinusoid.hpp"
#include "ehs/core/sim/closed_loop.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/sim/uncertainty.hpp"

namespace {

// The ends of a run's accepted steps, from 0 to the horizon.
std::vector<double> step_ends(const ehs::Scenario& s, const ehs::ActuatorParams& plant_params) {
  const ehs::Actuator plant(plant_params);
  const ehs::RobustNnBackstepping law(s.config<ehs::RobustNnConfig>(), s.nominal());
  const ehs::Sinusoid ref(s.reference.params_of<ehs::Sinusoid>());
  std::vector<double> ends{0.0};
  std::size_t last_step = 0;
  // The loop reports each accepted step's start (a new step index) and the output times inside
  // it (the same index); a new index at t means a step ended at t.
  const auto observer = [&](const ehs::Sample& smp) {
    if (smp.step != last_step) {
      ends.push_back(smp.t_s);
      last_step = smp.step;
    }
  };
  const ehs::SimResult r = ehs::simulate_continuous_ros34pw2(plant, law, ref, s.sim, observer);
  if (r.status != ehs::SimStatus::ok) {
    std::fprintf(stderr, "a run did not finish\n");
    std::exit(1);
  }
  if (ends.back() < s.sim.duration_s) ends.push_back(s.sim.duration_s);
  return ends;
}

// ∫ dt / min_i h_i(t) over [0, T] for the runs' step ends (each sorted, from 0 to T).
double lockstep_steps(const std::vector<const std::vector<double>*>& runs) {
  std::vector<double> cuts;
  for (const auto* r : runs) cuts.insert(cuts.end(), r->begin(), r->end());
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  std::vector<std::size_t> at(runs.size(), 0);  // each run's step containing the segment
  double n = 0.0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = cuts[k], b = cuts[k + 1];
    double h_min = 1e300;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const auto& e = *runs[i];
      while (at[i] + 2 < e.size() && e[at[i] + 1] <= a) ++at[i];
      h_min = std::min(h_min, e[at[i] + 1] - e[at[i]]);
    }
    n += (b - a) / h_min;
  }
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t runs = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 64;
  ehs::Scenario s = ehs::paper_scenario(true);
  for (const char* key : {"mass_kg", "damping_n_s_m", "bulk_modulus_pa", "leakage_m3_s_pa", "discharge_coeff",
                          "half_volume_m3", "supply_pressure_pa"}) {
    s.uncertainty.at(key) = ehs::parse_spread("uniform 20%");
  }
  const double rows = static_cast<double>(s.sim.output_count() + 1);
  std::vector<std::vector<double>> ends(runs);
  double n_sum = 0.0;
  for (std::size_t i = 0; i < runs; ++i) {
    ehs::RunStream stream(2026, i);
    ends[i] = step_ends(s, ehs::draw_plant(s.plant, s.uncertainty, stream));
    n_sum += static_cast<double>(ends[i].size() - 1);
  }
  std::printf("%zu runs of the 7-parameter study, seed 2026: %.0f steps a run on average, %.0f output rows\n", runs,
              n_sum / static_cast<double>(runs), rows);
  std::printf("B  mean steps of a run  lock-step steps (at least)  ratio  best gain of a B-lane batch\n");
  for (const std::size_t b : {1u, 2u, 4u, 8u}) {  // B = 1: the integral gives each run its own count
    double mean = 0.0, lock = 0.0;
    std::size_t groups = 0;
    for (std::size_t g = 0; g + b <= runs; g += b, ++groups) {
      std::vector<const std::vector<double>*> group;
      for (std::size_t i = g; i < g + b; ++i) {
        group.push_back(&ends[i]);
        mean += static_cast<double>(ends[i].size() - 1) / static_cast<double>(b);
      }
      lock += lockstep_steps(group);
    }
    mean /= static_cast<double>(groups);
    lock /= static_cast<double>(groups);
    const double gain = static_cast<double>(b) * (9.0 * mean + rows) / (9.0 * lock + rows);
    std::printf("%zu  %19.0f  %26.0f  %5.2f  %.2f\n", b, mean, lock, lock / mean, gain);
  }
  return 0;
}
