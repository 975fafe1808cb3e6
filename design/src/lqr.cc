#include "concord/design/lqr.h"

namespace concord::design {
namespace {

LqrResult FromRiccati(RiccatiResult r) {
  LqrResult out;
  out.status = r.status;
  out.K = r.K;
  out.P = r.X;
  out.riccati = std::move(r);
  return out;
}

}  // namespace

std::string LqrResult::Summary() const { return "LQR: " + riccati.Summary(); }

LqrResult LinearQuadraticRegulator(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                   const Eigen::Ref<const Eigen::MatrixXd>& B,
                                   const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                   const Eigen::Ref<const Eigen::MatrixXd>& R,
                                   const Eigen::Ref<const Eigen::MatrixXd>& S, const RiccatiOptions& options) {
  // K = R⁻¹(BᵀP + Sᵀ) is the gain the CARE solver returns with E = I (6.7).
  return FromRiccati(SolveContinuousAlgebraicRiccati(A, B, Q, R, S, Eigen::MatrixXd(), options));
}

LqrResult DiscreteLinearQuadraticRegulator(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                           const Eigen::Ref<const Eigen::MatrixXd>& B,
                                           const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                           const Eigen::Ref<const Eigen::MatrixXd>& R,
                                           const Eigen::Ref<const Eigen::MatrixXd>& S, const RiccatiOptions& options) {
  // K = (R + BᵀPB)⁻¹(BᵀPA + Sᵀ), returned by the DARE solver with E = I.
  return FromRiccati(SolveDiscreteAlgebraicRiccati(A, B, Q, R, S, Eigen::MatrixXd(), options));
}

}  // namespace concord::design
