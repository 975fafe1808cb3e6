#include "concord/design/theorem_2_1.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "concord/design/sdpa_format.h"
#include "concord/models/options_check.h"
#include "internal/validate_or_throw.h"

namespace concord::design {
namespace {

std::string Size(const Eigen::MatrixXd& X) { return std::to_string(X.rows()) + "×" + std::to_string(X.cols()); }

using Opt = std::optional<AffineMatrix>;

}  // namespace

Eigen::MatrixXd PseudoInverseM(const Eigen::Ref<const Eigen::MatrixXd>& B) {
  const Eigen::MatrixXd BtB = B.transpose() * B;
  Eigen::LLT<Eigen::MatrixXd> llt(BtB);
  if (B.cols() < 1 || llt.info() != Eigen::Success)
    throw std::invalid_argument("PseudoInverseM: B (" + Size(B) + ") is not of full column rank");
  return llt.solve(B.transpose());  // (BᵀB)⁻¹Bᵀ
}

Status Theorem21Options::Validate(std::string* why) const {
  std::string inner;
  return models::OptionsCheck("Theorem21Options", why)
      .NonNegative("strict_margin", strict_margin)
      .Nested("sdp", sdp.Validate(&inner), inner)
      .status();
}

namespace {
bool DropsEventRow(const Theorem21Data& data, const Theorem21Options& options) {
  return data.epsilon == 0.0 && options.drop_event_row_at_zero_epsilon;
}
}  // namespace

LmiProblem BuildLmi219(const Theorem21Data& data, const Theorem21Options& options) {
  data.Validate();
  internal::ValidateOrThrow(options);
  const int n = data.n(), m = data.m(), p = data.p();
  const bool drop_e = DropsEventRow(data, options);
  LmiProblem lmi(LmiOptions{options.strict_margin});
  const AffineMatrix Pt = lmi.AddSymmetric("Pt", n);
  const AffineMatrix Qt = lmi.AddSymmetric("Qt", n);
  const AffineMatrix Rt = lmi.AddSymmetric("Rt", n);
  const AffineMatrix Zt = lmi.AddSymmetric("Zt", n);
  const AffineMatrix Psit = drop_e ? AffineMatrix::Zero(n, n) : lmi.AddSymmetric("Psit", n);
  const AffineMatrix F = lmi.AddFull("F", m, n);
  const AffineMatrix g = lmi.AddScalar("gamma2");
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd Dt = data.Dtilde();
  const double tau2 = data.tau_max * data.tau_max;
  for (double lambda : data.lambdas) {
    const AffineMatrix FtBt = lambda * (F.transpose() * data.B.transpose());
    const AffineMatrix c7 = Pt * data.A.transpose() - FtBt;
    const AffineMatrix PAd = Pt * data.Ad.transpose();
    const AffineMatrix Y11 = -Pt + Qt + Rt - Zt + data.epsilon * Psit;
    const AffineMatrix Y22 = -Qt - 2.0 * Zt;
    const AffineMatrix Y33 = -Zt - Rt;
    const AffineMatrix gI = AffineMatrix::ScalarTimes(g, Eigen::MatrixXd::Identity(p, p));
    const AffineMatrix last = (1.0 / tau2) * (Zt - 2.0 * Pt);
    const AffineMatrix DtT(Eigen::MatrixXd(Dt.transpose()));
    // Block rows x, x_d, x_τ, e, w, z, x⁺, η of (2.19); std::nullopt = ⋆ or zero.
    std::vector<std::vector<Opt>> rows = {
        {Y11, Zt, Opt(), Opt(), Opt(), Pt, c7, c7 - Pt},
        {Opt(), Y22, Zt, Opt(), Opt(), Opt(), PAd, PAd},
        {Opt(), Opt(), Y33, Opt(), Opt(), Opt(), Opt(), Opt()},
        {Opt(), Opt(), Opt(), -Psit, Opt(), Opt(), FtBt, FtBt},
        {Opt(), Opt(), Opt(), Opt(), -gI, Opt(), DtT, DtT},
        {Opt(), Opt(), Opt(), Opt(), Opt(), AffineMatrix(Eigen::MatrixXd(-I)), Opt(), Opt()},
        {Opt(), Opt(), Opt(), Opt(), Opt(), Opt(), -Pt, Opt()},
        {Opt(), Opt(), Opt(), Opt(), Opt(), Opt(), Opt(), last},
    };
    if (drop_e) {  // ε = 0: remove block row and column 4 (e)
      rows.erase(rows.begin() + 3);
      for (auto& row : rows) row.erase(row.begin() + 3);
    }
    std::ostringstream name;
    name << "Phi(lambda=" << lambda << ") < 0 (2.19)";
    lmi.AddConstraint(SymmetricBlocks(rows), LmiRelation::kNegativeDefinite, name.str());
  }
  lmi.AddConstraint(Pt, LmiRelation::kPositiveDefinite, "Pt > 0");
  lmi.AddConstraint(Qt, LmiRelation::kPositiveDefinite, "Qt > 0");
  lmi.AddConstraint(Rt, LmiRelation::kPositiveDefinite, "Rt > 0");
  lmi.AddConstraint(Zt, LmiRelation::kPositiveDefinite, "Zt > 0");
  if (!drop_e) lmi.AddConstraint(Psit, LmiRelation::kPositiveDefinite, "Psit > 0");
  lmi.Minimize(g);
  return lmi;
}

void ExportLmi219Sdpa(const Theorem21Data& data, const std::string& path, const Theorem21Options& options) {
  WriteSdpaFile(BuildLmi219(data, options).Lower(), path,
                "concord: LMI (2.19) of Theorem 2.1, minimise gamma^2; eps=" + std::to_string(data.epsilon) +
                    " tau_M=" + std::to_string(data.tau_max) +
                    "; variables Pt Qt Rt Zt Psit (upper triangles), F "
                    "(column-major), gamma2");
}

Lmi219Result SolveLmi219(const Theorem21Data& data, const Theorem21Options& options) {
  const LmiProblem lmi = BuildLmi219(data, options);
  const LmiSolution s = lmi.Solve(options.sdp);
  Lmi219Result r;
  r.sdp = s.sdp;
  r.status = s.sdp.status;
  if (!s.values.empty()) {
    r.variables.Pt = s.Value("Pt");
    r.variables.Qt = s.Value("Qt");
    r.variables.Rt = s.Value("Rt");
    r.variables.Zt = s.Value("Zt");
    if (!DropsEventRow(data, options)) r.variables.Psit = s.Value("Psit");
    r.variables.F = s.Value("F");
    r.variables.gamma2 = s.Value("gamma2")(0, 0);
    r.gamma2 = r.variables.gamma2;
    r.certificate = CheckLmi219(data, r.variables);
  }
  if (r.status == Status::kSolved && !r.certificate.passed) {
    r.status = Status::kSolvedInaccurate;
    r.message = "the SDP reported optimal but the independent check of (2.19) failed (worst λ_min " +
                std::to_string(r.certificate.worst) + "); no gain returned";
  }
  if (r.certified()) {
    const Eigen::MatrixXd P = r.variables.Pt.inverse();  // P = P̃⁻¹
    r.P = 0.5 * (P + P.transpose());
    r.K = r.variables.F * r.P;  // Fᵀ = P̃Kᵀ ⇒ K = F P̃⁻¹
    if (r.variables.Psit.size() == 0) {
      r.Psi = Eigen::MatrixXd::Identity(data.n(), data.n());  // ε = 0: any Ψ ≻ 0 (see the header)
    } else {
      const Eigen::MatrixXd Psi = r.P * r.variables.Psit * r.P;
      r.Psi = 0.5 * (Psi + Psi.transpose());
    }
    r.gamma = std::sqrt(r.gamma2);
  } else if (r.message.empty()) {
    r.message = std::string("no certificate: ") + std::string(StatusName(r.status));
  }
  return r;
}

std::string Lmi219Result::Summary() const {
  std::ostringstream os;
  os << "LMI (2.19): " << StatusName(status);
  if (certified()) os << ", gamma = " << gamma << ", certificate worst λ_min = " << certificate.worst;
  os << "; SDP " << sdp.Summary();
  if (!message.empty()) os << " — " << message;
  return os.str();
}

}  // namespace concord::design
