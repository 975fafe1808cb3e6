#include "concord/online/time_varying_constraint_transform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace concord::online {
namespace {

// Remark 5.6 (Fig. 5.2): k_a(t) = 0.5 sin t + 1.5, k_b(t) = 0.4 sin t + 1,
// k̄_a = k̄_b = −0.3.
ConstraintBounds Remark56(double t) {
  return {.ka = 0.5 * std::sin(t) + 1.5,
          .kb = 0.4 * std::sin(t) + 1.0,
          .ka_dot = 0.5 * std::cos(t),
          .kb_dot = 0.4 * std::cos(t)};
}

TimeVaryingConstraintTransform Make(double ka_bar, double kb_bar) {
  TimeVaryingConstraintTransform t;
  EXPECT_EQ(t.Setup({.ka_bar = ka_bar, .kb_bar = kb_bar}), Status::kSolved);
  return t;
}

TEST(TimeVaryingConstraintTransform, TimeDerivativeIsPsiXdotPlusOmegaByFiniteDifferences) {
  const TimeVaryingConstraintTransform tr = Make(-0.3, -0.3);
  // A trajectory that stays inside (−k_a(t), k_b(t)): x(t) = 0.6 sin(1.3 t) − 0.1.
  auto x = [](double t) { return 0.6 * std::sin(1.3 * t) - 0.1; };
  auto xdot = [](double t) { return 0.78 * std::cos(1.3 * t); };
  for (double t = 0.0; t < 12.0; t += 0.173) {
    const TransformedOutput o = tr.Evaluate(x(t), Remark56(t));
    ASSERT_TRUE(o.inside) << t;
    const double h = 1e-5;
    const double fd = (tr.Chi(x(t + h), Remark56(t + h)) - tr.Chi(x(t - h), Remark56(t - h))) / (2.0 * h);
    const double exact = o.psi * xdot(t) + o.omega;  // (5.4)
    EXPECT_NEAR(fd, exact, 1e-7 * (1.0 + std::fabs(exact))) << "t = " << t;
    // ω alone: the partial derivative in time at fixed x.
    const double fd_omega = (tr.Chi(x(t), Remark56(t + h)) - tr.Chi(x(t), Remark56(t - h))) / (2.0 * h);
    EXPECT_NEAR(fd_omega, o.omega, 1e-7 * (1.0 + std::fabs(o.omega))) << "t = " << t;
  }
}

TEST(TimeVaryingConstraintTransform, ConstantBoundsGiveZeroOmegaAndThePsiOf47) {
  const TimeVaryingConstraintTransform tr = Make(-0.2, -0.2);
  const ConstraintBounds b{.ka = 2.2, .kb = 2.0};
  const TransformedOutput o = tr.Evaluate(1.0, b);
  EXPECT_NEAR(o.chi, 1.4125, 1e-15);  // by hand, see output_constraint_transform_test.cc
  EXPECT_EQ(o.omega, 0.0);
  EXPECT_NEAR(o.psi, 5.04 / (2 * 3.2 * 3.2) + 4.2 / 2.0, 1e-15);
}

TEST(TimeVaryingConstraintTransform, InverseOfForwardIsTheIdentityAlsoForBoundsOfOneSign) {
  const double eps = std::numeric_limits<double>::epsilon();
  const TimeVaryingConstraintTransform tr = Make(-0.3, -0.3);
  // Fig. 5.3's point: both bounds positive (0.5 < x < 2, i.e. k_a = −0.5) or
  // both negative (−2 < x < −0.5, k_b = −0.5).
  const ConstraintBounds cases[] = {Remark56(0.7), {.ka = -0.5, .kb = 2.0}, {.ka = 2.0, .kb = -0.5}};
  for (const ConstraintBounds& b : cases) {
    ASSERT_TRUE(tr.BoundsAdmissible(b));
    const double lo = -b.ka, hi = b.kb;
    for (int k = 1; k < 400; ++k) {
      const double x = lo + (hi - lo) * k / 400.0;
      const TransformedOutput o = tr.Evaluate(x, b);
      ASSERT_TRUE(o.inside) << x;
      EXPECT_GT(o.psi, 0.0);
      EXPECT_NEAR(tr.Inverse(o.chi, b), x, 16.0 * eps * (1.0 + std::fabs(x))) << x;
    }
    EXPECT_LT(tr.Chi(lo + 1e-9, b), -1e7);
    EXPECT_GT(tr.Chi(hi - 1e-9, b), 1e7);
  }
}

TEST(TimeVaryingConstraintTransform, RejectsBoundsThatBreakAssumption55) {
  const TimeVaryingConstraintTransform tr = Make(-0.3, 0.5);
  // k_b² − k̄_b = 0.25 − 0.5 < 0.
  const ConstraintBounds bad{.ka = 1.0, .kb = 0.5};
  EXPECT_FALSE(tr.BoundsAdmissible(bad));
  EXPECT_FALSE(tr.Evaluate(0.0, bad).inside);
  EXPECT_TRUE(std::isnan(tr.Inverse(0.0, bad)));
  // Empty set: k_a + k_b ≤ 0.
  EXPECT_FALSE(tr.BoundsAdmissible({.ka = -1.0, .kb = 0.9}));
  // Not set up.
  TimeVaryingConstraintTransform none;
  EXPECT_FALSE(none.Evaluate(0.0, {.ka = 1.0, .kb = 1.0}).inside);
  std::string why;
  EXPECT_EQ(none.Setup({.ka_bar = std::nan(""), .kb_bar = 0.0}, &why), Status::kInvalidInput);
  EXPECT_NE(why.find("ka_bar"), std::string::npos);
}

}  // namespace
}  // namespace concord::online
