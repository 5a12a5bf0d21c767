#include "ehs/fit/identify.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <optional>
#include <stdexcept>

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <glog/logging.h>
#include <fmt/format.h>

#include "ehs/core/analysis/linearize.hpp"

namespace ehs::fit {

namespace {

// Continuity residuals weigh this much more than a data residual of one noise level, in the
// last pass. The first passes tie the segments loosely (1, then 30), so that the search is not
// held to the narrow valley of near-exact continuity while the parameters are still far off.
constexpr std::array<double, 3> kContinuityWeights{1.0, 30.0, 1e3};
// A direction of the (normalised) information matrix this much weaker than the strongest
// is one the data do not see at all; kPoorlySeparated: one they see only faintly.
constexpr double kUnidentifiable = 1e-10;
constexpr double kPoorlySeparated = 1e-7;
constexpr double kZ95 = 1.959963984540054;  // the 97.5 % quantile of the normal distribution

// One estimated plant quantity in the search.
struct ThetaMap {
  std::size_t quantity = 0;  // in kPlantQuantities; for a log effect, in kLogQuantities
  bool log_effect = false;
  Transform transform = Transform::linear;
  double scale = 1.0;
};

// What a logged channel is of the plant's state.
enum class Observable {
  place,          // a place of the rig's state (y, p_A, p_B)
  load_pressure,  // the cylinder's p_L
  metering,       // the spool's x_v, clamped to its travel
};

// One logged channel the fit compares with the plant.
struct Channel {
  std::string name;  // "y", "p_L", "p_A", "p_B", "x_v"
  std::string unit;
  const std::vector<double>* data = nullptr;
  Observable what = Observable::place;
  std::size_t place = 0;  // for Observable::place
  double sigma = 1.0;     // the noise level it is weighed by
  int offset = -1;        // the θ of its sensor's offset (log.*_offset_*), or none
};

// Everything the segments share; the weights change between passes.
struct Shared {
  const MeasuredLog* log = nullptr;
  LoggedInput input;
  ActuatorParams prior_plant;
  PlantQuantities<double> prior{};
  std::vector<ThetaMap> theta;
  std::vector<std::size_t> places;  // the rig's places each segment's initial state holds
  std::vector<double> state_scale;  // each one's scale (RigActuator::kStates)
  std::vector<Channel> channels;
  Derivatives derivatives = Derivatives::automatic;
  std::vector<double> inv_continuity;  // per place of `places`
  int delay = -1;             // the θ of log.input_delay_s, or none
  double delay_step_z = 0.0;  // its difference step in the search coordinate: half a sub-step
  [[nodiscard]] std::size_t ns() const noexcept { return places.size(); }
};

struct Segment {
  std::size_t first = 0;  // its first row
  std::size_t last = 0;   // its last row: the next segment's first, or the log's last
  bool has_next = false;
  std::size_t compared_from = 0;  // its first row compared with the log (its first, but in the first segment)
  [[nodiscard]] std::size_t data_rows() const noexcept { return (has_next ? last : last + 1) - compared_from; }
};

template <class T>
T physical(const ThetaMap& m, const T& z) {
  using std::exp;
  return m.transform == Transform::log ? T(exp(z)) : T(z * m.scale);
}

inline double value_of(double x) { return x; }
template <int N>
double value_of(const ceres::Jet<double, N>& x) {
  return x.a;
}

template <class M, class S>
auto observed(const M& m, const Channel& c, const S& s) {
  using T = typename S::value_type;
  switch (c.what) {
    case Observable::load_pressure: return T(m.plant.load_pressure(s.data()));
    case Observable::metering: return T(m.plant.metering(0.0, s.data()));
    case Observable::place: break;
  }
  return s[c.place];
}

// The residuals of one segment: (simulated − measured)/σ for each channel at its data rows,
// then the continuity residuals (end state − next segment's state)/c.
template <class T>
void segment_residuals(const Shared& sh, const Segment& seg, const T* z_theta, const T* z_state,
                       const double* z_next, T* r) {
  PlantQuantities<T> q;
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = T(sh.prior[i]);
  for (std::size_t j = 0; j < sh.theta.size(); ++j) {
    if (!sh.theta[j].log_effect) q[sh.theta[j].quantity] = physical(sh.theta[j], z_theta[j]);
  }
  // The delay moves the input in time, a double: its column is a difference (SegmentCost).
  const double delay_s =
      sh.delay >= 0 ? value_of(physical(sh.theta[static_cast<std::size_t>(sh.delay)], z_theta[sh.delay])) : 0.0;
  std::vector<T> offset(sh.channels.size(), T(0.0));
  for (std::size_t c = 0; c < sh.channels.size(); ++c) {
    const int j = sh.channels[c].offset;
    if (j >= 0) offset[c] = physical(sh.theta[static_cast<std::size_t>(j)], z_theta[j]);
  }
  with_response_model(sh.prior_plant, q, [&](const auto& m) {
    using S = typename std::decay_t<decltype(m)>::StateVector;
    S x;
    for (auto& c : x) c = T(0.0);
    for (std::size_t b = 0; b < sh.ns(); ++b) x[sh.places[b]] = z_state[b] * sh.state_scale[b];
    std::size_t k = 0;
    integrate_rows(m, sh.input, seg.first, seg.last, x, [&](std::size_t i, const S& s) {
      if ((seg.has_next && i == seg.last) || i < seg.compared_from) return;
      for (std::size_t c = 0; c < sh.channels.size(); ++c) {
        const Channel& ch = sh.channels[c];
        r[k++] = (observed(m, ch, s) + offset[c] - (*ch.data)[i]) * (1.0 / ch.sigma);
      }
    }, delay_s);
    if (seg.has_next) {
      for (std::size_t b = 0; b < sh.ns(); ++b) {
        r[k++] = (x[sh.places[b]] - z_next[b] * sh.state_scale[b]) * sh.inv_continuity[b];
      }
    }
  });
}

class SegmentCost final : public ceres::CostFunction {
 public:
  SegmentCost(const Shared* shared, Segment seg) : sh_(shared), seg_(seg) {
    const std::size_t ns = shared->ns();
    set_num_residuals(static_cast<int>(seg.data_rows() * shared->channels.size() + (seg.has_next ? ns : 0)));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(shared->theta.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(ns));
    if (seg.has_next) mutable_parameter_block_sizes()->push_back(static_cast<int>(ns));
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* z_next = seg_.has_next ? parameters[2] : nullptr;
    if (jacobians == nullptr) {
      segment_residuals<double>(*sh_, seg_, parameters[0], parameters[1], z_next, residuals);
      return all_finite(residuals);
    }
    const std::size_t ns = sh_->ns();
    const std::size_t n = sh_->theta.size() + ns;
    if (sh_->derivatives == Derivatives::numeric) {
      numeric(parameters, residuals, jacobians);
    } else if (n <= 4) {
      automatic<4>(parameters, residuals, jacobians);
    } else if (n <= 8) {
      automatic<8>(parameters, residuals, jacobians);
    } else if (n <= 12) {
      automatic<12>(parameters, residuals, jacobians);
    } else if (n <= 16) {
      automatic<16>(parameters, residuals, jacobians);
    } else if (n <= kMaxFitUnknowns) {
      automatic<kMaxFitUnknowns>(parameters, residuals, jacobians);
    } else {
      numeric(parameters, residuals, jacobians);
    }
    if (sh_->delay >= 0 && jacobians[0] != nullptr) delay_column(parameters, jacobians[0]);
    if (seg_.has_next && jacobians[2] != nullptr) {
      const auto rows = static_cast<std::size_t>(num_residuals());
      std::fill(jacobians[2], jacobians[2] + rows * ns, 0.0);
      for (std::size_t c = 0; c < ns; ++c) {
        jacobians[2][(rows - ns + c) * ns + c] = -sh_->state_scale[c] * sh_->inv_continuity[c];
      }
    }
    return all_finite(residuals);
  }

 private:
  bool all_finite(const double* r) const {
    for (int i = 0; i < num_residuals(); ++i) {
      if (!std::isfinite(r[i])) return false;
    }
    return true;
  }

  // Dual numbers with N lanes: the plant parameters, then the segment's initial state.
  template <int N>
  void automatic(double const* const* parameters, double* residuals, double** jacobians) const {
    using J = ceres::Jet<double, N>;
    const std::size_t nt = sh_->theta.size();
    const std::size_t ns = sh_->ns();
    std::vector<J> zt(nt);
    for (std::size_t j = 0; j < nt; ++j) zt[j] = J(parameters[0][j], static_cast<int>(j));
    std::vector<J> zs(ns);
    for (std::size_t c = 0; c < ns; ++c) zs[c] = J(parameters[1][c], static_cast<int>(nt + c));
    std::vector<J> r(static_cast<std::size_t>(num_residuals()));
    segment_residuals<J>(*sh_, seg_, zt.data(), zs.data(), seg_.has_next ? parameters[2] : nullptr, r.data());
    for (std::size_t i = 0; i < r.size(); ++i) {
      residuals[i] = r[i].a;
      if (jacobians[0] != nullptr) {
        for (std::size_t j = 0; j < nt; ++j) jacobians[0][i * nt + j] = r[i].v[static_cast<int>(j)];
      }
      if (jacobians[1] != nullptr) {
        for (std::size_t c = 0; c < ns; ++c) jacobians[1][i * ns + c] = r[i].v[static_cast<int>(nt + c)];
      }
    }
  }

  // The delay's column: central differences over one sub-step (±half of one). The response is
  // piecewise linear in the delay between sub-step boundaries (delayed_spool), so the difference
  // is the slope across the sub-step the delay sits in, whatever the step within it.
  void delay_column(double const* const* parameters, double* jac) const {
    const std::size_t nt = sh_->theta.size();
    const auto j = static_cast<std::size_t>(sh_->delay);
    const auto rows = static_cast<std::size_t>(num_residuals());
    const double* z_next = seg_.has_next ? parameters[2] : nullptr;
    std::vector<double> zt(parameters[0], parameters[0] + nt);
    std::vector<double> plus(rows), minus(rows);
    const double h = sh_->delay_step_z;
    zt[j] = parameters[0][j] + h;
    segment_residuals<double>(*sh_, seg_, zt.data(), parameters[1], z_next, plus.data());
    zt[j] = parameters[0][j] - h;
    segment_residuals<double>(*sh_, seg_, zt.data(), parameters[1], z_next, minus.data());
    for (std::size_t i = 0; i < rows; ++i) jac[i * nt + j] = (plus[i] - minus[i]) / (2.0 * h);
  }

  // Central differences of the double integration, a step of 1e-6 (relative above 1).
  void numeric(double const* const* parameters, double* residuals, double** jacobians) const {
    const std::size_t nt = sh_->theta.size();
    const std::size_t ns = sh_->ns();
    const auto rows = static_cast<std::size_t>(num_residuals());
    const double* z_next = seg_.has_next ? parameters[2] : nullptr;
    std::vector<double> zt(parameters[0], parameters[0] + nt);
    std::vector<double> zs(parameters[1], parameters[1] + ns);
    segment_residuals<double>(*sh_, seg_, zt.data(), zs.data(), z_next, residuals);
    std::vector<double> plus(rows), minus(rows);
    auto column = [&](double& z, double* jac, std::size_t stride, std::size_t col) {
      const double z0 = z;
      const double h = 1e-6 * std::max(1.0, std::abs(z0));
      z = z0 + h;
      segment_residuals<double>(*sh_, seg_, zt.data(), zs.data(), z_next, plus.data());
      z = z0 - h;
      segment_residuals<double>(*sh_, seg_, zt.data(), zs.data(), z_next, minus.data());
      z = z0;
      for (std::size_t i = 0; i < rows; ++i) jac[i * stride + col] = (plus[i] - minus[i]) / (2.0 * h);
    };
    if (jacobians[0] != nullptr) {
      for (std::size_t j = 0; j < nt; ++j) column(zt[j], jacobians[0], nt, j);
    }
    if (jacobians[1] != nullptr) {
      for (std::size_t c = 0; c < ns; ++c) column(zs[c], jacobians[1], ns, c);
    }
  }

  const Shared* sh_;
  Segment seg_;
};

class ProgressCallback final : public ceres::IterationCallback {
 public:
  ProgressCallback(const IdentifyOptions& o, int pass) : o_(o), pass_(pass) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (o_.cancel != nullptr && o_.cancel->load()) return ceres::SOLVER_ABORT;
    if (o_.progress) o_.progress({pass_, s.iteration, s.cost, s.step_norm});
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const IdentifyOptions& o_;
  int pass_;
};

// Ceres logs through glog: a failed evaluation dumps every residual of the block (a megabyte for
// one bad cell) and "Logging before InitGoogleLogging" to stderr. What a fit reports, it says in
// its result; only a fatal message (a failed CHECK, before it aborts) still reaches stderr.
void quiet_solver_logging() {
  static std::once_flag once;
  std::call_once(once, [] { FLAGS_minloglevel = google::GLOG_FATAL; });
}

// Segments of about segment_s each; a last piece shorter than half of one joins the one before.
std::vector<Segment> make_segments(const std::vector<double>& t, double segment_s) {
  std::vector<std::size_t> starts{0};
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    if (t[i] - t[starts.back()] >= segment_s - 1e-12) starts.push_back(i);
  }
  if (starts.size() > 1 && t.back() - t[starts.back()] < 0.5 * segment_s) starts.pop_back();
  std::vector<Segment> segs;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const bool has_next = k + 1 < starts.size();
    segs.push_back({starts[k], has_next ? starts[k + 1] : t.size() - 1, has_next, starts[k]});
  }
  return segs;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// A robust high-pass estimate of white measurement noise: the median absolute third
// difference, which for noise of σ has a spread of √20 σ.
double difference_noise(const std::vector<double>& x) {
  std::vector<double> d;
  d.reserve(x.size());
  for (std::size_t i = 3; i < x.size(); ++i) d.push_back(std::abs(x[i] - 3.0 * x[i - 1] + 3.0 * x[i - 2] - x[i - 3]));
  return 1.482602218505602 * median(std::move(d)) / std::sqrt(20.0);
}

double range_of(const std::vector<double>& x) {
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  return *hi - *lo;
}

// The smallest noise level a channel is weighted by, so that a noise-free log's weights stay finite.
double noise_floor(const std::vector<double>& x) { return std::max(1e-12 * range_of(x), 1e-300); }

// The noise a log's channel carries, measured without the model: the high-pass estimate, at
// least the rounding of a sensor of the values' resolution (the smallest step between two
// rows, whose uniform error has a spread of step/√12): a quantised signal at rest has third
// differences of zero.
double measured_noise(const std::vector<double>& x) {
  double step = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < x.size(); ++i) {
    const double d = std::abs(x[i] - x[i - 1]);
    if (d > 0.0) step = std::min(step, d);
  }
  const double rounding = std::isfinite(step) ? step / std::sqrt(12.0) : 0.0;
  return std::max({difference_noise(x), rounding, noise_floor(x)});
}

// The shooting problem: the shared data, the segments and the search point.
struct Shooting {
  Shared sh;
  std::vector<Segment> segs;
  std::vector<double> theta;               // search coordinates of the plant parameters
  std::vector<std::vector<double>> state;  // scaled initial state of each segment (sh.places)
  std::vector<bool> state0_free;           // which places of the first segment's state are searched
  double continuity_weight = kContinuityWeights.front();
  double substep_s = 0.0;  // the sub-step bound in force
  double mean_dt = 0.0;

  // The channel that observes place `place` of the state, or the one whose rate it is: its
  // noise level (per row, for a rate), or 0 when no channel sees it.
  [[nodiscard]] double observing_sigma(std::size_t place) const {
    const auto at = [&](Observable what, std::size_t pl) {
      for (const auto& c : sh.channels) {
        if (c.what == what && (what != Observable::place || c.place == pl)) return c.sigma;
      }
      return 0.0;
    };
    if (place == 0) return at(Observable::place, 0);
    if (place == 1) return at(Observable::place, 0) / mean_dt;
    if (place < RigPlaces::kSpoolAt) {
      const double own = at(Observable::place, place);
      return own > 0.0 ? own : at(Observable::load_pressure, 0);
    }
    if (place == RigPlaces::kSpoolAt) return at(Observable::metering, 0);
    return at(Observable::metering, 0) / mean_dt;
  }
  void set_noise(const std::vector<double>& sigmas) {
    for (std::size_t c = 0; c < sh.channels.size(); ++c) sh.channels[c].sigma = sigmas[c];
    // Continuity: a thousandth of the noise of the channel that sees a place (of its rate over a
    // row, for ẏ and ẋ_v), or a millionth of its scale when no channel does.
    sh.inv_continuity.resize(sh.ns());
    for (std::size_t b = 0; b < sh.ns(); ++b) {
      const double sigma = observing_sigma(sh.places[b]);
      sh.inv_continuity[b] = sigma > 0.0 ? continuity_weight / sigma : 1e6 / sh.state_scale[b];
    }
  }
  [[nodiscard]] std::vector<double> sigmas() const {
    std::vector<double> out;
    for (const auto& c : sh.channels) out.push_back(c.sigma);
    return out;
  }
  [[nodiscard]] std::size_t rows_of(const Segment& s) const { return s.data_rows() * sh.channels.size(); }
  [[nodiscard]] std::size_t residuals_of(const Segment& s) const { return rows_of(s) + (s.has_next ? sh.ns() : 0); }
};

// The sub-step bound: the options', or (0) the one that resolves the prior's fastest mode.
double substep_of(const IdentifyOptions& o, const std::vector<double>& input, const Scenario& prior) {
  if (o.max_substep_s > 0.0) return o.max_substep_s;
  double u_max = 0.0;
  for (const double u : input) u_max = std::max(u_max, std::abs(u));
  return resolving_substep(prior.plant, u_max);
}

// The searched states of each slot's component in the prior plant.
struct PlantStates {
  std::size_t cylinder = 0;  // searched places from kCylinderAt
  std::size_t spool = 0;     // from kSpoolAt
  bool two_chambers = false;
};
PlantStates plant_states(const ActuatorParams& plant) {
  const RigModel<double> m(plant);
  PlantStates out;
  out.cylinder = visit_component(m.cylinder, []<class C>(const C&) { return kSearchedStatesOf<C>; });
  out.spool = visit_component(m.spool, []<class S>(const S&) { return kSearchedStatesOf<S>; });
  out.two_chambers = plant.cylinder.info().columns == ComponentColumns::chambers;
  return out;
}

// The prior plant's whole state at every row of the log, from its initial state.
std::vector<RigState<double>> prior_states(const ActuatorParams& plant, const LoadProfile& load, const State& x0,
                                           const LoggedInput& in, std::size_t rows) {
  const RigState<double> start = RigActuator(plant, load).initial(x0);
  std::vector<RigState<double>> out;
  out.reserve(rows);
  with_response_model(plant, plant_quantities(plant), [&](const auto& m) {
    using S = typename std::decay_t<decltype(m)>::StateVector;
    S x;
    std::copy_n(start.begin(), x.size(), x.begin());
    integrate_rows(m, in, 0, rows - 1, x, [&out](std::size_t /*i*/, const S& s) {
      RigState<double> whole{};
      std::copy(s.begin(), s.end(), whole.begin());
      out.push_back(whole);
    });
  });
  return out;
}

Shooting make_shooting(const MeasuredLog& log, const Scenario& prior, const std::vector<FitParameter>& params,
                       const IdentifyOptions& o) {
  if (params.empty()) throw std::invalid_argument("identification needs at least one parameter to estimate");
  require_plant_parameter(params);
  if (!(o.segment_s > 0.0) || !(o.max_substep_s >= 0.0)) {
    throw std::invalid_argument("the segment length must be > 0 and the sub-step >= 0");
  }
  const PlantStates ps = plant_states(prior.plant);
  // A spool with dynamics is driven by the command, and its state is what a logged x_v shows.
  const bool spool_states = ps.spool > 0;
  if (spool_states && log.command_m.empty()) {
    throw std::invalid_argument(fmt::format(
        "the prior's valve.dynamics = \"{}\" models how the spool follows the command, so the fit drives it with "
        "the command: the log has x_v (\"{}\") but neither u_sat nor u; log the command too, or set "
        "valve.dynamics = \"none\" to drive the cylinder with the measured x_v",
        prior.plant.valve_dynamics.name(), log.columns.x_v));
  }
  const std::vector<double>& input = spool_states ? log.command_m : log.u_sat_m;
  Shooting p;
  p.sh.log = &log;
  p.substep_s = substep_of(o, input, prior);
  {
    // The work of one pass over the log is bounded: every evaluation of the residuals takes it.
    double substeps = 0.0;
    for (std::size_t i = 0; i + 1 < log.rows(); ++i) {
      substeps += std::max(1.0, std::ceil((log.t_s[i + 1] - log.t_s[i]) / p.substep_s - 1e-9));
    }
    if (!(substeps <= kMaxFitSubsteps)) {
      throw SpelledError(SpelledText(fmt::format(
                             "a sub-step of {:.3g} s{} gives {:.3g} RK4 sub-steps over the log, more than the {:.3g} "
                             "one pass of the fit may take (each iteration takes several passes); use a larger "
                             "sub-step (0: the one that resolves the prior's fastest mode) or a shorter log",
                             p.substep_s,
                             o.max_substep_s > 0.0 ? "" : " (the one that resolves the prior plant's fastest mode)",
                             substeps, kMaxFitSubsteps))
                             .append(time_unit_hint(log)));
    }
  }
  p.sh.input = LoggedInput(log.t_s, input, o.hold, p.substep_s, prior.plant.spool, prior.load);
  p.sh.prior_plant = prior.plant;
  p.sh.prior = plant_quantities(prior.plant);
  p.sh.derivatives = o.derivatives;
  // The places searched: y, ẏ, the cylinder's pressures, the spool's states.
  p.sh.places = {0, 1};
  for (std::size_t c = 0; c < ps.cylinder; ++c) p.sh.places.push_back(RigPlaces::kCylinderAt + c);
  for (std::size_t c = 0; c < ps.spool; ++c) p.sh.places.push_back(RigPlaces::kSpoolAt + c);
  for (const std::size_t place : p.sh.places) p.sh.state_scale.push_back(RigActuator::kStates[place].scale);
  // The channels compared_channels() names, each with what it observes of the state.
  for (const std::string& name : compared_channels(prior.plant, log)) {
    if (name == "y") p.sh.channels.push_back({"y", "m", &log.y_m, Observable::place, 0});
    if (name == "p_A") p.sh.channels.push_back({"p_A", "Pa", &log.p_A_pa, Observable::place, RigPlaces::kCylinderAt});
    if (name == "p_B") {
      p.sh.channels.push_back({"p_B", "Pa", &log.p_B_pa, Observable::place, RigPlaces::kCylinderAt + 1});
    }
    if (name == "p_L") p.sh.channels.push_back({"p_L", "Pa", &log.p_L_pa, Observable::load_pressure, 0});
    if (name == "x_v") p.sh.channels.push_back({"x_v", "m", &log.x_v_m, Observable::metering, 0});
  }
  const std::size_t ns = p.sh.ns();
  // The first segment starts where the prior says, except for the initial_state.* keys
  // estimated and, for a rig's states beyond eq. (2)'s, those a channel observes.
  p.state0_free.assign(ns, false);
  for (std::size_t k = 0; k < params.size(); ++k) {
    const auto& fp = params[k];
    if (fp.initial_state) {
      if (fp.index == 2 && ps.two_chambers) {
        throw std::invalid_argument(
            "initial_state.p_L_pa cannot be estimated with plant.model = \"two_chamber\": the fit starts the "
            "chambers from the logged p_A and p_B (searched), or from the prior's chambers at rest; drop the key");
      }
      p.state0_free[fp.index] = true;
      continue;
    }
    const int j = static_cast<int>(p.sh.theta.size());
    p.sh.theta.push_back({fp.index, fp.log_effect, fp.transform, fp.scale});
    p.theta.push_back(fp.transform == Transform::log ? std::log(fp.prior) : fp.prior / fp.scale);
    if (!fp.log_effect) continue;
    const LogQuantityInfo& info = kLogQuantities[fp.index];
    if (fp.index == kInputDelay) {
      p.sh.delay = j;
      continue;
    }
    const auto ch = std::find_if(p.sh.channels.begin(), p.sh.channels.end(),
                                 [&](const Channel& c) { return c.name == info.channel; });
    if (ch == p.sh.channels.end()) {
      std::string compared;
      for (const auto& c : p.sh.channels) compared.append(compared.empty() ? "" : ", ").append(c.name);
      throw std::invalid_argument(fmt::format(
          "{} is the offset of the {} sensor, and the fit compares no {} with this log and prior (it compares {}{}); "
          "drop the key",
          info.key, info.channel, info.channel, compared,
          info.channel == "p_L" && ps.two_chambers ? ": with two chambers it compares p_A and p_B, log.p_A_offset_pa and log.p_B_offset_pa" : ""));
    }
    ch->offset = j;
  }
  p.mean_dt = (log.t_s.back() - log.t_s.front()) / static_cast<double>(log.rows() - 1);
  if (p.sh.delay >= 0) p.sh.delay_step_z = 0.5 * p.substep_s / p.sh.theta[static_cast<std::size_t>(p.sh.delay)].scale;
  // A delayed input reaches the plant before the log's first row with what the log does not
  // hold (the fit takes row 0's): the first segment's states that such a kick moves (ẏ, the
  // pressures, the spool's) are searched to take it up; y, its double integral, is not (a free
  // y(0) would leave a y sensor's offset undetermined).
  if (p.sh.delay >= 0) {
    for (std::size_t b = 0; b < ns; ++b) p.state0_free[b] = p.state0_free[b] || p.sh.places[b] != 0;
  }
  for (std::size_t b = 0; b < ns; ++b) {
    const std::size_t place = p.sh.places[b];
    const bool beyond_eq2 = ps.two_chambers ? place >= RigPlaces::kCylinderAt : place >= RigPlaces::kSpoolAt;
    if (beyond_eq2 && p.observing_sigma(place) > 0.0) p.state0_free[b] = true;
  }
  p.segs = make_segments(log.t_s, o.segment_s);
  for (const auto& s : p.segs) {
    if (s.last - s.first < 2) {
      throw SpelledError(
          SpelledText(fmt::format("a multiple-shooting segment of {} s must span at least two rows of the log",
                                  o.segment_s))
              .append(time_unit_hint(log)));
    }
  }
  // The log's first rows not compared, where the options say so.
  {
    const std::size_t skip = o.skip_first_rows;
    Segment& first = p.segs.front();
    const std::size_t end = first.has_next ? first.last : first.last + 1;
    first.compared_from = first.first + std::min(skip, end - first.first - 2);
  }
  // Initial states: the prior's at the start; elsewhere the log's y, the slope of y for ẏ (or
  // the logged ẏ), each logged pressure and x_v, and the prior plant's response for the rest.
  const State& x0 = prior.sim.initial_state;
  const std::vector<RigState<double>> prior_run = prior_states(prior.plant, prior.load, x0, p.sh.input, log.rows());
  const RigState<double> prior_x0 = RigActuator(prior.plant, prior.load).initial(x0);
  for (std::size_t k = 0; k < p.segs.size(); ++k) {
    const std::size_t i = p.segs[k].first;
    RigState<double> x = prior_run[i];
    const double v = y_slope_at(log, i);
    x[0] = log.y_m[i];
    x[1] = std::isfinite(v) ? v : 0.0;
    for (const auto& c : p.sh.channels) {
      if (c.what == Observable::place) x[c.place] = (*c.data)[i];
      // A logged x_v at the sleeve's limit says only that the spool is there or past it (the
      // metering clamp, where the residual's slope in x_v jumps from 1 to 0): the prior's
      // response says which.
      const double lim = (*c.data)[i] >= 0.0 ? prior.plant.spool.upper_m : -prior.plant.spool.lower_m;
      if (c.what == Observable::metering && std::abs((*c.data)[i]) < lim) x[RigPlaces::kSpoolAt] = (*c.data)[i];
      if (c.what == Observable::load_pressure && !ps.two_chambers) x[RigPlaces::kCylinderAt] = (*c.data)[i];
    }
    std::vector<double> s(ns);
    for (std::size_t b = 0; b < ns; ++b) {
      const std::size_t place = p.sh.places[b];
      // The prior's, except where searched: there the log's own first row is the better start.
      double value = k == 0 && !p.state0_free[b] ? prior_x0[place] : x[place];
      if (k == 0 && p.state0_free[b] && place == RigPlaces::kCylinderAt && !ps.two_chambers && !log.has_p_L()) {
        value = prior_x0[place];
      }
      s[b] = (std::isfinite(value) ? value : 0.0) / p.sh.state_scale[b];
    }
    p.state.push_back(std::move(s));
  }
  std::vector<double> sigmas;
  for (const auto& c : p.sh.channels) sigmas.push_back(std::max(difference_noise(*c.data), noise_floor(*c.data)));
  p.set_noise(sigmas);
  return p;
}

// Residuals of every segment at the current point, in order.
std::vector<double> all_residuals(const Shooting& p) {
  std::vector<double> r;
  for (std::size_t k = 0; k < p.segs.size(); ++k) {
    std::vector<double> rk(p.residuals_of(p.segs[k]));
    segment_residuals<double>(p.sh, p.segs[k], p.theta.data(), p.state[k].data(),
                              p.segs[k].has_next ? p.state[k + 1].data() : nullptr, rk.data());
    r.insert(r.end(), rk.begin(), rk.end());
  }
  return r;
}

// The data residuals of each channel, in its physical unit, and their lag-1 autocorrelation.
struct ChannelResiduals {
  std::vector<std::vector<double>> r;  // per channel
  std::vector<double> lag1;
};
ChannelResiduals channel_residuals(const Shooting& p) {
  const std::size_t nc = p.sh.channels.size();
  ChannelResiduals out;
  out.r.resize(nc);
  out.lag1.assign(nc, 0.0);
  std::vector<double> num(nc, 0.0);
  for (std::size_t k = 0; k < p.segs.size(); ++k) {
    const auto& seg = p.segs[k];
    std::vector<double> rk(p.residuals_of(seg));
    segment_residuals<double>(p.sh, seg, p.theta.data(), p.state[k].data(),
                              seg.has_next ? p.state[k + 1].data() : nullptr, rk.data());
    for (std::size_t i = 0; i < seg.data_rows(); ++i) {
      for (std::size_t c = 0; c < nc; ++c) {
        const double rc = rk[i * nc + c] * p.sh.channels[c].sigma;
        if (i > 0) num[c] += rc * out.r[c].back();
        out.r[c].push_back(rc);
      }
    }
  }
  const auto ss = [](const std::vector<double>& v) { return std::inner_product(v.begin(), v.end(), v.begin(), 0.0); };
  for (std::size_t c = 0; c < nc; ++c) out.lag1[c] = ss(out.r[c]) > 0.0 ? num[c] / ss(out.r[c]) : 0.0;
  return out;
}

struct PassOutcome {
  ceres::TerminationType termination = ceres::FAILURE;
  std::string message;
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
};

// One pass of the solver at the current weights; with `delay_held`, the input delay stays where
// it is (a whole sample of start_delay()'s profile).
PassOutcome solve_pass(Shooting& p, const std::vector<FitParameter>& params, const IdentifyOptions& o, int pass,
                       bool delay_held = false) {
  ceres::Problem problem;
  double* theta = p.theta.data();
  problem.AddParameterBlock(theta, static_cast<int>(p.theta.size()));
  if (delay_held && p.sh.delay >= 0) {
    if (p.theta.size() == 1) {
      problem.SetParameterBlockConstant(theta);
    } else {
      problem.SetManifold(theta, new ceres::SubsetManifold(static_cast<int>(p.theta.size()), {p.sh.delay}));
    }
  }
  const int ns = static_cast<int>(p.sh.ns());
  for (auto& s : p.state) problem.AddParameterBlock(s.data(), ns);
  for (std::size_t k = 0; k < p.segs.size(); ++k) {
    std::vector<double*> blocks{theta, p.state[k].data()};
    if (p.segs[k].has_next) blocks.push_back(p.state[k + 1].data());
    problem.AddResidualBlock(new SegmentCost(&p.sh, p.segs[k]), nullptr, blocks);
  }
  // The first segment starts where the prior says, except for the components estimated.
  std::vector<int> fixed;
  for (int c = 0; c < ns; ++c) {
    if (!p.state0_free[static_cast<std::size_t>(c)]) fixed.push_back(c);
  }
  if (static_cast<int>(fixed.size()) == ns) {
    problem.SetParameterBlockConstant(p.state[0].data());
  } else if (!fixed.empty()) {
    problem.SetManifold(p.state[0].data(), new ceres::SubsetManifold(ns, fixed));
  }
  // |p_L| ≤ p_s: beyond it the valve's root is clamped, the flow is zero and the fit sees
  // nothing. A chamber's pressure: within [−1 bar, 1.1 p_s], as a log's is checked.
  const double p_s = quantity<&ActuatorParams::supply_pressure_pa>(p.sh.prior);
  const bool chambers = p.sh.prior_plant.cylinder.info().columns == ComponentColumns::chambers;
  for (auto& s : p.state) {
    if (problem.IsParameterBlockConstant(s.data())) continue;
    for (int b = 0; b < ns; ++b) {
      const std::size_t place = p.sh.places[static_cast<std::size_t>(b)];
      if (place < RigPlaces::kCylinderAt || place >= RigPlaces::kSpoolAt) continue;
      const double scale = p.sh.state_scale[static_cast<std::size_t>(b)];
      problem.SetParameterLowerBound(s.data(), b, (chambers ? -kChamberPressureSlack_pa : -p_s) / scale);
      problem.SetParameterUpperBound(s.data(), b, (chambers ? 1.1 * p_s : p_s) / scale);
    }
  }
  std::size_t j = 0;
  for (const auto& fp : params) {
    if (fp.initial_state) continue;
    const double lo = fp.transform == Transform::log ? std::log(fp.lower) : fp.lower / fp.scale;
    const double hi = fp.transform == Transform::log ? std::log(fp.upper) : fp.upper / fp.scale;
    if (std::isfinite(lo)) problem.SetParameterLowerBound(theta, static_cast<int>(j), lo);
    if (std::isfinite(hi)) problem.SetParameterUpperBound(theta, static_cast<int>(j), hi);
    ++j;
  }
  ceres::Solver::Options so;
  // Each segment's residuals touch θ, its own state and the next one's: J is sparse, and the
  // normal equations of a 20 s log (65 unknowns) cost a thirtieth of its dense QR.
  so.linear_solver_type = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)
                              ? ceres::SPARSE_NORMAL_CHOLESKY
                              : ceres::DENSE_QR;
  so.num_threads = std::max(1, o.threads);
  so.max_num_iterations = o.max_iterations;
  // Passes 1 and 2 tie the segments loosely only to bring the parameters near the optimum that
  // the last weights define: there is nothing to gain from polishing theirs.
  const bool loose = pass < 3;
  so.function_tolerance = loose ? 1e-8 : 1e-12;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = loose ? 1e-6 : 1e-12;
  // A step the trust region rejects is retried with a smaller radius, not searched along: on a
  // bounded problem Ceres' projected line search costs a Jacobian per trial, and it was half
  // the fit's time on a 20 s log for the same steps.
  so.max_num_line_search_step_size_iterations = 0;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ProgressCallback cb(o, pass);
  so.callbacks.push_back(&cb);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (o.cancel != nullptr && o.cancel->load()) throw FitCancelled();
  PassOutcome out;
  out.termination = summary.termination_type;
  out.message = summary.message;
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  return out;
}

// Segment k's residuals and their Jacobian blocks (row-major) with respect to θ (rows × nθ), its
// own initial state (rows × ns) and, when it has a next segment, that one's (rows × ns).
struct SegmentJacobian {
  std::vector<double> r, theta, own_state, next_state;
};
SegmentJacobian segment_jacobian(const Shooting& p, std::size_t k) {
  const auto& seg = p.segs[k];
  SegmentCost cost(&p.sh, seg);
  const auto rows = static_cast<std::size_t>(cost.num_residuals());
  const std::size_t ns = p.sh.ns();
  SegmentJacobian out{std::vector<double>(rows), std::vector<double>(rows * p.theta.size()),
                      std::vector<double>(rows * ns), std::vector<double>(rows * ns)};
  const double* params[3] = {p.theta.data(), p.state[k].data(), seg.has_next ? p.state[k + 1].data() : nullptr};
  double* jacs[3] = {out.theta.data(), out.own_state.data(), seg.has_next ? out.next_state.data() : nullptr};
  cost.Evaluate(params, out.r.data(), jacs);
  return out;
}

// The Gauss-Newton information JᵀJ over every coordinate (θ, then ns per segment), and with
// `delta` (a change of every residual, segment after segment) Jᵀ·delta in `g`.
Eigen::MatrixXd information(const Shooting& p, const std::vector<double>* delta = nullptr,
                            Eigen::VectorXd* g = nullptr) {
  std::size_t offset = 0;
  const std::size_t nt = p.theta.size();
  const std::size_t ns = p.sh.ns();
  const std::size_t n = nt + ns * p.segs.size();
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < p.segs.size(); ++k) {
    const auto& seg = p.segs[k];
    const SegmentJacobian sj = segment_jacobian(p, k);
    const std::size_t rows = sj.r.size();
    const std::vector<double>& j0 = sj.theta;
    const std::vector<double>& j1 = sj.own_state;
    const std::vector<double>& j2 = sj.next_state;
    // The columns this segment touches, and where they sit.
    const std::size_t width = nt + (seg.has_next ? 2 * ns : ns);
    Eigen::MatrixXd jl(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(width));
    std::vector<std::size_t> where(width);
    for (std::size_t c = 0; c < nt; ++c) where[c] = c;
    for (std::size_t c = 0; c < ns; ++c) where[nt + c] = nt + ns * k + c;
    if (seg.has_next) {
      for (std::size_t c = 0; c < ns; ++c) where[nt + ns + c] = nt + ns * (k + 1) + c;
    }
    for (std::size_t i = 0; i < rows; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      for (std::size_t c = 0; c < nt; ++c) jl(ii, static_cast<Eigen::Index>(c)) = j0[i * nt + c];
      for (std::size_t c = 0; c < ns; ++c) jl(ii, static_cast<Eigen::Index>(nt + c)) = j1[i * ns + c];
      if (seg.has_next) {
        for (std::size_t c = 0; c < ns; ++c) jl(ii, static_cast<Eigen::Index>(nt + ns + c)) = j2[i * ns + c];
      }
    }
    if (delta != nullptr && g != nullptr) {
      if (g->size() != static_cast<Eigen::Index>(n)) *g = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
      const Eigen::Map<const Eigen::VectorXd> d(delta->data() + offset, static_cast<Eigen::Index>(rows));
      const Eigen::VectorXd gl = jl.transpose() * d;
      for (std::size_t a = 0; a < width; ++a) (*g)(static_cast<Eigen::Index>(where[a])) += gl(static_cast<Eigen::Index>(a));
    }
    offset += rows;
    const Eigen::MatrixXd local = jl.transpose() * jl;
    for (std::size_t a = 0; a < width; ++a) {
      for (std::size_t b = 0; b < width; ++b) {
        m(static_cast<Eigen::Index>(where[a]), static_cast<Eigen::Index>(where[b])) +=
            local(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
      }
    }
  }
  return m;
}

std::string direction_text(const std::vector<ParameterEstimate>& est, const Eigen::VectorXd& v) {
  std::string out;
  double big = v.cwiseAbs().maxCoeff();
  std::vector<std::size_t> involved;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (std::abs(v(i)) < 0.1 * big) continue;
    const auto& fp = est[static_cast<std::size_t>(i)].parameter;
    out.append(out.empty() ? "" : ", ")
        .append(fmt::format("{:+.2f}·{}{}", v(i) / big, fp.transform == Transform::log ? "log " : "", fp.key));
    involved.push_back(static_cast<std::size_t>(i));
  }
  std::string text = fmt::format("the data cannot separate {}: the fit does not change along ({})", [&] {
    std::string names;
    for (std::size_t k = 0; k < involved.size(); ++k) {
      names.append(k == 0 ? "" : (k + 1 == involved.size() ? " and " : ", ")).append(est[involved[k]].parameter.key);
    }
    return names;
  }(), out);
  if (involved.size() == 2) {
    const auto& a = est[involved[0]].parameter;
    const auto& b = est[involved[1]].parameter;
    if (a.transform == Transform::log && b.transform == Transform::log) {
      const bool same = v(static_cast<Eigen::Index>(involved[0])) * v(static_cast<Eigen::Index>(involved[1])) > 0.0;
      text.append(fmt::format(", so only {} {} {} is determined", a.symbol, same ? "/" : "·", b.symbol));
    }
  }
  return text;
}

// The mean step between the log's rows [s].
double mean_row_step(const MeasuredLog& log) {
  return log.rows() > 1 ? (log.t_s.back() - log.t_s.front()) / static_cast<double>(log.rows() - 1) : 1.0;
}

// The delay's start, a whole number of samples: the profile of the fit's cost in it on the
// log's first segments (some kProfileRows rows), the plant fitted (a first pass) with the delay
// held at each of kMinDelaySamples, kMinDelaySamples + 1, ... until three in a row cost more
// than the best. The cost has a valley per sample of delay where the input is rich, and the
// solver stays in the one it starts in; a prior 30 % off ranks the samples at random (its β_e
// and C_d shift the response's phase as a delay does), and a plant fitted at one delay has
// taken up part of it, so only a refit at each tells them apart (kProfileIterations each). The
// plant and the states of the best refit are the passes' start. Returns the iterations spent.
int start_delay(Shooting& p, const std::vector<FitParameter>& params, const IdentifyOptions& o) {
  constexpr std::size_t kProfileRows = 2000;
  constexpr int kProfileIterations = 20;
  const auto j = static_cast<std::size_t>(p.sh.delay);
  Shooting head = p;
  std::size_t rows = 0;
  std::size_t kept = 0;
  while (kept < head.segs.size() && rows < kProfileRows) rows += head.segs[kept++].data_rows();
  head.segs.resize(kept);
  head.state.resize(kept);
  head.state0_free = p.state0_free;
  head.segs.back().has_next = false;
  head.continuity_weight = kContinuityWeights.front();
  head.set_noise(head.sigmas());
  // A refit's first iterations rank the delays (the wrong ones stay far above the right one's);
  // the passes that follow polish the best.
  IdentifyOptions brief = o;
  brief.max_iterations = std::min(o.max_iterations, kProfileIterations);
  int iterations = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  std::optional<Shooting> best;
  int worse = 0;
  for (int m = kMinDelaySamples; m <= kMaxDelaySamples && worse < 3; ++m) {
    Shooting trial = head;
    trial.theta[j] = m;  // the search coordinate is in samples
    const PassOutcome held = solve_pass(trial, params, brief, 1, true);
    iterations += held.iterations;
    if (std::isfinite(held.final_cost) && held.final_cost < best_cost) {
      best_cost = held.final_cost;
      best = std::move(trial);
      worse = 0;
    } else {
      ++worse;
    }
  }
  if (best) {
    p.theta = best->theta;
    for (std::size_t k = 0; k < kept; ++k) p.state[k] = best->state[k];
  } else {
    p.theta[j] = 0.0;
  }
  return iterations;
}

}  // namespace

std::vector<std::string> compared_channels(const ActuatorParams& plant, const MeasuredLog& log) {
  const PlantStates ps = plant_states(plant);
  std::vector<std::string> out{"y"};
  if (ps.two_chambers && log.has_chambers()) {
    out.emplace_back("p_A");
    out.emplace_back("p_B");
  } else if (log.has_p_L()) {
    out.emplace_back("p_L");
  }
  if (ps.spool > 0 && log.has_x_v()) out.emplace_back("x_v");
  return out;
}

std::string_view to_string(FitStatus status) noexcept {
  switch (status) {
    case FitStatus::converged: return "converged";
    case FitStatus::unexplained: return "unexplained";
    case FitStatus::not_converged: break;
  }
  return "not_converged";
}

double resolving_substep(const ActuatorParams& p, double max_abs_spool_m) {
  if (!p.is_paper_plant()) {
    // The rig's Jacobian (linearize's differences, linearize.hpp) at rest mid-stroke, the
    // chambers at rest for p_L = 0, the spool's state (if any) open to 99 % of the command
    // (short of the sleeve's contact, which only a spool driven past its travel meets).
    const RigModel<double> m(p);
    const RigState<double> rest = RigActuator(p).initial(State{0.5 * p.stroke_m, 0.0, 0.0});
    const double u = std::min(max_abs_spool_m, p.spool.upper_m);
    constexpr std::size_t n = RigPlaces::kNumStates;
    std::vector<double> x(rest.begin(), rest.end()), scales;
    if (p.valve_dynamics.info().num_states > 0) x[RigPlaces::kSpoolAt] = 0.99 * u;
    for (const auto& s : RigActuator::kStates) scales.push_back(s.scale);
    const ehs::DifferenceJacobian d = ehs::difference_jacobian(
        [&](const std::vector<double>& at, std::vector<double>& fx) {
          fx.assign(n, 0.0);
          m.rates(at.data(), u, p.load_force_n, fx.data());
        },
        x, scales, scales, n);
    Eigen::MatrixXd jac(n, n);
    for (std::size_t r = 0; r < n; ++r) {
      for (std::size_t c = 0; c < n; ++c) jac(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = d(r, c);
    }
    const Eigen::VectorXcd eig = jac.eigenvalues();
    double lambda = 1e-300;
    for (Eigen::Index i = 0; i < eig.size(); ++i) lambda = std::max(lambda, std::abs(eig(i)));
    return std::min(1e-4, 0.1 / lambda);
  }
  // The (ẏ, p_L) block of the Jacobian: [[−b/m, A_p/m], [−K A_p, −K c]], K = 4β_e/V_t and
  // c = C_tl + |∂Q/∂p_L| = C_tl + C_d ω |u|/(2√(ρ p_s)) at p_L = 0.
  const double k = 4.0 * p.bulk_modulus_pa / p.half_volume_m3;
  const double c = p.leakage_m3_s_pa + p.discharge_coeff * p.area_gradient_m * max_abs_spool_m /
                                           (2.0 * std::sqrt(p.oil_density_kg_m3 * p.supply_pressure_pa));
  const double trace = p.damping_n_s_m / p.mass_kg + k * c;
  const double det = k * c * p.damping_n_s_m / p.mass_kg + k * p.piston_area_m2 * p.piston_area_m2 / p.mass_kg +
                     p.stiffness_n_m * k * c / p.mass_kg;
  const double disc = 0.25 * trace * trace - det;
  const double lambda = disc >= 0.0 ? 0.5 * trace + std::sqrt(disc) : std::sqrt(det);
  return std::min(1e-4, 0.1 / std::max(lambda, 1e-300));
}

PlantQuantities<double> plant_quantities(const ActuatorParams& p) {
  PlantQuantities<double> q{};
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = plant_quantity(p, i);
  return q;
}

PlantResponse simulate_response(const ActuatorParams& plant, const LoadProfile& load, const State& x0,
                                const std::vector<double>& t_s, const std::vector<double>& u_m, InputHold hold,
                                double max_substep_s, const LogEffects& effects) {
  const RigModel<double> m(plant);
  RigState<double> x{};
  x[0] = x0.y_m;
  x[1] = x0.v_m_s;
  visit_component(m.cylinder, [&](const auto& c) { c.initial(x0.p_L_pa, &x[RigPlaces::kCylinderAt]); });
  return simulate_response(plant, load, x, t_s, u_m, hold, max_substep_s, effects);
}

PlantResponse simulate_response(const ActuatorParams& plant, const LoadProfile& load, const RigState<double>& x0,
                                const std::vector<double>& t_s, const std::vector<double>& u_m, InputHold hold,
                                double max_substep_s, const LogEffects& effects) {
  const LoggedInput in(t_s, u_m, hold, max_substep_s, plant.spool, load);
  PlantResponse out;
  if (t_s.empty()) return out;
  const std::size_t n = t_s.size();
  const bool chambers = plant.cylinder.info().columns == ComponentColumns::chambers;
  const bool spool = plant.valve_dynamics.info().num_states > 0;
  out.y_m.assign(n, 0.0);
  out.y_dot_m_s.assign(n, 0.0);
  out.p_L_pa.assign(n, 0.0);
  if (chambers) {
    out.p_A_pa.assign(n, 0.0);
    out.p_B_pa.assign(n, 0.0);
  }
  if (spool) out.x_v_m.assign(n, 0.0);
  with_response_model(plant, plant_quantities(plant), [&](const auto& m) {
    using S = typename std::decay_t<decltype(m)>::StateVector;
    S x;
    std::copy_n(x0.begin(), x.size(), x.begin());
    integrate_rows(m, in, 0, n - 1, x, [&](std::size_t i, const S& s) {
      out.y_m[i] = s[0];
      out.y_dot_m_s[i] = s[1];
      out.p_L_pa[i] = m.plant.load_pressure(s.data());
      if constexpr (std::tuple_size_v<S> == RigPlaces::kNumStates) {  // the rig's
        if (chambers) {
          out.p_A_pa[i] = s[RigPlaces::kCylinderAt];
          out.p_B_pa[i] = s[RigPlaces::kCylinderAt + 1];
        }
        if (spool) out.x_v_m[i] = m.plant.metering(0.0, s.data());
      }
    }, effects.input_delay_s);
  });
  const auto shift = [](std::vector<double>& x, double by) {
    for (double& v : x) v += by;
  };
  shift(out.y_m, effects.y_offset_m);
  shift(out.p_L_pa, effects.p_L_offset_pa);
  shift(out.p_A_pa, effects.p_A_offset_pa);
  shift(out.p_B_pa, effects.p_B_offset_pa);
  shift(out.x_v_m, effects.x_v_offset_m);
  return out;
}

ShootingJacobian shooting_jacobian(const MeasuredLog& log, const Scenario& prior,
                                   const std::vector<FitParameter>& parameters, const IdentifyOptions& options,
                                   const std::vector<double>* point) {
  Shooting p = make_shooting(log, prior, for_log_rows(parameters, mean_row_step(log)), options);
  const std::size_t nt = p.theta.size();
  const std::size_t ns = p.sh.ns();
  if (point != nullptr) {
    for (std::size_t j = 0; j < nt; ++j) p.theta[j] = (*point)[j];
    for (std::size_t k = 0; k < p.segs.size(); ++k) {
      for (std::size_t c = 0; c < ns; ++c) p.state[k][c] = (*point)[nt + ns * k + c];
    }
  }
  ShootingJacobian out;
  out.point = p.theta;
  for (const auto& s : p.state) out.point.insert(out.point.end(), s.begin(), s.end());
  const std::size_t n = out.point.size();
  for (std::size_t k = 0; k < p.segs.size(); ++k) {
    const auto& seg = p.segs[k];
    const SegmentJacobian sj = segment_jacobian(p, k);
    const std::size_t rows = sj.r.size();
    const std::vector<double>& r = sj.r;
    const std::vector<double>& j0 = sj.theta;
    const std::vector<double>& j1 = sj.own_state;
    const std::vector<double>& j2 = sj.next_state;
    for (std::size_t i = 0; i < rows; ++i) {
      std::vector<double> row(n, 0.0);
      for (std::size_t c = 0; c < nt; ++c) row[c] = j0[i * nt + c];
      for (std::size_t c = 0; c < ns; ++c) row[nt + ns * k + c] = j1[i * ns + c];
      if (seg.has_next) {
        for (std::size_t c = 0; c < ns; ++c) row[nt + ns * (k + 1) + c] = j2[i * ns + c];
      }
      out.residuals.push_back(r[i]);
      out.jacobian.push_back(std::move(row));
    }
  }
  return out;
}

IdentifyResult identify(const MeasuredLog& log, const Scenario& prior, const std::vector<FitParameter>& requested,
                        const IdentifyOptions& o) {
  check_log_against_plant(log, prior.plant.stroke_m, prior.plant.supply_pressure_pa);
  quiet_solver_logging();
  const std::vector<FitParameter> parameters = for_log_rows(requested, mean_row_step(log));
  Shooting p = make_shooting(log, prior, parameters, o);
  IdentifyResult res;
  res.segments = p.segs.size();
  for (std::size_t i = 0; i < p.sh.input.substeps.size(); ++i) {
    res.substep_s = std::max(res.substep_s, (log.t_s[i + 1] - log.t_s[i]) / p.sh.input.substeps[i]);
  }
  const std::size_t nt = p.theta.size();
  const std::size_t ns = p.sh.ns();
  const std::size_t nc = p.sh.channels.size();
  std::size_t free_count = nt;
  for (const bool f : p.state0_free) free_count += f ? 1 : 0;
  free_count += ns * (p.segs.size() - 1);
  res.unknowns = free_count;
  const std::size_t data_count = log.rows() * nc;
  const double dof_factor = std::max(1.0 - static_cast<double>(free_count) / static_cast<double>(data_count), 0.5);

  // Pass 1 with the difference estimate of the noise; then with the residuals', until the
  // weights settle (10 %).
  PassOutcome pass;
  ChannelResiduals cr;
  if (p.sh.delay >= 0) {
    res.iterations += start_delay(p, parameters, o);
    // Until the delayed input is the log's own (its whole samples and one more) the plant got
    // what the log does not hold: those rows are not compared (the first segment's ẏ and
    // pressures, searched, take up what it left).
    const auto whole = static_cast<std::size_t>(std::max(0.0, std::ceil(p.theta[static_cast<std::size_t>(p.sh.delay)])));
    Segment& first = p.segs.front();
    const std::size_t end = first.has_next ? first.last : first.last + 1;
    first.compared_from = std::max(first.compared_from, first.first + std::min(whole + 1, end - first.first - 2));
  }
  constexpr int kMaxPasses = 6;
  for (int k = 1; k <= kMaxPasses; ++k) {
    p.continuity_weight = kContinuityWeights[static_cast<std::size_t>(std::min(k, 3) - 1)];
    p.set_noise(p.sigmas());
    pass = solve_pass(p, parameters, o, k);
    res.iterations += pass.iterations;
    res.passes = k;
    if (k == 1) res.initial_cost = pass.initial_cost;
    cr = channel_residuals(p);
    const auto rms = [](const std::vector<double>& v) {
      return v.empty() ? 0.0 : std::sqrt(std::inner_product(v.begin(), v.end(), v.begin(), 0.0) / static_cast<double>(v.size()));
    };
    std::vector<double> sigmas(nc);
    bool settled = true;
    for (std::size_t c = 0; c < nc; ++c) {
      sigmas[c] = std::max(rms(cr.r[c]) / std::sqrt(dof_factor), noise_floor(*p.sh.channels[c].data));
      settled = settled && std::abs(sigmas[c] / p.sh.channels[c].sigma - 1.0) < 0.1;
    }
    p.set_noise(sigmas);
    if (pass.termination != ceres::CONVERGENCE && k >= 3) break;
    if (settled && k >= 3) break;
  }
  if (p.sh.delay >= 0) {
    // Within a sub-step of a whole sample the optimum is the kink there (the pressures' slope
    // in the delay jumps at the rows): the solver dithers across it. The plant fitted with the
    // delay held at the whole sample is that optimum when it costs no more.
    const auto j = static_cast<std::size_t>(p.sh.delay);
    const double whole = std::round(p.theta[j]) + 0.0;  // + 0.0: no −0
    if (std::abs(p.theta[j] - whole) <= 2.0 * p.sh.delay_step_z && p.theta[j] != whole) {
      const auto cost_of = [](const Shooting& s) {
        double c = 0.0;
        for (const double r : all_residuals(s)) c += 0.5 * r * r;
        return c;
      };
      Shooting snapped = p;
      snapped.theta[j] = whole;
      const PassOutcome held = solve_pass(snapped, parameters, o, 3, true);
      res.iterations += held.iterations;
      if (held.termination == ceres::CONVERGENCE && cost_of(snapped) <= cost_of(p)) {
        p = std::move(snapped);
        pass = held;
      }
    }
  }
  cr = channel_residuals(p);
  res.final_cost = 0.0;
  for (const double r : all_residuals(p)) res.final_cost += 0.5 * r * r;
  res.status = pass.termination == ceres::CONVERGENCE ? FitStatus::converged : FitStatus::not_converged;
  res.message = pass.message;

  const auto rms = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : std::sqrt(std::inner_product(v.begin(), v.end(), v.begin(), 0.0) / static_cast<double>(v.size()));
  };
  for (std::size_t c = 0; c < nc; ++c) {
    const Channel& ch = p.sh.channels[c];
    res.channels.push_back({ch.name, ch.unit, cr.r[c].size(), ch.sigma, measured_noise(*ch.data), rms(cr.r[c]),
                            cr.lag1[c]});
  }
  double inflation = 1.0;
  for (const auto& c : res.channels) {
    // Only a correlation beyond the spread white noise gives it (2/√n) widens the covariance.
    const double white = 2.0 / std::sqrt(static_cast<double>(std::max<std::size_t>(c.samples, 1)));
    const double rho = std::clamp(c.lag1_autocorrelation - white, 0.0, 0.98);
    inflation = std::max(inflation, (1.0 + rho) / (1.0 - rho));
  }
  res.covariance_inflation = inflation;

  // The covariance: the information over every coordinate (weights = the final noise
  // levels, so σ² = 1), the segments' states eliminated, the reported ones kept.
  // The fit's own discretisation error: how much the residuals move when the sub-step is
  // halved (Richardson), carried through the estimator as a Gauss-Newton step.
  std::vector<double> delta;
  {
    Shooting half = p;
    half.sh.input = LoggedInput(log.t_s, *p.sh.input.u_sat_m, o.hold, 0.5 * p.substep_s, prior.plant.spool, prior.load);
    const std::vector<double> r_h = all_residuals(p);
    const std::vector<double> r_half = all_residuals(half);
    delta.resize(r_h.size());
    for (std::size_t i = 0; i < r_h.size(); ++i) delta[i] = r_h[i] - r_half[i];
  }
  Eigen::VectorXd g_all;
  const Eigen::MatrixXd m_all = information(p, &delta, &g_all);
  std::vector<std::size_t> reported;  // coordinates of `parameters`, in their order
  std::vector<std::size_t> nuisance;
  {
    std::size_t jt = 0;
    for (const auto& fp : parameters) reported.push_back(fp.initial_state ? nt + fp.index : jt++);
    for (std::size_t k = 1; k < p.segs.size(); ++k) {
      for (std::size_t c = 0; c < ns; ++c) nuisance.push_back(nt + ns * k + c);
    }
  }
  const auto nr = static_cast<Eigen::Index>(reported.size());
  const auto nn = static_cast<Eigen::Index>(nuisance.size());
  Eigen::MatrixXd m_rr(nr, nr), m_ru(nr, nn), m_uu(nn, nn);
  for (Eigen::Index a = 0; a < nr; ++a) {
    for (Eigen::Index b = 0; b < nr; ++b) {
      m_rr(a, b) = m_all(static_cast<Eigen::Index>(reported[static_cast<std::size_t>(a)]),
                         static_cast<Eigen::Index>(reported[static_cast<std::size_t>(b)]));
    }
    for (Eigen::Index b = 0; b < nn; ++b) {
      m_ru(a, b) = m_all(static_cast<Eigen::Index>(reported[static_cast<std::size_t>(a)]),
                         static_cast<Eigen::Index>(nuisance[static_cast<std::size_t>(b)]));
    }
  }
  for (Eigen::Index a = 0; a < nn; ++a) {
    for (Eigen::Index b = 0; b < nn; ++b) {
      m_uu(a, b) = m_all(static_cast<Eigen::Index>(nuisance[static_cast<std::size_t>(a)]),
                         static_cast<Eigen::Index>(nuisance[static_cast<std::size_t>(b)]));
    }
  }
  Eigen::MatrixXd f = m_rr;
  Eigen::VectorXd g_r(nr), g_u(nn);
  for (Eigen::Index a = 0; a < nr; ++a) g_r(a) = g_all(static_cast<Eigen::Index>(reported[static_cast<std::size_t>(a)]));
  for (Eigen::Index a = 0; a < nn; ++a) g_u(a) = g_all(static_cast<Eigen::Index>(nuisance[static_cast<std::size_t>(a)]));
  if (nn > 0) {
    // Scaled to unit diagonal before the solve: the states' columns differ by many decades.
    const Eigen::VectorXd d = m_uu.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd uu = d.asDiagonal() * m_uu * d.asDiagonal();
    const Eigen::MatrixXd ru = m_ru * d.asDiagonal();
    const auto ldlt = uu.ldlt();
    f -= ru * ldlt.solve(ru.transpose());
    g_r -= ru * ldlt.solve(d.asDiagonal() * g_u);
  }
  f = 0.5 * (f + f.transpose());
  const Eigen::VectorXd fd = f.diagonal();
  Eigen::VectorXd s(nr);
  for (Eigen::Index i = 0; i < nr; ++i) s(i) = fd(i) > 0.0 ? 1.0 / std::sqrt(fd(i)) : 0.0;
  const Eigen::MatrixXd fs = s.asDiagonal() * f * s.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(fs);
  const Eigen::VectorXd lam = eig.eigenvalues();
  // A loop, not maxCoeff(): GCC 12 sees a null dereference in Eigen's reduction once the
  // function inlines differently (a false positive that -Werror turns into a failed build).
  double lam_max = 1e-300;
  for (Eigen::Index i = 0; i < lam.size(); ++i) lam_max = std::max(lam_max, lam(i));
  Eigen::MatrixXd cs = Eigen::MatrixXd::Zero(nr, nr);
  std::vector<bool> identifiable(static_cast<std::size_t>(nr), true);
  for (Eigen::Index i = 0; i < nr; ++i) {
    if (fd(i) <= 0.0) identifiable[static_cast<std::size_t>(i)] = false;
  }
  for (Eigen::Index k = 0; k < nr; ++k) {
    const Eigen::VectorXd v = eig.eigenvectors().col(k);
    if (lam(k) < kUnidentifiable * lam_max) {
      for (Eigen::Index i = 0; i < nr; ++i) {
        if (std::abs(v(i)) > 0.1) identifiable[static_cast<std::size_t>(i)] = false;
      }
      continue;
    }
    cs += v * v.transpose() / lam(k);
  }
  const Eigen::MatrixXd cov = inflation * (s.asDiagonal() * cs * s.asDiagonal());
  // The estimates' shift from the fit's discretisation error, doubled to allow for the log's
  // own integrator (a rig has none, another program has one of its own).
  const Eigen::VectorXd numerical = 2.0 * (s.asDiagonal() * cs * s.asDiagonal() * g_r).cwiseAbs();

  // Estimates, errors and intervals in the physical units.
  for (Eigen::Index i = 0; i < nr; ++i) {
    const auto& fp = parameters[static_cast<std::size_t>(i)];
    ParameterEstimate e;
    e.parameter = fp;
    const std::size_t c = reported[static_cast<std::size_t>(i)];
    const double z = c < nt ? p.theta[c] : p.state[0][c - nt];
    const double se_noise = std::sqrt(std::max(cov(i, i), 0.0));
    // The delay is resolved to half a sub-step: its column is the slope across the sub-step it
    // sits in, and where the switches of a held input meet the rows (a whole number of samples),
    // the response has a kink in the delay that the fit's optimum lies within that of.
    const bool delay = static_cast<int>(c) == p.sh.delay;
    const double resolution = delay ? p.sh.delay_step_z : 0.0;
    const double numerical_z = std::hypot(numerical(i), resolution);
    const double se = std::hypot(se_noise, numerical_z);
    e.identifiable = identifiable[static_cast<std::size_t>(i)];
    const double state_scale = fp.initial_state ? p.sh.state_scale[fp.index] : 1.0;
    const double unit_scale = fp.initial_state ? state_scale : (fp.transform == Transform::log ? std::exp(z) : fp.scale);
    e.numerical_error = numerical_z * unit_scale;
    if (fp.initial_state) {
      e.value = z * state_scale;
      e.std_error = se * state_scale;
      e.lower95 = e.value - kZ95 * e.std_error;
      e.upper95 = e.value + kZ95 * e.std_error;
    } else if (fp.transform == Transform::log) {
      e.value = std::exp(z);
      e.std_error = e.value * se;
      e.lower95 = std::exp(z - kZ95 * se);
      e.upper95 = std::exp(z + kZ95 * se);
    } else {
      e.value = z * fp.scale;
      e.std_error = se * fp.scale;
      e.lower95 = e.value - kZ95 * e.std_error;
      e.upper95 = e.value + kZ95 * e.std_error;
    }
    if (!e.identifiable) {
      const double inf = std::numeric_limits<double>::infinity();
      e.std_error = inf;
      e.lower95 = fp.transform == Transform::log ? 0.0 : -inf;
      e.upper95 = inf;
    }
    res.estimates.push_back(e);
  }
  res.correlation.assign(static_cast<std::size_t>(nr), std::vector<double>(static_cast<std::size_t>(nr), 0.0));
  for (Eigen::Index a = 0; a < nr; ++a) {
    for (Eigen::Index b = 0; b < nr; ++b) {
      const double den = std::sqrt(cov(a, a) * cov(b, b));
      const bool ok = identifiable[static_cast<std::size_t>(a)] && identifiable[static_cast<std::size_t>(b)] && den > 0.0;
      res.correlation[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] =
          ok ? cov(a, b) / den : std::numeric_limits<double>::quiet_NaN();
    }
  }

  // What the data cannot tell apart, and what they can only just.
  for (Eigen::Index k = 0; k < nr; ++k) {
    if (lam(k) >= kPoorlySeparated * lam_max) continue;
    const Eigen::VectorXd v = eig.eigenvectors().col(k);
    std::string text = direction_text(res.estimates, v);
    if (lam(k) >= kUnidentifiable * lam_max) {
      text = fmt::format("poorly separated (information {:.1e} of the strongest direction's): {}", lam(k) / lam_max,
                         text);
    }
    res.warnings.push_back(text);
  }
  for (Eigen::Index i = 0; i < nr; ++i) {
    if (fd(i) <= 0.0) {
      res.warnings.push_back(fmt::format("{} does not change the fit at all: this log carries no information on it",
                                         parameters[static_cast<std::size_t>(i)].key));
    }
  }
  for (std::size_t a = 0; a < res.estimates.size(); ++a) {
    for (std::size_t b = a + 1; b < res.estimates.size(); ++b) {
      const double r = res.correlation[a][b];
      if (std::isfinite(r) && std::abs(r) > 0.99) {
        res.warnings.push_back(fmt::format("{} and {} are correlated {:+.3f}: the log barely tells them apart",
                                           res.estimates[a].parameter.key, res.estimates[b].parameter.key, r));
      }
    }
  }
  for (const auto& c : res.channels) {
    if (c.lag1_autocorrelation > 0.5) {
      res.warnings.push_back(fmt::format(
          "the residuals in {} are correlated from row to row (lag-1 autocorrelation {:.2f}): part of them is model "
          "error, not noise; the covariance is widened by {:.3g} for it",
          c.name, c.lag1_autocorrelation, res.covariance_inflation));
    }
  }

  // Whether the model explains the log: judged against what the log shows without the model,
  // since the noise levels above are the residuals' own and so always match them.
  std::vector<std::string> unexplained;
  for (const auto& c : res.channels) {
    if (!(c.rms_residual <= kExplainedFactor * c.measured_noise)) {
      unexplained.push_back(fmt::format("the residual in {} is {:.4g} {}, {:.3g} times the noise the log itself shows "
                                        "({:.4g} {}, from its high-pass)",
                                        c.name, c.rms_residual, c.unit, c.rms_residual / c.measured_noise,
                                        c.measured_noise, c.unit));
    }
  }
  bool any_plant_estimate = false;
  bool any_identifiable = false;
  for (const auto& e : res.estimates) {
    if (e.parameter.initial_state) continue;
    any_plant_estimate = any_plant_estimate || !e.parameter.log_effect;
    any_identifiable = any_identifiable || e.identifiable;
    if (!std::isfinite(e.value)) {
      res.status = FitStatus::not_converged;
      res.message = fmt::format("{} ended at {}, not a number", e.parameter.key, e.value);
    }
    const double lo = e.parameter.lower;
    const double hi = e.parameter.upper;
    if (e.value <= lo + 1e-6 * std::abs(lo) || e.value >= hi - 1e-6 * std::abs(hi)) {
      unexplained.push_back(fmt::format("{} = {:.6g} {} sits on a bound of its search [{:.6g}, {:.6g}]",
                                        e.parameter.key, e.value, e.parameter.unit, e.parameter.lower,
                                        e.parameter.upper));
    }
  }
  if (any_plant_estimate && !any_identifiable) unexplained.push_back("no estimate is identifiable from this log");
  if (!unexplained.empty()) {
    // Converged on a model that does not explain the log: that is the status. Stopped short:
    // the solver's reason stays the status, and the message says what the fit left unexplained.
    if (res.status == FitStatus::converged) {
      res.status = FitStatus::unexplained;
      res.message.clear();
    } else {
      res.message.append("; the model does not explain the log where it stopped");
    }
    for (const auto& why : unexplained) res.message.append(res.message.empty() ? "" : "; ").append(why);
    // The unit slips the parser cannot see (values that fit the plant's range in the wrong unit).
    const LogSignal pressure = log.p_L_from_chambers ? kPA : kPL;
    if (log.has_p_L() && log.columns.units[pressure].to_si == 1.0) {
      double p_max = 0.0;
      for (const double v : log.p_L_pa) p_max = std::max(p_max, std::abs(v));
      if (p_max < 1e-4 * prior.plant.supply_pressure_pa) {
        const std::string& name = *log.columns.names()[pressure];
        const std::string unit_hint =
            log.p_L_from_chambers ? fmt::format("p_A={}:bar,p_B={}:bar", name, log.columns.p_B)
                                  : fmt::format("p_L={}:bar", name);
        res.message.append(fmt::format("; {} never exceeds {:.4g} Pa, a ten-thousandth of p_s: if it is in bar, "
                                       "give the column its unit, {}",
                                       log.p_L_from_chambers ? "p_A − p_B" : name, p_max, unit_hint));
      }
    }
  }

  // The identified scenario and its response to the log.
  res.identified = prior;
  for (const auto& e : res.estimates) {
    if (e.parameter.initial_state) {
      State& x0 = res.identified.sim.initial_state;
      (e.parameter.index == 0 ? x0.y_m : (e.parameter.index == 1 ? x0.v_m_s : x0.p_L_pa)) = e.value;
    } else if (e.parameter.log_effect) {
      res.log_effects.*(kLogQuantities[e.parameter.index].member) = e.value;
    } else {
      set_plant_quantity(res.identified.plant, e.parameter.index, e.value);
    }
  }
  // From the first segment's state, as fitted (the chambers and the spool included).
  RigState<double> x0{};
  for (std::size_t b = 0; b < ns; ++b) x0[p.sh.places[b]] = p.state[0][b] * p.sh.state_scale[b];
  res.simulated = simulate_response(res.identified.plant, res.identified.load, x0, log.t_s, *p.sh.input.u_sat_m,
                                    o.hold, p.substep_s, res.log_effects);
  return res;
}

}  // namespace ehs::fit
