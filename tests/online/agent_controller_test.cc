#include "concord/online/agent_controller.h"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace concord::online {
namespace {

// u = −Σ_j a_ij (x − x_j) − b (x − x_r): a first-order consensus law, enough
// to exercise the entry point's checks.
class ConsensusLaw final : public AgentController {
 public:
  void Setup(int n) {
    SetSizes(n, n, n, n);
    MarkSetUp(true);
  }

 private:
  Status DoStep(const AgentInputs& in, Eigen::Ref<Eigen::VectorXd> u) override {
    Eigen::Map<const Eigen::VectorXd> x(in.state, state_size());
    u.setZero();
    for (const NeighbourMessage& m : in.neighbours) u -= m.weight * (x - Eigen::Map<const Eigen::VectorXd>(m.data, 2));
    if (in.leader_weight > 0.0) u -= in.leader_weight * (x - Eigen::Map<const Eigen::VectorXd>(in.leader, 2));
    return Status::kSolved;
  }
  void DoWriteMessage(Eigen::Ref<Eigen::VectorXd> message) const override { message.setZero(); }
};

TEST(AgentController, ComputesTheLawAndRejectsBadInputWithASafeInput) {
  ConsensusLaw law;
  Eigen::VectorXd u(2);
  const double x[2] = {1.0, 2.0};
  const double xj[2] = {0.0, 0.0};
  const double xr[2] = {1.0, 0.0};
  std::vector<NeighbourMessage> nb = {{1, 0.5, xj}};
  AgentInputs in;
  in.state = x;
  in.neighbours = nb;
  // Not set up yet.
  EXPECT_EQ(law.Step(in, u), Status::kInvalidInput);
  law.Setup(2);
  EXPECT_EQ(law.Step(in, u), Status::kSolved);
  EXPECT_DOUBLE_EQ(u[0], -0.5);
  EXPECT_DOUBLE_EQ(u[1], -1.0);
  in.leader_weight = 2.0;
  in.leader = xr;
  EXPECT_EQ(law.Step(in, u), Status::kSolved);
  EXPECT_DOUBLE_EQ(u[0], -0.5);
  EXPECT_DOUBLE_EQ(u[1], -5.0);
  // NaN in a neighbour's message: safe (zero) input and a status.
  const double bad[2] = {std::numeric_limits<double>::quiet_NaN(), 0.0};
  nb[0].data = bad;
  EXPECT_EQ(law.Step(in, u), Status::kInvalidInput);
  EXPECT_EQ(u.norm(), 0.0);
  // Wrong output size.
  Eigen::VectorXd u3(3);
  nb[0].data = xj;
  EXPECT_EQ(law.Step(in, u3), Status::kInvalidInput);
}

}  // namespace
}  // namespace concord::online
