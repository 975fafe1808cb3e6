#include "concord/models/mimo_square_agent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace concord::models {
namespace {

TEST(MimoSquareAgent, RightHandSideByHand) {
  const MimoSquareAgent agent;
  Eigen::Vector4d x(0.5, -0.2, 0.3, 0.4);  // [x11, x12, x21, x22]
  const Eigen::Vector2d u(1.0, -2.0);
  const double t = 1.5;
  const Eigen::VectorXd xdot = agent.Derivative(t, x, u);
  EXPECT_DOUBLE_EQ(xdot(0), 0.3);
  EXPECT_DOUBLE_EQ(xdot(1), 0.4);
  // g = diag(1 + 0.25, 1 + 0.04); f = [0.5·0.3 + 0.09, 0.3·0.4]; d = [0.2 cos 0.6, 0.1 sin 0.45]
  EXPECT_NEAR(xdot(2), 1.25 * 1.0 + 0.15 + 0.09 + 0.2 * std::cos(0.6), 1e-15);
  EXPECT_NEAR(xdot(3), 1.04 * -2.0 + 0.12 + 0.1 * std::sin(0.45), 1e-15);
}

TEST(MimoSquareAgent, FlippedGainSignReversesOnlyTheInputTerm) {
  MimoSquareAgentParameters flipped;
  flipped.gain_sign = -1.0;
  const MimoSquareAgent a, b(flipped);
  const Eigen::Vector4d x(0.1, 0.2, 0.3, 0.4);
  const Eigen::Vector2d u(0.7, -0.3);
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  const Eigen::VectorXd drift = a.Derivative(0.3, x, zero);
  EXPECT_LE((a.Derivative(0.3, x, u) - drift + (b.Derivative(0.3, x, u) - drift)).norm(), 1e-15);
  MimoSquareAgentParameters bad;
  bad.gain_sign = 0.5;
  EXPECT_THROW(MimoSquareAgent{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace concord::models
