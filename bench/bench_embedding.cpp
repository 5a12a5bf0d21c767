// The embedding's costs: update() through the C ABI (libehs.so) beside the C++ law it wraps, an
// FMU sample (controller + plant doStep at T_s = 1e-4 s through dlopen), and the paper's 40 s
// co-simulation of the three FMUs. These measure; they never assert.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

#include "ehs/c/ehs.h"
#include "ehs/core/control/robust_nn_backstepping.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "fmi/importer.hpp"

namespace {

void BM_CApiUpdate(benchmark::State& state) {
  ehs_controller* c = ehs_controller_create("", nullptr);
  ehs_measurement m{1e-3, 1e-3, 1e5};
  const ehs_reference_sample r{3.5e-3, 1e-3, 0.0, 0.0};
  double u = 0;
  ehs_signals s{};
  for (auto _ : state) {
    ehs_controller_update(c, &m, &r, 1e-4, &u, &s);
    benchmark::DoNotOptimize(u);
    m.y_m += 1e-12;  // a new measurement each time
  }
  ehs_controller_free(c);
}
BENCHMARK(BM_CApiUpdate);

void BM_CxxLawUpdate(benchmark::State& state) {
  const ehs::Scenario s = ehs::paper_scenario();
  ehs::RobustNnBackstepping law(s.config<ehs::RobustNnConfig>(), s.plant);
  law.reset();
  ehs::Measurement m{1e-3, 1e-3, 1e5};
  const ehs::ReferenceSample r{3.5e-3, 1e-3, 0.0, 0.0};
  for (auto _ : state) {
    double u = law.update(m, r, 1e-4);
    benchmark::DoNotOptimize(u);
    m.y_m += 1e-12;
  }
}
BENCHMARK(BM_CxxLawUpdate);

void BM_CApiPlantStep(benchmark::State& state) {
  ehs_plant* p = ehs_plant_create("", nullptr);
  for (auto _ : state) {
    ehs_plant_step(p, 1e-3, 1e-4);  // 10 RK4 sub-steps of 1e-5 s
    benchmark::ClobberMemory();
  }
  ehs_plant_free(p);
}
BENCHMARK(BM_CApiPlantStep);

struct Fmus {
  Fmus()
      : dir(std::filesystem::temp_directory_path() / ("ehs_bench_fmu_" + std::to_string(::getpid()))),
        ctrl(std::filesystem::path(EHS_FMU_DIR) / "ehs_controller.fmu", dir / "c"),
        plant(std::filesystem::path(EHS_FMU_DIR) / "ehs_plant.fmu", dir / "p"),
        ref(std::filesystem::path(EHS_FMU_DIR) / "ehs_reference.fmu", dir / "r"),
        cb(ehs_test::callbacks(log)) {
    for (auto* f : {&ctrl, &plant, &ref}) {
      const std::string uri = f->resource_uri();
      fmi2Component c = f->instantiate("bench", fmi2CoSimulation, f->guid().c_str(), uri.c_str(), &cb, fmi2False, fmi2False);
      f->setup_experiment(c, fmi2False, 0, 0, fmi2False, 0);
      f->enter_initialization_mode(c);
      f->exit_initialization_mode(c);
      comps.push_back(c);
    }
    in_vr = {ctrl.vr("y"), ctrl.vr("y_dot"), ctrl.vr("p_L"), ctrl.vr("y_d"), ctrl.vr("y_d_dot"), ctrl.vr("y_d_ddot"),
             ctrl.vr("y_d_dddot")};
    out_vr = {plant.vr("y"), plant.vr("y_dot"), plant.vr("p_L")};
    ref_vr = {ref.vr("y_d"), ref.vr("y_d_dot"), ref.vr("y_d_ddot"), ref.vr("y_d_dddot")};
    u_vr = ctrl.vr("u");
    plant_u_vr = plant.vr("u");
  }
  ~Fmus() {
    ctrl.free_instance(comps[0]);
    plant.free_instance(comps[1]);
    ref.free_instance(comps[2]);
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  // One sample of the master loop at t = k·T_s.
  void sample(long k, double ts) {
    const double t = static_cast<double>(k) * ts;
    double in[7];
    plant.get_real(comps[1], out_vr.data(), 3, in);
    ref.get_real(comps[2], ref_vr.data(), 4, in + 3);
    ctrl.set_real(comps[0], in_vr.data(), 7, in);
    double u = 0;
    ctrl.get_real(comps[0], &u_vr, 1, &u);
    plant.set_real(comps[1], &plant_u_vr, 1, &u);
    ctrl.do_step(comps[0], t, ts, fmi2True);
    plant.do_step(comps[1], t, ts, fmi2True);
    ref.do_step(comps[2], t, ts, fmi2True);
  }
  std::filesystem::path dir;
  ehs_test::Log log;
  ehs_test::Fmu ctrl, plant, ref;
  fmi2CallbackFunctions cb;
  std::vector<fmi2Component> comps;
  std::vector<fmi2ValueReference> in_vr, out_vr, ref_vr;
  fmi2ValueReference u_vr = 0, plant_u_vr = 0;
};

// One sample of the three-FMU loop (get, set, and a doStep of each) at T_s = 1e-4 s.
void BM_FmuSample(benchmark::State& state) {
  Fmus f;
  long k = 0;
  for (auto _ : state) f.sample(k++, 1e-4);
}
BENCHMARK(BM_FmuSample);

// The paper's 40 s, co-simulated: 400 000 samples.
void BM_FmuCoSimulation40s(benchmark::State& state) {
  for (auto _ : state) {
    Fmus f;
    for (long k = 0; k < 400000; ++k) f.sample(k, 1e-4);
  }
}
BENCHMARK(BM_FmuCoSimulation40s)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
