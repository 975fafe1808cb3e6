#include "concord/models/double_integrator.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "concord/models/rk4_integrator.h"
#include "support/checkers.h"

namespace concord::models {
namespace {

using concord::testing::MatricesNear;

TEST(PlanarDoubleIntegrator, MatricesOf61) {
  Eigen::Matrix4d A;
  A << 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0;
  EXPECT_TRUE(MatricesNear(PlanarDoubleIntegrator::A(), A, 0.0));
  Eigen::Matrix<double, 4, 2> B;
  B << 0, 0, 0, 0, 1, 0, 0, 1;
  EXPECT_TRUE(MatricesNear(PlanarDoubleIntegrator::B(), B, 0.0));
  const PlanarDoubleIntegrator agent;
  const Eigen::Vector4d x(1.0, 2.0, 0.3, -0.4);
  const Eigen::Vector2d u(0.5, -1.0);
  EXPECT_TRUE(MatricesNear(agent.Derivative(0.0, x, u), A * x + B * u, 0.0));
}

TEST(PlanarDoubleIntegrator, ConstantAccelerationGivesTheParabola) {
  const PlanarDoubleIntegrator agent;
  Eigen::VectorXd u = Eigen::Vector2d(0.5, -1.0);
  Eigen::VectorXd x = Eigen::Vector4d(0.52, 0.95, 0.1, 0.2);
  const Eigen::Vector4d x0 = x;
  Rk4Options options;
  options.step_s = 0.05;
  Rk4Integrator rk4(4, options);
  const double T = 2.0;
  ASSERT_EQ(rk4.Integrate(WithHeldInput(agent, &u), 0.0, T, x).status, Status::kSolved);
  // p = p0 + v0 T + ½ u T², v = v0 + u T: RK4 is exact for this quadratic.
  EXPECT_TRUE(MatricesNear(x.head<2>(), x0.head<2>() + x0.tail<2>() * T + 0.5 * u * T * T, 1e-13));
  EXPECT_TRUE(MatricesNear(x.tail<2>(), x0.tail<2>() + u * T, 1e-13));
}

TEST(PlanarDoubleIntegrator, LimitsOfSection64) {
  const PlanarDoubleIntegrator agent;  // β = 0.5 m/s, α = 1 m/s²
  EXPECT_TRUE(agent.WithinSpeedLimit(Eigen::Vector4d(9, 9, 0.5, -0.5)));
  EXPECT_FALSE(agent.WithinSpeedLimit(Eigen::Vector4d(0, 0, 0.51, 0)));
  EXPECT_TRUE(agent.WithinAccelerationLimit(Eigen::Vector2d(-1.0, 1.0)));
  EXPECT_FALSE(agent.WithinAccelerationLimit(Eigen::Vector2d(0, 1.01)));
  PlanarDoubleIntegratorParameters bad;
  bad.max_speed = 0.0;
  EXPECT_THROW(PlanarDoubleIntegrator{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace concord::models
