// Every options struct of design/ validates itself (docs/style.md item 6):
// the defaults pass, one broken field gives kInvalidInput with a message
// naming the struct, the field and the value, and the module's public entry
// points throw std::invalid_argument with that message (item 9).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "concord/design/hysteresis_identification.h"
#include "concord/design/lmi_model.h"
#include "concord/design/lqr_consensus.h"
#include "concord/design/riccati.h"
#include "concord/design/sdp_solver.h"
#include "concord/design/theorem_2_1.h"
#include "concord/design/theorem_2_1_search.h"
#include "support/options_expect.h"

namespace concord::design {
namespace {

using concord::testing::Accepts;
using concord::testing::RejectsNaming;

// The message of the std::invalid_argument that f throws ("" when none).
template <class F>
std::string ThrownMessage(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(OptionsValidate, LmiOptions) {
  EXPECT_TRUE(Accepts(LmiOptions{}));
  LmiOptions o;
  o.strict_margin = -1.0;
  EXPECT_TRUE(RejectsNaming(o, "LmiOptions", "strict_margin"));
  std::string why;
  (void)o.Validate(&why);
  EXPECT_EQ(ThrownMessage([&] { LmiProblem p(o); }), why);
}

TEST(OptionsValidate, SdpSolverOptions) {
  using concord::testing::DefaultsPassAndBreaking;
  EXPECT_TRUE(DefaultsPassAndBreaking<SdpSolverOptions>([](auto& o) { o.step_fraction = 1.0; }, "SdpSolverOptions",
                                                        "step_fraction"));
  // above max_mu_ratio = 0.5
  EXPECT_TRUE(DefaultsPassAndBreaking<SdpSolverOptions>([](auto& o) { o.min_mu_ratio = 0.9; }, "SdpSolverOptions",
                                                        "min_mu_ratio"));
  SdpSolverOptions o;
  o.max_newton_iterations = 0;
  EXPECT_TRUE(RejectsNaming(o, "SdpSolverOptions", "max_newton_iterations"));
  EXPECT_TRUE(DefaultsPassAndBreaking<SdpSolverOptions>([](auto& o) { o.phase1_boundary_tolerance = NAN; },
                                                        "SdpSolverOptions", "phase1_boundary_tolerance"));
  // minimise y s.t. y ≥ 0 as a 1×1 LMI; SolveSdp throws with the message.
  SdpProblem p;
  p.block_sizes = {1};
  p.c = Eigen::VectorXd::Ones(1);
  p.F.resize(2);
  p.F[1].entries.push_back({0, 0, 0, 1.0});
  std::string why;
  (void)o.Validate(&why);
  EXPECT_EQ(ThrownMessage([&] { (void)SolveSdp(p, o); }), why);
}

TEST(OptionsValidate, ParameterSearchOptions) {
  EXPECT_TRUE(Accepts(ParameterSearchOptions{}));
  ParameterSearchOptions o;
  o.upper = o.lower;
  EXPECT_TRUE(RejectsNaming(o, "ParameterSearchOptions", "upper"));
  o = {};
  o.max_probes = 0;
  EXPECT_TRUE(RejectsNaming(o, "ParameterSearchOptions", "max_probes"));
  // The searches throw before they probe anything.
  std::string why;
  (void)o.Validate(&why);
  EXPECT_EQ(ThrownMessage([&] { (void)MaxEpsilonLmi219(Theorem21Data{}, o); }), why);
}

// One broken field per struct (the defaults pass), nested structs included.
TEST(OptionsValidate, OneBrokenFieldIsNamed) {
  using concord::testing::DefaultsPassAndBreaking;
  EXPECT_TRUE(DefaultsPassAndBreaking<Theorem21Options>([](auto& o) { o.strict_margin = std::nan(""); },
                                                        "Theorem21Options", "strict_margin"));
  EXPECT_TRUE(DefaultsPassAndBreaking<Theorem21Options>([](auto& o) { o.sdp.target_gap = 0.0; }, "Theorem21Options",
                                                        "sdp: SdpSolverOptions.target_gap"));
  EXPECT_TRUE(
      DefaultsPassAndBreaking<GainSearchOptions>([](auto& o) { o.xtol_abs = 0.0; }, "GainSearchOptions", "xtol_abs"));
  EXPECT_TRUE(DefaultsPassAndBreaking<GainSearchOptions>([](auto& o) { o.lmi.strict_margin = -1.0; },
                                                         "GainSearchOptions", "lmi: Theorem21Options.strict_margin"));
  EXPECT_TRUE(DefaultsPassAndBreaking<RiccatiOptions>([](auto& o) { o.max_scaling_passes = 0; }, "RiccatiOptions",
                                                      "max_scaling_passes"));
  EXPECT_TRUE(DefaultsPassAndBreaking<RiccatiOptions>([](auto& o) { o.stability_tolerance = 1.0; }, "RiccatiOptions",
                                                      "stability_tolerance"));
  EXPECT_TRUE(DefaultsPassAndBreaking<LqrConsensusOptions>([](auto& o) { o.coupling_gain_factor = 0.0; },
                                                           "LqrConsensusOptions", "coupling_gain_factor"));
  EXPECT_TRUE(DefaultsPassAndBreaking<LqrConsensusOptions>([](auto& o) { o.riccati.symmetry_tolerance = -1.0; },
                                                           "LqrConsensusOptions",
                                                           "riccati: RiccatiOptions.symmetry_tolerance"));
  EXPECT_TRUE(DefaultsPassAndBreaking<HysteresisIdentificationOptions>(
      [](auto& o) { o.max_iterations = 0; }, "HysteresisIdentificationOptions", "max_iterations"));
  // initial.a below min_a
  EXPECT_TRUE(DefaultsPassAndBreaking<HysteresisIdentificationOptions>([](auto& o) { o.initial.a = 0.0; },
                                                                       "HysteresisIdentificationOptions", "initial.a"));
}

}  // namespace
}  // namespace concord::design
