// LQR gains and the Chapter 6 consensus design (6.3)–(6.8), Lemma 6.1.

#include "concord/design/lqr_consensus.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/KroneckerProduct>

#include "concord/design/lqr.h"
#include "concord/models/graph.h"
#include "support/checkers.h"

namespace concord::design {
namespace {

using Mat = Eigen::MatrixXd;
using Cmat = Eigen::MatrixXcd;

// Planar double integrator of Chapter 6: x = [p; v], ṗ = v, v̇ = u.
void DoubleIntegrator(Mat* A, Mat* B) {
  *A = Mat::Zero(4, 4);
  A->topRightCorner(2, 2).setIdentity();
  *B = Mat::Zero(4, 2);
  B->bottomRows(2).setIdentity();
}

TEST(Lqr, Chapter6GainAndDiscreteGain) {
  Mat A, B;
  DoubleIntegrator(&A, &B);
  const Mat Q = Eigen::Vector4d(0.05, 0.05, 1.0, 1.0).asDiagonal();
  const LqrResult lqr = LinearQuadraticRegulator(A, B, Q, Mat::Identity(2, 2));
  ASSERT_EQ(lqr.status, Status::kSolved) << lqr.Summary();
  Mat K(2, 4);  // (6.27); analysis: k₁ = √0.05, k₂ = √(1 + 2√0.05)
  K << 0.2236068, 0, 1.2030019, 0, 0, 0.2236068, 0, 1.2030019;
  EXPECT_TRUE(concord::testing::MatricesNear(lqr.K, K, 1e-6));
  // K = R⁻¹BᵀP (6.7).
  EXPECT_TRUE(concord::testing::MatricesNear(lqr.K, B.transpose() * lqr.P, 1e-14));

  // Discrete: scalar x⁺ = x + u, q = r = 1 gives p² − p − 1 = 0, p = φ
  // (golden ratio), k = p / (1 + p) = 1/φ.
  const LqrResult d =
      DiscreteLinearQuadraticRegulator(Mat::Ones(1, 1), Mat::Ones(1, 1), Mat::Ones(1, 1), Mat::Ones(1, 1));
  ASSERT_EQ(d.status, Status::kSolved) << d.Summary();
  const double phi = 0.5 * (1.0 + std::sqrt(5.0));
  EXPECT_NEAR(d.P(0, 0), phi, 1e-14);
  EXPECT_NEAR(d.K(0, 0), 1.0 / phi, 1e-14);
}

// A directed graph with a leader whose L + B has complex eigenvalues: the
// directed ring 0 → 1 → 2 → 3 → 0 with agent 0 pinned.
models::Graph DirectedRingWithLeader() {
  models::Graph g = models::MakeRing(4, /*directed=*/true);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(4);
  b(0) = 1.0;
  g.SetPinning(b);
  return g;
}

TEST(LqrConsensus, CouplingGainAndLemma61OnDirectedGraph) {
  Mat A, B;
  DoubleIntegrator(&A, &B);
  const Mat Q = Eigen::Vector4d(0.05, 0.05, 1.0, 1.0).asDiagonal();
  const Mat R = Mat::Identity(2, 2);
  const models::Graph g = DirectedRingWithLeader();
  const LqrConsensusResult r = DesignLqrConsensus(A, B, Q, R, g);
  ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
  ASSERT_GT(r.eigenvalues.imag().cwiseAbs().maxCoeff(), 0.1) << "the test graph must have complex eigenvalues";
  // c = 1 / (2 min Re λ_i(L + B)), eigenvalues computed here independently.
  const Eigen::VectorXcd lambda = g.PinnedLaplacian().eigenvalues();
  const double min_re = lambda.real().minCoeff();
  EXPECT_NEAR(r.c, 1.0 / (2.0 * min_re), 1e-12);
  EXPECT_GE(r.c * min_re, 0.5 - 1e-12);
  // Lemma 6.1 re-checked on the whole network: eig(A_c) with
  // A_c = I ⊗ A − c(L + B) ⊗ BK (6.6) is the union of eig(A − cλ_iBK).
  const Mat Ac =
      Eigen::kroneckerProduct(Mat::Identity(4, 4), A) - r.c * Eigen::kroneckerProduct(g.PinnedLaplacian(), B * r.K);
  const double net_abscissa = Ac.eigenvalues().real().maxCoeff();
  EXPECT_TRUE(r.lemma_6_1_hurwitz);
  EXPECT_LT(r.lemma_6_1_max_real_part, 0.0);
  EXPECT_NEAR(r.lemma_6_1_max_real_part, net_abscissa, 1e-7);
  // (6.8): (A − cλBK)ᴴP + P(A − cλBK) + Q + (2c Re λ − 1)KᵀRK = 0 for each λ_i
  // (an identity when K = R⁻¹BᵀP and P solves (6.4)).
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    const Cmat Mi = A.cast<std::complex<double>>() - (r.c * lambda(i)) * (B * r.K).cast<std::complex<double>>();
    const Cmat res =
        Mi.adjoint() * r.P + r.P * Mi + Q + (2.0 * r.c * lambda(i).real() - 1.0) * r.K.transpose() * R * r.K;
    EXPECT_LE(res.norm(), 1e-12 * (1.0 + r.P.norm())) << "λ = " << lambda(i);
  }
}

TEST(LqrConsensus, RejectsGraphsTheLeaderDoesNotReach) {
  Mat A, B;
  DoubleIntegrator(&A, &B);
  const Mat Q = Mat::Identity(4, 4), R = Mat::Identity(2, 2);
  EXPECT_THROW((void)DesignLqrConsensus(A, B, Q, R, models::MakeRing(3)), std::invalid_argument);  // no leader
  // Leader pins agent 0 of the directed path 1 → 2: agent 1 is not reached.
  models::Graph g = models::Graph::FromEdges(3, {{1, 2, 1.0}}, /*directed=*/true);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(3);
  b(0) = 1.0;
  g.SetPinning(b);
  EXPECT_THROW((void)DesignLqrConsensus(A, B, Q, R, g), std::invalid_argument);
}

TEST(LqrConsensus, ReportsALemma61FailureBelowTheBound) {
  // Scalar unstable agent ẋ = x + u, q = r = 1: P = 1 + √2, K = P. Each mode
  // is 1 − cλK; with λ = 1 (one pinned agent) it is Hurwitz iff c > 1/K =
  // 0.414…, while the bound asks c ≥ 0.5. Factor 0.5 (c = 0.25) must fail.
  models::Graph g(1, /*directed=*/true);
  g.SetPinning(Eigen::VectorXd::Ones(1));
  LqrConsensusOptions options;
  options.coupling_gain_factor = 0.5;
  const LqrConsensusResult r =
      DesignLqrConsensus(Mat::Ones(1, 1), Mat::Ones(1, 1), Mat::Ones(1, 1), Mat::Ones(1, 1), g, options);
  EXPECT_EQ(r.status, Status::kNoStabilizingSolution) << r.Summary();
  EXPECT_FALSE(r.lemma_6_1_hurwitz);
  EXPECT_NEAR(r.lemma_6_1_max_real_part, 1.0 - 0.25 * (1.0 + std::sqrt(2.0)), 1e-12);
}

}  // namespace
}  // namespace concord::design
