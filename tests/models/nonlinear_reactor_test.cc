#include "concord/models/nonlinear_reactor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace concord::models {
namespace {

TEST(NonlinearReactor, RightHandSideByHand) {
  const NonlinearReactor reactor;  // Section 4.4 values
  const Eigen::Vector2d x(0.4, -0.3);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 1.5);
  const Eigen::VectorXd xdot = reactor.Derivative(2.0, x, u);
  // (4.44) with T = 5, C1 = 0.3, C2 = 0.2, v = R2 = g = 0.5, f1 = 0.6 sin x1, f2 = x1 + 0.1 x2
  const double e1 = -0.4 / 5.0 - 0.3 * 0.4 + (1.0 - 0.5) / 0.5 * (-0.3) + 0.6 * std::sin(0.4);
  const double e2 = 0.3 / 5.0 + 0.2 * 0.3 + 0.5 / 0.5 * 1.5 + 0.4 + 0.1 * (-0.3);
  EXPECT_NEAR(xdot(0), e1, 1e-15);
  EXPECT_NEAR(xdot(1), e2, 1e-15);
}

TEST(NonlinearReactor, Validation) {
  NonlinearReactorParameters p;
  EXPECT_EQ(p.Validate(), Status::kSolved);
  p.volume2 = -1.0;
  EXPECT_EQ(p.Validate(), Status::kInvalidInput);
  EXPECT_THROW(NonlinearReactor{p}, std::invalid_argument);
}

}  // namespace
}  // namespace concord::models
