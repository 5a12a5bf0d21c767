#include "ehs/fit/model_selection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

namespace ehs::fit {

namespace {

using nlohmann::json;

constexpr std::string_view kLumpedLeakage = "plant.leakage_m3_s_pa";
constexpr std::string_view kChamberLeakage = "plant.internal_leakage_m3_s_pa";

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::vector<std::string> split(std::string_view list, char by) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t at = list.find(by, start);
    const std::size_t end = at == std::string_view::npos ? list.size() : at;
    out.emplace_back(trimmed(list.substr(start, end - start)));
    start = end + 1;
  }
  return out;
}

std::string joined(const std::vector<std::string>& v, std::string_view by) {
  std::string out;
  for (const auto& s : v) out.append(out.empty() ? "" : by).append(s);
  return out;
}

bool contains(const std::vector<std::string>& v, std::string_view s) { return std::find(v.begin(), v.end(), s) != v.end(); }

double number_or_nan(double v) { return std::isfinite(v) ? v : std::numeric_limits<double>::quiet_NaN(); }
json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

std::vector<ModelStructure> parse_models(std::string_view list, const Scenario& prior) {
  const std::string text = fmt::format("\"{}\"", std::string(list));
  const ActuatorParams& p = prior.plant;
  const bool has_valve = p.valve_dynamics != ValveDynamics{};
  const bool has_friction = p.friction != FrictionModel{};
  const bool has_chambers = p.cylinder != CylinderModel{};
  std::vector<ModelStructure> out;
  for (const std::string& item : split(list, ',')) {
    if (item.empty()) {
      throw ArgumentError(kModelsArgument, text,
                          "holds an empty item; list structures separated by commas, e.g. paper,valve,friction,rig");
    }
    ModelStructure s;
    s.name = item;
    for (const std::string& part : split(item, '+')) {
      if (part == "paper") continue;
      if (part == "rig") {
        if (!has_valve && !has_friction && !has_chambers) {
          throw ArgumentError(kModelsArgument, item,
                              "names the prior's whole plant, and every component of the prior's is the paper's: "
                              "rig would be paper; give the prior the components to try (e.g. --set "
                              "valve.dynamics=second_order, --set friction.model=stribeck, --set "
                              "plant.model=two_chamber, with their numbers)");
        }
        s.valve = s.valve || has_valve;
        s.friction = s.friction || has_friction;
        s.chambers = s.chambers || has_chambers;
        continue;
      }
      const auto refuse_absent = [&](std::string_view slot, std::string_view example) {
        throw ArgumentError(kModelsArgument, item,
                            fmt::format("tries the prior's {}, and it is the paper's; give the prior the one to try "
                                        "(--set {}={}, with its numbers)",
                                        slot, slot, example));
      };
      if (part == "valve") {
        if (!has_valve) refuse_absent("valve.dynamics", "second_order");
        s.valve = true;
      } else if (part == "friction") {
        if (!has_friction) refuse_absent("friction.model", "stribeck");
        s.friction = true;
      } else if (part == "chambers") {
        if (!has_chambers) refuse_absent("plant.model", "two_chamber");
        s.chambers = true;
      } else if (part == "delay") {
        s.delay = true;
      } else {
        throw ArgumentError(kModelsArgument, item,
                            fmt::format("{}is not a structure: name paper, rig, or the effects to add joined by "
                                        "'+': valve, friction, chambers, delay (e.g. rig+delay)",
                                        part.empty() ? std::string() : fmt::format("'{}' ", part)));
      }
    }
    for (const auto& o : out) {
      if (o.valve == s.valve && o.friction == s.friction && o.chambers == s.chambers && o.delay == s.delay) {
        throw ArgumentError(kModelsArgument, text, fmt::format("names one structure twice ({} and {})", o.name, s.name));
      }
    }
    out.push_back(std::move(s));
  }
  if (out.size() < 2) {
    throw ArgumentError(kModelsArgument, text, "names one structure; model selection compares two or more");
  }
  return out;
}

Scenario structure_prior(const Scenario& prior, const ModelStructure& s) {
  Scenario out = prior;
  if (!s.valve) out.plant.valve_dynamics = ValveDynamics{};
  if (!s.friction) out.plant.friction = FrictionModel{};
  if (!s.chambers) out.plant.cylinder = CylinderModel{};
  return out;
}

std::vector<FitParameter> structure_parameters(const Scenario& structure, const ModelStructure& s,
                                               const IdentifyRequest& request, const MeasuredLog& log,
                                               std::vector<std::string>* dropped) {
  const bool chambers = structure.plant.cylinder.info().columns == ComponentColumns::chambers;
  std::vector<std::string> keys = split(request.estimate, ',');
  // One leakage across the piston, spelled as the structure's cylinder has it.
  for (auto& k : keys) {
    if (chambers && k == kLumpedLeakage) k = kChamberLeakage;
    if (!chambers && k == kChamberLeakage) k = kLumpedLeakage;
  }
  // A component the request names no number of: its own numbers.
  const auto add_component = [&](std::string_view slot) {
    const std::vector<std::string> own = component_estimable_keys(slot, structure.plant);
    if (std::none_of(own.begin(), own.end(), [&](const std::string& k) { return contains(keys, k); })) {
      keys.insert(keys.end(), own.begin(), own.end());
    }
  };
  if (s.valve) add_component("valve.dynamics");
  if (s.friction) add_component("friction.model");
  if (s.chambers && !contains(keys, kChamberLeakage)) {
    const std::vector<std::string> own = component_estimable_keys("plant.model", structure.plant);
    if (std::none_of(own.begin(), own.end(), [&](const std::string& k) { return contains(keys, k); })) {
      keys.emplace_back(kChamberLeakage);
    }
  }
  if (s.delay && !contains(keys, kLogQuantities[kInputDelay].key)) keys.emplace_back(kLogQuantities[kInputDelay].key);
  // What the structure's plant reads, each key alone (beside a plant number, for the keys that
  // are estimated only beside one).
  std::vector<std::string> kept;
  for (const auto& k : keys) {
    if (contains(kept, k)) continue;
    bool reads = false;
    const bool beside = k.rfind("log.", 0) == 0 || k.rfind("initial_state.", 0) == 0;
    if (k.rfind("log.", 0) == 0) {
      const auto q = std::find_if(kLogQuantities.begin(), kLogQuantities.end(),
                                  [&](const LogQuantityInfo& i) { return i.key == k; });
      reads = q != kLogQuantities.end() && (q->channel.empty() || contains(compared_channels(structure.plant, log), q->channel));
    } else {
      try {
        (void)parse_estimate_keys(beside ? "plant.mass_kg," + k : k, structure);
        reads = true;
      } catch (const ArgumentError&) {
        reads = false;
      }
    }
    if (reads) {
      kept.push_back(k);
    } else if (dropped != nullptr && !contains(*dropped, k)) {
      dropped->push_back(k);
    }
  }
  return parse_estimate_keys(joined(kept, ","), structure);
}

ModelSelection select_model(const MeasuredLog& log, const Scenario& prior, const std::vector<ModelStructure>& structures,
                            const IdentifyRequest& request, const IdentifyOptions& options, const MeasuredLog* held_out,
                            const std::function<void(const ModelStructure&, std::size_t)>& progress) {
  ModelSelection m;
  // Every structure compared on the same rows: a delay's fit leaves out the log's first ones
  // (as many as its whole samples and one more, identify.cpp), and the criteria's sums must
  // run over the same samples.
  IdentifyOptions same = options;
  if (std::any_of(structures.begin(), structures.end(), [](const ModelStructure& s) { return s.delay; }) ||
      request.estimate.find(kLogQuantities[kInputDelay].key) != std::string::npos) {
    same.skip_first_rows = std::max<std::size_t>(same.skip_first_rows, kMaxDelaySamples + 1);
  }
  for (std::size_t i = 0; i < structures.size(); ++i) {
    if (progress) progress(structures[i], i);
    ModelFit f;
    f.structure = structures[i];
    f.prior = structure_prior(prior, f.structure);
    f.parameters = structure_parameters(f.prior, f.structure, request, log, &f.dropped_keys);
    f.result = identify(log, f.prior, f.parameters, same);
    if (held_out != nullptr) {
      f.validation = validate(*held_out, f.result.identified, same.hold, f.result.substep_s, f.result.log_effects);
    }
    m.fits.push_back(std::move(f));
  }
  // The channels every structure compares, in the first's order.
  for (const auto& c : m.fits.front().result.channels) {
    const bool everywhere = std::all_of(m.fits.begin(), m.fits.end(), [&](const ModelFit& f) {
      return std::any_of(f.result.channels.begin(), f.result.channels.end(),
                         [&](const ChannelFit& g) { return g.name == c.name; });
    });
    if (everywhere) m.compared.push_back(c.name);
  }
  for (auto& f : m.fits) {
    double ln_l = 0.0;
    std::size_t n = 0;
    for (const auto& c : f.result.channels) {
      if (!contains(m.compared, c.name) || c.samples == 0) continue;
      const auto nc = static_cast<double>(c.samples);
      // The residual's variance, at least a millionth of the noise the log shows, squared: a
      // noise-free log fitted by its own law leaves residuals at the rounding of the
      // simulation, whose logarithm would rank the structures by their rounding.
      const double floor = 1e-6 * c.measured_noise;
      const double variance = std::max(c.rms_residual * c.rms_residual, floor * floor + 1e-300);
      ln_l += -0.5 * nc * (std::log(2.0 * std::numbers::pi * variance) + 1.0);
      n += c.samples;
    }
    f.samples = n;
    f.log_likelihood = number_or_nan(ln_l);
    const auto k = static_cast<double>(f.result.unknowns);
    f.aic = -2.0 * ln_l + 2.0 * k;
    f.bic = -2.0 * ln_l + k * std::log(static_cast<double>(std::max<std::size_t>(n, 1)));
  }
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < m.fits.size(); ++i) {
    if (m.fits[i].eligible() && std::isfinite(m.fits[i].bic) && m.fits[i].bic < best) {
      best = m.fits[i].bic;
      m.chosen = i;
    }
  }
  m.effects = effect_support(m.fits);
  return m;
}

std::vector<EffectSupport> effect_support(const std::vector<ModelFit>& fits) {
  std::vector<EffectSupport> out;
  for (const std::string_view effect : kModelEffects) {
    const auto has = [&](const ModelStructure& s) {
      return effect == "valve" ? s.valve : effect == "friction" ? s.friction : effect == "chambers" ? s.chambers : s.delay;
    };
    const double inf = std::numeric_limits<double>::infinity();
    double with = inf;
    double without = inf;
    bool any_with = false;
    bool any_without = false;
    for (const auto& f : fits) {
      (has(f.structure) ? any_with : any_without) = true;
      if (!f.eligible() || !std::isfinite(f.bic)) continue;
      double& b = has(f.structure) ? with : without;
      b = std::min(b, f.bic);
    }
    if (!any_with || !any_without) continue;
    const bool decided = std::isfinite(with) && std::isfinite(without);
    out.push_back({std::string(effect), decided ? without - with : std::numeric_limits<double>::quiet_NaN()});
  }
  return out;
}

std::string_view to_string(EffectVerdict v) noexcept {
  switch (v) {
    case EffectVerdict::supported: return "supported";
    case EffectVerdict::not_supported: return "not_supported";
    case EffectVerdict::undecided: break;
  }
  return "undecided";
}

json model_selection_document(const ModelSelection& m) {
  json fits = json::array();
  const double chosen_bic = m.chosen ? m.fits[*m.chosen].bic : std::numeric_limits<double>::quiet_NaN();
  for (const auto& f : m.fits) {
    json est = json::array();
    for (const auto& e : f.result.estimates) {
      est.push_back({{"key", e.parameter.key},
                     {"unit", e.parameter.unit},
                     {"estimate", e.value},
                     {"std_error", number_or_null(e.std_error)},
                     {"ci95", {number_or_null(e.lower95), number_or_null(e.upper95)}},
                     {"identifiable", e.identifiable}});
    }
    json held_out = nullptr;
    if (f.validation && !f.validation->diverged()) {
      held_out = json::object();
      for (const auto& c : f.validation->channels) held_out[c.name] = number_or_null(c.fit_percent);
    } else if (f.validation) {
      held_out = {{"diverged_at_line", f.validation->diverged_line}};
    }
    const ModelStructure& s = f.structure;
    fits.push_back({{"name", s.name},
                    {"components",
                     {{"valve.dynamics", std::string(f.prior.plant.valve_dynamics.name())},
                      {"friction.model", std::string(f.prior.plant.friction.name())},
                      {"plant.model", std::string(f.prior.plant.cylinder.name())},
                      {"input_delay", s.delay}}},
                    {"status", std::string(to_string(f.result.status))},
                    {"message", f.result.message},
                    {"unknowns", f.result.unknowns},
                    {"samples", f.samples},
                    {"log_likelihood", number_or_null(f.log_likelihood)},
                    {"aic", number_or_null(f.aic)},
                    {"bic", number_or_null(f.bic)},
                    {"delta_bic", number_or_null(f.bic - chosen_bic)},
                    {"held_out_fit_percent", held_out},
                    {"dropped_keys", f.dropped_keys},
                    {"estimates", est}});
  }
  json effects = json::array();
  for (const auto& e : m.effects) {
    effects.push_back(
        {{"effect", e.effect}, {"delta_bic", number_or_null(e.delta_bic)}, {"verdict", std::string(to_string(e.verdict()))}});
  }
  return {{"criterion", "BIC"},
          {"compared_channels", m.compared},
          {"chosen", m.chosen ? json(m.fits[*m.chosen].structure.name) : json(nullptr)},
          {"models", fits},
          {"effects", effects}};
}

}  // namespace ehs::fit
