#include "concord/models/rk4_integrator.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "support/allocation_counter.h"

namespace concord::models {
namespace {

// A damped rotation coupled to a decaying mode: ẋ = A x, exact e^{At} x0.
Eigen::MatrixXd TestMatrix() {
  Eigen::MatrixXd A(3, 3);
  A << -0.5, 2.0, 0.1,  //
      -2.0, -0.5, 0.0,  //
      0.3, 0.0, -1.0;
  return A;
}

OdeRhs LinearRhs(const Eigen::MatrixXd& A) {
  return [A](double, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) {
    xdot.noalias() = A * x;
  };
}

// Least-squares slope of log(err) against log(h).
double FitSlope(const std::vector<double>& h, const std::vector<double>& err) {
  const int n = static_cast<int>(h.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < n; ++i) {
    const double x = std::log(h[i]), y = std::log(err[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

TEST(Rk4Integrator, ObservedOrderIsFourOnLinearSystem) {
  const Eigen::MatrixXd A = TestMatrix();
  const Eigen::Vector3d x0(1.0, -0.5, 2.0);
  const double T = 2.0;
  const Eigen::VectorXd exact = (A * T).exp() * x0;  // reference: Eigen's matrix exponential

  std::vector<double> hs, errs;
  for (double h : {0.2, 0.1, 0.05, 0.025, 0.0125}) {
    Rk4Options options;
    options.step_s = h;
    Rk4Integrator rk4(3, options);
    Eigen::VectorXd x = x0;
    const IntegrationResult r = rk4.Integrate(LinearRhs(A), 0.0, T, x);
    ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
    EXPECT_EQ(r.steps, std::lround(T / h));
    EXPECT_EQ(r.rhs_evaluations, 4 * r.steps);
    hs.push_back(h);
    errs.push_back((x - exact).norm());
  }
  const double slope = FitSlope(hs, errs);
  std::printf("RK4 observed order %.4f, errors %.3e (h=0.2) … %.3e (h=0.0125)\n", slope, errs[0], errs.back());
  EXPECT_GE(slope, 3.8) << "errors " << errs[0] << " … " << errs.back();
  EXPECT_LE(slope, 4.2) << "errors " << errs[0] << " … " << errs.back();
  EXPECT_LT(errs.back(), 1e-7);
}

TEST(Rk4Integrator, StepMatchesIntegrateAndLastStepLandsOnEnd) {
  const Eigen::MatrixXd A = TestMatrix();
  Rk4Options options;
  options.step_s = 0.3;  // 1.0 / 0.3 is not an integer: 4 equal steps of 0.25
  Rk4Integrator rk4(3, options);
  Eigen::VectorXd x = Eigen::Vector3d(1.0, 0.0, 0.0);
  Eigen::VectorXd y = x;
  const IntegrationResult r = rk4.Integrate(LinearRhs(A), 0.0, 1.0, x);
  ASSERT_EQ(r.status, Status::kSolved);
  EXPECT_EQ(r.steps, 4);
  for (int k = 0; k < 4; ++k) ASSERT_EQ(rk4.Step(LinearRhs(A), 0.25 * k, y, 0.25), Status::kSolved);
  EXPECT_LE((x - y).lpNorm<Eigen::Infinity>(), 1e-15);
}

// The plant step of a sampled controller: no allocation after the first
// call (Odeint sizes its stage vectors once).
TEST(Rk4Integrator, StepAllocatesNothingAfterTheFirstCall) {
  const Eigen::MatrixXd A = TestMatrix();
  const OdeRhs f = LinearRhs(A);
  Rk4Integrator rk4(3);
  Eigen::VectorXd x = Eigen::Vector3d(1.0, 0.0, 0.0);
  ASSERT_EQ(rk4.Step(f, 0.0, x, 0.01), Status::kSolved);
  const long before = concord::testing::AllocationCount();
  Status s = Status::kSolved;
  for (int k = 1; k < 1000; ++k) {
    if (rk4.Step(f, 0.01 * k, x, 0.01) != Status::kSolved) s = Status::kNumericalFailure;
  }
  EXPECT_EQ(concord::testing::AllocationCount() - before, 0);
  EXPECT_EQ(s, Status::kSolved);
  EXPECT_LE((x - (A * 10.0).exp() * Eigen::Vector3d(1.0, 0.0, 0.0)).norm(), 1e-9);
}

TEST(Rk4Integrator, NonFiniteStateEndsWithStatusAndTime) {
  // f becomes NaN for t ≥ 0.5.
  const OdeRhs f = [](double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) {
    xdot = -x;
    if (t >= 0.5) xdot(0) = std::numeric_limits<double>::quiet_NaN();
  };
  Rk4Options options;
  options.step_s = 0.1;
  Rk4Integrator rk4(2, options);
  Eigen::VectorXd x = Eigen::Vector2d(1.0, 1.0);
  const IntegrationResult r = rk4.Integrate(f, 0.0, 2.0, x);
  EXPECT_EQ(r.status, Status::kNumericalFailure);
  EXPECT_EQ(r.stop, IntegrationStop::kNonFiniteState);
  // The step [0.4, 0.5] evaluates f at 0.5 in its last stage.
  EXPECT_NEAR(r.t_reached, 0.4, 1e-12);
  EXPECT_TRUE(x.allFinite());
  EXPECT_NEAR(x(1), std::exp(-0.4), 1e-6);
}

TEST(Rk4Integrator, StepBudgetAndBadInput) {
  Rk4Options options;
  options.step_s = 0.1;
  options.max_steps = 5;
  Rk4Integrator rk4(1, options);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(1);
  const OdeRhs f = [](double, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) {
    xdot = x;
  };
  const IntegrationResult r = rk4.Integrate(f, 0.0, 1.0, x);
  EXPECT_EQ(r.status, Status::kIterationLimit);
  EXPECT_EQ(r.stop, IntegrationStop::kMaxSteps);

  Eigen::VectorXd wrong = Eigen::VectorXd::Ones(2);
  EXPECT_THROW(rk4.Integrate(f, 0.0, 1.0, wrong), std::invalid_argument);
  EXPECT_THROW(rk4.Integrate(f, 1.0, 0.0, x), std::invalid_argument);
  EXPECT_EQ(rk4.Step(f, 0.0, wrong, 0.1), Status::kInvalidInput);
  Rk4Options bad;
  bad.step_s = -1.0;
  EXPECT_EQ(bad.Validate(), Status::kInvalidInput);
  EXPECT_THROW(Rk4Integrator(1, bad), std::invalid_argument);
  EXPECT_THROW(Rk4Integrator(0), std::invalid_argument);
}

}  // namespace
}  // namespace concord::models
