#pragma once
// Least-squares projection of a dual estimate X of an SDP in SDPA primal
// form (sdp_problem.h) onto the affine set {X : F_i • X = c_i, i = 1..m}
// (private helper of the SDP solver):
//
//   X ← X − Σ_i λ_i F_i,   G λ = r,   r_i = F_i • X − c_i,   G_ij = F_i • F_j.
//
// The barrier's dual estimate satisfies F_i • X = c_i only up to the
// accuracy of the Newton solve with the (ill-conditioned) barrier Hessian;
// G depends on the data only and is factored once. When the primal point y
// is large (a zero-cost recession direction held by the trace bound, e.g.
// gpp100), the duality gap cᵀy − F_0•X = X•Z − yᵀr needs r far below the
// Newton solve's accuracy. Residuals are accumulated in long double.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "concord/design/sdp_problem.h"

namespace concord::design::internal {

class DualProjection {
 public:
  explicit DualProjection(const SdpProblem& problem);
  // r_i = F_i • X − c_i, accumulated in long double.
  Eigen::VectorXd Residual(const std::vector<Eigen::MatrixXd>& X) const;
  // Projects X (dense blocks) in place, `passes` times. Returns false when G
  // could not be factored (X unchanged).
  bool Project(std::vector<Eigen::MatrixXd>& X, int passes = 2) const;

 private:
  const SdpProblem& p_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
  bool ok_ = false;
};

}  // namespace concord::design::internal
