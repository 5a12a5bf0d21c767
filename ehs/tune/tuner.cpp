#include "ehs/tune/tuner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>

#include <fmt/core.h>
#include <nlopt.hpp>

#include "ehs/core/sim/operating_point.hpp"
#include "ehs/core/sim/run.hpp"
#include "ehs/freq/report.hpp"
#include "ehs/io/mpi_batch.hpp"
#include "ehs/io/parallel.hpp"
#include "ehs/io/summary.hpp"
#include "ehs/tune/evaluation_codec.hpp"

namespace ehs::tune {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The merit of a candidate that did not run, in units of the penalty weight: above any
// feasible candidate's and any finite violation's that a search is likely to meet.
constexpr double kFailedMerit = 1e3;

// SplitMix64's finaliser: a search's seed from the batch seed and its index.
std::uint64_t mix(std::uint64_t seed, std::uint64_t k) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (k + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

nlopt::algorithm nlopt_algorithm(GlobalAlgorithm a) {
  switch (a) {
    case GlobalAlgorithm::crs2: return nlopt::GN_CRS2_LM;
    case GlobalAlgorithm::isres: return nlopt::GN_ISRES;
    case GlobalAlgorithm::direct: return nlopt::GN_DIRECT_L;
    case GlobalAlgorithm::none: break;
  }
  throw std::logic_error("no global algorithm");
}

nlopt::algorithm nlopt_algorithm(LocalAlgorithm a) {
  switch (a) {
    case LocalAlgorithm::bobyqa: return nlopt::LN_BOBYQA;
    case LocalAlgorithm::sbplx: return nlopt::LN_SBPLX;
    case LocalAlgorithm::none: break;
  }
  throw std::logic_error("no local algorithm");
}

// The candidates of one search, scored in order.
struct Search {
  std::vector<Evaluation> evaluations;
  [[nodiscard]] const Evaluation* best() const {
    const Evaluation* b = nullptr;
    for (const auto& e : evaluations) {
      if (b == nullptr || e.merit < b->merit) b = &e;
    }
    return b;
  }
};

// Shared by the searches: the progress count and the best feasible objective so far.
struct Progress {
  std::mutex mutex;
  std::size_t done = 0;
  double best = kNaN;
  // A candidate as it is scored (scored_here) or as its search's results reach rank 0: on one
  // process the first, across MPI ranks the second (rank 0 does not see the others' scoring).
  void count(const TuneOptions& o, const Evaluation& e, bool scored_here = true) {
    if (scored_here == (o.across_ranks && io::mpi::active())) return;
    const std::lock_guard<std::mutex> lock(mutex);
    ++done;
    if (e.feasible && (std::isnan(best) || e.objective < best)) best = e.objective;
    if (o.progress) o.progress(done, o.max_evals, best);
  }
};

struct SearchSetup {
  nlopt::algorithm algorithm;
  std::size_t budget = 0;
  std::vector<double> lower, upper, start;  // in the unit cube
  std::uint64_t seed = 0;
  bool native_constraints = false;          // ISRES
  std::string stage;
  std::size_t index = 0;
  double initial_step = 0.0;                // local stage: 0 keeps NLopt's
};

struct Context {
  const CandidateScorer& scorer;
  const TuneOptions& options;
  double merit_scale;
  Progress& progress;
};

struct Data {
  const SearchSetup* setup;
  const Context* ctx;
  Search* search;
  nlopt::opt* opt;
  std::map<std::vector<double>, std::size_t> seen;  // unit point -> its evaluation
};

struct ConstraintData {
  Data* data;
  std::size_t c;
};

// The candidate at x, scored once per search: ISRES asks for the objective and then for each
// constraint at the same point, and CRS2 proposes a point it has seen again now and then. A
// point met again costs no run and is not recorded again.
const Evaluation& evaluate_at(const double* x, std::size_t size, Data& d) {
  auto& evals = d.search->evaluations;
  std::vector<double> unit(x, x + size);
  if (const auto it = d.seen.find(unit); it != d.seen.end()) return evals[it->second];
  if (evals.size() >= d.setup->budget && !evals.empty()) {
    // The budget counts distinct candidates: the search stops here.
    d.opt->force_stop();
    return evals.back();
  }
  Evaluation e = d.ctx->scorer.score(from_unit(d.ctx->scorer.gains(), unit), d.ctx->merit_scale);
  e.stage = d.setup->stage;
  e.search = d.setup->index;
  d.ctx->progress.count(d.ctx->options, e);
  d.seen.emplace(std::move(unit), evals.size());
  evals.push_back(std::move(e));
  return evals.back();
}

Search run_search(const SearchSetup& setup, const Context& ctx) {
  Search search;
  const std::size_t n = setup.start.size();
  nlopt::srand(setup.seed);  // NLopt's generator is per thread: this search's alone
  nlopt::opt opt(setup.algorithm, static_cast<unsigned>(n));
  opt.set_lower_bounds(setup.lower);
  opt.set_upper_bounds(setup.upper);
  // NLopt counts the points met again too; the budget of distinct candidates is kept by
  // evaluate_at, with room here for the repeats.
  opt.set_maxeval(static_cast<int>(std::min<std::size_t>(10 * setup.budget + 100, 2'000'000'000)));
  if (setup.algorithm == nlopt::GN_CRS2_LM || setup.algorithm == nlopt::GN_ISRES) {
    // NLopt's populations (10(n+1), 20(n+1)) would spend a small budget on the first
    // generation alone: at most a third of it here.
    const std::size_t standard = setup.algorithm == nlopt::GN_CRS2_LM ? 10 * (n + 1) : 20 * (n + 1);
    opt.set_population(static_cast<unsigned>(std::max<std::size_t>(n + 2, std::min(standard, setup.budget / 3))));
  }
  if (setup.initial_step > 0.0) opt.set_initial_step(setup.initial_step);
  if (setup.stage == "local") opt.set_xtol_abs(1e-6);

  Data data{&setup, &ctx, &search, &opt, {}};
  opt.set_min_objective(
      [](unsigned size, const double* x, double* /*grad*/, void* p) -> double {
        auto& d = *static_cast<Data*>(p);
        const Evaluation& e = evaluate_at(x, size, d);
        if (!d.setup->native_constraints) return e.merit;
        return e.ran ? e.objective : kFailedMerit * d.ctx->merit_scale;
      },
      &data);
  std::vector<ConstraintData> constraint_data;
  if (setup.native_constraints) {
    constraint_data.reserve(ctx.scorer.constraint_count());  // no reallocation: NLopt keeps pointers
    for (std::size_t c = 0; c < ctx.scorer.constraint_count(); ++c) {
      constraint_data.push_back({&data, c});
      opt.add_inequality_constraint(
          [](unsigned size, const double* x, double* /*grad*/, void* p) -> double {
            auto& k = *static_cast<ConstraintData*>(p);
            const Evaluation& e = evaluate_at(x, size, *k.data);
            // NLopt's penalty skips a NaN: a constraint that cannot be evaluated is violated.
            return e.ran && !std::isnan(e.constraints[k.c]) ? e.constraints[k.c] : kFailedMerit;
          },
          &constraint_data.back(), 0.0);
    }
  }
  std::vector<double> x = setup.start;
  double f = 0.0;
  try {
    (void)opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    // The search stopped where it could make no further progress: its best point stands.
  } catch (const nlopt::forced_stop&) {
    // The budget is spent.
  } catch (const std::runtime_error&) {
    // NLOPT_FAILURE (a polish that cannot build its model, say): the search ends, and the
    // candidates it scored stand like any others.
  }
  return search;
}

// The searches of a stage on every rank's threads (one process: a thread pool); every rank
// gets every search's result, so that all take the same next step.
std::vector<Search> run_searches(const std::vector<SearchSetup>& setups, const Context& ctx, unsigned threads) {
  std::vector<Search> out(setups.size());
  if (!ctx.options.across_ranks) {
    io::parallel_for(setups.size(), threads, [&](std::size_t k) { out[k] = run_search(setups[k], ctx); });
    return out;
  }
  io::mpi::distribute(
      0, setups.size(), threads, [&](std::size_t k) { return pack_evaluations(run_search(setups[k], ctx).evaluations); },
      [&](std::size_t k, std::string&& bytes) {
        out[k].evaluations = unpack_evaluations(bytes);
        // Candidates scored on another rank are counted as they arrive.
        if (io::mpi::active()) {
          for (const auto& e : out[k].evaluations) ctx.progress.count(ctx.options, e, /*scored_here=*/false);
        }
      });
  std::string all;
  if (io::mpi::rank() == 0) {
    std::vector<std::string> parts;
    parts.reserve(out.size());
    for (const auto& s : out) parts.push_back(pack_evaluations(s.evaluations));
    all = pack_strings(parts);
  }
  io::mpi::broadcast(all);
  if (io::mpi::active() && io::mpi::rank() != 0) {
    const auto parts = unpack_strings(all);
    if (parts.size() != out.size()) throw std::runtime_error("a stage's searches arrived cut short");
    for (std::size_t k = 0; k < out.size(); ++k) out[k].evaluations = unpack_evaluations(parts[k]);
  }
  return out;
}

}  // namespace

std::string_view to_string(GlobalAlgorithm a) noexcept {
  switch (a) {
    case GlobalAlgorithm::crs2: return "crs2";
    case GlobalAlgorithm::isres: return "isres";
    case GlobalAlgorithm::direct: return "direct";
    case GlobalAlgorithm::none: return "none";
  }
  return "?";
}

std::string_view to_string(LocalAlgorithm a) noexcept {
  switch (a) {
    case LocalAlgorithm::bobyqa: return "bobyqa";
    case LocalAlgorithm::sbplx: return "sbplx";
    case LocalAlgorithm::none: return "none";
  }
  return "?";
}

GlobalAlgorithm parse_global_algorithm(const std::string& name) {
  for (const auto a : {GlobalAlgorithm::crs2, GlobalAlgorithm::isres, GlobalAlgorithm::direct, GlobalAlgorithm::none}) {
    if (name == to_string(a)) return a;
  }
  throw std::invalid_argument(
      fmt::format("'{}': unknown global algorithm; choose crs2 (NLopt's CRS2 with local mutation), isres "
                  "(improved stochastic ranking), direct (DIRECT-L) or none",
                  name));
}

LocalAlgorithm parse_local_algorithm(const std::string& name) {
  for (const auto a : {LocalAlgorithm::bobyqa, LocalAlgorithm::sbplx, LocalAlgorithm::none}) {
    if (name == to_string(a)) return a;
  }
  throw std::invalid_argument(
      fmt::format("'{}': unknown local algorithm; choose bobyqa (Powell's BOBYQA), sbplx (Rowan's Subplex) or none",
                  name));
}

namespace {

[[noreturn]] void refuse_robust_without_spread(std::size_t robust) {
  throw ArgumentError(kRobustArgument, std::to_string(robust),
                      "the scenario's [uncertainty] section spreads no parameter, so there are no plants to draw; "
                      "spread one, e.g. uncertainty.mass_kg = \"uniform 20%\" (docs/scenarios.md)");
}

}  // namespace

MetricScope metric_scope(const Scenario& base) {
  return {base.windows.size(), !Reference(base.reference).moves().empty()};
}

std::string loop_point(const Scenario& base, const std::string& loop_at) {
  if (!loop_at.empty()) return loop_at;
  return fmt::format("y={:.9g},v=0", Reference(base.reference).sample(0.0).y_m);
}

LoopFigures loop_figures(const Scenario& s, const std::string& at) {
  freq::LinearizeRequest request;
  request.at = at;
  const freq::LinearizationReport r = freq::run_linearize(s, request);
  const freq::LoopMargins& m = r.margins;
  constexpr double inf = std::numeric_limits<double>::infinity();
  LoopFigures f;
  if (!m.closed_loop_stable) {
    // No margins, and no bandwidth either: NaN fails a requirement on it either way.
    return {-inf, -inf, -inf, inf, inf, std::numeric_limits<double>::quiet_NaN()};
  }
  f = {m.gain_margin_db, m.phase_margin_deg, m.disk_alpha, m.peak_sensitivity, m.peak_complementary, 0.0};
  f.bandwidth_hz = std::isnan(r.closed_loop_bandwidth_hz) ? request.f_max_hz : r.closed_loop_bandwidth_hz;
  return f;
}

CandidateScorer::CandidateScorer(const Scenario& base, const TuneOptions& options)
    : base_(base),
      gains_(options.gains),
      seed_(options.seed),
      objective_(options.objective, metric_scope(base)) {
  const MetricScope scope = metric_scope(base);
  bool loop = objective_.needs_loop();
  for (const auto& c : options.constraints) {
    constraints_.emplace_back(c, scope);
    loop = loop || constraints_.back().needs_loop();
  }
  if (loop) loop_at_ = loop_point(base, options.loop_at);
  if (options.robust == 0) {
    plants_.push_back(base);
  } else {
    if (!base.uncertainty.any()) refuse_robust_without_spread(options.robust);
    // Plant j is the true plant of Monte Carlo run j with the same seed.
    for (std::size_t j = 0; j < options.robust; ++j) {
      Scenario s = base;
      RunStream stream(options.seed, j);
      s.nominal_plant = base.nominal();
      s.plant = draw_plant(base.plant, base.uncertainty, stream);
      plants_.push_back(std::move(s));
    }
  }
}

Scenario CandidateScorer::with_gains(const std::vector<double>& gains) const {
  Scenario s = base_;
  write_gains(gains_, gains, s);
  return s;
}

Evaluation CandidateScorer::score(const std::vector<double>& gains, double merit_scale) const {
  Evaluation e;
  e.gains = gains;
  e.objective = kNaN;
  e.constraints.assign(constraints_.size(), kNaN);
  e.merit = kFailedMerit * merit_scale;
  std::vector<Metrics> metrics;
  std::vector<LoopFigures> loops;
  metrics.reserve(plants_.size());
  for (std::size_t j = 0; j < plants_.size(); ++j) {
    Scenario s = plants_[j];
    write_gains(gains_, gains, s);
    try {
      s.validate();
    } catch (const std::invalid_argument& ex) {
      const std::string what = ex.what();
      e.failure = "invalid: " + what.substr(0, what.find('\n'));
      return e;
    }
    NullSink sink;
    const auto out = run_scenario(s, sink, j, seed_);
    if (out.sim.status != SimStatus::ok) {
      e.failure = io::describe_stop(out.sim);
      if (j == 0) e.nominal = out.metrics;
      return e;
    }
    metrics.push_back(out.metrics);
    if (!loop_at_.empty()) {
      try {
        loops.push_back(loop_figures(s, loop_at_));
      } catch (const std::invalid_argument& ex) {
        const std::string what = ex.what();
        e.failure = "no loop figures at " + loop_at_ + ": " + what.substr(0, what.find('\n'));
        if (j == 0) e.nominal = out.metrics;
        return e;
      }
    }
  }
  if (metrics.empty()) return e;  // no plants: cannot happen, the constructor draws at least one
  e.nominal = metrics[0];
  if (!loops.empty()) e.nominal_loop = loops[0];
  std::vector<PlantFigures> figures(metrics.size());
  for (std::size_t j = 0; j < metrics.size(); ++j) figures[j] = {&metrics[j], loops.empty() ? nullptr : &loops[j]};
  e.objective = objective_.evaluate(figures);
  if (!std::isfinite(e.objective)) {
    e.failure = "the objective is not finite";
    e.objective = kNaN;
    return e;
  }
  e.ran = true;
  double penalty = 0.0;
  bool holds = true;
  for (std::size_t c = 0; c < constraints_.size(); ++c) {
    const double g = constraints_[c].violation(figures);
    e.constraints[c] = g;
    if (!(g <= 0.0)) {
      holds = false;
      penalty += std::isfinite(g) ? g / constraints_[c].scale(figures) : kFailedMerit;
    }
  }
  e.feasible = holds;
  e.merit = e.objective + merit_scale * penalty;
  return e;
}

void parse_algorithm(const std::string& text, TuneOptions& o) {
  const auto plus = text.find('+');
  try {
    o.global = parse_global_algorithm(text.substr(0, plus));
    o.local = plus == std::string::npos ? LocalAlgorithm::bobyqa : parse_local_algorithm(text.substr(plus + 1));
  } catch (const std::invalid_argument& e) {
    throw ArgumentError(kAlgorithmArgument, text,
                        fmt::format("{} (write GLOBAL+LOCAL, e.g. crs2+bobyqa, isres+sbplx, direct+none, none+bobyqa)",
                                    e.what()));
  }
}

void check_options(const Scenario& base, const TuneOptions& o) {
  if (o.gains.empty()) throw ArgumentError(kGainsArgument, "(none)", "no gains to tune; name at least one");
  for (std::size_t i = 0; i < o.gains.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (o.gains[i].key == o.gains[j].key) {
        throw ArgumentError(kGainsArgument, o.gains[i].key, "is named twice; give each gain once");
      }
    }
  }
  const MetricScope scope = metric_scope(base);
  bool loop = false;
  try {
    loop = MetricExpression(o.objective, scope).needs_loop();
  } catch (const ExpressionError& e) {
    throw ArgumentError(kObjectiveArgument, "'" + o.objective + "'", e.what());
  }
  for (const auto& c : o.constraints) {
    try {
      loop = MetricConstraint(c, scope).needs_loop() || loop;
    } catch (const ExpressionError& e) {
      throw ArgumentError(kConstraintArgument, "'" + c + "'", e.what());
    }
  }
  if (!o.loop_at.empty() || loop) {
    const std::string at = loop_point(base, o.loop_at);
    try {
      (void)parse_linearize_at(at);
    } catch (const ArgumentError&) {
      throw ArgumentError(kLoopAtArgument, "'" + at + "'",
                          "is not an operating point; write y=Y,v=0 (an equilibrium at position Y [m]) or t=T "
                          "(the state the run reaches at T [s])");
    }
    if (loop) {
      // The scenario's own gains must linearise there: a point without an equilibrium would
      // fail every candidate.
      try {
        (void)loop_figures(base, at);
      } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        throw ArgumentError(kLoopAtArgument, "'" + at + "'",
                            "the loop metrics cannot linearise the scenario there: " + what.substr(0, what.find('\n')));
      }
    }
  }
  if (o.robust > kMaxRobustPlants) {
    throw ArgumentError(kRobustArgument, std::to_string(o.robust),
                        fmt::format("give 0 (the nominal plant) to {} plants", kMaxRobustPlants));
  }
  if (o.robust > 0 && !base.uncertainty.any()) refuse_robust_without_spread(o.robust);
  const std::size_t n = o.gains.size();
  if (o.max_evals < 2 * (n + 1) || o.max_evals > 1'000'000) {
    throw ArgumentError(kMaxEvalsArgument, std::to_string(o.max_evals),
                        fmt::format("with {} gain{} give at least {} (and at most 1000000)", n, n == 1 ? "" : "s",
                                    2 * (n + 1)));
  }
  if (o.starts < 1 || o.starts > 64) throw ArgumentError(kStartsArgument, std::to_string(o.starts), "give 1 to 64");
  if (o.global == GlobalAlgorithm::none && o.local == LocalAlgorithm::none) {
    throw ArgumentError(kAlgorithmArgument, "none+none", "searches nothing; name a global or a local stage");
  }
}

TuneResult tune(const Scenario& base, const TuneOptions& o) {
  check_options(base, o);
  const std::size_t n = o.gains.size();
  const auto t0 = std::chrono::steady_clock::now();
  const CandidateScorer scorer(base, o);
  TuneResult r;
  r.loop_at = scorer.loop_at();

  // The scenario's own gains: the start of every search, and the scale of the penalty.
  const std::vector<double> start_gains = read_gains(o.gains, base);
  r.before = scorer.score(start_gains, 1.0);
  const double f0 = r.before.ran ? std::abs(r.before.objective) : 0.0;
  const double merit_scale = f0 > 0.0 && std::isfinite(f0) ? 1e3 * f0 : 1.0;
  r.before = scorer.score(start_gains, merit_scale);
  r.before.stage = "start";
  r.history.push_back(r.before);
  const std::vector<double> start = to_unit(o.gains, start_gains);

  Progress progress;
  const Context ctx{scorer, o, merit_scale, progress};
  const bool has_global = o.global != GlobalAlgorithm::none;
  const bool has_local = o.local != LocalAlgorithm::none;
  const std::size_t global_total =
      !has_global ? 0 : !has_local ? o.max_evals : static_cast<std::size_t>(std::floor(o.global_share * static_cast<double>(o.max_evals)));
  const std::size_t starts = has_global ? std::min(o.starts, std::max<std::size_t>(1, global_total / (n + 2))) : 0;

  // Global stage: `starts` searches of global_total / starts candidates each.
  std::vector<Search> global(starts);
  std::size_t global_used = 0;
  if (has_global) {
    std::vector<SearchSetup> setups(starts);
    for (std::size_t k = 0; k < starts; ++k) {
      auto& s = setups[k];
      s.algorithm = nlopt_algorithm(o.global);
      s.budget = global_total / starts;
      s.lower.assign(n, 0.0);
      s.upper.assign(n, 1.0);
      if (o.global == GlobalAlgorithm::direct) {
        // DIRECT is deterministic: the searches differ by their slab of the first gain.
        s.lower[0] = static_cast<double>(k) / static_cast<double>(starts);
        s.upper[0] = static_cast<double>(k + 1) / static_cast<double>(starts);
      }
      s.start = start;
      for (std::size_t i = 0; i < n; ++i) s.start[i] = std::clamp(s.start[i], s.lower[i], s.upper[i]);
      s.seed = mix(o.seed, k);
      s.native_constraints = o.global == GlobalAlgorithm::isres;
      s.stage = "global";
      s.index = k;
      global_used += s.budget;
    }
    global = run_searches(setups, ctx, o.threads);
  }

  // Local stage: the best point of each of the best searches (at most two), polished.
  std::vector<Search> local;
  if (has_local) {
    std::vector<std::vector<double>> from;
    if (!has_global) {
      from.push_back(start);
    } else {
      std::vector<std::size_t> order(starts);
      for (std::size_t k = 0; k < starts; ++k) order[k] = k;
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        const auto* ea = global[a].best();
        const auto* eb = global[b].best();
        return (ea ? ea->merit : kFailedMerit * merit_scale) < (eb ? eb->merit : kFailedMerit * merit_scale);
      });
      for (std::size_t k = 0; k < std::min<std::size_t>(2, starts); ++k) {
        const auto* b = global[order[k]].best();
        from.push_back(b != nullptr && b->merit < r.before.merit ? to_unit(o.gains, b->gains) : start);
      }
    }
    const std::size_t budget = (o.max_evals - global_used) / from.size();
    std::vector<SearchSetup> setups(from.size());
    for (std::size_t k = 0; k < from.size(); ++k) {
      auto& s = setups[k];
      s.algorithm = nlopt_algorithm(o.local);
      s.budget = budget;
      s.lower.assign(n, 0.0);
      s.upper.assign(n, 1.0);
      s.start = from[k];
      s.seed = mix(o.seed, 1000 + k);
      s.stage = "local";
      s.index = k;
      // A tenth of the unit cube: the global stage has found the basin, not the bottom.
      s.initial_step = has_global ? 0.05 : 0.1;
    }
    local = run_searches(setups, ctx, o.threads);
  }

  for (auto* stage : {&global, &local}) {
    for (auto& s : *stage) {
      for (auto& e : s.evaluations) r.history.push_back(std::move(e));
    }
  }
  // The best: the feasible candidate with the least objective (the first of equals), else
  // the least merit.
  const Evaluation* best = nullptr;
  for (const auto& e : r.history) {
    if (e.feasible && (best == nullptr || e.objective < best->objective)) best = &e;
  }
  if (best == nullptr) {
    for (const auto& e : r.history) {
      if (best == nullptr || e.merit < best->merit) best = &e;
    }
  }
  if (best == nullptr) throw std::logic_error("tune: no candidate was scored");  // the start always is
  r.best = *best;
  if (!r.best.feasible) {
    r.status = "infeasible";
  } else if (!r.before.feasible) {
    r.status = "made_feasible";  // better in the constraints: the objective may have risen
  } else if (r.best.objective < r.before.objective) {
    r.status = "improved";
  } else {
    r.status = "no_improvement";
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::vector<GainOnBound> gains_on_bounds(const std::vector<GainRange>& gains, const std::vector<double>& values) {
  std::vector<GainOnBound> out;
  for (std::size_t i = 0; i < gains.size() && i < values.size(); ++i) {
    const GainRange& g = gains[i];
    const auto on = [&](double bound) {
      if (g.log_scale) return std::abs(std::log10(values[i] / bound)) <= 1e-3 * std::log10(g.upper / g.lower);
      return std::abs(values[i] - bound) <= 1e-3 * (g.upper - g.lower);
    };
    if (on(g.lower)) out.push_back({i, false});
    else if (on(g.upper)) out.push_back({i, true});
  }
  return out;
}

}  // namespace ehs::tune
