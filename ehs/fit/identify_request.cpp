#include "ehs/fit/identify_request.hpp"

#include <cmath>
#include <string>

#include <fmt/core.h>

#include "ehs/core/validation.hpp"

namespace ehs::fit {

namespace {

std::string quoted(const std::string& text) { return fmt::format("'{}'", text); }

}  // namespace

IdentifyPlan plan_identify(const Scenario& prior, const IdentifyRequest& r) {
  IdentifyPlan plan;
  IdentifyOptions& o = plan.options;
  if (r.input_hold == "zoh") {
    o.hold = InputHold::zero_order;
  } else if (r.input_hold == "linear") {
    o.hold = InputHold::linear;
  } else {
    throw ArgumentError(kInputHoldArgument, quoted(r.input_hold),
                        "must be zoh (u_sat held until the next row, as a sampled-data controller applies it) or "
                        "linear");
  }
  if (r.derivatives == "automatic") {
    o.derivatives = Derivatives::automatic;
  } else if (r.derivatives == "numeric") {
    o.derivatives = Derivatives::numeric;
  } else {
    throw ArgumentError(kDerivativesArgument, quoted(r.derivatives),
                        "must be automatic (dual numbers through the plant) or numeric (central differences)");
  }
  if (!(r.segment_s > 0.0) || !std::isfinite(r.segment_s)) {
    throw ArgumentError(kSegmentArgument, check::format_value(r.segment_s) + " s", "must be a finite number > 0");
  }
  if (!(r.max_substep_s >= 0.0 && r.max_substep_s <= kMaxRequestSubstepS)) {
    throw ArgumentError(kSubstepArgument, check::format_value(r.max_substep_s) + " s",
                        fmt::format("must be in [0, {}] s (0: automatic)", kMaxRequestSubstepS));
  }
  if (r.max_iterations < 1) {
    throw ArgumentError(kMaxIterationsArgument, std::to_string(r.max_iterations), "must be at least 1");
  }
  if (r.threads < 1) throw ArgumentError(kThreadsArgument, std::to_string(r.threads), "must be at least 1");
  o.segment_s = r.segment_s;
  o.max_substep_s = r.max_substep_s;
  o.max_iterations = r.max_iterations;
  o.threads = r.threads;
  // The default names eq. (2)'s C_tl; two chambers have C_i across the piston in its place.
  std::string keys = r.estimate;
  if (keys == kDefaultEstimateKeys && prior.plant.cylinder.info().columns == ComponentColumns::chambers) {
    keys.replace(keys.find("plant.leakage_m3_s_pa"), std::string_view("plant.leakage_m3_s_pa").size(),
                 "plant.internal_leakage_m3_s_pa");
  }
  plan.parameters = parse_estimate_keys(keys, prior);
  if (!r.columns.empty()) plan.columns.apply(r.columns);
  return plan;
}

std::vector<IdentifyNote> identify_notes(const MeasuredLog& log, const Scenario& prior, const IdentifyPlan& plan) {
  std::vector<IdentifyNote> notes;
  const double span_s = log.t_s.back() - log.t_s.front();
  if (plan.options.segment_s > span_s) {
    // Said, not refused: a short log needs no more than single shooting.
    notes.push_back({false, fmt::format("the segment of {} s covers the whole log ({} s): one segment", plan.options.segment_s,
                                span_s)});
  }
  // Where the fit's input and pressure come from, when not from u_sat and p_L themselves.
  const bool spool_states = prior.plant.valve_dynamics.info().num_states > 0;
  const bool chambers = prior.plant.cylinder.info().columns == ComponentColumns::chambers;
  if (spool_states) {
    const std::string command = *log.columns.names()[log.command_from];
    if (!log.command_m.empty()) notes.push_back({false, fmt::format("the prior's valve.dynamics = \"{}\": the fit drives the spool with the "
                                        "command ({}, saturated){}",
                                        prior.plant.valve_dynamics.name(), command,
                                        log.x_v_m.empty() ? "" : fmt::format(" and compares its state with the "
                                                                             "logged x_v ({})", log.columns.x_v))});
  } else if (log.spool_from == kXv) {
    notes.push_back({false, fmt::format("the spool is the log's measured position {} (x_v), clamped to the spool "
                                        "limits: the fit's input u_sat",
                                        log.spool_column())});
  } else if (log.spool_from == kU) {
    notes.push_back({false, fmt::format("the spool is the log's command {} (u) saturated at the spool limits, "
                                        "sat(u) of eq. (2): the paper's plant has no valve dynamics, so the spool "
                                        "follows it at once",
                                        log.spool_column())});
  }
  if (chambers && log.has_chambers()) {
    notes.push_back({false, fmt::format("the prior's plant.model = \"two_chamber\": the fit compares p_A ({}) and "
                                        "p_B ({}) with the chambers'",
                                        log.columns.p_A, log.columns.p_B)});
  } else if (log.p_L_from_chambers) {
    notes.push_back({false, fmt::format("p_L is {} − {} (p_A − p_B, the paper's symmetric cylinder)",
                                        log.columns.p_A, log.columns.p_B)});
  }
  bool state0_estimated = false;
  for (const auto& p : plan.parameters) {
    // A sensor's offset estimated: the log's y is the plant's plus an unknown, so it cannot
    // disagree with the prior's start.
    const bool y_offset = p.log_effect && kLogQuantities[p.index].channel == "y";
    state0_estimated = state0_estimated || p.initial_state || y_offset;
  }
  const State& x0 = prior.sim.initial_state;
  if (!state0_estimated && std::abs(log.y_m.front() - x0.y_m) > 1e-4 + 1e-2 * std::abs(x0.y_m)) {
    // The first segment starts from the prior's initial state: the log disagrees with it.
    notes.push_back({true, fmt::format("the log starts at y = {} m but the prior's initial_state.y_m = {} m; set it, or "
                                "estimate initial_state.y_m,initial_state.v_m_s,initial_state.p_L_pa too",
                                log.y_m.front(), x0.y_m)});
  }
  return notes;
}

}  // namespace ehs::fit
