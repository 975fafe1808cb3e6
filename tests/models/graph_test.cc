#include "concord/models/graph.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <stdexcept>

#include "support/checkers.h"

namespace concord::models {
namespace {

using concord::testing::IsLaplacian;
using concord::testing::MatricesNear;

TEST(Graph, RingOfFigure21HasThePrintedLaplacianAndSpectrum) {
  const Graph ring = MakeRing(6);
  Eigen::MatrixXd printed(6, 6);  // the Laplacian printed under Fig. 2.1
  printed << 2, -1, 0, 0, 0, -1,  //
      -1, 2, -1, 0, 0, 0,         //
      0, -1, 2, -1, 0, 0,         //
      0, 0, -1, 2, -1, 0,         //
      0, 0, 0, -1, 2, -1,         //
      -1, 0, 0, 0, -1, 2;
  EXPECT_TRUE(MatricesNear(ring.Laplacian(), printed, 0.0));
  // Analysis: a ring of 6 has eigenvalues 2 − 2cos(2πk/6) = {0, 1, 1, 3, 3, 4}.
  const Eigen::VectorXcd ev = ring.LaplacianEigenvalues();
  const double expected[] = {0, 1, 1, 3, 3, 4};
  ASSERT_EQ(ev.size(), 6);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(ev[k].real(), expected[k], 1e-12) << k;
    EXPECT_EQ(ev[k].imag(), 0.0) << k;
  }
  EXPECT_TRUE(IsLaplacian(ring.Laplacian(), 1e-14));
  EXPECT_TRUE(ring.IsConnected());
  EXPECT_TRUE(ring.IsStronglyConnected());
}

TEST(Graph, LaplacianAnnihilatesOnesForEveryFamily) {
  Eigen::MatrixXd positions;
  const Graph graphs[] = {MakeRing(7, true), MakeComplete(5, true), MakeComplete(5), MakePath(4, true),
                          MakeStar(6, 2, true), MakeRandomGeometric(30, 0.3, 42, &positions)};
  for (const Graph& g : graphs) {
    EXPECT_TRUE(IsLaplacian(g.Laplacian(), 1e-12));
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(g.num_agents());
    EXPECT_LE((g.Laplacian() * ones).cwiseAbs().maxCoeff(), 1e-12);
  }
  EXPECT_EQ(positions.rows(), 30);
}

TEST(Graph, CompleteGraphSpectrumIsZeroThenN) {
  // Analysis: K_N has Laplacian eigenvalues 0 and N (multiplicity N−1).
  const Eigen::VectorXcd ev = MakeComplete(5).LaplacianEigenvalues();
  EXPECT_NEAR(ev[0].real(), 0.0, 1e-12);
  for (int k = 1; k < 5; ++k) EXPECT_NEAR(ev[k].real(), 5.0, 1e-12);
}

TEST(Graph, DirectedRingHasComplexSpectrum) {
  // Analysis: the directed N-ring has L = I − P (P cyclic shift), eigenvalues
  // 1 − e^{2πik/N}; for N = 4: 0, 1 ± i, 2.
  const Eigen::VectorXcd ev = MakeRing(4, true).LaplacianEigenvalues();
  EXPECT_NEAR(std::abs(ev[0]), 0.0, 1e-12);
  EXPECT_NEAR(ev[1].real(), 1.0, 1e-12);
  EXPECT_NEAR(ev[1].imag(), -1.0, 1e-12);
  EXPECT_NEAR(ev[2].real(), 1.0, 1e-12);
  EXPECT_NEAR(ev[2].imag(), 1.0, 1e-12);
  EXPECT_NEAR(ev[3].real(), 2.0, 1e-12);
}

TEST(Graph, SpanningTreeDetection) {
  EXPECT_TRUE(MakePath(5, true).HasSpanningTree());           // rooted at 0
  EXPECT_FALSE(MakePath(5, true).IsStronglyConnected());
  EXPECT_TRUE(MakeStar(5, 0, true).HasSpanningTree());
  // Two roots that cannot reach each other: 0 → 1 ← 2.
  const Graph two_roots = Graph::FromEdges(3, {{0, 1, 1.0}, {2, 1, 1.0}}, true);
  EXPECT_FALSE(two_roots.HasSpanningTree());
  EXPECT_TRUE(two_roots.IsConnected());  // weakly connected all the same
  // Disconnected undirected graph.
  const Graph split = Graph::FromEdges(4, {{0, 1, 1.0}, {2, 3, 1.0}}, false);
  EXPECT_FALSE(split.IsConnected());
  EXPECT_FALSE(split.HasSpanningTree());
  // λ₂ > 0 ⇔ connected (undirected).
  EXPECT_NEAR(split.LaplacianEigenvalues()[1].real(), 0.0, 1e-12);
  EXPECT_GT(MakePath(4).LaplacianEigenvalues()[1].real(), 1e-3);
}

TEST(Graph, LeaderSpanningTreeAndPinnedSpectrum) {
  Graph path = MakePath(4, true);  // 0 → 1 → 2 → 3
  EXPECT_FALSE(path.HasSpanningTreeFromLeader());  // no leader yet
  Eigen::VectorXd b = Eigen::VectorXd::Zero(4);
  b[0] = 1.0;
  path.SetPinning(b);
  EXPECT_TRUE(path.HasSpanningTreeFromLeader());
  // L + B is lower triangular with diagonal (1, 1, 1, 1): all eigenvalues 1.
  const Eigen::VectorXcd ev = path.PinnedLaplacianEigenvalues();
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(std::abs(ev[k] - 1.0), 0.0, 1e-6);
  // Pinning only the last agent does not reach the others.
  b.setZero();
  b[3] = 1.0;
  path.SetPinning(b);
  EXPECT_FALSE(path.HasSpanningTreeFromLeader());
}

TEST(Graph, RejectsBadInput) {
  EXPECT_THROW(Graph::FromEdges(3, {{0, 3, 1.0}}, false), std::invalid_argument);
  EXPECT_THROW(Graph::FromEdges(3, {{1, 1, 1.0}}, false), std::invalid_argument);
  EXPECT_THROW(Graph::FromEdges(3, {{0, 1, -1.0}}, false), std::invalid_argument);
  EXPECT_THROW(Graph::FromEdges(3, {{0, 1, 1.0}, {0, 1, 2.0}}, true), std::invalid_argument);
  Eigen::MatrixXd asym = Eigen::MatrixXd::Zero(2, 2);
  asym(0, 1) = 1.0;
  EXPECT_THROW(Graph::FromAdjacency(asym, false), std::invalid_argument);
  EXPECT_NO_THROW(Graph::FromAdjacency(asym, true));
  Graph g = MakeRing(3);
  EXPECT_THROW(g.SetPinning(Eigen::VectorXd::Ones(2)), std::invalid_argument);
  EXPECT_THROW(g.SetPinning(-Eigen::VectorXd::Ones(3)), std::invalid_argument);
}

}  // namespace
}  // namespace concord::models
