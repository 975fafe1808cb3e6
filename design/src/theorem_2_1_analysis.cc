#include "concord/design/theorem_2_1_analysis.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "concord/design/sdpa_format.h"
#include "internal/validate_or_throw.h"

namespace concord::design {
namespace {

using Opt = std::optional<AffineMatrix>;

void CheckGain(const Theorem21Data& data, const Eigen::Ref<const Eigen::MatrixXd>& K) {
  data.Validate();
  if (K.rows() != data.m() || K.cols() != data.n() || !K.allFinite())
    throw std::invalid_argument("Theorem 2.1 analysis: expects a finite K of size " + std::to_string(data.m()) + "×" +
                                std::to_string(data.n()) + ", got " + std::to_string(K.rows()) + "×" +
                                std::to_string(K.cols()));
}

bool DropE(const Theorem21Data& data, const Theorem21Options& options) {
  return data.epsilon == 0.0 && options.drop_event_row_at_zero_epsilon;
}

// Φ_a(λ) as block rows (x, x_d, x_τ, e, w, z, x⁺, η) of affine blocks.
std::vector<std::vector<Opt>> AnalysisRows(const Theorem21Data& data, const Eigen::MatrixXd& K, double lambda,
                                           const AffineMatrix& P, const AffineMatrix& Q, const AffineMatrix& R,
                                           const AffineMatrix& Z, const AffineMatrix& Psi, const AffineMatrix& gI,
                                           bool drop_e) {
  const int n = data.n();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd Ac = data.A - lambda * data.B * K;
  const Eigen::MatrixXd Be = -lambda * data.B * K;
  const Eigen::MatrixXd Dt = data.Dtilde();
  const double tau2 = data.tau_max * data.tau_max;
  const Eigen::MatrixXd AcT = Ac.transpose(), AcIT = (Ac - I).transpose(), AdT = data.Ad.transpose();
  const Eigen::MatrixXd BeT = Be.transpose(), DtT = Dt.transpose();
  std::vector<std::vector<Opt>> rows = {
      {-P + Q + R - Z + data.epsilon * Psi, Z, Opt(), Opt(), Opt(), AffineMatrix(I), AcT * P, AcIT * Z},
      {Opt(), -Q - 2.0 * Z, Z, Opt(), Opt(), Opt(), AdT * P, AdT * Z},
      {Opt(), Opt(), -Z - R, Opt(), Opt(), Opt(), Opt(), Opt()},
      {Opt(), Opt(), Opt(), -Psi, Opt(), Opt(), BeT * P, BeT * Z},
      {Opt(), Opt(), Opt(), Opt(), -gI, Opt(), DtT * P, DtT * Z},
      {Opt(), Opt(), Opt(), Opt(), Opt(), AffineMatrix(Eigen::MatrixXd(-I)), Opt(), Opt()},
      {Opt(), Opt(), Opt(), Opt(), Opt(), Opt(), -P, Opt()},
      {Opt(), Opt(), Opt(), Opt(), Opt(), Opt(), Opt(), (-1.0 / tau2) * Z},
  };
  if (drop_e) {
    rows.erase(rows.begin() + 3);
    for (auto& row : rows) row.erase(row.begin() + 3);
  }
  return rows;
}

}  // namespace

LmiProblem BuildAnalysisLmi(const Theorem21Data& data, const Eigen::Ref<const Eigen::MatrixXd>& K,
                            const Theorem21Options& options) {
  CheckGain(data, K);
  internal::ValidateOrThrow(options);
  const int n = data.n();
  const bool drop_e = DropE(data, options);
  LmiProblem lmi(LmiOptions{options.strict_margin});
  const AffineMatrix P = lmi.AddSymmetric("P", n);
  const AffineMatrix Q = lmi.AddSymmetric("Q", n);
  const AffineMatrix R = lmi.AddSymmetric("R", n);
  const AffineMatrix Z = lmi.AddSymmetric("Z", n);
  const AffineMatrix Psi = drop_e ? AffineMatrix::Zero(n, n) : lmi.AddSymmetric("Psi", n);
  const AffineMatrix g = lmi.AddScalar("gamma2");
  const AffineMatrix gI = AffineMatrix::ScalarTimes(g, Eigen::MatrixXd::Identity(data.p(), data.p()));
  const Eigen::MatrixXd Kd = K;
  for (double lambda : data.lambdas) {
    std::ostringstream name;
    name << "Phi_a(lambda=" << lambda << ") < 0";
    lmi.AddConstraint(SymmetricBlocks(AnalysisRows(data, Kd, lambda, P, Q, R, Z, Psi, gI, drop_e)),
                      LmiRelation::kNegativeDefinite, name.str());
  }
  lmi.AddConstraint(P, LmiRelation::kPositiveDefinite, "P > 0");
  lmi.AddConstraint(Q, LmiRelation::kPositiveDefinite, "Q > 0");
  lmi.AddConstraint(R, LmiRelation::kPositiveDefinite, "R > 0");
  lmi.AddConstraint(Z, LmiRelation::kPositiveDefinite, "Z > 0");
  if (!drop_e) lmi.AddConstraint(Psi, LmiRelation::kPositiveDefinite, "Psi > 0");
  lmi.Minimize(g);
  return lmi;
}

AnalysisResult SolveAnalysisLmi(const Theorem21Data& data, const Eigen::Ref<const Eigen::MatrixXd>& K,
                                const Theorem21Options& options) {
  const LmiProblem lmi = BuildAnalysisLmi(data, K, options);
  const LmiSolution s = lmi.Solve(options.sdp);
  AnalysisResult r;
  r.K = K;
  r.sdp = s.sdp;
  r.status = s.sdp.status;
  if (!s.values.empty()) {
    r.variables.P = s.Value("P");
    r.variables.Q = s.Value("Q");
    r.variables.R = s.Value("R");
    r.variables.Z = s.Value("Z");
    if (!DropE(data, options)) r.variables.Psi = s.Value("Psi");
    r.variables.gamma2 = s.Value("gamma2")(0, 0);
    r.gamma2 = r.variables.gamma2;
    r.certificate = CheckAnalysisLmi(data, K, r.variables);
  }
  if (r.status == Status::kSolved && !r.certificate.passed) {
    r.status = Status::kSolvedInaccurate;
    r.message = "the SDP reported optimal but the independent check failed (worst λ_min " +
                std::to_string(r.certificate.worst) + ")";
  }
  if (r.certified()) {
    r.gamma = std::sqrt(r.gamma2);
    r.Psi = r.variables.Psi.size() ? r.variables.Psi : Eigen::MatrixXd::Identity(data.n(), data.n());
  }
  return r;
}

void ExportAnalysisLmiSdpa(const Theorem21Data& data, const Eigen::Ref<const Eigen::MatrixXd>& K,
                           const std::string& path, const Theorem21Options& options) {
  std::ostringstream comment;
  comment.precision(17);
  comment << "concord: analysis condition of Theorem 2.1 for K = [";
  for (Eigen::Index c = 0; c < K.cols(); ++c)
    for (Eigen::Index r = 0; r < K.rows(); ++r) comment << (r + c ? " " : "") << K(r, c);
  comment << "] (column-major), minimise gamma^2; eps=" << data.epsilon << " tau_M=" << data.tau_max
          << "; variables P Q R Z Psi (upper triangles), gamma2";
  WriteSdpaFile(BuildAnalysisLmi(data, K, options).Lower(), path, comment.str());
}

double AnalysisInfeasibility(const Theorem21Data& data, const Eigen::Ref<const Eigen::MatrixXd>& K,
                             const Theorem21Options& options, double trace_bound) {
  CheckGain(data, K);
  const int n = data.n();
  const bool drop_e = DropE(data, options);
  LmiProblem lmi(LmiOptions{0.0});
  const AffineMatrix P = lmi.AddSymmetric("P", n);
  const AffineMatrix Q = lmi.AddSymmetric("Q", n);
  const AffineMatrix R = lmi.AddSymmetric("R", n);
  const AffineMatrix Z = lmi.AddSymmetric("Z", n);
  const AffineMatrix Psi = drop_e ? AffineMatrix::Zero(n, n) : lmi.AddSymmetric("Psi", n);
  const AffineMatrix g = lmi.AddScalar("gamma2");
  const AffineMatrix s = lmi.AddScalar("s");
  const AffineMatrix gI = AffineMatrix::ScalarTimes(g, Eigen::MatrixXd::Identity(data.p(), data.p()));
  const Eigen::MatrixXd Kd = K;
  for (double lambda : data.lambdas) {
    const AffineMatrix Phi = SymmetricBlocks(AnalysisRows(data, Kd, lambda, P, Q, R, Z, Psi, gI, drop_e));
    lmi.AddConstraint(Phi - AffineMatrix::ScalarTimes(s, Eigen::MatrixXd::Identity(Phi.rows(), Phi.rows())),
                      LmiRelation::kNegativeSemidefinite);
  }
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  AffineMatrix trace(1, 1);
  for (const AffineMatrix* X : {&P, &Q, &R, &Z, &Psi}) {
    if (drop_e && X == &Psi) continue;
    lmi.AddConstraint(*X - I, LmiRelation::kPositiveSemidefinite);
    for (int i = 0; i < n; ++i) trace += X->block(i, i, 1, 1);
  }
  lmi.AddConstraint(Eigen::MatrixXd::Constant(1, 1, trace_bound) - trace, LmiRelation::kPositiveSemidefinite);
  lmi.AddConstraint(g, LmiRelation::kPositiveSemidefinite);
  lmi.AddConstraint(Eigen::MatrixXd::Constant(1, 1, 1e4) - g, LmiRelation::kPositiveSemidefinite);
  lmi.Minimize(s);
  const LmiSolution sol = lmi.Solve(options.sdp);
  if (sol.sdp.status != Status::kSolved && sol.sdp.status != Status::kSolvedInaccurate)
    return std::numeric_limits<double>::quiet_NaN();
  return sol.objective;
}

std::string AnalysisResult::Summary() const {
  std::ostringstream os;
  os << "analysis LMI (K fixed): " << StatusName(status);
  if (certified()) os << ", gamma = " << gamma << ", certificate worst λ_min = " << certificate.worst;
  os << "; SDP " << sdp.Summary();
  if (!message.empty()) os << " — " << message;
  return os.str();
}

}  // namespace concord::design
