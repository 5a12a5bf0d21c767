// Random call sequences against the C API: create (good and refused scenarios), free and free
// again, every function on live, freed, wrong-kind, NULL and never-issued handles, with
// arguments normal, NaN, infinite, huge, negative and NULL. The test keeps the set of live
// handles and asserts after every call: nothing crashes (it runs under ASan + UBSan too); a
// handle that is not a live one of the right kind is EHS_INVALID_ARGUMENT (or NULL, NaN, 0)
// with a message; nothing comes with EHS_OK unless it is finite; a refused call changes
// nothing that a later call can see.
//
// Seeded: a failure prints the seed and the sequence's number, and the same run repeats it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ehs/c/ehs.h"

namespace {

enum class Kind { controller, plant, trajectory, error };

struct H {
  void* p = nullptr;
  Kind kind = Kind::controller;
  bool live = true;
};

bool finite(const ehs_signals& s) {
  return std::isfinite(s.u_m) && std::isfinite(s.e_m) && std::isfinite(s.r_m_s) && std::isfinite(s.p_Ld_pa) &&
         std::isfinite(s.z_pa) && std::isfinite(s.w_hat) && std::isfinite(s.delta_hat) && std::isfinite(s.sigma) &&
         std::isfinite(s.theta_z0);
}

class Sequencer {
 public:
  explicit Sequencer(std::uint64_t seed) : rng_(seed) {}

  std::string run(int length) {
    trace_.clear();
    handles_.clear();
    std::string why;
    for (int i = 0; i < length && why.empty(); ++i) why = one_call();
    for (H& h : handles_) {
      if (!h.live) continue;
      switch (h.kind) {
        case Kind::controller: ehs_controller_free(static_cast<ehs_controller*>(h.p)); break;
        case Kind::plant: ehs_plant_free(static_cast<ehs_plant*>(h.p)); break;
        case Kind::trajectory: ehs_trajectory_free(static_cast<ehs_trajectory*>(h.p)); break;
        case Kind::error: ehs_error_free(static_cast<ehs_error*>(h.p)); break;
      }
    }
    return why.empty() ? why : why + "\n  calls: " + trace_ + "\n  last error: " + ehs_last_error();
  }

 private:
  double value() {
    static constexpr double kValues[] = {0.0, 1e-3, -1e-3, 3.5e-3, 0.02, 1e5, -1e5, 1.0, 1e300, -1e300, 1e-300};
    switch (rng_() % 10) {
      case 0: return std::numeric_limits<double>::quiet_NaN();
      case 1: return (rng_() % 2 != 0 ? 1.0 : -1.0) * std::numeric_limits<double>::infinity();
      case 2: return std::numeric_limits<double>::max();
      default: return kValues[rng_() % std::size(kValues)];
    }
  }
  double period() {
    static constexpr double kPeriods[] = {1e-4, 1e-4, 1e-3, 0.0, -1e-4, 1.0, 1.5, 1e9, 1e300, 1e-300, 5e-5};
    if (rng_() % 15 == 0) return std::numeric_limits<double>::quiet_NaN();
    return kPeriods[rng_() % std::size(kPeriods)];
  }
  // A handle for a call expecting `kind`: usually a live one of that kind, else a freed one,
  // one of another kind, NULL or a value never issued. `ok` says whether it is a live one of
  // the right kind.
  void* pick(Kind kind, bool& ok) {
    std::vector<H*> right;
    std::vector<H*> other;
    for (H& h : handles_) (h.live && h.kind == kind ? right : other).push_back(&h);
    const unsigned r = static_cast<unsigned>(rng_() % 10);
    if (r < 7 && !right.empty()) {
      ok = true;
      return right[rng_() % right.size()]->p;
    }
    ok = false;
    if (r < 9 && !other.empty()) return other[rng_() % other.size()]->p;
    if (r == 9) return reinterpret_cast<void*>(static_cast<std::uintptr_t>(0x10 + (rng_() % 4096) * 16));
    return nullptr;
  }
  std::string expect(const std::string& call, bool ok, bool handle_ok) {
    trace_ += call + (ok ? " " : "! ");
    if (!ok) return call + ": " + (handle_ok ? "a live handle's call misbehaved" : "a bad handle was taken");
    return "";
  }
  bool message_has(const char* text) const { return std::string(ehs_last_error()).find(text) != std::string::npos; }

  std::string one_call() {
    const unsigned op = static_cast<unsigned>(rng_() % 100);
    bool ok = false;
    const ehs_measurement m{value(), rng_() % 3 == 0 ? value() : 0.0, rng_() % 3 == 0 ? value() : 1e5};
    const ehs_reference_sample r{rng_() % 3 == 0 ? value() : 3.5e-3, 0.0, 0.0, rng_() % 4 == 0 ? value() : 0.0};
    if (op < 12) {  // create: good, another law, or refused
      static const char* kScenarios[] = {"", "[controller]\ntype = \"pid\"\n", "[controller]\ntype = \"aux_backstepping\"\n",
                                         "[plant]\nmass_kg = -3\n", "[plant\n"};
      const char* text = kScenarios[rng_() % std::size(kScenarios)];
      const bool refused = text[0] == '[' && (text[1] == 'p');
      ehs_error* e = nullptr;
      void* p = nullptr;
      const unsigned which = static_cast<unsigned>(rng_() % 3);
      if (which == 0) p = ehs_controller_create(text, &e);
      if (which == 1) p = ehs_plant_create(refused ? text : "", &e);
      if (which == 2) p = ehs_trajectory_create(refused ? text : "", &e);
      if (refused != (p == nullptr) || refused != (e != nullptr)) return expect("create", false, true);
      if (p != nullptr) handles_.push_back({p, which == 0 ? Kind::controller : which == 1 ? Kind::plant : Kind::trajectory});
      if (e != nullptr) handles_.push_back({e, Kind::error});
      return expect("create", true, true);
    }
    if (op < 20) {  // free, or free again, any kind
      if (handles_.empty()) return "";
      H& h = handles_[rng_() % handles_.size()];
      const bool was_live = h.live;
      switch (h.kind) {
        case Kind::controller: ehs_controller_free(static_cast<ehs_controller*>(h.p)); break;
        case Kind::plant: ehs_plant_free(static_cast<ehs_plant*>(h.p)); break;
        case Kind::trajectory: ehs_trajectory_free(static_cast<ehs_trajectory*>(h.p)); break;
        case Kind::error: ehs_error_free(static_cast<ehs_error*>(h.p)); break;
      }
      h.live = false;
      return expect(was_live ? "free" : "free(again)", was_live || message_has("not a live"), was_live);
    }
    if (op < 40) {  // controller update / output
      auto* c = static_cast<ehs_controller*>(pick(Kind::controller, ok));
      double u = 12345.0;
      ehs_signals s{};
      const double dt = period();
      const bool update = rng_() % 3 != 0;
      const ehs_status st = update ? ehs_controller_update(c, &m, &r, dt, &u, &s) : ehs_controller_output(c, &m, &r, &u, &s);
      if (!ok) return expect("update(bad)", st == EHS_INVALID_ARGUMENT && u == 12345.0, false);
      const bool bad_dt = update && (!std::isfinite(dt) || dt < 0.0 || dt > EHS_CONTROLLER_MAX_DT_S);
      if (bad_dt) return expect("update(dt)", st == EHS_INVALID_ARGUMENT && u == 12345.0, true);
      if (st == EHS_OK) return expect("update", std::isfinite(u) && finite(s) && s.fault == 0, true);
      // EHS_HELD: the last valid u, finite, and a message.
      return expect("update(held)", st == EHS_HELD && std::isfinite(u) && s.fault == 1 && message_has("held"), true);
    }
    if (op < 48) {  // controller states
      auto* c = static_cast<ehs_controller*>(pick(Kind::controller, ok));
      const std::size_t n = ehs_controller_state_count(c);
      double x[3] = {value(), value(), value()};
      const std::size_t asked = rng_() % 4 == 0 ? static_cast<std::size_t>(rng_() % 4) : n;
      if (rng_() % 2 == 0) {
        const ehs_status st = ehs_controller_get_state(c, x, asked);
        if (!ok || asked != n) return expect("get_state(bad)", st == EHS_INVALID_ARGUMENT, ok);
        for (std::size_t i = 0; i < n; ++i) {
          if (!std::isfinite(x[i])) return expect("get_state", false, true);
        }
        return expect("get_state", st == EHS_OK, true);
      }
      bool all_finite = true;
      for (std::size_t i = 0; i < asked && i < 3; ++i) all_finite = all_finite && std::isfinite(x[i]);
      const ehs_status st = ehs_controller_set_state(c, x, asked);
      if (!ok || asked != n || !all_finite) return expect("set_state(bad)", st == EHS_INVALID_ARGUMENT, ok);
      return expect("set_state", st == EHS_OK, true);
    }
    if (op < 52) {  // controller queries and reset
      auto* c = static_cast<ehs_controller*>(pick(Kind::controller, ok));
      const char* type = ehs_controller_type(c);
      const double ts = ehs_controller_sample_time(c);
      ehs_controller_reset(c);
      if (!ok) return expect("type(bad)", type == nullptr && std::isnan(ts) && ehs_controller_fault_count(c) == 0, false);
      return expect("type", type != nullptr && ts > 0.0 && ehs_controller_fault_count(c) == 0, true);
    }
    if (op < 72) {  // plant step: bounded work, the state kept on refusal
      auto* p = static_cast<ehs_plant*>(pick(Kind::plant, ok));
      const double h = period();
      const double u = rng_() % 5 == 0 ? value() : 1e-3;
      const double t0 = ehs_plant_time(p);
      ehs_measurement before{}, after{};
      (void)ehs_plant_measure(p, &before);
      if (!ok) return expect("step(bad)", ehs_plant_step(p, u, h) == EHS_INVALID_ARGUMENT && std::isnan(t0), false);
      if (h > 1e-2 && h <= 100.0) return "";  // long but allowed: slow, and tested elsewhere
      const ehs_status st = ehs_plant_step(p, u, h);
      (void)ehs_plant_measure(p, &after);
      const bool refused = !std::isfinite(h) || !(h > 0.0) || std::isnan(u) || h > 100.0 || !(t0 + h > t0);
      if (refused || st != EHS_OK) {
        // Nothing changed: the time and the state are as they were.
        return expect(refused ? "step(refused)" : "step(diverged)",
                      (refused ? st == EHS_INVALID_ARGUMENT : st == EHS_DIVERGED) && ehs_plant_time(p) == t0 &&
                          after.y_m == before.y_m && after.p_L_pa == before.p_L_pa,
                      true);
      }
      return expect("step", std::isfinite(after.y_m) && std::isfinite(after.y_dot_m_s) && std::isfinite(after.p_L_pa) &&
                                ehs_plant_time(p) == t0 + h,
                    true);
    }
    if (op < 80) {  // plant state, force, saturation, reset
      auto* p = static_cast<ehs_plant*>(pick(Kind::plant, ok));
      const ehs_measurement x{value(), value(), value()};
      const bool x_ok = std::isfinite(x.y_m) && std::isfinite(x.y_dot_m_s) && std::isfinite(x.p_L_pa);
      const ehs_status st = ehs_plant_set_state(p, &x);
      const double f = value();
      const ehs_status sf = ehs_plant_set_external_force(p, f);
      const double sat = ehs_plant_saturate(p, value());
      if (rng_() % 8 == 0) ehs_plant_reset(p);
      if (!ok) return expect("plant(bad)", st == EHS_INVALID_ARGUMENT && sf == EHS_INVALID_ARGUMENT && std::isnan(sat), false);
      return expect("plant", (st == EHS_OK) == x_ok && (sf == EHS_OK) == std::isfinite(f) &&
                                 (std::isnan(sat) || std::abs(sat) <= 7.9e-3),
                    true);
    }
    if (op < 90) {  // the reference
      auto* tr = static_cast<ehs_trajectory*>(pick(Kind::trajectory, ok));
      ehs_reference_sample s{};
      const double t = value();
      const ehs_status st = ehs_trajectory_sample(tr, t, &s);
      if (!ok) return expect("sample(bad)", st == EHS_INVALID_ARGUMENT && std::isnan(ehs_trajectory_duration(tr)), false);
      if (st == EHS_OK) {
        return expect("sample", std::isfinite(t) && std::isfinite(s.y_d_m) && std::isfinite(s.y_d_dot_m_s) &&
                                    std::isfinite(s.y_d_ddot_m_s2) && std::isfinite(s.y_d_dddot_m_s3),
                      true);
      }
      return expect("sample(refused)", st == EHS_INVALID_ARGUMENT, true);
    }
    // the errors
    auto* e = static_cast<ehs_error*>(pick(Kind::error, ok));
    const std::size_t n = ehs_error_count(e);
    const char* text = ehs_error_text(e);
    const char* msg = ehs_error_message(e, rng_() % 3);
    if (!ok) return expect("error(bad)", n == 0 && text != nullptr && *text == '\0' && msg == nullptr, false);
    return expect("error", n >= 1 && text != nullptr && *text != '\0', true);
  }

  std::mt19937_64 rng_;
  std::vector<H> handles_;
  std::string trace_;
};

TEST(CApiCallSequences, RandomSequencesNeverCrashAndNeverReturnNonFiniteValuesWithOk) {
  constexpr std::uint64_t kSeed = 20261223;
  constexpr int kSequences = 3000;
  Sequencer seq(kSeed);
  std::mt19937 lengths(kSeed);
  for (int i = 0; i < kSequences; ++i) {
    const std::string why = seq.run(5 + static_cast<int>(lengths() % 40));
    ASSERT_EQ(why, "") << "seed " << kSeed << ", sequence " << i;
  }
}

}  // namespace
