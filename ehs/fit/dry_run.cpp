#include "ehs/fit/dry_run.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "ehs/core/control/external_controller.hpp"
#include "ehs/core/sim/run.hpp"

namespace ehs::fit {

namespace {

// 1e3 for a value in metres shown in millimetres.
constexpr double kMm = 1e3;

// The command of row k, held until row k + 1: the sampled loop's controller.
class Replay final : public ExternalController {
 public:
  Replay(const std::vector<double>& u, double period_s) : u_(u), period_s_(period_s) {}
  double control(double t_s, const Measurement& /*m*/, const ReferenceSample& /*ref*/) override {
    const auto k = static_cast<std::size_t>(std::llround(t_s / period_s_));
    return u_[std::min(k, u_.size() - 1)];
  }

 private:
  const std::vector<double>& u_;
  double period_s_;
};

// A plant beyond eqs. (1)-(2) (a spool, two chambers, friction, end stops): the scenario's own
// plant in `ehsctl run`'s sampled loop, the command replayed at the rows' rate, its y, ẏ, p_L
// taken at each row (the loop's RK4 at the scenario's dt, or finer to divide the period).
PlantResponse rig_response(const Scenario& s, const Excitation& e, std::uint64_t& steps) {
  const double period = e.t_s[1] - e.t_s[0];
  Scenario r = s;
  r.sim.mode = SimMode::sampled;
  r.sim.sample_time_s = period;
  r.sim.output_interval_s = period;
  r.sim.dt_s = period / std::ceil(period / s.sim.dt_s - 1e-9);
  r.sim.duration_s = e.t_s.back() - e.t_s.front();
  r.windows.clear();
  steps = static_cast<std::uint64_t>(std::llround(r.sim.duration_s / r.sim.dt_s));
  if (steps > kMaxDryRunSubsteps) return {};
  Replay replay(e.u_m, period);
  PlantResponse out;
  struct Collect {
    PlantResponse& out;
    void operator()(const Sample& x) {
      out.y_m.push_back(x.x.y_m);
      out.y_dot_m_s.push_back(x.x.v_m_s);
      out.p_L_pa.push_back(x.x.p_L_pa);
      if (chambers) {
        out.p_A_pa.push_back(x.rig.p_A_pa);
        out.p_B_pa.push_back(x.rig.p_B_pa);
      }
      if (spool) out.x_v_m.push_back(x.rig.x_v_m);
    }
    bool chambers;
    bool spool;
  } collect{out, s.plant.cylinder.info().columns == ComponentColumns::chambers,
            s.plant.valve_dynamics.info().num_states > 0};
  ScenarioRunner runner(r);
  const SimResult res = runner.run_with(replay, collect);
  if (res.status != SimStatus::ok || out.y_m.size() != e.t_s.size()) {
    throw DryRunDiverged(fmt::format("the dry run of the scenario's plant stopped at t = {} s ({} of {} rows): the "
                                     "plant did not stay finite under the command, so no log is written",
                                     res.t_end_s, out.y_m.size(), e.t_s.size()));
  }
  return out;
}

}  // namespace

double DryRun::centred_start_m(double stroke_m, double y0_m) const noexcept {
  return y0_m + 0.5 * stroke_m - 0.5 * (y_min_m + y_max_m);
}

std::string near_supply_warning(std::string_view who, double p_L_abs_max_pa, double supply_pa,
                                std::string_view remedy) {
  if (!(p_L_abs_max_pa > 0.9 * supply_pa)) return {};
  return fmt::format("{} |p_L| reaches {:.4g} bar, {:.0f} % of the supply pressure {:.4g} bar: there the valve passes "
                     "little flow and the log tells little about the plant; {}",
                     who, p_L_abs_max_pa / 1e5, 100.0 * p_L_abs_max_pa / supply_pa, supply_pa / 1e5, remedy);
}

void add_log_noise(PlantResponse& r, double sigma_y_m, double sigma_p_pa, std::uint64_t seed) {
  add_white_noise(r.y_m, sigma_y_m, seed);
  add_white_noise(r.p_L_pa, sigma_p_pa, seed + 1);
  add_white_noise(r.p_A_pa, sigma_p_pa, seed + 2);
  add_white_noise(r.p_B_pa, sigma_p_pa, seed + 3);
}

DryRun dry_run(const Scenario& s, const Excitation& e) {
  DryRun out;
  if (e.t_s.size() < 2) throw std::invalid_argument("a dry run needs at least two rows");
  double u_max = 0.0;
  out.u_sat_m = e.u_m;
  for (double& u : out.u_sat_m) {
    u = ehs::sat(u, s.plant.spool);
    u_max = std::max(u_max, std::abs(u));
  }
  // The loops' own dt unless the plant is faster: RK4 at 0.1/|λ|max (plant_response.hpp).
  out.substep_s = std::min(kDefaultMaxSubstep_s, resolving_substep(s.plant, u_max));
  const double span_s = e.t_s.back() - e.t_s.front();
  const double substeps = static_cast<double>(e.t_s.size() - 1) + span_s / out.substep_s;
  if (!(substeps <= static_cast<double>(kMaxDryRunSubsteps))) {
    const bool stiff = out.substep_s < kDefaultMaxSubstep_s;
    throw std::invalid_argument(fmt::format(
        "the dry run of the {} s signal needs {:.3g} RK4 sub-steps of {:.3g} s, more than the {:.3g} it may take; {}",
        span_s, substeps, out.substep_s, static_cast<double>(kMaxDryRunSubsteps),
        stiff ? "the plant's fastest mode needs that sub-step: check plant.mass_kg, plant.bulk_modulus_pa and "
                "plant.half_volume_m3 (a plant this stiff is not a rig's), or shorten --duration"
              : "shorten --duration, or split the experiment"));
  }
  if (s.plant.is_paper_plant()) {
    out.response = simulate_response(s.plant, s.load, s.sim.initial_state, e.t_s, out.u_sat_m,
                                     InputHold::zero_order, out.substep_s);
  } else {
    std::uint64_t steps = 0;
    out.substep_s = s.sim.dt_s;
    out.response = rig_response(s, e, steps);
    if (steps > kMaxDryRunSubsteps) {
      throw std::invalid_argument(fmt::format("the dry run of the {} s signal through the scenario's rig plant needs "
                                              "{} steps of the loop's dt, more than the {:.3g} it may take; shorten "
                                              "--duration, or split the experiment",
                                              span_s, steps, static_cast<double>(kMaxDryRunSubsteps)));
    }
  }
  const PlantResponse& r = out.response;
  for (std::size_t i = 0; i < e.t_s.size(); ++i) {
    const char* bad = !std::isfinite(r.y_m[i]) ? "y" : !std::isfinite(r.y_dot_m_s[i]) ? "y_dot"
                                                   : !std::isfinite(r.p_L_pa[i])    ? "p_L"
                                                                                    : nullptr;
    if (bad != nullptr) {
      throw DryRunDiverged(fmt::format("the dry run diverged: {} is not finite at t = {} s (row {}); the plant "
                                       "integrated with sub-steps of {:.3g} s did not stay finite, so no log is written",
                                       bad, e.t_s[i], i + 1, out.substep_s));
    }
  }
  const auto [y_lo, y_hi] = std::minmax_element(r.y_m.begin(), r.y_m.end());
  out.y_min_m = *y_lo;
  out.y_max_m = *y_hi;
  for (const double p : r.p_L_pa) out.p_L_abs_max_pa = std::max(out.p_L_abs_max_pa, std::abs(p));
  const double stroke = s.plant.stroke_m;
  const double travel = out.y_max_m - out.y_min_m;
  if (travel > stroke) {
    throw std::invalid_argument(fmt::format(
        "the experiment needs {:.4g} mm of travel (y from {:.4g} to {:.4g} mm in the dry run) but the stroke "
        "plant.stroke_m is {:.4g} mm: lower --amplitude or --duration (the cylinder integrates the flow, so a slow "
        "or long signal drifts further), or raise a multisine's --f-min",
        travel * kMm, out.y_min_m * kMm, out.y_max_m * kMm, stroke * kMm));
  }
  // Eqs. (1)-(2) depend on y only through the spring k·y: without one, where the piston starts
  // changes nothing but an offset, and the rig's operator centres it (the summary says where).
  if ((out.y_min_m < 0.0 || out.y_max_m > stroke) && s.plant.stiffness_n_m != 0.0) {
    const double start = out.centred_start_m(stroke, s.sim.initial_state.y_m);
    out.warnings.push_back(fmt::format(
        "from initial_state.y_m = {:.4g} mm the dry run reaches y = [{:.4g}, {:.4g}] mm, outside the stroke [0, {:.4g}] "
        "mm, and the spring plant.stiffness_n_m makes the force depend on where; set initial_state.y_m = {:.4g} mm "
        "(and start the piston there on the rig)",
        s.sim.initial_state.y_m * kMm, out.y_min_m * kMm, out.y_max_m * kMm, stroke * kMm, start * kMm));
  }
  if (std::string w = near_supply_warning("the dry run's", out.p_L_abs_max_pa, s.plant.supply_pressure_pa,
                                          "lower --amplitude or raise --f-min");
      !w.empty()) {
    out.warnings.push_back(std::move(w));
  }
  return out;
}

}  // namespace ehs::fit
