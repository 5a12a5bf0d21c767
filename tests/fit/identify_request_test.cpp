// identify's and excite's requests are validated once, in the library: each refusal names the
// argument it is about (ArgumentError), in both spellings, and the first bad one wins.
#include "ehs/fit/identify_request.hpp"

#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "ehs/fit/excitation.hpp"

namespace {

using ehs::ArgumentError;
using ehs::FrontEnd;

// The argument an ArgumentError names first, as the command line spells it, or "" for none.
template <class F>
std::string refused_option(F&& f) {
  try {
    f();
  } catch (const ArgumentError& e) {
    return std::string(e.given().front().argument.option);
  }
  return "";
}

TEST(IdentifyRequest, EachBadArgumentIsNamed) {
  const ehs::Scenario prior;
  const auto refused = [&prior](auto change) {
    ehs::fit::IdentifyRequest r;
    change(r);
    return refused_option([&] { (void)ehs::fit::plan_identify(prior, r); });
  };
  EXPECT_EQ(refused([](auto&) {}), "");  // the defaults are a request
  EXPECT_EQ(refused([](auto& r) { r.input_hold = "cubic"; }), "--input-hold");
  EXPECT_EQ(refused([](auto& r) { r.derivatives = "guess"; }), "--derivatives");
  EXPECT_EQ(refused([](auto& r) { r.segment_s = 0.0; }), "--segment");
  EXPECT_EQ(refused([](auto& r) { r.segment_s = std::numeric_limits<double>::infinity(); }), "--segment");
  EXPECT_EQ(refused([](auto& r) { r.max_substep_s = -1e-6; }), "--substep");
  EXPECT_EQ(refused([](auto& r) { r.max_substep_s = 0.011; }), "--substep");
  EXPECT_EQ(refused([](auto& r) { r.max_substep_s = 0.01; }), "");  // the bound is allowed
  EXPECT_EQ(refused([](auto& r) { r.max_iterations = 0; }), "--max-iterations");
  EXPECT_EQ(refused([](auto& r) { r.threads = 0; }), "--threads");
  EXPECT_EQ(refused([](auto& r) { r.estimate = ""; }), "--estimate");
  EXPECT_EQ(refused([](auto& r) { r.estimate = "plant.mass_kg,,plant.damping_n_s_m"; }), "--estimate");
  EXPECT_EQ(refused([](auto& r) { r.estimate = "plant.mass_kg,plant.mass_kg"; }), "--estimate");
  EXPECT_EQ(refused([](auto& r) { r.estimate = "initial_state.y_m"; }), "--estimate");
  EXPECT_EQ(refused([](auto& r) { r.columns = "q=pos"; }), "--columns");
  EXPECT_EQ(refused([](auto& r) { r.columns = "y=pos:furlong"; }), "--columns");
  // The first bad argument is the one named.
  EXPECT_EQ(refused([](auto& r) { r.segment_s = 0.0; r.threads = 0; }), "--segment");
}

TEST(IdentifyRequest, EachFrontEndSpellsTheSameProblem) {
  ehs::fit::IdentifyRequest r;
  r.segment_s = 0.0;
  try {
    (void)ehs::fit::plan_identify(ehs::Scenario{}, r);
    FAIL() << "segment_s = 0 was taken";
  } catch (const ArgumentError& e) {
    EXPECT_EQ(e.shown(FrontEnd::command_line), "--segment 0 s: must be a finite number > 0");
    EXPECT_EQ(e.shown(FrontEnd::python), "segment_s=0 s: must be a finite number > 0");
  }
}

TEST(IdentifyRequest, ThePlanCarriesTheRequest) {
  ehs::fit::IdentifyRequest r;
  r.input_hold = "linear";
  r.derivatives = "numeric";
  r.segment_s = 0.25;
  r.max_iterations = 7;
  r.estimate = "plant.mass_kg";
  r.columns = "y=pos:mm";
  const auto plan = ehs::fit::plan_identify(ehs::Scenario{}, r);
  EXPECT_EQ(plan.options.hold, ehs::fit::InputHold::linear);
  EXPECT_EQ(plan.options.derivatives, ehs::fit::Derivatives::numeric);
  EXPECT_EQ(plan.options.segment_s, 0.25);
  EXPECT_EQ(plan.options.max_iterations, 7);
  ASSERT_EQ(plan.parameters.size(), 1u);
  EXPECT_EQ(plan.parameters[0].key, "plant.mass_kg");
  EXPECT_EQ(plan.columns.y, "pos");
  EXPECT_EQ(plan.columns.units[2].to_si, 1e-3);
}

TEST(ExcitationRequest, EachBadSettingIsNamed) {
  const ehs::SpoolLimits spool{-5e-3, 5e-3};
  const auto refused = [&spool](auto change) {
    ehs::fit::ExcitationSpec s;
    change(s);
    return refused_option([&] { s.validate(spool); });
  };
  EXPECT_EQ(refused([](auto&) {}), "");
  EXPECT_EQ(refused([](auto& s) { s.amplitude_m = 6e-3; }), "--amplitude");
  EXPECT_EQ(refused([](auto& s) { s.duration_s = 0.0; }), "--duration");
  EXPECT_EQ(refused([](auto& s) { s.sample_rate_hz = 2e6; }), "--rate");
  EXPECT_EQ(refused([](auto& s) { s.duration_s = 0.05; }), "--duration");  // 51 rows at 1 kHz
  EXPECT_EQ(refused([](auto& s) { s.f_max_hz = 600.0; }), "--f-max");     // above 1 kHz / 2
  EXPECT_EQ(refused([](auto& s) { s.f_min_hz = 300.0; }), "--f-min");     // above f_max = 200 Hz
  EXPECT_EQ(refused([](auto& s) { s.f_min_hz = 0.05; }), "--f-min");      // below 1/10 s
  EXPECT_EQ(refused_option([] { (void)ehs::fit::parse_excitation_kind("chirp"); }), "--signal");
}

}  // namespace
