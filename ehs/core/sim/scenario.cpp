#include "ehs/core/sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <charconv>
#include <string>

#include "ehs/core/validation.hpp"

namespace ehs {

namespace {
std::string window_text(const TimeWindow& w) {
  std::string text(1, '[');  // append, not "[" + …: GCC 12 warns falsely (-Wrestrict)
  text.append(check::format_value(w.t0_s)).append(", ").append(check::format_value(w.t1_s)).append("]");
  return text;
}
}  // namespace

void Scenario::validate(check::Problems& problems) const {
  // The name appears in outputs and may name a directory, so it is kept to a safe alphabet.
  const bool name_ok = !name.empty() && name.size() <= 64 &&
                       name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789_-.") == std::string::npos &&
                       name != "." && name != "..";
  if (!name_ok) {
    std::string shown(1, '"');
    shown.append(name.substr(0, 64)).append("\"");
    problems.add_text("name", shown, "must be 1-64 characters of letters, digits, '_', '-' and '.'");
  }
  plant.validate(problems);
  const double stroke_m = plant.stroke_m;
  load.validate(problems);
  validate_controller(controller_type, controllers, nominal(), sim.mode == SimMode::sampled ? sim.sample_time_s : 0.0,
                      problems);
  sim.validate(problems);
  uncertainty.validate(problems);
  {
    // A relative spread of a parameter whose nominal value is 0 would draw nothing.
    for (std::size_t i = 0; i < kNumUncertainParameters; ++i) {
      const UncertainParameter& p = kUncertainParameters[i];
      const Spread& spread = uncertainty.spreads[i];
      if (spread.kind != Spread::Kind::none && spread.relative && spread.amount > 0.0 && plant.*p.parameter == 0.0) {
        // Built with append(): GCC 12 raises a false -Wrestrict on operator+ here.
        std::string shown(1, '"');
        shown.append(spread.to_string()).append("\"");
        std::string allowed("is relative, but the nominal value is 0, so it would draw nothing; give an absolute "
                            "spread in ");
        allowed.append(p.unit).append(", e.g. \"uniform 50\"");
        problems.add_text(std::string("uncertainty.").append(p.key), shown, allowed);
      }
    }
  }
  sensor.validate(problems);
  if (!(settling_band > 0.0 && settling_band < 1.0)) {
    problems.add("metrics.settling_band", settling_band, "must be > 0 and < 1 (a fraction of the move; 0.02: 2 %)");
  }
  if (!(std::isfinite(final_cycle_s) && final_cycle_s >= 0.0)) {
    problems.add("metrics.final_cycle_s", final_cycle_s, "must be finite and >= 0 (0: the reference's cycle)");
  }
  if (sensor.any() && sim.mode != SimMode::sampled) {
    problems.add_text("sensor", "noise, quantisation or delay",
                      "needs simulation.mode = \"sampled\": continuous mode has no sampling instants");
  }
  if (std::isfinite(sim.duration_s) && sim.duration_s > 0.0) load.validate_horizon(problems, sim.duration_s);
  const std::size_t before = problems.items().size();
  reference.validate(problems);
  const bool horizon_ok = std::isfinite(sim.duration_s) && sim.duration_s > 0.0;
  if (problems.items().size() == before && horizon_ok) {
    reference.validate_horizon(problems, sim.duration_s);  // a table: no holding past the samples
  }
  if (problems.items().size() == before && horizon_ok && std::isfinite(stroke_m) && stroke_m > 0.0) {
    const Reference ref(reference);
    // At the output interval (1 ms at most), but at most 1e6 samples: a 1 µs interval over
    // 40 s would take seconds to check (found by fuzz_scenario).
    const double step = std::max(std::isfinite(sim.output_interval_s) && sim.output_interval_s > 0.0
                                     ? std::min(sim.output_interval_s, 1e-3)
                                     : 1e-3,
                                 sim.duration_s * 1e-6);
    if (const auto exit = leaves_stroke(ref, sim.duration_s, step, 0.0, stroke_m)) {
      // "%.6g" by std::to_chars: the core formats, but writes nothing.
      auto g6 = [](double v) {
        char b[32];
        const auto r = std::to_chars(b, b + sizeof b, v, std::chars_format::general, 6);
        return std::string(b, r.ptr);
      };
      std::string where("y_d(");
      where.append(g6(exit->t_s)).append(" s) = ").append(g6(exit->y_m)).append(" m");
      problems.add_text("reference", "type \"" + std::string(reference.type.name()) + "\"",
                        "y_d leaves the stroke [0, " + check::format_value(stroke_m) + "] m (plant.stroke_m): " +
                            where + "; keep the reference inside it");
    }
  }
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const std::string f = "metrics.windows_s[" + std::to_string(i) + "]";
    const double t0 = windows[i].t0_s;
    const double t1 = windows[i].t1_s;
    if (!(std::isfinite(t0) && std::isfinite(t1) && t0 >= 0.0 && t1 > t0)) {
      problems.add_text(f, window_text(windows[i]),
                        "must be [t0, t1] with 0 <= t0 < t1, both finite");
    } else if (std::isfinite(sim.duration_s) && t1 > sim.duration_s * (1.0 + 1e-12)) {
      problems.add_text(f, window_text(windows[i]),
                        "must lie inside the horizon: t1 <= simulation.duration_s = " +
                            check::format_value(sim.duration_s));
    }
  }
}

void Scenario::validate() const { check::throw_if_invalid(*this); }

TimeWindow Scenario::final_cycle_window(const Reference& ref) const noexcept {
  double c = final_cycle_s;
  if (c <= 0.0) c = ref.cycle_s();
  if (!(c > 0.0) || c > sim.duration_s) c = c > sim.duration_s ? sim.duration_s : 0.1 * sim.duration_s;
  return {sim.duration_s - c, sim.duration_s};
}

Scenario paper_scenario(bool nn_enabled) {
  Scenario s;  // every default in the structs is the paper's value
  s.name = nn_enabled ? "proposed" : "without_nn";
  s.config<RobustNnConfig>().nn_enabled = nn_enabled;
  return s;
}

std::string continuous_gains_warning(const Scenario& s, std::string_view target) {
  if (s.sim.mode == SimMode::sampled) return {};
  char ts[32];
  const auto r = std::to_chars(ts, ts + sizeof ts, s.sim.sample_time_s, std::chars_format::general, 6);
  std::string w(target);
  w.append(" runs the law sampled at simulation.sample_time_s = ")
      .append(ts, r.ptr)
      .append(" s, but the scenario is in simulation.mode = \"continuous\": its gains were set (and by ehsctl tune "
              "scored) for the continuous law, and a law tuned so can saturate nearly all the time when sampled; check "
              "with ehsctl run --mode sampled, or tune with --set simulation.mode=\"sampled\"");
  return w;
}

}  // namespace ehs
