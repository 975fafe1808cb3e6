#include "concord/models/robotic_manipulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "concord/models/rk4_integrator.h"

namespace concord::models {
namespace {

TEST(RoboticManipulator, RightHandSideByHand) {
  const RoboticManipulator arm(ThesisManipulatorParameters(0));  // M = 1.1, m = 0.5, l = 0.85
  const Eigen::Vector2d x(0.3, -0.2);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.7);
  const double t = 0.4;
  const Eigen::VectorXd xdot = arm.Derivative(t, x, u);
  // (3.49): ẋ₂ = u/M − m/(2M)·l·g·sin x₁ + cos(t)·x₂
  const double expected = 0.7 / 1.1 - 0.5 / 2.2 * 0.85 * 9.8 * std::sin(0.3) + std::cos(0.4) * (-0.2);
  EXPECT_DOUBLE_EQ(xdot(0), -0.2);
  EXPECT_NEAR(xdot(1), expected, 1e-15);
}

TEST(RoboticManipulator, GravityHoldingTorqueIsAnEquilibrium) {
  for (int i = 0; i < 4; ++i) {
    const RoboticManipulatorParameters p = ThesisManipulatorParameters(i);
    const RoboticManipulator arm(p);
    const double q = 0.8;
    Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.5 * p.mass * p.length * p.gravity * std::sin(q));
    Eigen::VectorXd x = Eigen::Vector2d(q, 0.0);
    Rk4Options options;
    options.step_s = 0.01;
    Rk4Integrator rk4(2, options);
    const IntegrationResult r = rk4.Integrate(WithHeldInput(arm, &u), 0.0, 5.0, x);
    ASSERT_EQ(r.status, Status::kSolved);
    EXPECT_NEAR(x(0), q, 1e-12) << "agent " << i;
    EXPECT_NEAR(x(1), 0.0, 1e-12) << "agent " << i;
  }
}

TEST(RoboticManipulator, ThesisTableAndValidation) {
  EXPECT_DOUBLE_EQ(ThesisManipulatorParameters(1).inertia, 0.9);
  EXPECT_DOUBLE_EQ(ThesisManipulatorParameters(2).length, 0.90);
  EXPECT_DOUBLE_EQ(ThesisManipulatorParameters(3).mass, 0.6);
  EXPECT_THROW((void)ThesisManipulatorParameters(4), std::out_of_range);
  RoboticManipulatorParameters bad;
  bad.inertia = 0.0;
  EXPECT_EQ(bad.Validate(), Status::kInvalidInput);
  EXPECT_THROW(RoboticManipulator{bad}, std::invalid_argument);
  const RoboticManipulator arm;
  Eigen::VectorXd xdot(2);
  EXPECT_THROW(arm.Derivative(0.0, Eigen::Vector3d::Zero(), Eigen::VectorXd::Zero(1), xdot), std::invalid_argument);
}

}  // namespace
}  // namespace concord::models
