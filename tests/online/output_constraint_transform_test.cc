#include "concord/online/output_constraint_transform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace concord::online {
namespace {

// Thesis Section 4.4: −2.2 < x < 2, k̄_a = k̄_b = −0.2.
OutputConstraintTransform Thesis() {
  OutputConstraintTransform t;
  EXPECT_EQ(t.Setup({.ka = 2.2, .kb = 2.0, .ka_bar = -0.2, .kb_bar = -0.2}), Status::kSolved);
  return t;
}

TEST(OutputConstraintTransform, MatchesHandEvaluatedValues) {
  const OutputConstraintTransform t = Thesis();
  // x = 1: (2.2 − 0.2)/(2·3.2) + (2 + 0.2)/(2·1) = 0.3125 + 1.1 (by hand).
  EXPECT_NEAR(t.Chi(1.0), 1.4125, 1e-15);
  // x = 0: −0.2/4.4 + 0.2/4 = 1/220.
  EXPECT_NEAR(t.Chi(0.0), 1.0 / 220.0, 1e-16);
  // ψ(0) = (4.84 + 0.2)/(2·4.84) + (4 + 0.2)/(2·4).
  EXPECT_NEAR(t.Psi(0.0), 5.04 / 9.68 + 4.2 / 8.0, 1e-15);
  const TransformedOutput o = t.Evaluate(1.5);
  EXPECT_TRUE(o.inside);
  EXPECT_DOUBLE_EQ(o.margin, 0.5);
  EXPECT_EQ(o.omega, 0.0);
}

TEST(OutputConstraintTransform, PsiIsTheDerivativeByFiniteDifferences) {
  const OutputConstraintTransform t = Thesis();
  for (double x = -2.19; x < 1.995; x += 0.0137) {
    const double h = 1e-6 * std::fmin(1.0, std::fmin(x + 2.2, 2.0 - x));
    const double fd = (t.Chi(x + h) - t.Chi(x - h)) / (2.0 * h);
    const double psi = t.Psi(x);
    EXPECT_GT(psi, 0.0) << "x = " << x;
    EXPECT_NEAR(fd, psi, 1e-6 * psi) << "x = " << x;
  }
}

TEST(OutputConstraintTransform, TendsToMinusInfinityAtTheLowerBoundAndPlusInfinityAtTheUpper) {
  const OutputConstraintTransform t = Thesis();
  // Near x = −k_a + δ, χ·δ → (k̄_a − k_a²)/2 = −2.52; near k_b − δ, χ·δ → (k_b² − k̄_b)/2 = 2.1.
  double previous_low = 0.0, previous_high = 0.0;
  for (double delta = 1e-2; delta >= 1e-14; delta *= 1e-2) {
    const double low = t.Chi(-2.2 + delta);
    const double high = t.Chi(2.0 - delta);
    EXPECT_LT(low, previous_low);
    EXPECT_GT(high, previous_high);
    previous_low = low;
    previous_high = high;
    const double d_low = (-2.2 + delta) + 2.2;  // the δ that the rounded x really has
    const double d_high = 2.0 - (2.0 - delta);
    EXPECT_NEAR(low * d_low, -2.52, 2.0 * d_low + 1e-9) << delta;
    EXPECT_NEAR(high * d_high, 2.1, 2.0 * d_high + 1e-9) << delta;
  }
  EXPECT_LT(previous_low, -1e13);
  EXPECT_GT(previous_high, 1e13);
}

TEST(OutputConstraintTransform, TendsToTheIdentityAsTheBoundsGoToInfinity) {
  // k_a = k_b = K, k̄ = 0: χ = x / (1 − x²/K²) exactly, so χ − x ≈ x³/K².
  // With k̄_a = k̄_b = −0.2 the extra term is O(1/K). Both vanish as K → ∞
  // (the L'Hôpital limit of Section 4.3.1).
  const double x = 0.7;
  double previous = std::numeric_limits<double>::infinity();
  for (double K = 10.0; K <= 1e6; K *= 10.0) {
    OutputConstraintTransform t0, t1;
    ASSERT_EQ(t0.Setup({.ka = K, .kb = K, .ka_bar = 0.0, .kb_bar = 0.0}), Status::kSolved);
    ASSERT_EQ(t1.Setup({.ka = K, .kb = K, .ka_bar = -0.2, .kb_bar = -0.2}), Status::kSolved);
    EXPECT_NEAR(t0.Chi(x), x / (1.0 - x * x / (K * K)), 1e-15);
    const double err = std::fabs(t1.Chi(x) - x);
    EXPECT_LT(err, 0.25 / K);  // |k̄|/(2(K−|x|)) + |k̄|/(2(K+|x|)) + x³/K² < 0.25/K for K ≥ 10
    EXPECT_LT(err, previous);
    previous = err;
  }
  EXPECT_LT(previous, 3e-7);
}

TEST(OutputConstraintTransform, InverseOfForwardIsTheIdentity) {
  const OutputConstraintTransform t = Thesis();
  const double eps = std::numeric_limits<double>::epsilon();
  for (double x = -2.2 + 1e-12; x < 2.0; x += 0.001) {
    const double back = t.Inverse(t.Chi(x));
    EXPECT_NEAR(back, x, 8.0 * eps * (1.0 + std::fabs(x))) << "x = " << x;
  }
  for (double delta : {1e-3, 1e-6, 1e-9, 1e-12}) {
    for (double x : {-2.2 + delta, 2.0 - delta}) {
      EXPECT_NEAR(t.Inverse(t.Chi(x)), x, 8.0 * eps * 2.2) << "x = " << x;
    }
  }
  // Forward of inverse over many orders of magnitude of χ.
  for (double chi = -1e12; chi <= 1e12; chi = (chi < 0 ? chi / 3.7 : chi * 3.7)) {
    const double x = t.Inverse(chi);
    EXPECT_TRUE(t.Contains(x)) << chi;
    // Near a bound χ is ill-conditioned in x (χ ≈ c/δ, so one ulp of x moves χ
    // by |χ|·ulp/δ): ask for x to be the root to within two ulps, i.e. the
    // root is bracketed by x ∓ 2 ulps, or for a relative residual ≤ 1e-12.
    const double below = std::nextafter(std::nextafter(x, -3.0), -3.0);
    const double above = std::nextafter(std::nextafter(x, 3.0), 3.0);
    const bool bracketed = t.Chi(below) <= chi && chi <= t.Chi(above);
    EXPECT_TRUE(bracketed || std::fabs(t.Chi(x) - chi) <= 1e-12 * std::fmax(1.0, std::fabs(chi))) << chi;
    if (chi < 0 && chi > -1e-9) chi = 1e-9;
  }
  EXPECT_EQ(t.Inverse(std::numeric_limits<double>::infinity()), 2.0);
  EXPECT_EQ(t.Inverse(-std::numeric_limits<double>::infinity()), -2.2);
  EXPECT_TRUE(std::isnan(t.Inverse(std::numeric_limits<double>::quiet_NaN())));
  // So large that x rounds onto the bound: the nearest double inside.
  const double x_top = t.Inverse(1e300);
  EXPECT_LT(x_top, 2.0);
  EXPECT_GE(x_top, std::nextafter(2.0, 0.0) - 4 * eps);
}

TEST(OutputConstraintTransform, ReportsStatesOutsideTheSetInsteadOfMappingThem) {
  const OutputConstraintTransform t = Thesis();
  for (double x : {-2.2, 2.0, 2.5, -3.0, std::numeric_limits<double>::infinity()}) {
    const TransformedOutput o = t.Evaluate(x);
    EXPECT_FALSE(o.inside) << x;
    EXPECT_TRUE(std::isnan(o.chi) && std::isnan(o.psi)) << x;
    EXPECT_FALSE(t.Contains(x));
  }
  EXPECT_DOUBLE_EQ(t.Margin(2.5), -0.5);
  EXPECT_DOUBLE_EQ(t.Margin(-3.0), -0.8);
  EXPECT_EQ(t.Margin(2.0), 0.0);
  EXPECT_FALSE(t.Evaluate(std::numeric_limits<double>::quiet_NaN()).inside);
}

TEST(OutputConstraintTransform, RejectsOptionsThatBreakCondition45) {
  OutputConstraintTransform t;
  std::string why;
  EXPECT_EQ(t.Setup({.ka = 2.2, .kb = 2.0, .ka_bar = 5.0, .kb_bar = 0.0}, &why), Status::kInvalidInput);
  EXPECT_NE(why.find("ka_bar"), std::string::npos) << why;
  EXPECT_NE(why.find("(4.5)"), std::string::npos) << why;
  EXPECT_FALSE(t.is_set_up());
  EXPECT_FALSE(t.Evaluate(0.0).inside);
  EXPECT_EQ(t.Setup({.ka = 1.0, .kb = 2.0, .ka_bar = 0.0, .kb_bar = 5.0}, &why), Status::kInvalidInput);
  EXPECT_NE(why.find("kb_bar"), std::string::npos) << why;
  EXPECT_EQ(t.Setup({.ka = -2.0, .kb = 1.0, .ka_bar = 0.0, .kb_bar = 0.0}, &why), Status::kInvalidInput);
  EXPECT_NE(why.find("empty"), std::string::npos) << why;
  EXPECT_EQ(t.Setup({.ka = std::nan(""), .kb = 1.0}, &why), Status::kInvalidInput);
}

}  // namespace
}  // namespace concord::online
