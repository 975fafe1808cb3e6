// Every options struct of models/ validates itself (docs/style.md item 6):
// the defaults pass, and one broken field gives kInvalidInput with a message
// naming the struct, the field and the value. Also OptionsCheck's wording.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "concord/models/adaptive_integrator.h"
#include "concord/models/closed_loop_integration.h"
#include "concord/models/options_check.h"
#include "concord/models/rk4_integrator.h"
#include "support/options_expect.h"

namespace concord::models {
namespace {

using concord::testing::Accepts;
using concord::testing::RejectsNaming;

TEST(OptionsCheck, WordsTheFirstBrokenRule) {
  std::string why;
  const Status s = OptionsCheck("ZbfQpOptions", &why).Positive("gamma", -1.0).Positive("min_gap_m", -2.0).status();
  EXPECT_EQ(s, Status::kInvalidInput);
  EXPECT_EQ(why, "ZbfQpOptions.gamma must be finite and > 0, got -1");
  why.clear();
  EXPECT_EQ(OptionsCheck("X", &why).InRange("f", 1.0, 0.0, true, 1.0, false).status(), Status::kInvalidInput);
  EXPECT_EQ(why, "X.f must be in [0, 1), got 1");
  EXPECT_EQ(OptionsCheck("X", &why).IntAtLeast("n", 0, 1).status(), Status::kInvalidInput);
  EXPECT_EQ(why, "X.n must be ≥ 1, got 0");
  const double w[] = {1.0, 2.0, std::nan("")};
  EXPECT_EQ(OptionsCheck("X", &why).PositiveEach("w", w).status(), Status::kInvalidInput);
  EXPECT_EQ(why, "X.w[2] must be finite and > 0, got nan");
  EXPECT_EQ(OptionsCheck("Y", &why).Nested("x", Status::kInvalidInput, why).status(), Status::kInvalidInput);
  EXPECT_EQ(why, "Y.x: X.w[2] must be finite and > 0, got nan");
  // Passing checks leave *why alone; a null why is allowed.
  why = "untouched";
  EXPECT_EQ(OptionsCheck("X", &why).Positive("a", 1.0).NonNegative("b", 0.0).status(), Status::kSolved);
  EXPECT_EQ(why, "untouched");
  EXPECT_EQ(OptionsCheck("X", nullptr).Positive("a", 0.0).status(), Status::kInvalidInput);
  EXPECT_EQ(OptionsCheck::Format(0.1), "0.1");
  EXPECT_EQ(OptionsCheck::Format(1e-8), "1e-08");
  EXPECT_EQ(OptionsCheck::Format(INFINITY), "inf");
}

TEST(OptionsValidate, Rk4Options) {
  using concord::testing::DefaultsPassAndBreaking;
  EXPECT_TRUE(DefaultsPassAndBreaking<Rk4Options>([](auto& o) { o.step_s = 0.0; }, "Rk4Options", "step_s"));
  EXPECT_TRUE(DefaultsPassAndBreaking<Rk4Options>([](auto& o) { o.max_steps = 0; }, "Rk4Options", "max_steps"));
  // The integrator throws with the message.
  Rk4Options o;
  o.step_s = -1.0;
  std::string why;
  (void)o.Validate(&why);
  try {
    Rk4Integrator integrator(1, o);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), why);
  }
}

TEST(OptionsValidate, AdaptiveIntegratorOptions) {
  EXPECT_TRUE(Accepts(AdaptiveIntegratorOptions{}));
  AdaptiveIntegratorOptions o;
  o.initial_step_s = -1.0;
  EXPECT_TRUE(RejectsNaming(o, "AdaptiveIntegratorOptions", "initial_step_s"));
  o = {};
  o.absolute_tolerance = 0.0;
  o.relative_tolerance = 0.0;
  EXPECT_TRUE(RejectsNaming(o, "AdaptiveIntegratorOptions", "relative_tolerance"));
  o = {};
  o.error_weight = Eigen::VectorXd::Ones(2);  // kDormandPrince5 takes no weights
  EXPECT_TRUE(RejectsNaming(o, "AdaptiveIntegratorOptions", "error_weight"));
  o.method = AdaptiveMethod::kRosenbrock4;
  EXPECT_TRUE(Accepts(o));
  o.error_weight[1] = 0.0;
  EXPECT_TRUE(RejectsNaming(o, "AdaptiveIntegratorOptions", "error_weight[1]"));
}

TEST(OptionsValidate, EventLocationOptions) {
  using concord::testing::DefaultsPassAndBreaking;
  EXPECT_TRUE(DefaultsPassAndBreaking<EventLocationOptions>([](auto& o) { o.subintervals = 0; }, "EventLocationOptions",
                                                            "subintervals"));
  EXPECT_TRUE(DefaultsPassAndBreaking<EventLocationOptions>([](auto& o) { o.time_tolerance_s = std::nan(""); },
                                                            "EventLocationOptions", "time_tolerance_s"));
}

TEST(OptionsValidate, ClosedLoopIntegrationOptions) {
  using concord::testing::DefaultsPassAndBreaking;
  EXPECT_TRUE(DefaultsPassAndBreaking<ClosedLoopIntegrationOptions>(
      [](auto& o) { o.max_locate_restarts = -1; }, "ClosedLoopIntegrationOptions", "max_locate_restarts"));
  EXPECT_TRUE(DefaultsPassAndBreaking<ClosedLoopIntegrationOptions>([](auto& o) { o.events.subintervals = 0; },
                                                                    "ClosedLoopIntegrationOptions",
                                                                    "events: EventLocationOptions.subintervals"));
}

}  // namespace
}  // namespace concord::models
