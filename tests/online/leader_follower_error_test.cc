#include "concord/online/leader_follower_error.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <vector>

namespace concord::online {
namespace {

// A directed graph with a leader: leader → 0, 0 → 1, 0 → 2, 1 → 3, 2 → 3,
// 3 → 1 (weights 1, 0.5, 2, 1, 1.5), leader → 2 with b = 0.7.
models::Graph TestGraph() {
  models::Graph g =
      models::Graph::FromEdges(4, {{0, 1, 1.0}, {0, 2, 0.5}, {1, 3, 2.0}, {2, 3, 1.0}, {3, 1, 1.5}}, /*directed=*/true);
  g.SetPinning(Eigen::Vector4d(1.0, 0.0, 0.7, 0.0));
  return g;
}

TEST(LeaderFollowerError, LocalNetworkAndMatrixFormsAgree) {
  const models::Graph g = TestGraph();
  ASSERT_TRUE(g.HasSpanningTreeFromLeader());
  const Eigen::Vector4d chi(0.3, -1.2, 0.8, 2.0);
  const Eigen::Vector4d gamma(0.1, 0.1, 0.15, 0.1);  // agent 2 has other bounds
  // (L + B) χ − B γ.
  const Eigen::Vector4d expected = g.PinnedLaplacian() * chi - g.PinningMatrix() * gamma;
  // By hand for agent 3: 2(2 − (−1.2)) + 1(2 − 0.8) = 7.6; for agent 0: 1·(0.3 − 0.1) = 0.2.
  EXPECT_NEAR(expected[3], 7.6, 1e-15);
  EXPECT_NEAR(expected[0], 0.2, 1e-15);
  Eigen::MatrixXd z(1, 4);
  NetworkLeaderFollowerErrors(g, chi.transpose(), gamma.transpose(), z);
  for (int i = 0; i < 4; ++i) {
    std::vector<WeightedValue> nb;
    std::vector<NeighbourMessage> msgs;
    for (int j = 0; j < 4; ++j) {
      if (g.adjacency()(i, j) > 0) {
        nb.push_back({g.adjacency()(i, j), chi[j]});
        msgs.push_back({j, g.adjacency()(i, j), &chi[j]});
      }
    }
    const double b = g.pinning()[i];
    EXPECT_NEAR(LeaderFollowerError(chi[i], nb, b, gamma[i]), expected[i], 1e-14) << i;
    EXPECT_NEAR(z(0, i), expected[i], 1e-14) << i;
    Eigen::VectorXd zi(1);
    LeaderFollowerError(chi.segment(i, 1), msgs, 0, b, gamma.segment(i, 1), zi);
    EXPECT_NEAR(zi[0], expected[i], 1e-14) << i;
  }
}

TEST(LeaderFollowerError, VanishesExactlyAtConsensusWithTheLeader) {
  const models::Graph g = TestGraph();
  Eigen::MatrixXd chi(2, 4), gamma(2, 4), z(2, 4);
  gamma.colwise() = Eigen::Vector2d(0.4, -0.9);
  chi = gamma;
  NetworkLeaderFollowerErrors(g, chi, gamma, z);
  EXPECT_EQ(z.norm(), 0.0);
  // L + B is nonsingular (spanning tree from the leader), so a single agent
  // off consensus gives a non-zero error, and z determines χ: χ = (L+B)⁻¹(z + Bγ).
  chi(1, 3) += 0.25;
  NetworkLeaderFollowerErrors(g, chi, gamma, z);
  EXPECT_GT(z.norm(), 0.2);
  const Eigen::MatrixXd lb = g.PinnedLaplacian();
  const Eigen::RowVector4d rebuilt =
      lb.partialPivLu().solve((z.row(1) + gamma.row(1) * g.PinningMatrix()).transpose()).transpose();
  EXPECT_NEAR((rebuilt - chi.row(1)).norm(), 0.0, 1e-14);
}

}  // namespace
}  // namespace concord::online
