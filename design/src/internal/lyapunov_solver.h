#pragma once
// Dense Lyapunov and Stein (discrete Lyapunov) equations by the
// Bartels–Stewart method on a real Schur form: the linear systems of each
// Newton step of the Riccati solvers (Kleinman 1968, Hewer 1971).

#include <Eigen/Core>

namespace concord::design::internal {

// Solves Fᵀ X + X F = C (continuous Lyapunov) for X, F n×n, C n×n symmetric.
// Returns false when the Schur decomposition fails or the equation is
// singular (F has eigenvalues λ_i + λ_j = 0) — then X is unspecified.
bool SolveContinuousLyapunov(const Eigen::Ref<const Eigen::MatrixXd>& F, const Eigen::Ref<const Eigen::MatrixXd>& C,
                             Eigen::MatrixXd* X);

// Solves Fᵀ X F − X = C (Stein equation) for X. Returns false when the Schur
// decomposition fails or the equation is singular (λ_i λ_j = 1).
bool SolveDiscreteLyapunov(const Eigen::Ref<const Eigen::MatrixXd>& F, const Eigen::Ref<const Eigen::MatrixXd>& C,
                           Eigen::MatrixXd* X);

// The same on a real Schur form T (quasi-upper-triangular): Tᵀ Z + Z T = C,
// respectively Tᵀ Z T − Z = C.
bool SolveQuasiTriangularLyapunov(const Eigen::Ref<const Eigen::MatrixXd>& T,
                                  const Eigen::Ref<const Eigen::MatrixXd>& C, Eigen::MatrixXd* Z);
bool SolveQuasiTriangularStein(const Eigen::Ref<const Eigen::MatrixXd>& T, const Eigen::Ref<const Eigen::MatrixXd>& C,
                               Eigen::MatrixXd* Z);

}  // namespace concord::design::internal
