// The trade-off module's pure parts: the knee rule on hand-made curves (an
// analysis of the rule: the point farthest above the chord of the normalised
// curve) and the options' validation. The searches themselves run on the
// Section 2.4 data in tests/problems/chapter2_tradeoff_test.cc.

#include "concord/design/theorem_2_1_tradeoff.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using namespace concord::design;

std::vector<TradeoffPoint> Curve(const std::vector<double>& eps, const std::vector<double>& gamma) {
  std::vector<TradeoffPoint> out;
  for (size_t i = 0; i < eps.size(); ++i) {
    TradeoffPoint p;
    p.epsilon = eps[i];
    p.gamma = gamma[i];
    p.certificate.status = concord::Status::kSolved;
    p.certificate.certificate.passed = true;
    out.push_back(p);
  }
  return out;
}

TEST(Theorem21Tradeoff, KneeIsFarthestAboveTheChord) {
  // ε̂ = ε/1, γ̂ = (γ − 1)/9: scores 0.25, 0.489, 0.694, 0 → the third point.
  EXPECT_EQ(KneeIndex(Curve({0.25, 0.5, 0.75, 1.0}, {1.0, 1.1, 1.5, 10.0})), 2);
  // ε̂ = (0.5, 1), γ̂ = (0, 1): scores 0.5 and 0 → the first point.
  EXPECT_EQ(KneeIndex(Curve({0.5, 1.0}, {1.0, 2.0})), 0);
  // γ flat: the largest ε (no performance is lost).
  EXPECT_EQ(KneeIndex(Curve({0.1, 0.2, 0.3}, {2.0, 2.0, 2.0})), 2);
  // Uncertified points are not candidates.
  std::vector<TradeoffPoint> c = Curve({0.25, 0.5, 0.75, 1.0}, {1.0, 1.1, 1.5, 10.0});
  c[2].certificate.status = concord::Status::kPrimalInfeasible;
  EXPECT_EQ(KneeIndex(c), 1);
  EXPECT_EQ(KneeIndex({}), -1);
}

TEST(Theorem21Tradeoff, OptionsNameTheBrokenField) {
  std::string why;
  EXPECT_EQ(MaxEpsilonOptions{}.Validate(&why), concord::Status::kSolved) << why;
  MaxEpsilonOptions m;
  m.upper = 1.0;
  EXPECT_EQ(m.Validate(&why), concord::Status::kInvalidInput);
  EXPECT_NE(why.find("MaxEpsilonOptions.upper"), std::string::npos) << why;
  TradeoffOptions t;
  EXPECT_EQ(t.Validate(&why), concord::Status::kSolved) << why;
  t.tau_grid = {0.5, 0.25};
  EXPECT_EQ(t.Validate(&why), concord::Status::kInvalidInput);
  EXPECT_NE(why.find("tau_grid[1]"), std::string::npos) << why;
  t.tau_grid = {};
  EXPECT_EQ(t.Validate(&why), concord::Status::kInvalidInput);
}

}  // namespace
