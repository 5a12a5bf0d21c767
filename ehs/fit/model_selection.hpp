#pragma once
/// \file Model selection (`ehsctl identify --models`): the log fitted by several structures of
/// the prior's plant, each with the components it names and the paper's in place of the rest,
/// and the structures compared by the information criteria of their fits.
///
/// A structure is `paper` (every component the paper's), `rig` (every component the prior
/// has), or the components it keeps joined by '+': `valve` (the prior's valve.dynamics),
/// `friction` (its friction.model), `chambers` (its plant.model), and `delay` (the log's input
/// delay, log.input_delay_s): "paper,valve,friction,rig,rig+delay". The end stops and pressure
/// limits are the prior's in every structure.
///
/// What each fits: the request's keys that its plant reads (C_tl and C_i are one leakage
/// across the piston, spelled as the structure's cylinder has it), and, for a component of the
/// structure whose numbers the request names none of, the component's estimable numbers
/// (component_estimable_keys; for two chambers only C_i).
///
/// The criteria: each channel's residual taken as white Gaussian noise of its own (maximum-
/// likelihood) variance, ln L = Σ_c −n_c/2 (ln(2π RSS_c/n_c) + 1), over the channels every
/// structure compares (y, and the others they share: a lumped cylinder compares p_L, two
/// chambers p_A and p_B); k the fit's free unknowns (the estimates and the segments' searched
/// states, IdentifyResult::unknowns), N the samples:
///   AIC = −2 ln L + 2k,   BIC = −2 ln L + k ln N.
/// The structure chosen has the least BIC among those whose fit converged (BIC is consistent:
/// with enough data it picks the true structure among nested ones, where AIC keeps a
/// spurious component with a fixed probability). An effect is supported when the best structure
/// with it has a lower BIC than the best without it.

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "ehs/fit/identify.hpp"
#include "ehs/fit/identify_request.hpp"
#include "ehs/fit/validation.hpp"

namespace ehs::fit {

inline constexpr Argument kModelsArgument{"models", "--models"};

/// One structure to fit.
struct ModelStructure {
  std::string name;       ///< as written: "paper", "valve+friction", "rig+delay"
  bool valve = false;     ///< the prior's valve.dynamics (else the paper's x_v = sat(u))
  bool friction = false;  ///< the prior's friction.model (else the paper's viscous b only)
  bool chambers = false;  ///< the prior's plant.model (else the paper's lumped p_L)
  bool delay = false;     ///< log.input_delay_s estimated
};

/// The effects a structure may add to the paper's plant, as --models spells them.
inline constexpr std::array<std::string_view, 4> kModelEffects{"valve", "friction", "chambers", "delay"};

/// Parses "paper,valve,rig+delay" against the prior. Throws an ArgumentError (kModelsArgument)
/// naming the item for an empty list or item, an unknown name, a component the prior's plant
/// does not have (the --set that gives it one), a structure twice, or a single structure.
[[nodiscard]] std::vector<ModelStructure> parse_models(std::string_view list, const Scenario& prior);

/// The prior with the components `s` does not keep set to the paper's.
[[nodiscard]] Scenario structure_prior(const Scenario& prior, const ModelStructure& s);

/// One structure's fit and its criteria.
struct ModelFit {
  ModelStructure structure;
  Scenario prior;                         ///< structure_prior()
  std::vector<FitParameter> parameters;   ///< what it estimated
  std::vector<std::string> dropped_keys;  ///< the request's keys its plant does not read
  IdentifyResult result;
  std::optional<Validation> validation;   ///< on the held-out log, when one is given
  std::size_t samples = 0;                ///< N: the samples of the compared channels
  double log_likelihood = 0.0;
  double aic = 0.0;
  double bic = 0.0;
  /// Whether it may be chosen: its fit converged (an unexplained fit may be, and is said so;
  /// one that did not converge is not), and its held-out simulation did not diverge.
  [[nodiscard]] bool eligible() const noexcept {
    return result.status != FitStatus::not_converged && !(validation && validation->diverged());
  }
};

enum class EffectVerdict {
  supported,      ///< the best fit with it has the lower BIC
  not_supported,  ///< the best fit without it has
  undecided,      ///< no fit with it, or none without it, is eligible
};

/// Whether the log supports an effect: the best BIC with it against the best without it, each
/// over the eligible fits.
struct EffectSupport {
  std::string effect;       ///< of kModelEffects
  double delta_bic = 0.0;   ///< best BIC without − best with: > 0 supports it; NaN when undecided
  [[nodiscard]] EffectVerdict verdict() const noexcept {
    if (!(delta_bic == delta_bic)) return EffectVerdict::undecided;
    return delta_bic > 0.0 ? EffectVerdict::supported : EffectVerdict::not_supported;
  }
};

/// Each effect that some of `fits` have and some do not, in kModelEffects' order.
[[nodiscard]] std::vector<EffectSupport> effect_support(const std::vector<ModelFit>& fits);
[[nodiscard]] std::string_view to_string(EffectVerdict v) noexcept;

struct ModelSelection {
  std::vector<ModelFit> fits;
  std::vector<std::string> compared;  ///< the channels the criteria are on
  std::optional<std::size_t> chosen;  ///< none when no fit is eligible
  std::vector<EffectSupport> effects; ///< each effect some structures have and some do not
};

/// Fits every structure to `log` (identify(), the plan's options) and compares them; with a
/// held-out log, validates each. `progress` (or null) is told each structure before its fit.
[[nodiscard]] ModelSelection select_model(const MeasuredLog& log, const Scenario& prior,
                                          const std::vector<ModelStructure>& structures,
                                          const IdentifyRequest& request, const IdentifyOptions& options,
                                          const MeasuredLog* held_out = nullptr,
                                          const std::function<void(const ModelStructure&, std::size_t)>& progress = {});

/// The keys one structure estimates from the request (see the file's comment); the request's
/// keys it drops go to `dropped`.
/// An offset (log.*_offset_*) is kept where the structure compares its channel with `log`.
[[nodiscard]] std::vector<FitParameter> structure_parameters(const Scenario& structure, const ModelStructure& s,
                                                             const IdentifyRequest& request, const MeasuredLog& log,
                                                             std::vector<std::string>* dropped);

/// summary.json's "model_selection": the criterion, the compared channels, each structure's
/// components, status, k, N, ln L, AIC, BIC, ΔBIC to the chosen, held-out y fit and estimates
/// with their intervals, the chosen one, and the effects' support.
[[nodiscard]] nlohmann::json model_selection_document(const ModelSelection& m);

}  // namespace ehs::fit
