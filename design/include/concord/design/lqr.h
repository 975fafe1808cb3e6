#pragma once
// Linear-quadratic regulators from the Riccati solvers (riccati.h).
//
//   continuous: minimise ∫ xᵀQx + 2xᵀSu + uᵀRu dt for ẋ = Ax + Bu;
//               u = −Kx, K = R⁻¹(BᵀP + Sᵀ), P the stabilising CARE solution
//               (the thesis' (6.4), (6.7) with S = 0).
//   discrete:   minimise Σ xᵀQx + 2xᵀSu + uᵀRu for x⁺ = Ax + Bu;
//               u = −Kx, K = (R + BᵀPB)⁻¹(BᵀPA + Sᵀ), P the stabilising DARE solution.

#include <Eigen/Core>
#include <string>

#include "concord/design/riccati.h"

namespace concord::design {

struct LqrResult {
  Status status = Status::kNumericalFailure;  // the Riccati solver's status
  Eigen::MatrixXd K;                          // m×n gain, u = −Kx
  Eigen::MatrixXd P;                          // n×n cost matrix (the Riccati solution)
  RiccatiResult riccati;                      // residual, closed loop, time, backend details
  std::string Summary() const;
};

// Continuous-time LQR. A n×n, B n×m, Q n×n symmetric, R m×m symmetric
// positive definite, S n×m (empty: S = 0). Throws std::invalid_argument as
// SolveContinuousAlgebraicRiccati.
LqrResult LinearQuadraticRegulator(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                   const Eigen::Ref<const Eigen::MatrixXd>& B,
                                   const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                   const Eigen::Ref<const Eigen::MatrixXd>& R,
                                   const Eigen::Ref<const Eigen::MatrixXd>& S = Eigen::MatrixXd(),
                                   const RiccatiOptions& options = {});

// Discrete-time LQR. R m×m symmetric positive semidefinite with R + BᵀPB
// nonsingular at the solution. Throws std::invalid_argument as
// SolveDiscreteAlgebraicRiccati.
LqrResult DiscreteLinearQuadraticRegulator(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                           const Eigen::Ref<const Eigen::MatrixXd>& B,
                                           const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                           const Eigen::Ref<const Eigen::MatrixXd>& R,
                                           const Eigen::Ref<const Eigen::MatrixXd>& S = Eigen::MatrixXd(),
                                           const RiccatiOptions& options = {});

}  // namespace concord::design
