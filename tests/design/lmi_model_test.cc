// LMI modelling: small LMIs with analytic answers, lowering, the SDPA
// round trip, Kronecker products and ⋆ completion.
#include "concord/design/lmi_model.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "concord/design/sdpa_format.h"
#include "support/checkers.h"

namespace concord::design {
namespace {

// Lyapunov equation AᵀP + PA + Q = 0 solved by Kronecker vectorisation
// (independent of the LMI machinery): (I ⊗ Aᵀ + Aᵀ ⊗ I) vec P = −vec Q.
Eigen::MatrixXd LyapunovByKron(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd K = KronConstant(I, A.transpose()) + KronConstant(A.transpose(), I);
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(Q.data(), n * n);
  const Eigen::VectorXd p = K.fullPivLu().solve(-q);
  return Eigen::Map<const Eigen::MatrixXd>(p.data(), n, n);
}

TEST(LmiModel, LyapunovLmiOfAStableMatrixGivesTheLyapunovSolution) {
  // minimise tr P s.t. AᵀP + PA + Q ⪯ 0: every feasible P satisfies
  // P ⪰ P* (the Lyapunov solution), so the optimum is P* with tr P*.
  Eigen::MatrixXd A(3, 3);
  A << -1.0, 2.0, 0.0, 0.0, -3.0, 1.0, 0.5, 0.0, -2.0;
  ASSERT_LT(A.eigenvalues().real().maxCoeff(), 0.0);
  const Eigen::MatrixXd Q = Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal();
  LmiProblem lmi;
  const AffineMatrix P = lmi.AddSymmetric("P", 3);
  lmi.AddConstraint(A.transpose() * P + P * A + Q, LmiRelation::kNegativeSemidefinite, "lyapunov");
  AffineMatrix trace(1, 1);
  for (int i = 0; i < 3; ++i) trace += P.block(i, i, 1, 1);
  lmi.Minimize(trace);
  const LmiSolution s = lmi.Solve();
  ASSERT_EQ(s.sdp.status, Status::kSolved) << s.sdp.Summary();
  const Eigen::MatrixXd Pstar = LyapunovByKron(A, Q);
  EXPECT_NEAR(s.objective, Pstar.trace(), 1e-7 * Pstar.trace());
  EXPECT_TRUE(testing::MatricesNear(s.Value("P"), Pstar, 1e-4 * Pstar.norm()));
  ASSERT_EQ(s.constraint_margins.size(), 1u);
  EXPECT_GE(s.constraint_margins[0], -1e-9);
}

TEST(LmiModel, StrictLyapunovFeasibilityHasTheMargin) {
  Eigen::MatrixXd A(2, 2);
  A << 0.0, 1.0, -2.0, -3.0;
  LmiOptions opt;
  opt.strict_margin = 1e-3;
  LmiProblem lmi(opt);
  const AffineMatrix P = lmi.AddSymmetric("P", 2);
  lmi.AddConstraint(P - Eigen::MatrixXd::Identity(2, 2), LmiRelation::kPositiveSemidefinite);
  lmi.AddConstraint(A.transpose() * P + P * A, LmiRelation::kNegativeDefinite);
  AffineMatrix tr = P.block(0, 0, 1, 1) + P.block(1, 1, 1, 1);
  lmi.Minimize(tr);
  const LmiSolution s = lmi.Solve();
  ASSERT_EQ(s.sdp.status, Status::kSolved) << s.sdp.Summary();
  const Eigen::MatrixXd Pv = s.Value("P");
  const double lmax = (A.transpose() * Pv + Pv * A).selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff();
  EXPECT_LE(lmax, -opt.strict_margin + 1e-8);  // ≺ 0 honoured with the margin
  EXPECT_GE(s.constraint_margins[1], opt.strict_margin - 1e-8);
}

// Bounded-real lemma: ‖C(sI − A)⁻¹B‖∞² = min γ² s.t.
// [AᵀP + PA + CᵀC, PB; ⋆, −γ² I] ⪯ 0, P ≻ 0.
double HInfinityNormSquared(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                            SdpResult* result = nullptr) {
  const Eigen::Index n = A.rows(), m = B.cols();
  LmiProblem lmi;
  const AffineMatrix P = lmi.AddSymmetric("P", n);
  const AffineMatrix g = lmi.AddScalar("gamma2");
  lmi.AddConstraint(SymmetricBlocks({{A.transpose() * P + P * A + C.transpose() * C, P * B},
                                     {std::nullopt, -AffineMatrix::ScalarTimes(g, Eigen::MatrixXd::Identity(m, m))}}),
                    LmiRelation::kNegativeSemidefinite, "brl");
  lmi.AddConstraint(P, LmiRelation::kPositiveDefinite, "P");
  lmi.Minimize(g);
  const LmiSolution s = lmi.Solve();
  if (result) *result = s.sdp;
  EXPECT_EQ(s.sdp.status, Status::kSolved) << s.sdp.Summary();
  return s.Value("gamma2")(0, 0);
}

TEST(LmiModel, BoundedRealLemmaFirstOrderSystem) {
  // G(s) = 1/(s + a): ‖G‖∞ = 1/a (at ω = 0).
  const double a = 2.0;
  const double g2 = HInfinityNormSquared(Eigen::MatrixXd::Constant(1, 1, -a), Eigen::MatrixXd::Ones(1, 1),
                                         Eigen::MatrixXd::Ones(1, 1));
  EXPECT_NEAR(std::sqrt(g2), 1.0 / a, 1e-6);
}

TEST(LmiModel, BoundedRealLemmaDiagonalSystem) {
  // G = diag(1/(s+1), 2/(s+3)): ‖G‖∞ = max(1, 2/3) = 1.
  const Eigen::MatrixXd A = Eigen::Vector2d(-1.0, -3.0).asDiagonal();
  const Eigen::MatrixXd B = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd C = Eigen::Vector2d(1.0, 2.0).asDiagonal();
  EXPECT_NEAR(std::sqrt(HInfinityNormSquared(A, B, C)), 1.0, 1e-6);
}

TEST(LmiModel, KroneckerNetworkLmiMatchesPerEigenvalueLmis) {
  // I_N ⊗ (AᵀP + PA) + L ⊗ (PB...) style: block-diagonal Kron with a
  // diagonal matrix equals the per-eigenvalue LMIs (Λ ⊗ X = diag(λ_i X)).
  const Eigen::MatrixXd Lambda = Eigen::Vector2d(1.0, 4.0).asDiagonal();
  Eigen::MatrixXd A(2, 2);
  A << -1.0, 0.5, 0.0, -2.0;
  LmiProblem lmi;
  const AffineMatrix P = lmi.AddSymmetric("P", 2);
  const AffineMatrix expr = Kron(Eigen::MatrixXd::Identity(2, 2), A.transpose() * P + P * A) + Kron(Lambda, P);
  EXPECT_EQ(expr.rows(), 4);
  Eigen::VectorXd y(3);
  y << 1.0, 0.2, 3.0;  // P = [1 0.2; 0.2 3]
  const Eigen::MatrixXd Pv = lmi.Unpack(y).at("P");
  const Eigen::MatrixXd V = expr.Evaluate(y);
  EXPECT_TRUE(testing::MatricesNear(V.block(0, 0, 2, 2), A.transpose() * Pv + Pv * A + 1.0 * Pv, 1e-14));
  EXPECT_TRUE(testing::MatricesNear(V.block(2, 2, 2, 2), A.transpose() * Pv + Pv * A + 4.0 * Pv, 1e-14));
  EXPECT_TRUE(testing::MatricesNear(V.block(0, 2, 2, 2), Eigen::MatrixXd::Zero(2, 2), 1e-14));
  const AffineMatrix right = Kron(P, Eigen::MatrixXd::Identity(2, 2));
  EXPECT_TRUE(testing::MatricesNear(right.Evaluate(y), KronConstant(Pv, Eigen::MatrixXd::Identity(2, 2)), 1e-14));
}

TEST(LmiModel, SymmetricCompletionAndSizeChecks) {
  LmiProblem lmi;
  const AffineMatrix X = lmi.AddFull("X", 2, 3);
  const AffineMatrix S = lmi.AddSymmetric("S", 2);
  const AffineMatrix M = SymmetricBlocks({{S, X}, {std::nullopt, Eigen::MatrixXd::Identity(3, 3)}});
  EXPECT_EQ(M.rows(), 5);
  EXPECT_TRUE(M.IsSymmetric());
  Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(lmi.num_scalars(), 1.0, 9.0);
  const Eigen::MatrixXd V = M.Evaluate(y);
  EXPECT_TRUE(testing::MatricesNear(V.block(2, 0, 3, 2), lmi.Unpack(y).at("X").transpose(), 0.0));
  EXPECT_THROW(X + S, std::invalid_argument);
  EXPECT_THROW(lmi.AddConstraint(X, LmiRelation::kPositiveSemidefinite), std::invalid_argument);
  EXPECT_THROW(SymmetricBlocks({{S, X}, {X, Eigen::MatrixXd::Identity(3, 3)}}), std::invalid_argument);
  LmiProblem unused;
  unused.AddSymmetric("P", 2);
  unused.AddScalar("t");
  unused.AddConstraint(unused.AddSymmetric("Q", 1), LmiRelation::kPositiveSemidefinite);
  EXPECT_THROW(unused.Lower(), std::invalid_argument);  // P and t appear in no constraint
}

TEST(LmiModel, ExportImportSdpaRoundTripGivesTheSameOptimum) {
  SdpResult direct;
  const Eigen::MatrixXd A = Eigen::MatrixXd::Constant(1, 1, -4.0);
  const double g2 = HInfinityNormSquared(A, Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1), &direct);
  // Rebuild, export, re-read, solve as a plain SDP and as an LmiProblem.
  LmiProblem lmi;
  const AffineMatrix P = lmi.AddSymmetric("P", 1);
  const AffineMatrix g = lmi.AddScalar("gamma2");
  lmi.AddConstraint(SymmetricBlocks({{A.transpose() * P + P * A + Eigen::MatrixXd::Ones(1, 1), P}, {std::nullopt, -g}}),
                    LmiRelation::kNegativeSemidefinite);
  lmi.AddConstraint(P, LmiRelation::kPositiveDefinite);
  lmi.Minimize(g);
  const std::string path = (std::filesystem::temp_directory_path() / "concord_lmi_brl.dat-s").string();
  lmi.ExportSdpa(path);
  const SdpProblem read = ReadSdpaFile(path);
  std::filesystem::remove(path);
  EXPECT_EQ(read.num_variables(), 2);
  const SdpResult r = SolveSdp(read);
  ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
  EXPECT_NEAR(r.primal_objective, g2, 1e-8);
  EXPECT_NEAR(std::sqrt(r.primal_objective), 0.25, 1e-6);
  const LmiSolution back = LmiProblem::FromSdp(read).Solve();
  ASSERT_EQ(back.sdp.status, Status::kSolved);
  EXPECT_NEAR(back.objective, g2, 1e-8);
}

TEST(LmiModel, InfeasibleLmiIsAStatusWithACertificate) {
  // P ⪰ I and P ⪯ 0 cannot both hold.
  LmiProblem lmi;
  const AffineMatrix P = lmi.AddSymmetric("P", 2);
  lmi.AddConstraint(P - Eigen::MatrixXd::Identity(2, 2), LmiRelation::kPositiveSemidefinite);
  lmi.AddConstraint(P, LmiRelation::kNegativeSemidefinite);
  lmi.Minimize(AffineMatrix(1, 1));
  const LmiSolution s = lmi.Solve();
  EXPECT_EQ(s.sdp.status, Status::kPrimalInfeasible) << s.sdp.Summary();
  EXPECT_FALSE(s.sdp.primal_infeasibility_certificate.empty());
}

}  // namespace
}  // namespace concord::design
