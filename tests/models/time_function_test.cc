#include "concord/models/time_function.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace concord::models {
namespace {

TEST(TimeFunction, ValuesAndDerivatives) {
  const TimeFunction s = TimeFunction::Sine(0.4, 1.0, 0.3);
  EXPECT_DOUBLE_EQ(s(2.0), 0.4 * std::sin(2.0) + 0.3);
  EXPECT_DOUBLE_EQ(s.Derivative(2.0), 0.4 * std::cos(2.0));
  const TimeFunction l = TimeFunction::Linear(0.5, 0.0);
  EXPECT_DOUBLE_EQ(l(7.0), 3.5);
  EXPECT_DOUBLE_EQ(l.Derivative(7.0), 0.5);
  const TimeFunction e = TimeFunction::Exponential(0.2, -0.01, 0.0);  // η(t) of Section 3.5
  EXPECT_DOUBLE_EQ(e(100.0), 0.2 * std::exp(-1.0));
  EXPECT_DOUBLE_EQ(e.Derivative(100.0), -0.002 * std::exp(-1.0));
  EXPECT_DOUBLE_EQ(TimeFunction::Constant(1.5)(123.0), 1.5);
}

TEST(TimeFunction, ExactRanges) {
  const double pi = std::numbers::pi;
  const TimeFunction s = TimeFunction::Sine(0.4, 1.0, 0.3);
  // Over a full period: [c − |a|, c + |a|].
  auto [lo, hi] = s.Range(5.0, 5.0 + 2 * pi);
  EXPECT_NEAR(lo, -0.1, 1e-15);
  EXPECT_NEAR(hi, 0.7, 1e-15);
  // [0, π/4]: increasing, end points only.
  std::tie(lo, hi) = s.Range(0.0, pi / 4);
  EXPECT_DOUBLE_EQ(lo, 0.3);
  EXPECT_DOUBLE_EQ(hi, 0.4 * std::sin(pi / 4) + 0.3);
  // [π/4, π]: the maximum at π/2 only.
  std::tie(lo, hi) = s.Range(pi / 4, pi);
  EXPECT_NEAR(hi, 0.7, 1e-15);
  EXPECT_NEAR(lo, 0.3, 1e-15);
  // Negative amplitude and frequency: −0.4 sin(−2t) = 0.4 sin 2t.
  std::tie(lo, hi) = TimeFunction::Sine(-0.4, -2.0, 0.0).Range(0.0, pi / 2);
  EXPECT_NEAR(lo, 0.0, 1e-15);
  EXPECT_NEAR(hi, 0.4, 1e-15);
  std::tie(lo, hi) = TimeFunction::Linear(-1.0, 2.0).Range(1.0, 3.0);
  EXPECT_DOUBLE_EQ(lo, -1.0);
  EXPECT_DOUBLE_EQ(hi, 1.0);
  EXPECT_THROW(s.Range(2.0, 1.0), std::invalid_argument);
}

TEST(TimeFunction, ConstancyAndValidation) {
  double v = 0.0;
  EXPECT_TRUE(TimeFunction::Linear(0.0, 2.0).IsConstant(&v));
  EXPECT_DOUBLE_EQ(v, 2.0);
  EXPECT_TRUE(TimeFunction::Sine(0.5, 0.0, 1.0, std::numbers::pi / 2).IsConstant(&v));
  EXPECT_DOUBLE_EQ(v, 1.5);
  EXPECT_FALSE(TimeFunction::Sine(0.5, 1.0, 1.0).IsConstant());
  EXPECT_EQ(TimeFunction::Linear(std::nan(""), 0.0).Validate(), Status::kInvalidInput);
  EXPECT_EQ(TimeFunction::Sine(0.4, 1.0, 0.3).ToString(), "0.4 sin(1 t + 0) + 0.3");
}

}  // namespace
}  // namespace concord::models
