// cosimulate: a sampled-data co-simulation master for the three FMUs `ehsctl fmu` writes
// (docs/embedding.md, docs/workflow.md). At each t_k = k·T_s the plant's outputs and the
// reference's go into the controller, its u into the plant, then the three step by T_s: the
// loop `ehsctl run --mode sampled` runs, here through the FMI 2.0 calls any importer makes.
//
//   cosimulate DIR DURATION_S SAMPLE_TIME_S OUT.csv [EVERY]
//
// DIR holds ehs_controller.fmu, ehs_plant.fmu and ehs_reference.fmu; OUT.csv gets t, y_d, y and
// u every EVERY samples (default 1) and at the end. Exit 0, 1 when an FMU refuses a call (its
// log is printed), 2 for bad arguments.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

#include "importer.hpp"

namespace fs = std::filesystem;

namespace {

struct Instance {
  Instance(const fs::path& file, const fs::path& dir) : fmu(file, dir), cb(ehs_test::callbacks(log)) {}
  ~Instance() {
    if (c != nullptr) fmu.free_instance(c);
  }
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;
  ehs_test::Log log;
  ehs_test::Fmu fmu;
  fmi2CallbackFunctions cb;
  fmi2Component c = nullptr;
};

bool number(const char* text, double& v) {
  const std::string s(text);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(v) && v > 0.0;
}

// Stops with the FMU's log when a call is refused (a warning, e.g. the controller holding its
// last u, goes on).
void need(fmi2Status s, const Instance& i, const char* what) {
  if (s == fmi2OK || s == fmi2Warning) return;
  throw std::runtime_error(std::string(what) + " refused by " + i.fmu.model_identifier() + ":\n" + i.log.all());
}

}  // namespace

int main(int argc, char** argv) {
  double duration = 0.0;
  double ts = 0.0;
  double every_d = 1.0;
  if ((argc != 5 && argc != 6) || !number(argv[2], duration) || !number(argv[3], ts) ||
      (argc == 6 && (!number(argv[5], every_d) || every_d != std::floor(every_d)))) {
    std::fprintf(stderr,
                 "usage: cosimulate DIR DURATION_S SAMPLE_TIME_S OUT.csv [EVERY]\n"
                 "  DIR: ehs_controller.fmu, ehs_plant.fmu, ehs_reference.fmu (ehsctl fmu --out DIR);\n"
                 "  DURATION_S, SAMPLE_TIME_S > 0; EVERY: a positive whole number of samples\n");
    return 2;
  }
  const fs::path dir = argv[1];
  const auto every = static_cast<long>(every_d);
  const fs::path work = fs::temp_directory_path() / ("ehs_cosimulate_" + std::to_string(::getpid()));
  int rc = 0;
  try {
    Instance ctrl(dir / "ehs_controller.fmu", work / "controller");
    Instance plant(dir / "ehs_plant.fmu", work / "plant");
    Instance ref(dir / "ehs_reference.fmu", work / "reference");
    for (Instance* i : {&ctrl, &plant, &ref}) {
      const std::string uri = i->fmu.resource_uri();
      i->c = i->fmu.instantiate(i->fmu.model_identifier().c_str(), fmi2CoSimulation, i->fmu.guid().c_str(),
                                uri.c_str(), &i->cb, fmi2False, fmi2False);
      if (i->c == nullptr) throw std::runtime_error("fmi2Instantiate failed: " + i->log.all());
      need(i->fmu.setup_experiment(i->c, fmi2False, 0.0, 0.0, fmi2True, duration), *i, "fmi2SetupExperiment");
      need(i->fmu.enter_initialization_mode(i->c), *i, "fmi2EnterInitializationMode");
      need(i->fmu.exit_initialization_mode(i->c), *i, "fmi2ExitInitializationMode");
    }
    const auto& cf = ctrl.fmu;
    const std::vector<fmi2ValueReference> ctrl_in = {cf.vr("y"),   cf.vr("y_dot"),   cf.vr("p_L"),     cf.vr("y_d"),
                                                     cf.vr("y_d_dot"), cf.vr("y_d_ddot"), cf.vr("y_d_dddot")};
    const std::vector<fmi2ValueReference> plant_out = {plant.fmu.vr("y"), plant.fmu.vr("y_dot"), plant.fmu.vr("p_L")};
    const std::vector<fmi2ValueReference> ref_out = {ref.fmu.vr("y_d"), ref.fmu.vr("y_d_dot"), ref.fmu.vr("y_d_ddot"),
                                                     ref.fmu.vr("y_d_dddot")};
    const fmi2ValueReference u_vr = cf.vr("u");
    const fmi2ValueReference plant_u = plant.fmu.vr("u");
    std::ofstream out(argv[4]);
    if (!out) throw std::runtime_error(std::string("cannot write ") + argv[4]);
    out.precision(17);
    out << "t,y_d,y,u\n";
    const long n = std::lround(duration / ts);
    double u = 0.0;
    double r[4] = {0, 0, 0, 0};
    double y[3] = {0, 0, 0};
    for (long k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) * ts;
      need(plant.fmu.get_real(plant.c, plant_out.data(), 3, y), plant, "fmi2GetReal");
      need(ref.fmu.get_real(ref.c, ref_out.data(), 4, r), ref, "fmi2GetReal");
      const double in[7] = {y[0], y[1], y[2], r[0], r[1], r[2], r[3]};
      need(ctrl.fmu.set_real(ctrl.c, ctrl_in.data(), 7, in), ctrl, "fmi2SetReal");
      need(ctrl.fmu.get_real(ctrl.c, &u_vr, 1, &u), ctrl, "fmi2GetReal");
      if (k % every == 0 || k == n) out << t << ',' << r[0] << ',' << y[0] << ',' << u << '\n';
      if (k == n) break;
      need(plant.fmu.set_real(plant.c, &plant_u, 1, &u), plant, "fmi2SetReal");
      for (Instance* i : {&ctrl, &plant, &ref}) need(i->fmu.do_step(i->c, t, ts, fmi2True), *i, "fmi2DoStep");
    }
    for (Instance* i : {&ctrl, &plant, &ref}) need(i->fmu.terminate(i->c), *i, "fmi2Terminate");
    std::printf("cosimulate: %ld samples of %g s through the three FMUs of %s: wrote %s\n", n, ts, dir.c_str(), argv[4]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosimulate: %s\n", e.what());
    rc = 1;
  }
  std::error_code ec;
  fs::remove_all(work, ec);
  return rc;
}
