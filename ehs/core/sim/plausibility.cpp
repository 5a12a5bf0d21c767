#include "ehs/core/sim/plausibility.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>

#include "ehs/core/reference/reference.hpp"

namespace ehs {

namespace {

// "%.4g" by std::to_chars: the core formats, but writes nothing.
std::string g4(double v) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v, std::chars_format::general, 4);
  return {b, r.ptr};
}

struct Range {
  std::string_view key;
  double value;
  double lo;
  double hi;
  std::string_view unit;
  std::string_view typical;  // what a rig has, and the slip that gives the value
};

}  // namespace

double steady_speed_m_s(const ActuatorParams& p, double x_m) noexcept {
  const double sign = x_m < 0.0 ? -1.0 : 1.0;
  const double kq = p.discharge_coeff * p.area_gradient_m * std::abs(x_m) / std::sqrt(p.oil_density_kg_m3);
  // g(|v|) = flow needed − flow given, increasing in |v|: 0 at the steady speed.
  const auto g = [&](double speed) {
    const double v = sign * speed;
    const double p_l = (p.damping_n_s_m * v + p.load_force_n) / p.piston_area_m2;
    const double drop_sign = p.valve_law == ValveLaw::signed_load_pressure ? sign : 1.0;
    const double drop = std::max(p.supply_pressure_pa - drop_sign * p_l, 0.0);
    return p.piston_area_m2 * speed + sign * p.leakage_m3_s_pa * p_l - kq * std::sqrt(drop);
  };
  double lo = 0.0;
  double hi = kq * std::sqrt(p.supply_pressure_pa) / p.piston_area_m2;  // no load, no leakage
  if (!(g(lo) < 0.0)) return 0.0;  // the load holds the piston: it does not move this way
  for (int i = 0; i < 200 && g(hi) < 0.0; ++i) hi *= 2.0;
  for (int i = 0; i < 100; ++i) {
    const double m = 0.5 * (lo + hi);
    (g(m) < 0.0 ? lo : hi) = m;
  }
  return sign * 0.5 * (lo + hi);
}

std::vector<std::string> plausibility_warnings(const Scenario& s) {
  std::vector<std::string> out;
  const ActuatorParams& p = s.plant;
  // Wide bounds: a value outside is no hydraulic rig's, and most often a unit slip.
  const Range ranges[] = {
      {"valve.spool_upper_m", p.spool.upper_m, 1e-5, 0.02, "m",
       "a servo-valve's spool travels a few millimetres (Table I: 7.9e-3 m); a value in mm gives this"},
      {"valve.spool_lower_m", -p.spool.lower_m, 1e-5, 0.02, "m",
       "a servo-valve's spool travels a few millimetres (Table I: -7.9e-3 m); a value in mm gives this"},
      {"plant.supply_pressure_pa", p.supply_pressure_pa, 1e5, 1e8, "Pa",
       "a supply is 10-350 bar, 1e6-3.5e7 Pa; a value in bar or MPa gives this"},
      {"plant.piston_area_m2", p.piston_area_m2, 1e-6, 0.5, "m²",
       "a cylinder's area is 1e-5 to 0.1 m² (Table I: 2.01e-4); a value in mm² or cm² gives this"},
      {"plant.stroke_m", p.stroke_m, 1e-3, 10.0, "m", "a stroke is millimetres to metres; a value in mm gives this"},
      {"plant.bulk_modulus_pa", p.bulk_modulus_pa, 1e7, 1e10, "Pa",
       "oil's effective bulk modulus is 1e8-2e9 Pa; a value in bar or MPa gives this"},
      {"plant.mass_kg", p.mass_kg, 1e-3, 1e5, "kg", "a value in g or t gives this"},
  };
  for (const Range& r : ranges) {
    if (!(r.value >= r.lo && r.value <= r.hi)) {
      out.push_back(std::string(r.key) + " = " + g4(r.key == "valve.spool_lower_m" ? -r.value : r.value) + " " +
                    std::string(r.unit) + " is outside [" + g4(r.lo) + ", " + g4(r.hi) + "] " + std::string(r.unit) +
                    ", where every rig's is: " + std::string(r.typical) + " (the key is in SI units)");
    }
  }
  // The reference against the valve's no-load speed, each way.
  const Reference ref(s.reference);
  const double step = std::max(std::min(s.sim.output_interval_s, 1e-3), s.sim.duration_s * 1e-6);
  double v_out = 0.0, v_in = 0.0, t_out = 0.0, t_in = 0.0;
  for (double t = 0.0; t <= s.sim.duration_s + 0.5 * step; t += step) {
    const double v = ref.sample(std::min(t, s.sim.duration_s)).dy_m_s;
    if (v > v_out) {
      v_out = v;
      t_out = t;
    }
    if (-v > v_in) {
      v_in = -v;
      t_in = t;
    }
  }
  const double cap_out = steady_speed_m_s(p, p.spool.upper_m), cap_in = -steady_speed_m_s(p, p.spool.lower_m);
  std::string ways;
  const auto too_fast = [&](double v, double t, double cap, const char* way, const char* limit, double x) {
    ways += std::string(ways.empty() ? "" : "; ") + g4(v) + " m/s " + way + " at t = " + g4(t) + " s, where the " +
            "valve open to " + limit + " = " + g4(x) + " m moves the piston at most " + g4(cap) + " m/s";
  };
  if (v_out > cap_out) too_fast(v_out, t_out, cap_out, "outwards", "valve.spool_upper_m", p.spool.upper_m);
  if (v_in > cap_in) too_fast(-v_in, t_in, cap_in, "inwards", "valve.spool_lower_m", p.spool.lower_m);
  if (!ways.empty()) {
    out.push_back("the reference asks for more speed than the valve gives at the supply pressure (steadily, eqs. 1-3 "
                  "with the damping, the leakage and the load): ẏ_d = " + ways + ". The law saturates there and the "
                  "error grows (the paper's study does so on purpose); else slow the reference, or check "
                  "plant.supply_pressure_pa, valve.area_gradient_m and plant.piston_area_m2");
  }
  return out;
}

}  // namespace ehs
