#include "concord/gains/theorem_2_1_certificate.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace concord::gains {
namespace {

std::string Size(const Eigen::MatrixXd& X) { return std::to_string(X.rows()) + "×" + std::to_string(X.cols()); }

void ExpectSize(const char* name, const Eigen::MatrixXd& X, Eigen::Index r, Eigen::Index c) {
  if (X.rows() != r || X.cols() != c)
    throw std::invalid_argument(std::string("Theorem21Data: expects ") + name + " of size " + std::to_string(r) + "×" +
                                std::to_string(c) + ", got " + Size(X));
  if (!X.allFinite()) throw std::invalid_argument(std::string("Theorem21Data: ") + name + " has a non-finite entry");
}

// λ_min of the symmetric part; NaN for an empty or non-finite matrix.
double MinEig(const Eigen::MatrixXd& S) {
  if (S.size() == 0 || !S.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (S + S.transpose()), Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0);
}

// The certificate from the blocks that must be positive definite: λ_min of
// each, passed when every one is > 0 and γ² is finite.
LmiCertificate FromBlocks(const std::vector<std::pair<std::string, Eigen::MatrixXd>>& blocks, double gamma2) {
  LmiCertificate c;
  c.passed = std::isfinite(gamma2);
  c.worst = std::numeric_limits<double>::infinity();
  for (const auto& [name, block] : blocks) {
    const double e = MinEig(block);
    c.names.push_back(name);
    c.min_eigenvalues.push_back(e);
    if (!(e > 0.0)) c.passed = false;
    c.worst = std::isnan(e) ? e : std::min(c.worst, e);
  }
  return c;
}

std::string LambdaName(const char* phi, double lambda) {
  std::ostringstream name;
  name << phi << "(lambda=" << lambda << ")";
  return name.str();
}

}  // namespace

Eigen::MatrixXd Theorem21Data::Dtilde() const {
  return (Eigen::MatrixXd::Identity(A.rows(), A.rows()) - B * M) * D;  // (2.13)
}

void Theorem21Data::Validate() const {
  const Eigen::Index nn = A.rows();
  if (nn < 1) throw std::invalid_argument("Theorem21Data: A is empty");
  ExpectSize("A", A, nn, nn);
  ExpectSize("A_d", Ad, nn, nn);
  if (B.rows() != nn || B.cols() < 1)
    throw std::invalid_argument("Theorem21Data: expects B of size " + std::to_string(nn) + "×m, got " + Size(B));
  ExpectSize("B", B, nn, B.cols());
  if (D.rows() != nn || D.cols() < 1)
    throw std::invalid_argument("Theorem21Data: expects D of size " + std::to_string(nn) + "×p, got " + Size(D));
  ExpectSize("D", D, nn, D.cols());
  ExpectSize("M", M, B.cols(), nn);
  const double mb = (M * B - Eigen::MatrixXd::Identity(B.cols(), B.cols())).cwiseAbs().maxCoeff();
  if (!(mb <= 1e-9))
    throw std::invalid_argument("Theorem21Data: M B must be the identity (max |M B − I| = " + std::to_string(mb) + ")");
  if (lambdas.empty()) throw std::invalid_argument("Theorem21Data: lambdas is empty (need the non-zero eigenvalues)");
  for (size_t i = 0; i < lambdas.size(); ++i)
    if (!(lambdas[i] > 0.0) || !std::isfinite(lambdas[i]))
      throw std::invalid_argument("Theorem21Data: lambdas[" + std::to_string(i) + "] must be finite and > 0, got " +
                                  std::to_string(lambdas[i]));
  if (!(epsilon >= 0.0 && epsilon < 1.0))
    throw std::invalid_argument("Theorem21Data: epsilon must be in [0, 1), got " + std::to_string(epsilon));
  if (!(tau_max > 0.0) || !std::isfinite(tau_max))
    throw std::invalid_argument("Theorem21Data: tau_max must be finite and > 0, got " + std::to_string(tau_max));
}

Eigen::MatrixXd AssembleLmi219(const Theorem21Data& data, const Lmi219Variables& v, double lambda) {
  const int n = data.n(), p = data.p();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd& Pt = v.Pt;
  const Eigen::MatrixXd FtBt = v.F.transpose() * data.B.transpose();  // FᵀBᵀ
  const Eigen::MatrixXd c7 = Pt * data.A.transpose() - lambda * FtBt;
  const Eigen::MatrixXd Dt = data.Dtilde();
  const int sizes[8] = {n, n, n, n, p, n, n, n};
  int off[9] = {0};
  for (int b = 0; b < 8; ++b) off[b + 1] = off[b] + sizes[b];
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(off[8], off[8]);
  auto put = [&](int i, int j, const Eigen::MatrixXd& blk) {
    T.block(off[i], off[j], sizes[i], sizes[j]) = blk;
    if (i != j) T.block(off[j], off[i], sizes[j], sizes[i]) = blk.transpose();
  };
  const bool drop_e = v.Psit.size() == 0;  // ε = 0 form without the e row (see the header)
  const Eigen::MatrixXd Psit = drop_e ? Eigen::MatrixXd::Zero(n, n) : v.Psit;
  put(0, 0, -Pt + v.Qt + v.Rt - v.Zt + data.epsilon * Psit);  // Ỹ11
  put(0, 1, v.Zt);
  put(0, 5, Pt);
  put(0, 6, c7);
  put(0, 7, c7 - Pt);
  put(1, 1, -v.Qt - 2.0 * v.Zt);  // Ỹ22
  put(1, 2, v.Zt);
  put(1, 6, Pt * data.Ad.transpose());
  put(1, 7, Pt * data.Ad.transpose());
  put(2, 2, -v.Zt - v.Rt);  // Ỹ33
  put(3, 3, -Psit);         // Ỹ44
  put(3, 6, lambda * FtBt);
  put(3, 7, lambda * FtBt);
  put(4, 4, -v.gamma2 * Eigen::MatrixXd::Identity(p, p));
  put(4, 6, Dt.transpose());
  put(4, 7, Dt.transpose());
  put(5, 5, -I);
  put(6, 6, -Pt);
  put(7, 7, (v.Zt - 2.0 * Pt) / (data.tau_max * data.tau_max));
  if (!drop_e) return T;
  std::vector<int> keep;
  for (int r = 0; r < off[8]; ++r)
    if (r < off[3] || r >= off[4]) keep.push_back(r);
  Eigen::MatrixXd S(keep.size(), keep.size());
  for (size_t i = 0; i < keep.size(); ++i)
    for (size_t j = 0; j < keep.size(); ++j) S(i, j) = T(keep[i], keep[j]);
  return S;
}

LmiCertificate CheckLmi219(const Theorem21Data& data, const Lmi219Variables& v) {
  std::vector<std::pair<std::string, Eigen::MatrixXd>> blocks;
  for (double lambda : data.lambdas) blocks.emplace_back(LambdaName("-Phi", lambda), -AssembleLmi219(data, v, lambda));
  for (const auto& [name, X] : {std::pair<const char*, const Eigen::MatrixXd*>{"Pt", &v.Pt},
                                {"Qt", &v.Qt},
                                {"Rt", &v.Rt},
                                {"Zt", &v.Zt},
                                {"Psit", &v.Psit}})
    if (X->size() != 0 || std::string(name) != "Psit") blocks.emplace_back(name, *X);
  return FromBlocks(blocks, v.gamma2);
}

Eigen::MatrixXd AssembleAnalysisLmi(const Theorem21Data& data, const Eigen::Ref<const Eigen::MatrixXd>& K,
                                    const AnalysisVariables& v, double lambda) {
  const int n = data.n(), p = data.p();
  const bool drop_e = v.Psi.size() == 0;
  const Eigen::MatrixXd Psi = drop_e ? Eigen::MatrixXd::Zero(n, n) : v.Psi;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd Ac = data.A - lambda * data.B * K;
  const Eigen::MatrixXd Be = -lambda * data.B * K;
  const Eigen::MatrixXd Dt = data.Dtilde();
  std::vector<int> sizes = {n, n, n, n, p, n, n, n};
  std::vector<int> off(9, 0);
  for (int b = 0; b < 8; ++b) off[b + 1] = off[b] + sizes[b];
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(off[8], off[8]);
  auto put = [&](int i, int j, const Eigen::MatrixXd& blk) {
    T.block(off[i], off[j], sizes[i], sizes[j]) = blk;
    if (i != j) T.block(off[j], off[i], sizes[j], sizes[i]) = blk.transpose();
  };
  put(0, 0, -v.P + v.Q + v.R - v.Z + data.epsilon * Psi);
  put(0, 1, v.Z);
  put(0, 5, I);
  put(0, 6, Ac.transpose() * v.P);
  put(0, 7, (Ac - I).transpose() * v.Z);
  put(1, 1, -v.Q - 2.0 * v.Z);
  put(1, 2, v.Z);
  put(1, 6, data.Ad.transpose() * v.P);
  put(1, 7, data.Ad.transpose() * v.Z);
  put(2, 2, -v.Z - v.R);
  put(3, 3, -Psi);
  put(3, 6, Be.transpose() * v.P);
  put(3, 7, Be.transpose() * v.Z);
  put(4, 4, -v.gamma2 * Eigen::MatrixXd::Identity(p, p));
  put(4, 6, Dt.transpose() * v.P);
  put(4, 7, Dt.transpose() * v.Z);
  put(5, 5, -I);
  put(6, 6, -v.P);
  put(7, 7, -v.Z / (data.tau_max * data.tau_max));
  if (!drop_e) return T;
  std::vector<int> keep;
  for (int r = 0; r < off[8]; ++r)
    if (r < off[3] || r >= off[4]) keep.push_back(r);
  Eigen::MatrixXd S(keep.size(), keep.size());
  for (size_t i = 0; i < keep.size(); ++i)
    for (size_t j = 0; j < keep.size(); ++j) S(i, j) = T(keep[i], keep[j]);
  return S;
}

LmiCertificate CheckAnalysisLmi(const Theorem21Data& data, const Eigen::Ref<const Eigen::MatrixXd>& K,
                                const AnalysisVariables& v) {
  std::vector<std::pair<std::string, Eigen::MatrixXd>> blocks;
  for (double lambda : data.lambdas)
    blocks.emplace_back(LambdaName("-Phi_a", lambda), -AssembleAnalysisLmi(data, K, v, lambda));
  for (const auto& [name, X] : {std::pair<const char*, const Eigen::MatrixXd*>{"P", &v.P},
                                {"Q", &v.Q},
                                {"R", &v.R},
                                {"Z", &v.Z},
                                {"Psi", &v.Psi}})
    if (X->size() != 0 || std::string(name) != "Psi") blocks.emplace_back(name, *X);
  return FromBlocks(blocks, v.gamma2);
}

}  // namespace concord::gains
