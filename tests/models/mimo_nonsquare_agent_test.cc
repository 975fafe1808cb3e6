#include "concord/models/mimo_nonsquare_agent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace concord::models {
namespace {

TEST(MimoNonsquareAgent, RightHandSideByHand) {
  const MimoNonsquareAgent agent;
  const Eigen::Vector4d x(0.5, -0.2, 0.3, 0.4);
  const Eigen::Vector3d u(1.0, -2.0, 0.5);
  const double t = 0.7;
  const Eigen::VectorXd xdot = agent.Derivative(t, x, u);
  const double a = 2.0 + 0.2 * std::sin(t);
  const double s = 0.4;
  EXPECT_DOUBLE_EQ(xdot(0), 0.3);
  EXPECT_DOUBLE_EQ(xdot(1), 0.4);
  EXPECT_NEAR(xdot(2), a * 1.0 + 1.0 * -2.0 + 0.2 * 0.25 + 0.2 * -0.2 + std::sin(0.3) + 1.2 * std::cos(t), 1e-14);
  EXPECT_NEAR(xdot(3), a * -2.0 + 1.0 * 0.5 + (std::exp(s) - 1.0) / (std::exp(s) + 1.0) + std::cos(0.5) + std::sin(t),
              1e-14);
}

TEST(MimoNonsquareAgent, DriftIsFiniteForLargeStates) {
  const MimoNonsquareAgent agent;
  // (e^s − 1)/(e^s + 1) evaluated naively overflows to NaN at s = 1000.
  const Eigen::Vector2d f = agent.Drift(Eigen::Vector4d(0.0, 0.0, 0.0, 1000.0));
  EXPECT_TRUE(f.allFinite());
  EXPECT_DOUBLE_EQ(f(1), 1.0 + 1.0);
  EXPECT_EQ(agent.ControlGain(0.0).cols(), 3);
  EXPECT_DOUBLE_EQ(agent.ControlGain(0.0)(1, 2), 1.0);
  MimoNonsquareAgentParameters bad;
  bad.disturbance_gain = std::nan("");
  EXPECT_THROW(MimoNonsquareAgent{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace concord::models
