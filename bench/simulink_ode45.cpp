// The paper's window errors under Simulink's ode45 defaults (simulink_ode45.hpp), beside the
// converged solution: which integration setup gives the paper's 2.27 mm (with the NN term) and
// 2.83 mm (without)? It measures, never asserts; docs/reproduction.md holds its table.
//   build/release/bench/ehs_simulink_ode45
#include <cstdio>

#include "bench/simulink_ode45.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace {

struct Setup {
  const char* name;
  ehs::study::SimulinkSettings s;
};

}  // namespace

int main() {
  using ehs::study::SimulinkSettings;
  std::vector<Setup> setups;
  SimulinkSettings s = {};
  s.max_steps = 3'000'000;
  setups.push_back({"ode45 with Simulink's defaults: rtol 1e-3, atol auto, hmax 0.8 s, ZC on the Sign and Saturation blocks", s});
  s.zc_abs = true;
  setups.push_back({"  the same, ZC also on the Abs of |z|", s});
  s = {};
  s.zc_sign = false;
  setups.push_back({"  ZC on the Saturation block only", s});
  s.zc_saturation = false;
  setups.push_back({"  ZC off", s});
  s = {};
  s.zc_sign = false;
  s.abs_tol = 1e-6;
  setups.push_back({"  ZC on the Saturation only, atol 1e-6 fixed", s});
  s = {};
  s.zc_sign = false;
  s.rel_tol = 1e-4;
  setups.push_back({"  ZC on the Saturation only, rtol 1e-4", s});
  s.zc_saturation = false;
  setups.push_back({"  ZC off, rtol 1e-4", s});
  s = {};
  s.zc_sign = false;
  s.rel_tol = 1e-6;
  setups.push_back({"converged: rtol 1e-6, atol auto, ZC on the Saturation", s});
  std::printf("| setup | with NN [mm] | without NN [mm] | improvement | with NN, 1 ms grid [mm] | without, 1 ms grid "
              "[mm] | steps (with / without) | zero crossings | longest consecutive |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const Setup& st : setups) {
    ehs::study::SimulinkResult r[2];
    for (int nn = 1; nn >= 0; --nn) {
      const ehs::Scenario sc = ehs::paper_scenario(nn == 1);
      const ehs::study::PaperLoop loop(sc.plant, sc.config<ehs::RobustNnConfig>(), sc.reference, st.s);
      r[1 - nn] = ehs::study::simulate_like_simulink(loop);
    }
    // A run that stopped after the window still has its window errors.
    const bool has_window = r[0].finite && r[1].finite && (!*r[0].stopped || r[0].stopped_at_s > 23.0) &&
                            (!*r[1].stopped || r[1].stopped_at_s > 23.0);
    if (!has_window) {
      std::printf("| %s | stopped: %s at t = %.4f s | stopped: %s at t = %.4f s | | | | %zu / %zu | %zu / %zu | %zu / %zu |\n",
                  st.name, *r[0].stopped ? r[0].stopped : "-", r[0].stopped_at_s, *r[1].stopped ? r[1].stopped : "-",
                  r[1].stopped_at_s, r[0].steps, r[1].steps, r[0].zero_crossings, r[1].zero_crossings,
                  r[0].longest_consecutive_crossings, r[1].longest_consecutive_crossings);
      std::fflush(stdout);
      continue;
    }
    const double a = r[0].window_max_abs_error_m * 1e3, b = r[1].window_max_abs_error_m * 1e3;
    if (*r[0].stopped || *r[1].stopped) {
      std::printf("| %s (stopped after the window: %s at t = %.1f / %.1f s) |", st.name,
                  *r[0].stopped ? r[0].stopped : r[1].stopped, r[0].stopped_at_s, r[1].stopped_at_s);
    } else {
      std::printf("| %s |", st.name);
    }
    std::printf(" %.4f | %.4f | %.2f %% | %.4f | %.4f | %zu / %zu | %zu / %zu | %zu / %zu |\n", a, b,
                100.0 * (b - a) / b, r[0].window_max_abs_error_1ms_m * 1e3, r[1].window_max_abs_error_1ms_m * 1e3,
                r[0].steps, r[1].steps, r[0].zero_crossings, r[1].zero_crossings,
                r[0].longest_consecutive_crossings, r[1].longest_consecutive_crossings);
    std::fflush(stdout);
  }
  std::printf("| the paper | 2.27 | 2.83 | 19.78 %% | | | | | |\n");
  return 0;
}
