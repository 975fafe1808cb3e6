#include "concord/gains/gains.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <stdexcept>

#include "concord/gains/lemma_6_1.h"

namespace concord::gains {
namespace {

// max |a − b| / max(1, max |b|).
double RelativeDifference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return std::numeric_limits<double>::infinity();
  if (a.size() == 0) return 0.0;
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

std::string Format(const char* fmt, double a, double b = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

std::string SizeText(const Eigen::MatrixXd& X) { return std::to_string(X.rows()) + "×" + std::to_string(X.cols()); }

CertificateCheck Failed(CertificateCheck c, std::string field, std::string message) {
  c.passed = false;
  c.field = std::move(field);
  c.message = std::move(message);
  return c;
}

// Copies an LMI re-check into `c`; the first block with λ_min ≤ 0 fails it.
CertificateCheck FromLmi(CertificateCheck c, const LmiCertificate& lmi, const std::string& variables_field,
                         const char* condition) {
  c.names = lmi.names;
  c.margins = lmi.min_eigenvalues;
  c.worst = lmi.worst;
  for (size_t i = 0; i < lmi.names.size(); ++i) {
    if (!(lmi.min_eigenvalues[i] > 0.0))
      return Failed(c, variables_field,
                    std::string(condition) +
                        " does not hold for the stored gains (K, Ψ, ε, τ_M) with the stored "
                        "certificate variables: λ_min of block " +
                        lmi.names[i] + " is " + Format("%.6g", lmi.min_eigenvalues[i]) + " (must be > 0)");
  }
  if (!lmi.passed) return Failed(c, "/certificate/variables/gamma2", "γ² must be a finite number");
  c.passed = true;
  return c;
}

bool SizeIs(const Eigen::MatrixXd& X, int r, int c) { return X.rows() == r && X.cols() == c; }

}  // namespace

const char* ConditionName(Theorem21Condition c) { return c == Theorem21Condition::kLmi219 ? "lmi_2_19" : "analysis"; }

Theorem21Data IsmcGains::CertificateData() const {
  Theorem21Data d;
  d.A = A;
  d.Ad = Ad;
  d.B = B;
  d.D = D;
  d.M = M;
  d.lambdas = lambdas;
  d.epsilon = epsilon;
  d.tau_max = tau_max;
  return d;
}

CertificateCheck CheckCertificate(const IsmcGains& g) {
  CertificateCheck c;
  const Theorem21Data data = g.CertificateData();
  try {
    data.Validate();
  } catch (const std::invalid_argument& e) {
    // The field the data's message is about (Theorem21Data::Validate names it).
    const std::string what = e.what();
    const std::string field = what.find("M B") != std::string::npos || what.find(" M ") != std::string::npos
                                  ? "/gains/M"
                              : what.find("epsilon") != std::string::npos ? "/gains/epsilon"
                              : what.find("tau_max") != std::string::npos ? "/gains/tau_max"
                              : what.find("lambdas") != std::string::npos ? "/certificate/laplacian_eigenvalues"
                                                                          : "/certificate/plant";
    return Failed(c, field, what);
  }
  const int n = data.n(), m = data.m();
  if (!SizeIs(g.K, m, n))
    return Failed(c, "/gains/K",
                  "expects K of size m×n = " + std::to_string(m) + "×" + std::to_string(n) + ", got " + SizeText(g.K));
  if (!SizeIs(g.Psi, n, n)) return Failed(c, "/gains/Psi", "expects Ψ of size n×n, got " + SizeText(g.Psi));
  if (!g.K.allFinite() || !g.Psi.allFinite()) return Failed(c, "/gains", "K and Ψ must be finite");
  if (!(g.gamma > 0.0) || !std::isfinite(g.gamma))
    return Failed(c, "/gains/gamma", "γ must be finite and > 0, got " + Format("%.17g", g.gamma));
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  if (g.condition == Theorem21Condition::kLmi219) {
    const Lmi219Variables& v = g.lmi;
    const char* names[5] = {"Pt", "Qt", "Rt", "Zt", "Psit"};
    const Eigen::MatrixXd* mats[5] = {&v.Pt, &v.Qt, &v.Rt, &v.Zt, &v.Psit};
    for (int k = 0; k < 5; ++k) {
      if (k == 4 && v.Psit.size() == 0) continue;
      if (!SizeIs(*mats[k], n, n))
        return Failed(c, std::string("/certificate/variables/") + names[k],
                      std::string("expects ") + names[k] + " of size n×n, got " + SizeText(*mats[k]));
    }
    if (!SizeIs(v.F, m, n)) return Failed(c, "/certificate/variables/F", "expects F of size m×n, got " + SizeText(v.F));
    if (v.Psit.size() == 0 && g.epsilon != 0.0)
      return Failed(
          c, "/certificate/variables/Psit",
          "the form without the event row (Psit null) certifies only ε = 0, got ε = " + Format("%.17g", g.epsilon));
    // The designer's own arithmetic: P = sym(P̃⁻¹), K = F P, Ψ = sym(P Ψ̃ P).
    Eigen::FullPivLU<Eigen::MatrixXd> lu(v.Pt);
    if (!lu.isInvertible()) return Failed(c, "/certificate/variables/Pt", "P̃ is singular");
    const Eigen::MatrixXd Pinv = v.Pt.inverse();
    const Eigen::MatrixXd P = 0.5 * (Pinv + Pinv.transpose());
    const Eigen::MatrixXd K = v.F * P;
    const double dk = RelativeDifference(g.K, K);
    if (!(dk <= 1e-9))
      return Failed(
          c, "/gains/K",
          "K is not F P̃⁻¹ of the stored certificate (relative difference " + Format("%.3g", dk) + ", allowed 1e-9)");
    Eigen::MatrixXd Psi = I;
    if (v.Psit.size() != 0) {
      const Eigen::MatrixXd S = P * v.Psit * P;
      Psi = 0.5 * (S + S.transpose());
    }
    const double dpsi = RelativeDifference(g.Psi, Psi);
    if (!(dpsi <= 1e-9))
      return Failed(c, "/gains/Psi",
                    "Ψ is not P̃⁻¹Ψ̃P̃⁻¹ of the stored certificate (relative difference " + Format("%.3g", dpsi) +
                        ", allowed 1e-9)");
    if (!(std::abs(g.gamma - std::sqrt(v.gamma2)) <= 1e-12 * std::max(1.0, g.gamma)))
      return Failed(
          c, "/gains/gamma",
          "γ is not √γ² of the stored certificate (" + Format("%.17g vs %.17g", g.gamma, std::sqrt(v.gamma2)) + ")");
    return FromLmi(c, CheckLmi219(data, v), "/gains", "(2.19)");
  }
  const AnalysisVariables& v = g.analysis;
  const char* names[5] = {"P", "Q", "R", "Z", "Psi"};
  const Eigen::MatrixXd* mats[5] = {&v.P, &v.Q, &v.R, &v.Z, &v.Psi};
  for (int k = 0; k < 5; ++k) {
    if (k == 4 && v.Psi.size() == 0) continue;
    if (!SizeIs(*mats[k], n, n))
      return Failed(c, std::string("/certificate/variables/") + names[k],
                    std::string("expects ") + names[k] + " of size n×n, got " + SizeText(*mats[k]));
  }
  if (v.Psi.size() == 0 && g.epsilon != 0.0)
    return Failed(
        c, "/certificate/variables/Psi",
        "the form without the event row (Psi null) certifies only ε = 0, got ε = " + Format("%.17g", g.epsilon));
  const Eigen::MatrixXd Psi = v.Psi.size() != 0 ? v.Psi : I;
  const double dpsi = RelativeDifference(g.Psi, Psi);
  if (!(dpsi <= 1e-12))
    return Failed(c, "/gains/Psi",
                  "Ψ differs from the certificate's Ψ (relative difference " + Format("%.3g", dpsi) + ")");
  if (!(std::abs(g.gamma - std::sqrt(v.gamma2)) <= 1e-12 * std::max(1.0, g.gamma)))
    return Failed(
        c, "/gains/gamma",
        "γ is not √γ² of the stored certificate (" + Format("%.17g vs %.17g", g.gamma, std::sqrt(v.gamma2)) + ")");
  return FromLmi(c, CheckAnalysisLmi(data, g.K, v), "/gains", "the analysis condition");
}

CertificateCheck CheckCertificate(const LqrConsensusGains& g) {
  CertificateCheck c;
  const int n = static_cast<int>(g.A.rows()), m = static_cast<int>(g.B.cols());
  if (n < 1 || !SizeIs(g.A, n, n)) return Failed(c, "/certificate/plant/A", "expects A square, got " + SizeText(g.A));
  if (!SizeIs(g.B, n, m) || m < 1)
    return Failed(c, "/certificate/plant/B", "expects B of size n×m, got " + SizeText(g.B));
  if (!SizeIs(g.Q, n, n)) return Failed(c, "/certificate/weights/Q", "expects Q of size n×n, got " + SizeText(g.Q));
  if (!SizeIs(g.R, m, m)) return Failed(c, "/certificate/weights/R", "expects R of size m×m, got " + SizeText(g.R));
  if (!SizeIs(g.P, n, n)) return Failed(c, "/certificate/P", "expects P of size n×n, got " + SizeText(g.P));
  if (!SizeIs(g.K, m, n)) return Failed(c, "/gains/K", "expects K of size m×n, got " + SizeText(g.K));
  for (const Eigen::MatrixXd* X : {&g.A, &g.B, &g.Q, &g.R, &g.P, &g.K})
    if (!X->allFinite()) return Failed(c, "/certificate", "every matrix must be finite");
  if (!(g.c > 0.0) || !std::isfinite(g.c))
    return Failed(c, "/gains/c", "the coupling gain c must be finite and > 0, got " + Format("%.17g", g.c));
  if (g.eigenvalues.size() < 1 || !g.eigenvalues.allFinite())
    return Failed(c, "/certificate/eigenvalues_L_plus_B", "needs the finite eigenvalues of L + B");

  auto add = [&c](const std::string& name, double margin) {
    c.names.push_back(name);
    c.margins.push_back(margin);
    c.worst = c.margins.size() == 1 ? margin : std::min(c.worst, margin);
  };
  // P = Pᵀ ⪰ 0.
  const double pscale = std::max(1.0, g.P.cwiseAbs().maxCoeff());
  const double asym = (g.P - g.P.transpose()).cwiseAbs().maxCoeff() / pscale;
  if (!(asym <= 1e-10))
    return Failed(c, "/certificate/P", "P must be symmetric (relative asymmetry " + Format("%.3g", asym) + ")");
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> pe(g.P, Eigen::EigenvaluesOnly);
  if (!(pe.eigenvalues()(0) >= -1e-12 * pscale))
    return Failed(c, "/certificate/P",
                  "P must be positive semidefinite, λ_min = " + Format("%.6g", pe.eigenvalues()(0)));
  // R ≻ 0, K = R⁻¹BᵀP (6.7).
  Eigen::LLT<Eigen::MatrixXd> rl(0.5 * (g.R + g.R.transpose()));
  if (rl.info() != Eigen::Success) return Failed(c, "/certificate/weights/R", "R must be positive definite");
  const Eigen::MatrixXd K = rl.solve(g.B.transpose() * g.P);
  const double dk = RelativeDifference(g.K, K);
  if (!(dk <= 1e-9))
    return Failed(
        c, "/gains/K",
        "K is not R⁻¹BᵀP of the stored certificate (relative difference " + Format("%.3g", dk) + ", allowed 1e-9)");
  // The CARE (6.4) residual.
  const Eigen::MatrixXd AtP = g.A.transpose() * g.P, PBK = g.P * g.B * K;
  const double scale = AtP.norm() * 2.0 + PBK.norm() + g.Q.norm();
  const double residual = (AtP + AtP.transpose() - PBK + g.Q).norm() / std::max(scale, 1e-300);
  if (!(residual <= 1e-8))
    return Failed(c, "/certificate/P",
                  "P does not solve the CARE (6.4): relative residual " + Format("%.3g", residual) + " > 1e-8");
  // Stabilising: A − BK Hurwitz.
  Eigen::EigenSolver<Eigen::MatrixXd> cl(g.A - g.B * K, false);
  const double abscissa = cl.eigenvalues().real().maxCoeff();
  add("-max Re eig(A - BK)", -abscissa);
  if (!(abscissa < 0.0))
    return Failed(c, "/certificate/P",
                  "P is not the stabilising solution: max Re λ(A − BK) = " + Format("%.6g", abscissa));
  // c ≥ c_min (Zhang, Lewis and Das 2011).
  const double min_re = g.eigenvalues.real().minCoeff();
  if (!(min_re > 0.0))
    return Failed(
        c, "/certificate/eigenvalues_L_plus_B",
        "every eigenvalue of L + B needs a positive real part (the leader must reach every agent), min Re = " +
            Format("%.6g", min_re));
  const double c_min = 1.0 / (2.0 * min_re);
  add("c - c_min", g.c - c_min);
  if (!(g.c >= c_min * (1.0 - 1e-12)))
    return Failed(
        c, "/gains/c",
        "c = " + Format("%.17g", g.c) + " is below c_min = 1/(2 min Re λ_i(L + B)) = " + Format("%.17g", c_min));
  // Lemma 6.1.
  const Eigen::VectorXd modes = ConsensusModeAbscissae(g.A, g.B, g.K, g.c, g.eigenvalues);
  for (Eigen::Index i = 0; i < modes.size(); ++i) {
    add("-max Re eig(A - c lambda_" + std::to_string(i) + " B K)", -modes(i));
    if (!(modes(i) < 0.0))
      return Failed(c, "/gains",
                    "Lemma 6.1 fails: A − cλ_" + std::to_string(i) + "BK has max Re λ = " + Format("%.6g", modes(i)));
  }
  c.passed = true;
  return c;
}

}  // namespace concord::gains
