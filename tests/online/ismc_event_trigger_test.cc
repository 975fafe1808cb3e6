// The event rule (2.10): on a scripted trajectory the trigger fires exactly
// at k_0 and when f_i(k) = e_iᵀΨe_i − ε x_iᵀΨx_i > 0 (computed here
// component by component, independently of the class), never at f = 0; the
// periodic mode fires every step; Setup() rejects bad Ψ and ε.

#include "concord/online/ismc_event_trigger.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace concord::online {
namespace {

IsmcEventTriggerOptions Options(double epsilon, bool periodic = false) {
  IsmcEventTriggerOptions o;
  o.Psi.resize(2, 2);
  o.Psi << 2.0, 0.5, 0.5, 1.0;
  o.epsilon = epsilon;
  o.periodic = periodic;
  return o;
}

// f = eᵀΨe − ε xᵀΨx with Ψ = [2 0.5; 0.5 1], written out.
double HandF(double e1, double e2, double x1, double x2, double eps) {
  const double ePe = 2.0 * e1 * e1 + 2.0 * 0.5 * e1 * e2 + 1.0 * e2 * e2;
  const double xPx = 2.0 * x1 * x1 + 2.0 * 0.5 * x1 * x2 + 1.0 * x2 * x2;
  return ePe - eps * xPx;
}

TEST(IsmcEventTrigger, FiresExactlyWhenTheFunctionIsPositiveOnAScriptedTrajectory) {
  IsmcEventTrigger trigger;
  ASSERT_EQ(trigger.Setup(Options(0.3)), Status::kSolved) << trigger.message();
  double h1 = 0.0, h2 = 0.0;  // the held x̂, tracked here independently
  int events = 0, quiet = 0;
  for (int k = 0; k < 200; ++k) {
    const double x1 = std::pow(0.97, k) * std::cos(0.4 * k) + 0.05 * std::sin(1.3 * k);
    const double x2 = std::pow(0.98, k) * std::sin(0.25 * k) - 0.3;
    const Eigen::Vector2d x(x1, x2);
    const double f = HandF(h1 - x1, h2 - x2, x1, x2, 0.3);
    const bool expected = k == 0 || f > 0.0;
    const bool fired = trigger.Update(x);
    ASSERT_EQ(fired, expected) << "k = " << k << ", f = " << f;
    if (k > 0) {
      EXPECT_NEAR(trigger.last_function_value(), f, 1e-12 * (1.0 + std::abs(f)));
    }
    if (fired) {
      h1 = x1;
      h2 = x2;
      ++events;
    } else {
      ++quiet;
    }
    EXPECT_EQ(trigger.held()(0), h1);
    EXPECT_EQ(trigger.held()(1), h2);
    // (2.11) between events: eᵀΨe ≤ ε xᵀΨx.
    EXPECT_LE(HandF(h1 - x1, h2 - x2, x1, x2, 0.3), 0.0);
  }
  EXPECT_EQ(trigger.events(), events);
  EXPECT_EQ(trigger.updates(), 200);
  // The script exercises both branches.
  EXPECT_GT(events, 5);
  EXPECT_GT(quiet, 20);
}

TEST(IsmcEventTrigger, ZeroFunctionDoesNotFireStrictInequality) {
  IsmcEventTrigger trigger;
  ASSERT_EQ(trigger.Setup(Options(0.0)), Status::kSolved);
  EXPECT_TRUE(trigger.Update(Eigen::Vector2d(1.0, 0.0)));   // k_0
  EXPECT_FALSE(trigger.Update(Eigen::Vector2d(1.0, 0.0)));  // e = 0, ε = 0: f = 0, not > 0
  EXPECT_EQ(trigger.last_function_value(), 0.0);
  EXPECT_TRUE(trigger.Update(Eigen::Vector2d(1.0, 1e-9)));  // ε = 0: any change fires
  EXPECT_EQ(trigger.events(), 2);
}

TEST(IsmcEventTrigger, PeriodicModeFiresEveryStep) {
  IsmcEventTrigger trigger;
  ASSERT_EQ(trigger.Setup(Options(0.9, /*periodic=*/true)), Status::kSolved);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector2d x(1.0, 1.0);  // constant: (2.10) would fire only at k_0
    EXPECT_TRUE(trigger.Update(x)) << k;
  }
  EXPECT_EQ(trigger.events(), 50);
  trigger.Reset();
  EXPECT_EQ(trigger.events(), 0);
  EXPECT_FALSE(trigger.has_fired());
}

TEST(IsmcEventTrigger, SetupRejectsBadPsiAndEpsilon) {
  IsmcEventTrigger trigger;
  IsmcEventTriggerOptions o = Options(1.0);
  EXPECT_EQ(trigger.Setup(o), Status::kInvalidInput);
  EXPECT_NE(trigger.message().find("epsilon"), std::string::npos) << trigger.message();
  o = Options(-0.1);
  EXPECT_EQ(trigger.Setup(o), Status::kInvalidInput);
  o = Options(0.5);
  o.Psi << 1.0, 2.0, 2.0, 1.0;  // indefinite
  EXPECT_EQ(trigger.Setup(o), Status::kInvalidInput);
  EXPECT_NE(trigger.message().find("positive definite"), std::string::npos) << trigger.message();
  o.Psi << 1.0, 0.1, 0.0, 1.0;  // not symmetric
  EXPECT_EQ(trigger.Setup(o), Status::kInvalidInput);
  EXPECT_NE(trigger.message().find("symmetric"), std::string::npos) << trigger.message();
  o.Psi = Eigen::MatrixXd::Identity(2, 3);
  EXPECT_EQ(trigger.Setup(o), Status::kInvalidInput);
  EXPECT_FALSE(trigger.is_set_up());
  EXPECT_FALSE(trigger.Update(Eigen::Vector2d(1.0, 0.0)));  // not set up: no event
  ASSERT_EQ(trigger.Setup(Options(0.5)), Status::kSolved);
  EXPECT_FALSE(trigger.Update(Eigen::Vector3d(1.0, 0.0, 0.0)));  // wrong size: ignored
  EXPECT_EQ(trigger.updates(), 0);
}

}  // namespace
}  // namespace concord::online
