// Model selection (model_selection.hpp): structures of the prior's plant fitted to one log and
// compared by BIC.
//  - The rig (a second-order spool, two chambers, Stribeck friction), logged with noise and
//    without a spool-position output: "chambers", "valve+chambers" and "rig" are fitted, and
//    rig is chosen, the spool's lag and the friction supported (without either the residuals
//    stay far above the noise: the chambers alone are driven by the command as if the spool
//    followed it at once).
//  - An effect is judged only by fits that converged: with its fit stopped short, undecided.
//  - Each structure estimates what its plant reads: the leakage across the piston in its
//    cylinder's spelling, its components' numbers, the request's other keys dropped and said.
//  - A structure the prior cannot give is refused with the --set that gives it.
#include "ehs/fit/model_selection.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "synthetic_log.hpp"

namespace ehs::fit {
namespace {

using testing::multisine;
using testing::rig_log;
using testing::rig_truth;

std::vector<std::string> keys_of(const std::vector<FitParameter>& p) {
  std::vector<std::string> out;
  for (const auto& f : p) out.push_back(f.key);
  return out;
}

TEST(ModelSelection, TheLogsOwnStructureIsChosen) {
  const Scenario truth = rig_truth();
#if defined(__SANITIZE_ADDRESS__)
  // Under the sanitizers (the asan-ubsan preset) the test's job is the memory and UB checks of
  // the same path; its three rig fits take 20 s in release and would take half an hour there:
  // a 0.3 s log, 5 iterations a pass, and the checks of what the selection computes, not of
  // what it chooses.
  constexpr bool kWhole = false;
  constexpr double kDuration = 0.3;
#else
  constexpr bool kWhole = true;
  constexpr double kDuration = 1.0;
#endif
  // 1 s of a 1-30 Hz multisine, the command, y, p_A and p_B logged (no x_v), with a 1 µm
  // position sensor and 0.05 bar pressure transducers.
  MeasuredLog log = rig_log(truth, multisine(kDuration, 5e-3, 30.0), 2e-6);
  log.u_sat_m = log.command_m;
  log.spool_from = kUSat;
  log.x_v_m.clear();
  add_white_noise(log.y_m, 1e-6, 21);
  add_white_noise(log.p_A_pa, 5e3, 22);
  add_white_noise(log.p_B_pa, 5e3, 23);
  for (std::size_t i = 0; i < log.rows(); ++i) log.p_L_pa[i] = log.p_A_pa[i] - log.p_B_pa[i];

  Scenario prior = truth;
  prior.plant.mass_kg *= 1.2;
  prior.plant.valve_natural_frequency_hz *= 0.85;
  prior.plant.coulomb_friction_n *= 0.85;
  IdentifyRequest request;
  request.estimate = "plant.mass_kg";
  IdentifyOptions o;
  o.segment_s = 0.5;
  o.max_substep_s = 1e-5;
  if (!kWhole) o.max_iterations = 5;
  const auto structures = parse_models("chambers,valve+chambers,rig", prior);
  const ModelSelection m = select_model(log, prior, structures, request, o);
  ASSERT_EQ(m.fits.size(), 3u);
  // Compared on what all three compare: y, p_A and p_B.
  EXPECT_EQ(m.compared, (std::vector<std::string>{"y", "p_A", "p_B"}));
  // What each estimated: the request's, C_i for the chambers, f_n and ζ for the spool, F_S,
  // F_C and v_S for the friction.
  EXPECT_EQ(keys_of(m.fits[0].parameters), (std::vector<std::string>{"plant.mass_kg", "plant.internal_leakage_m3_s_pa"}));
  EXPECT_EQ(m.fits[1].parameters.size(), 4u);
  EXPECT_EQ(m.fits[2].parameters.size(), 7u);
  // The criteria are the fits' own: BIC − AIC = k (ln N − 2), N the compared samples.
  for (const auto& f : m.fits) {
    EXPECT_EQ(f.samples, 3 * log.rows());
    EXPECT_NEAR(f.bic - f.aic,
                static_cast<double>(f.result.unknowns) * (std::log(3.0 * static_cast<double>(log.rows())) - 2.0), 1e-6);
  }
  ASSERT_EQ(m.effects.size(), 2u);  // chambers are in every structure
  if (!kWhole) return;
  ASSERT_TRUE(m.chosen.has_value());
  EXPECT_EQ(m.fits[*m.chosen].structure.name, "rig")
      << "BIC: " << m.fits[0].bic << ", " << m.fits[1].bic << ", " << m.fits[2].bic;
  const ModelFit& best = m.fits[2];
  EXPECT_EQ(best.result.status, FitStatus::converged) << best.result.message;
  for (const auto& e : best.result.estimates) {
    if (!e.identifiable) continue;
    const double t = plant_quantity(truth.plant, e.parameter.index);
    EXPECT_LE(e.lower95, t) << e.parameter.key << " = " << e.value;
    EXPECT_GE(e.upper95, t) << e.parameter.key << " = " << e.value;
  }
  // Without the friction or the spool's lag, the residuals are far above the noise.
  EXPECT_EQ(m.fits[0].result.status, FitStatus::unexplained);
  EXPECT_EQ(m.fits[1].result.status, FitStatus::unexplained);
  EXPECT_EQ(m.effects[0].effect, "valve");
  EXPECT_EQ(m.effects[0].verdict(), EffectVerdict::supported) << m.effects[0].delta_bic;
  EXPECT_EQ(m.effects[1].effect, "friction");
  EXPECT_EQ(m.effects[1].verdict(), EffectVerdict::supported) << m.effects[1].delta_bic;
  // The document summary.json carries.
  const nlohmann::json doc = model_selection_document(m);
  EXPECT_EQ(doc["chosen"], "rig");
  EXPECT_EQ(doc["models"].size(), 3u);
  EXPECT_EQ(doc["models"][2]["delta_bic"], 0.0);
}

TEST(ModelSelection, AnEffectIsSupportedOnlyByFitsThatConverged) {
  // Hand-made fits: BIC 100 without friction, 90 with it (converged): supported by 10. With
  // the friction fit not converged, undecided, whatever its BIC.
  std::vector<ModelFit> fits(2);
  fits[0].structure = {"chambers", false, false, true, false};
  fits[0].result.status = FitStatus::unexplained;
  fits[0].bic = 100.0;
  fits[1].structure = {"chambers+friction", false, true, true, false};
  fits[1].result.status = FitStatus::converged;
  fits[1].bic = 90.0;
  std::vector<EffectSupport> e = effect_support(fits);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].effect, "friction");
  EXPECT_DOUBLE_EQ(e[0].delta_bic, 10.0);
  EXPECT_EQ(e[0].verdict(), EffectVerdict::supported);
  fits[1].bic = 120.0;
  EXPECT_EQ(effect_support(fits)[0].verdict(), EffectVerdict::not_supported);
  fits[1].result.status = FitStatus::not_converged;
  fits[1].bic = 50.0;
  EXPECT_EQ(effect_support(fits)[0].verdict(), EffectVerdict::undecided);
}

TEST(ModelSelection, EachStructureEstimatesWhatItsPlantReads) {
  const Scenario prior = rig_truth();
  IdentifyRequest request;  // the default keys, C_tl among them
  const MeasuredLog log = rig_log(prior, multisine(0.2, 2e-3, 40.0), 1e-5);
  ModelStructure paper;
  paper.name = "paper";
  std::vector<std::string> dropped;
  const auto p = structure_parameters(structure_prior(prior, paper), paper, request, log, &dropped);
  EXPECT_EQ(keys_of(p), (std::vector<std::string>{"plant.mass_kg", "plant.damping_n_s_m", "plant.bulk_modulus_pa",
                                                  "plant.leakage_m3_s_pa", "valve.discharge_coeff"}));
  EXPECT_TRUE(dropped.empty());
  ModelStructure rig{"rig+delay", true, true, true, true};
  request.estimate = "plant.mass_kg,plant.leakage_m3_s_pa,valve.natural_frequency_hz,log.p_L_offset_pa";
  const auto r = structure_parameters(structure_prior(prior, rig), rig, request, log, &dropped);
  // C_tl in the chambers' spelling; the spool's numbers as asked (f_n only); the friction's
  // added; p_L's offset dropped (two chambers compare p_A and p_B); the delay.
  EXPECT_EQ(keys_of(r), (std::vector<std::string>{"plant.mass_kg", "plant.internal_leakage_m3_s_pa",
                                                  "valve.natural_frequency_hz", "friction.static_force_n",
                                                  "friction.coulomb_force_n", "friction.stribeck_velocity_m_s",
                                                  "log.input_delay_s"}));
  EXPECT_EQ(dropped, (std::vector<std::string>{"log.p_L_offset_pa"}));
  // The paper's structure drops the spool's number and keeps p_L's offset: its lumped
  // cylinder compares the log's p_L (p_A − p_B).
  dropped.clear();
  const auto q = structure_parameters(structure_prior(prior, paper), paper, request, log, &dropped);
  EXPECT_EQ(dropped, (std::vector<std::string>{"valve.natural_frequency_hz"}));
  EXPECT_EQ(keys_of(q), (std::vector<std::string>{"plant.mass_kg", "plant.leakage_m3_s_pa", "log.p_L_offset_pa"}));
}

TEST(ModelSelection, AStructureThePriorCannotGiveIsRefused) {
  const Scenario paper;
  const auto refused = [](std::string_view list, const Scenario& prior, std::string_view says) {
    try {
      (void)parse_models(list, prior);
      ADD_FAILURE() << list << " was accepted";
    } catch (const ArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << list << ": " << e.what();
    }
  };
  refused("paper,valve", paper, "--set valve.dynamics=second_order");
  refused("paper,rig", paper, "rig would be paper");
  refused("paper", paper, "two or more");
  refused("paper,paper+delay,paper", paper, "twice");
  refused("paper,,rig", rig_truth(), "empty item");
  refused("paper,rig+spool", rig_truth(), "'spool' is not a structure");
  const auto s = parse_models("paper, rig+delay ,valve+friction", rig_truth());
  ASSERT_EQ(s.size(), 3u);
  EXPECT_TRUE(s[1].valve && s[1].friction && s[1].chambers && s[1].delay);
  EXPECT_TRUE(s[2].valve && s[2].friction && !s[2].chambers && !s[2].delay);
}

}  // namespace
}  // namespace ehs::fit
