// models::StrictFeedbackPlant, the single-input agent (3.1): the right-hand
// side against hand-computed values, and every refusal of the constructor.

#include "concord/models/strict_feedback_plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace concord::models {
namespace {

// The third-order example of problems/data/ch3_third_order.yaml:
// φ_1 = (sin x_1, 0), φ_2 = 0, φ_3 = (0, sin x_2).
void ThirdOrderPhi(int q, const double* x, double* phi) {
  phi[0] = q == 1 ? std::sin(x[0]) : 0.0;
  phi[1] = q == 3 ? std::sin(x[1]) : 0.0;
}

TEST(StrictFeedbackPlant, ThirdOrderRightHandSideByHand) {
  const StrictFeedbackPlant plant(
      3, ThirdOrderPhi, Eigen::Vector2d(0.4, -0.6), 1.2,
      [](double t, const Eigen::Ref<const Eigen::VectorXd>& x) { return 0.1 * std::sin(t) + 0.01 * x[2]; });
  EXPECT_EQ(plant.state_size(), 3);
  EXPECT_EQ(plant.input_size(), 1);
  EXPECT_EQ(plant.order(), 3);
  EXPECT_EQ(plant.parameter_count(), 2);
  const Eigen::Vector3d x(0.3, -0.5, 0.7);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, -2.0);
  const double t = 0.8;
  const Eigen::VectorXd xdot = plant.Derivative(t, x, u);
  EXPECT_DOUBLE_EQ(xdot[0], -0.5 + 0.4 * std::sin(0.3));  // x_2 + φ_1ᵀθ
  EXPECT_DOUBLE_EQ(xdot[1], 0.7);                         // x_3 + 0
  // b u + φ_3ᵀθ + d(t, x)
  EXPECT_NEAR(xdot[2], 1.2 * -2.0 - 0.6 * std::sin(-0.5) + 0.1 * std::sin(0.8) + 0.01 * 0.7, 1e-15);
}

TEST(StrictFeedbackPlant, FirstOrderWithoutDisturbanceOrParameters) {
  const StrictFeedbackPlant plant(
      1, [](int, const double*, double*) {}, Eigen::VectorXd(), -0.5);
  const Eigen::VectorXd xdot = plant.Derivative(0.0, Eigen::VectorXd::Constant(1, 3.0), Eigen::VectorXd::Ones(1));
  EXPECT_DOUBLE_EQ(xdot[0], -0.5);  // ẋ_1 = b u only
}

TEST(StrictFeedbackPlant, CallsTheRegressorOncePerRowInOrder) {
  std::vector<int> rows;
  const StrictFeedbackPlant plant(
      4, [&rows](int q, const double*, double* phi) { rows.push_back(q), phi[0] = 0.0; }, Eigen::VectorXd::Ones(1),
      1.0);
  (void)plant.Derivative(0.0, Eigen::Vector4d::Zero(), Eigen::VectorXd::Zero(1));
  EXPECT_EQ(rows, (std::vector<int>{1, 2, 3, 4}));
}

TEST(StrictFeedbackPlant, RefusesBadData) {
  const Eigen::Vector2d theta(0.4, -0.6);
  EXPECT_THROW(StrictFeedbackPlant(0, ThirdOrderPhi, theta, 1.0), std::invalid_argument);
  EXPECT_THROW(StrictFeedbackPlant(3, StrictFeedbackPlant::Regressor(), theta, 1.0), std::invalid_argument);
  EXPECT_THROW(StrictFeedbackPlant(3, ThirdOrderPhi, theta, 0.0), std::invalid_argument);
  EXPECT_THROW(StrictFeedbackPlant(3, ThirdOrderPhi, theta, std::nan("")), std::invalid_argument);
  EXPECT_THROW(StrictFeedbackPlant(3, ThirdOrderPhi, Eigen::Vector2d(0.4, INFINITY), 1.0), std::invalid_argument);
  EXPECT_THROW(
      StrictFeedbackPlant(3, ThirdOrderPhi, Eigen::VectorXd::Zero(StrictFeedbackPlant::kMaxParameters + 1), 1.0),
      std::invalid_argument);
  EXPECT_NO_THROW(
      StrictFeedbackPlant(3, ThirdOrderPhi, Eigen::VectorXd::Zero(StrictFeedbackPlant::kMaxParameters), 1.0));
}

TEST(StrictFeedbackPlant, DerivativeChecksSizes) {
  const StrictFeedbackPlant plant(3, ThirdOrderPhi, Eigen::Vector2d(0.4, -0.6), 1.0);
  EXPECT_THROW((void)plant.Derivative(0.0, Eigen::Vector2d::Zero(), Eigen::VectorXd::Zero(1)), std::invalid_argument);
  EXPECT_THROW((void)plant.Derivative(0.0, Eigen::Vector3d::Zero(), Eigen::VectorXd::Zero(2)), std::invalid_argument);
}

}  // namespace
}  // namespace concord::models
