// Random call sequences against the three FMUs, through the tests' importer: instantiate,
// setup, enter and exit initialization, set and get values (valid and invalid value
// references; values normal, NaN, infinite, huge), steps of every size (0, negative, tiny,
// huge, from the wrong time), get/set/serialize/deserialize state (corrupted bytes too), reset,
// terminate, free and free again. The test keeps a model of the FMI 2.0 state machine and
// asserts after every call: nothing crashes; the status is one FMI 2.0 allows in the phase the
// model says the instance is in, and a call out of sequence is fmi2Error that changes nothing;
// no value comes with fmi2OK unless it is finite; the FMU's time is the model's.
//
// Seeded: a failure prints the seed and the sequence's number, and the same run repeats it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "importer.hpp"

namespace {

namespace fs = std::filesystem;
using ehs_test::Fmu;

enum class Phase { instantiated, initialization, step, terminated, error };

const char* name(Phase p) {
  switch (p) {
    case Phase::instantiated: return "instantiated";
    case Phase::initialization: return "initialization";
    case Phase::step: return "step";
    case Phase::terminated: return "terminated";
    case Phase::error: return "error";
  }
  return "";
}

struct Var {
  std::string name;
  fmi2ValueReference vr;
  std::string causality;
  std::string type;  // Real, Integer, Boolean
};

// The variables of modelDescription.xml: value reference, causality and type.
std::vector<Var> variables(const std::string& xml) {
  std::vector<Var> out;
  for (auto at = xml.find("<ScalarVariable"); at != std::string::npos; at = xml.find("<ScalarVariable", at + 1)) {
    const auto end = xml.find("</ScalarVariable>", at);
    const std::string e = xml.substr(at, end - at);
    const auto attr = [&e](const std::string& key) {
      const auto k = e.find(" " + key + "=\"");
      if (k == std::string::npos) return std::string();
      const auto b = k + key.size() + 3;
      return e.substr(b, e.find('"', b) - b);
    };
    Var v;
    v.name = attr("name");
    v.vr = static_cast<fmi2ValueReference>(std::stoul(attr("valueReference")));
    v.causality = attr("causality");
    v.type = e.find("<Real") != std::string::npos ? "Real" : e.find("<Integer") != std::string::npos ? "Integer" : "Boolean";
    out.push_back(v);
  }
  return out;
}

struct Saved {
  fmi2FMUstate state = nullptr;
  Phase phase = Phase::instantiated;
  double time = 0.0;
  bool live = true;
};

class Sequencer {
 public:
  Sequencer(const std::string& model, std::uint64_t seed)
      : model_(model),
        fmu_(fs::path(EHS_FMU_DIR) / (model + ".fmu"),
             fs::temp_directory_path() / ("ehs_fmu_seq_" + std::to_string(::getpid()) + "_" + model)),
        vars_(variables(fmu_.xml())),
        rng_(seed),
        cb_(ehs_test::callbacks(log_)) {}
  ~Sequencer() {
    std::error_code ec;
    fs::remove_all(fs::temp_directory_path() / ("ehs_fmu_seq_" + std::to_string(::getpid()) + "_" + model_), ec);
  }

  // One random sequence; returns "" or what went wrong.
  std::string run(int length) {
    trace_.clear();
    log_.messages.clear();
    log_.statuses.clear();
    const std::string uri = fmu_.resource_uri();
    c_ = fmu_.instantiate("seq", fmi2CoSimulation, fmu_.guid().c_str(), uri.c_str(), &cb_, fmi2False, fmi2False);
    if (c_ == nullptr) return "fmi2Instantiate failed: " + log_.all();
    phase_ = Phase::instantiated;
    time_ = 0.0;
    freed_ = false;
    states_.clear();
    std::string why;
    for (int i = 0; i < length && why.empty(); ++i) why = one_call();
    for (Saved& s : states_) {
      if (s.live && !freed_) fmu_.free_fmu_state(c_, &s.state);
    }
    if (!freed_) fmu_.free_instance(c_);
    return why.empty() ? why : why + "\n  calls: " + trace_ + "\n  log: " + log_.all();
  }

 private:
  double pick_value() {
    static constexpr double kValues[] = {0.0,   1e-3,   -1e-3, 0.02,   1.0,    -1.0,   3.0,     1e5,
                                         1e300, -1e300, 1e-300, 7.9e-3, 0.0245, 1e-12, 2200.0, -0.5};
    switch (rng_() % 10) {
      case 0: return std::numeric_limits<double>::quiet_NaN();
      case 1: return (rng_() % 2 != 0 ? 1.0 : -1.0) * std::numeric_limits<double>::infinity();
      case 2: return std::numeric_limits<double>::max();
      default: return kValues[rng_() % std::size(kValues)];
    }
  }
  double pick_step() {
    // Sizes the FMUs take quickly, and sizes over the FMU's limit (refused at once): the
    // controller's 1 s, the plant's 1e7 sub-steps of dt (100 s; dt is never set here).
    static constexpr double kSteps[] = {1e-4, 1e-4, 1e-4, 5e-5, 1e-3, 1e-2, 0.0, -1e-4, 1e-300, 1.5, 1e3, 1e6, 1e300};
    if (rng_() % 20 == 0) return std::numeric_limits<double>::quiet_NaN();
    const double h = kSteps[rng_() % std::size(kSteps)];
    return model_ == "ehs_plant" && h == 1.5 ? 1e2 + 1e-3 : h;
  }
  // Any variable but simulation.dt_s and simulation.sample_time_s, which the step sizes
  // above assume.
  const Var& pick_var() {
    for (;;) {
      const Var& v = vars_[rng_() % vars_.size()];
      if (v.name.rfind("simulation.", 0) != 0) return v;
    }
  }
  bool in(std::initializer_list<Phase> ps) const {
    for (const Phase p : ps) {
      if (p == phase_) return true;
    }
    return false;
  }
  std::string expect(const char* call, fmi2Status got, std::initializer_list<fmi2Status> allowed) {
    trace_ += std::string(call) + "=" + std::to_string(got) + " ";
    for (const fmi2Status a : allowed) {
      if (a == got) return "";
    }
    return std::string(call) + " returned " + std::to_string(got) + " in phase " + name(phase_);
  }
  std::string check_time() {
    double t = 0;
    const fmi2Status s = fmu_.get_real_status(c_, fmi2LastSuccessfulTime, &t);
    if (s != fmi2OK) return "fmi2GetRealStatus failed";
    if (!std::isfinite(t)) return "the FMU's time is not finite";
    if (t != time_) return "the FMU's time is " + std::to_string(t) + ", the model's " + std::to_string(time_);
    return "";
  }

  std::string one_call() {
    if (freed_) {
      // Every call on a freed instance is refused; a second free does nothing.
      const fmi2ValueReference vr = 0;
      double v = 0;
      if (rng_() % 2 == 0) fmu_.free_instance(c_);
      std::string w = expect("step(freed)", fmu_.do_step(c_, time_, 1e-4, fmi2True), {fmi2Error});
      if (w.empty()) w = expect("getReal(freed)", fmu_.get_real(c_, &vr, 1, &v), {fmi2Error});
      if (w.empty()) w = expect("reset(freed)", fmu_.reset(c_), {fmi2Error});
      return w;
    }
    const unsigned op = static_cast<unsigned>(rng_() % 100);
    if (op < 6) {  // setup
      const double start = rng_() % 4 == 0 ? pick_value() : 0.0;
      const bool stop_defined = rng_() % 2 == 0;
      const double stop = rng_() % 3 == 0 ? pick_value() : 40.0;
      const bool ok = phase_ == Phase::instantiated && std::isfinite(start) && (!stop_defined || stop >= start);
      const fmi2Status s = fmu_.setup_experiment(c_, fmi2False, 0.0, start, stop_defined ? fmi2True : fmi2False, stop);
      if (ok) time_ = start;
      return expect("setup", s, {ok ? fmi2OK : fmi2Error});
    }
    if (op < 14) {  // enter initialization
      const bool ok = phase_ == Phase::instantiated;
      const fmi2Status s = fmu_.enter_initialization_mode(c_);
      if (ok) phase_ = Phase::initialization;
      return expect("enter", s, {ok ? fmi2OK : fmi2Error});
    }
    if (op < 22) {  // exit initialization: the parameters set may be refused as a whole
      const bool allowed = phase_ == Phase::initialization;
      const fmi2Status s = fmu_.exit_initialization_mode(c_);
      std::string w = expect("exit", s, allowed ? std::initializer_list<fmi2Status>{fmi2OK, fmi2Error}
                                                : std::initializer_list<fmi2Status>{fmi2Error});
      if (allowed && s == fmi2OK) phase_ = Phase::step;
      return w;
    }
    if (op < 25) {  // terminate
      const bool ok = phase_ == Phase::step;
      const fmi2Status s = fmu_.terminate(c_);
      if (ok) phase_ = Phase::terminated;
      return expect("terminate", s, {ok ? fmi2OK : fmi2Error});
    }
    if (op < 28) {  // reset: from any phase
      const fmi2Status s = fmu_.reset(c_);
      phase_ = Phase::instantiated;
      time_ = 0.0;
      return expect("reset", s, {fmi2OK});
    }
    if (op < 42) {  // set values
      const int n = 1 + static_cast<int>(rng_() % 3);
      std::vector<fmi2ValueReference> vrs;
      std::vector<double> values;
      bool refused = !in({Phase::instantiated, Phase::initialization, Phase::step});
      bool maybe = false;  // a parameter: `ehsctl check` decides
      const bool real = rng_() % 4 != 0;
      for (int i = 0; i < n; ++i) {
        if (rng_() % 15 == 0) {
          vrs.push_back(99999);
          refused = true;
        } else {
          const Var& v = pick_var();
          vrs.push_back(v.vr);
          if (v.type != "Real" && real) refused = true;  // no Real of that reference
          if (v.causality == "output") refused = true;
          if (v.causality == "parameter") {
            if (phase_ == Phase::step) refused = true;
            maybe = true;
          }
        }
        values.push_back(real ? pick_value() : 1.0);
        if (!std::isfinite(values.back())) refused = true;
      }
      fmi2Status s = fmi2OK;
      if (real) {
        s = fmu_.set_real(c_, vrs.data(), vrs.size(), values.data());
      } else {
        const std::vector<fmi2Integer> ints(vrs.size(), 1);
        s = fmu_.set_integer(c_, vrs.data(), vrs.size(), ints.data());
        // fmi2SetInteger takes Integer parameters only (the one Integer output cannot be set),
        // and those before step mode.
        bool all = in({Phase::instantiated, Phase::initialization});
        for (const auto vr : vrs) {
          bool integer_parameter = false;
          for (const Var& v : vars_) {
            integer_parameter = integer_parameter || (v.vr == vr && v.type == "Integer" && v.causality == "parameter");
          }
          all = all && integer_parameter;
        }
        refused = !all;
        maybe = all;
      }
      if (refused) return expect("setReal", s, {fmi2Error});
      return expect("setReal", s, maybe ? std::initializer_list<fmi2Status>{fmi2OK, fmi2Error}
                                        : std::initializer_list<fmi2Status>{fmi2OK});
    }
    if (op < 56) {  // get values: fmi2OK only with finite values
      std::vector<fmi2ValueReference> vrs;
      bool refused = !in({Phase::initialization, Phase::step, Phase::terminated, Phase::error});
      bool outputs = false;
      const int n = 1 + static_cast<int>(rng_() % 4);
      for (int i = 0; i < n; ++i) {
        if (rng_() % 15 == 0) {
          vrs.push_back(88888);
          refused = true;
          continue;
        }
        const Var& v = pick_var();
        if (v.type != "Real") {
          refused = true;
        }
        outputs = outputs || v.causality == "output";
        vrs.push_back(v.vr);
      }
      std::vector<double> values(vrs.size(), 0.0);
      const fmi2Status s = fmu_.get_real(c_, vrs.data(), vrs.size(), values.data());
      if (s == fmi2OK) {
        for (const double x : values) {
          if (!std::isfinite(x)) return "fmi2GetReal returned fmi2OK with a value that is not finite";
        }
      }
      if (refused) return expect("getReal", s, {fmi2Error});
      // Outputs in initialization mode need the model: parameters refused as a whole fail it.
      if (outputs && phase_ == Phase::initialization) return expect("getReal", s, {fmi2OK, fmi2Error});
      // Otherwise fmi2Error only for an output that is not finite, said so.
      if (s == fmi2Error && outputs && !log_.messages.empty() &&
          log_.messages.back().find("is not finite") != std::string::npos) {
        return expect("getReal", s, {fmi2Error});
      }
      return expect("getReal", s, {fmi2OK});
    }
    if (op < 78) {  // a step
      const double h = pick_step();
      // From the FMU's time, or from one well outside its tolerance (1e-6·h, for drift).
      const double t = rng_() % 12 == 0 ? time_ + 1.0 + (std::isfinite(h) ? 2.0 * std::abs(h) : 0.0) : time_;
      const fmi2Status s = fmu_.do_step(c_, t, h, fmi2True);
      trace_ += "(t=" + std::to_string(t) + ",h=" + std::to_string(h) + ")";
      const bool too_long = (model_ == "ehs_controller" && h > 1.0) || (model_ == "ehs_plant" && h > 100.0);
      const bool refused = phase_ != Phase::step || !(h > 0.0) || !std::isfinite(h) || t != time_ || !(t + h > t) ||
                           too_long;
      std::string w;
      if (refused) {
        w = expect("doStep", s, {fmi2Error});
      } else {
        w = expect("doStep", s, {fmi2OK, fmi2Warning, fmi2Error});
        if (s == fmi2OK || s == fmi2Warning) time_ = t + h;
        if (s == fmi2Error) phase_ = Phase::error;  // a diverged plant
      }
      return w.empty() && phase_ != Phase::instantiated ? check_time() : w;
    }
    if (op < 84) {  // get a state
      fmi2FMUstate st = nullptr;
      const bool ok = in({Phase::initialization, Phase::step, Phase::terminated});
      const fmi2Status s = fmu_.get_fmu_state(c_, &st);
      if (s == fmi2OK) states_.push_back({st, phase_, time_, true});
      return expect("getState", s, {ok ? fmi2OK : fmi2Error});
    }
    if (op < 90) {  // set a state: a live one, or one freed
      if (states_.empty()) return "";
      Saved& saved = states_[rng_() % states_.size()];
      const fmi2Status s = fmu_.set_fmu_state(c_, saved.state);
      if (!saved.live) return expect("setState(freed)", s, {fmi2Error});
      phase_ = saved.phase;
      time_ = saved.time;
      std::string w = expect("setState", s, {fmi2OK});
      return w.empty() ? check_time() : w;
    }
    if (op < 94) {  // free a state (a second time too)
      if (states_.empty()) return "";
      Saved& saved = states_[rng_() % states_.size()];
      fmi2FMUstate copy = saved.state;
      const fmi2Status s = fmu_.free_fmu_state(c_, &copy);
      const bool was_live = saved.live;
      saved.live = false;
      return expect("freeState", s, {was_live ? fmi2OK : fmi2Error});
    }
    if (op < 98) {  // serialize, corrupt one byte (or not), deserialize
      if (states_.empty()) return "";
      Saved& saved = states_[rng_() % states_.size()];
      std::size_t size = 0;
      const fmi2Status s = fmu_.serialized_size(c_, saved.state, &size);
      if (!saved.live) return expect("serializedSize(freed)", s, {fmi2Error});
      std::string w = expect("serializedSize", s, {fmi2OK});
      if (!w.empty()) return w;
      std::vector<fmi2Byte> bytes(size);
      w = expect("serialize", fmu_.serialize(c_, saved.state, bytes.data(), size), {fmi2OK});
      if (!w.empty()) return w;
      const bool corrupt = rng_() % 2 == 0;
      if (corrupt) {
        const std::size_t at = rng_() % size;
        bytes[at] = static_cast<fmi2Byte>(bytes[at] ^ static_cast<fmi2Byte>(1 + rng_() % 255));
      }
      fmi2FMUstate back = nullptr;
      const fmi2Status d = fmu_.deserialize(c_, bytes.data(), bytes.size(), &back);
      if (d == fmi2OK) states_.push_back({back, saved.phase, saved.time, true});
      return expect("deserialize", d, {corrupt ? fmi2Error : fmi2OK});
    }
    // free the instance (its states go with it)
    fmu_.free_instance(c_);
    freed_ = true;
    trace_ += "free ";
    return "";
  }

  std::string model_;
  Fmu fmu_;
  std::vector<Var> vars_;
  std::mt19937_64 rng_;
  ehs_test::Log log_;
  fmi2CallbackFunctions cb_;
  fmi2Component c_ = nullptr;
  Phase phase_ = Phase::instantiated;
  double time_ = 0.0;
  bool freed_ = false;
  std::vector<Saved> states_;
  std::string trace_;
};

TEST(FmuCallSequences, RandomSequencesKeepTheStateMachineAndNeverReturnNonFiniteValues) {
  constexpr std::uint64_t kSeed = 20261223;
  constexpr int kSequences = 1000;  // per FMU
  for (const std::string model : {"ehs_controller", "ehs_plant", "ehs_reference"}) {
    Sequencer seq(model, kSeed);
    std::mt19937 lengths(kSeed);
    for (int i = 0; i < kSequences; ++i) {
      const std::string why = seq.run(5 + static_cast<int>(lengths() % 40));
      ASSERT_EQ(why, "") << model << ", seed " << kSeed << ", sequence " << i;
    }
  }
}

}  // namespace
