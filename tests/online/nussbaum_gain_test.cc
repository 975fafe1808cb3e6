#include "concord/online/nussbaum_gain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace concord::online {
namespace {

constexpr double kPi = std::numbers::pi;

NussbaumGain Make(NussbaumType type, double zeta0 = 0.0) {
  NussbaumGain n;
  EXPECT_EQ(n.Setup({.type = type, .zeta0 = zeta0}), Status::kSolved);
  return n;
}

// Composite Simpson on [0, s] with m (even) intervals: the test's own
// quadrature, independent of NussbaumGain::Integral().
double Simpson(const NussbaumGain& n, double s, int m) {
  const double h = s / m;
  double sum = n.Value(0.0) + n.Value(s);
  for (int k = 1; k < m; ++k) sum += (k % 2 == 1 ? 4.0 : 2.0) * n.Value(k * h);
  return sum * h / 3.0;
}

TEST(NussbaumGain, ValuesAtHandPoints) {
  const NussbaumGain s = Make(NussbaumType::kZeta2Sin);
  const NussbaumGain c = Make(NussbaumType::kZeta2Cos);
  const NussbaumGain e = Make(NussbaumType::kExpZeta2Cos);
  // The thesis' start ζ(0) = 3.1π: N = (3.1π)² sin(3.1π) = −(3.1π)² sin(0.1π).
  EXPECT_NEAR(s.Value(3.1 * kPi), -std::pow(3.1 * kPi, 2) * std::sin(0.1 * kPi), 1e-12);
  EXPECT_NEAR(s.Value(3.1 * kPi), -29.3093, 1e-4);  // 94.8484 · 0.309017
  EXPECT_NEAR(s.Value(kPi / 2), kPi * kPi / 4, 1e-14);
  EXPECT_NEAR(c.Value(kPi), -kPi * kPi, 1e-13);
  EXPECT_NEAR(c.Value(2.0), 4.0 * std::cos(2.0), 1e-15);
  EXPECT_NEAR(e.Value(1.0), 0.0, 1e-15);  // cos(π/2) = 0
  EXPECT_NEAR(e.Value(2.0), -std::exp(4.0), 1e-12);
  EXPECT_NEAR(e.Value(0.0), 1.0, 0.0);
}

TEST(NussbaumGain, DerivativeMatchesCentralDifferences) {
  for (NussbaumType t : {NussbaumType::kZeta2Sin, NussbaumType::kZeta2Cos, NussbaumType::kExpZeta2Cos}) {
    const NussbaumGain n = Make(t);
    for (double z : {-2.3, -0.4, 0.0, 0.7, 1.9, 3.1}) {
      const double h = 1e-6;
      const double fd = (n.Value(z + h) - n.Value(z - h)) / (2 * h);
      EXPECT_NEAR(n.Derivative(z), fd, 1e-7 * std::max(1.0, std::fabs(fd))) << NussbaumTypeName(t) << " at " << z;
    }
  }
}

TEST(NussbaumGain, IntegralMatchesIndependentQuadrature) {
  for (NussbaumType t : {NussbaumType::kZeta2Sin, NussbaumType::kZeta2Cos, NussbaumType::kExpZeta2Cos}) {
    const NussbaumGain n = Make(t);
    for (double s : {-3.0, 0.5, 2.0, 4.5, 7.0}) {
      const double ref = Simpson(n, s, 20000);
      EXPECT_NEAR(n.Integral(s), ref, 1e-9 * std::max(1.0, std::fabs(ref))) << NussbaumTypeName(t) << " at " << s;
    }
    EXPECT_EQ(n.Integral(0.0), 0.0);
  }
}

// Definition 5.1: the running average (1/s)∫_0^s N reaches arbitrarily large
// positive and negative values. Checked on [0, S] for growing S: the extreme
// averages over a fine grid exceed ±M(S), with M growing without bound.
TEST(NussbaumGain, RunningAverageSatisfiesDefinition51) {
  for (NussbaumType t : {NussbaumType::kZeta2Sin, NussbaumType::kZeta2Cos, NussbaumType::kExpZeta2Cos}) {
    const NussbaumGain n = Make(t);
    // The polynomial kinds' averages swing like ±s (e.g. ζ² sin ζ at s = (2k+1)π:
    // (s² − 4)/s; at s = 2kπ: −s); the exponential kind's like ±e^{s²}/s.
    const double horizon = t == NussbaumType::kExpZeta2Cos ? 16.0 : 200.0;  // quarters ≥ one period
    double previous_max = 0.0, previous_min = 0.0;
    for (double end = horizon / 4; end <= horizon + 1e-9; end += horizon / 4) {
      double max_avg = -1e300, min_avg = 1e300;
      for (double s = 0.5; s <= end; s += 0.01) {
        const double avg = n.Integral(s) / s;
        max_avg = std::max(max_avg, avg);
        min_avg = std::min(min_avg, avg);
      }
      EXPECT_GT(max_avg, previous_max) << NussbaumTypeName(t) << " up to " << end;
      EXPECT_LT(min_avg, previous_min) << NussbaumTypeName(t) << " up to " << end;
      previous_max = max_avg;
      previous_min = min_avg;
    }
    const double target = t == NussbaumType::kExpZeta2Cos ? 1e12 : 150.0;
    EXPECT_GT(previous_max, target) << NussbaumTypeName(t);
    EXPECT_LT(previous_min, -target) << NussbaumTypeName(t);
  }
  // The closed form for ζ² sin ζ at the half periods.
  const NussbaumGain s = Make(NussbaumType::kZeta2Sin);
  EXPECT_NEAR(s.Integral(21 * kPi) / (21 * kPi), (std::pow(21 * kPi, 2) - 4) / (21 * kPi), 1e-9);
  EXPECT_NEAR(s.Integral(20 * kPi) / (20 * kPi), -20 * kPi, 1e-9);
}

TEST(NussbaumGain, SetupRejectsExponentialKindFromTheThesisStart) {
  NussbaumGain n;
  std::string why;
  EXPECT_EQ(n.Setup({.type = NussbaumType::kExpZeta2Cos, .zeta0 = 3.1 * kPi}, &why), Status::kInvalidInput);
  EXPECT_NE(why.find("exp_zeta2_cos"), std::string::npos) << why;
  EXPECT_NE(why.find("zeta0"), std::string::npos) << why;
  EXPECT_FALSE(n.is_set_up());
  // The polynomial kinds accept it, and the exponential one a small start.
  EXPECT_EQ(n.Setup({.type = NussbaumType::kZeta2Sin, .zeta0 = 3.1 * kPi}), Status::kSolved);
  EXPECT_EQ(n.Setup({.type = NussbaumType::kZeta2Cos, .zeta0 = 3.1 * kPi}), Status::kSolved);
  EXPECT_EQ(n.Setup({.type = NussbaumType::kExpZeta2Cos, .zeta0 = 3.7}), Status::kSolved);
  EXPECT_EQ(n.Setup({.type = NussbaumType::kExpZeta2Cos, .zeta0 = 3.75}), Status::kInvalidInput);  // e^{14.06} > 1e6
  EXPECT_EQ(n.Setup({.type = NussbaumType::kZeta2Sin, .zeta0 = std::nan("")}), Status::kInvalidInput);
}

TEST(NussbaumGain, NamesRoundTrip) {
  for (NussbaumType t : {NussbaumType::kZeta2Sin, NussbaumType::kZeta2Cos, NussbaumType::kExpZeta2Cos}) {
    NussbaumType parsed = NussbaumType::kZeta2Sin;
    ASSERT_TRUE(ParseNussbaumType(NussbaumTypeName(t), &parsed));
    EXPECT_EQ(parsed, t);
  }
  NussbaumType parsed = NussbaumType::kZeta2Cos;
  EXPECT_FALSE(ParseNussbaumType("zeta_sin", &parsed));
  EXPECT_EQ(parsed, NussbaumType::kZeta2Cos);
}

}  // namespace
}  // namespace concord::online
