#include "concord/models/linear_delay_agent.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <stdexcept>
#include <vector>

#include "concord/models/chemical_reactor.h"
#include "support/allocation_counter.h"
#include "support/checkers.h"

namespace concord::models {
namespace {

using concord::testing::MatricesNear;

TEST(RoundDelay, RulesAndClamping) {
  EXPECT_EQ(RoundDelay(0.84, DelayRounding::kFloor, 1), 0);
  EXPECT_EQ(RoundDelay(0.84, DelayRounding::kNearest, 1), 1);
  EXPECT_EQ(RoundDelay(0.34, DelayRounding::kNearest, 1), 0);
  EXPECT_EQ(RoundDelay(0.5, DelayRounding::kNearest, 1), 1);
  EXPECT_EQ(RoundDelay(0.01, DelayRounding::kCeil, 1), 1);
  EXPECT_EQ(RoundDelay(0.0, DelayRounding::kCeil, 1), 0);
  EXPECT_EQ(RoundDelay(7.2, DelayRounding::kFloor, 3), 3);
  EXPECT_THROW(RoundDelay(-0.1, DelayRounding::kFloor, 1), std::invalid_argument);
  EXPECT_THROW(RoundDelay(std::nan(""), DelayRounding::kFloor, 1), std::invalid_argument);
}

TEST(LinearDelayAgent, OneStepByHand) {
  LinearDelayAgent agent(PrintedReactorModel231(), 1);
  Eigen::MatrixXd history(2, 2);
  history << 0.2, 1.0,  // column 0 = x(−1), column 1 = x(0)
      -0.4, 0.5;
  agent.ResetHistory(history);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 2.0);
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(1, 0.5);
  ASSERT_EQ(agent.Step(u, w, 1), Status::kSolved);
  // x(1) = A x(0) + A_d x(−1) + B u + D w with the printed (2.31):
  //   row 1: −0.91·1 + 0.65·0.5 + 0 + 0.05·0.5 = −0.56
  //   row 2: −0.73·0.5 + 0.1·0.2 + 0.06·(−0.4) + 0.12·2 + 0.09·0.5 = −0.084
  EXPECT_NEAR(agent.state()(0), -0.56, 1e-15);
  EXPECT_NEAR(agent.state()(1), -0.084, 1e-15);
  EXPECT_EQ(agent.k(), 1);
  EXPECT_TRUE(MatricesNear(agent.Delayed(1), Eigen::Vector2d(1.0, 0.5), 0.0));
}

// Seeded random delays: the ring buffer against a simulation that keeps the
// whole history.
TEST(LinearDelayAgent, RingBufferMatchesFullHistorySimulation) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const int n = 3, m = 2, p = 1, tau = 4;
  LinearDelayModel model;
  model.A = 0.4 * Eigen::MatrixXd::NullaryExpr(n, n, [&] { return uni(rng); });
  model.A_d = 0.2 * Eigen::MatrixXd::NullaryExpr(n, n, [&] { return uni(rng); });
  model.B = Eigen::MatrixXd::NullaryExpr(n, m, [&] { return uni(rng); });
  model.D = Eigen::MatrixXd::NullaryExpr(n, p, [&] { return uni(rng); });
  LinearDelayAgent agent(model, tau);
  Eigen::MatrixXd phi = Eigen::MatrixXd::NullaryExpr(n, tau + 1, [&] { return uni(rng); });
  agent.ResetHistory(phi);

  std::vector<Eigen::VectorXd> full;  // full[j] = x(j − τ)
  for (int j = 0; j <= tau; ++j) full.push_back(phi.col(j));
  std::uniform_int_distribution<int> delay_dist(0, tau);
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd u = Eigen::VectorXd::NullaryExpr(m, [&] { return uni(rng); });
    const Eigen::VectorXd w = Eigen::VectorXd::NullaryExpr(p, [&] { return uni(rng); });
    const int d = delay_dist(rng);
    const Eigen::VectorXd& xk = full[k + tau];
    const Eigen::VectorXd& xd = full[k + tau - d];
    full.push_back(model.A * xk + model.A_d * xd + model.B * u + model.D * w);
    ASSERT_EQ(agent.Step(u, w, d), Status::kSolved);
    ASSERT_TRUE(MatricesNear(agent.state(), full.back(), 1e-13)) << "k = " << k;
    for (int dd = 0; dd <= tau; ++dd) {
      ASSERT_TRUE(MatricesNear(agent.Delayed(dd), full[full.size() - 1 - dd], 0.0)) << "k = " << k << ", d = " << dd;
    }
  }
}

TEST(LinearDelayAgent, StepAllocatesNothing) {
  LinearDelayAgent agent(PrintedReactorModel231(), 1);
  agent.Reset(Eigen::Vector2d(0.3, -0.2));
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.1);
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(1, 0.2);
  const long before = concord::testing::AllocationCount();
  Status s = Status::kSolved;
  for (int k = 0; k < 1000; ++k) {
    const Status sk = agent.Step(u, w, k % 2);
    if (sk != Status::kSolved) s = sk;
  }
  const long after = concord::testing::AllocationCount();
  EXPECT_EQ(s, Status::kSolved);
  EXPECT_EQ(after - before, 0);
}

TEST(LinearDelayAgent, RejectsBadInputWithSizesInTheMessage) {
  LinearDelayModel model = PrintedReactorModel231();
  model.A_d = Eigen::MatrixXd::Zero(2, 3);
  try {
    LinearDelayAgent agent(model, 1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expects A_d of size 2×2, got 2×3"), std::string::npos) << e.what();
  }
  model = PrintedReactorModel231();
  model.B(1, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(LinearDelayAgent(model, 1), std::invalid_argument);
  EXPECT_THROW(LinearDelayAgent(PrintedReactorModel231(), -1), std::invalid_argument);

  LinearDelayAgent agent(PrintedReactorModel231(), 1);
  agent.Reset(Eigen::Vector2d(1.0, 1.0));
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(1), w = Eigen::VectorXd::Zero(1);
  EXPECT_EQ(agent.Step(u, w, 2), Status::kInvalidInput);
  EXPECT_EQ(agent.Step(Eigen::VectorXd::Zero(2), w, 0), Status::kInvalidInput);
  EXPECT_EQ(agent.Step(Eigen::VectorXd::Constant(1, std::nan("")), w, 0), Status::kInvalidInput);
  EXPECT_EQ(agent.k(), 0);  // unchanged by rejected steps
  EXPECT_THROW(agent.Reset(Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(agent.ResetHistory(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  EXPECT_THROW((void)agent.Delayed(2), std::out_of_range);
}

}  // namespace
}  // namespace concord::models
