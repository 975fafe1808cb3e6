#include "concord/design/sdp_problem.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace concord::design {

void SdpMatrix::Canonicalize() {
  std::sort(entries.begin(), entries.end(), [](const SdpEntry& a, const SdpEntry& b) {
    if (a.block != b.block) return a.block < b.block;
    if (a.row != b.row) return a.row < b.row;
    return a.col < b.col;
  });
  std::vector<SdpEntry> merged;
  merged.reserve(entries.size());
  for (const SdpEntry& e : entries) {
    if (!merged.empty() && merged.back().block == e.block && merged.back().row == e.row && merged.back().col == e.col) {
      merged.back().value += e.value;
    } else {
      merged.push_back(e);
    }
  }
  merged.erase(std::remove_if(merged.begin(), merged.end(), [](const SdpEntry& e) { return e.value == 0.0; }),
               merged.end());
  entries = std::move(merged);
}

int SdpProblem::total_dimension() const {
  int n = 0;
  for (int s : block_sizes) n += std::abs(s);
  return n;
}

void SdpProblem::Validate() const {
  const int m = num_variables();
  if (static_cast<int>(F.size()) != m + 1) {
    std::ostringstream os;
    os << "SdpProblem expects F of size m + 1 = " << m + 1 << ", got " << F.size();
    throw std::invalid_argument(os.str());
  }
  if (block_sizes.empty()) throw std::invalid_argument("SdpProblem expects at least one block");
  for (size_t b = 0; b < block_sizes.size(); ++b) {
    if (block_sizes[b] == 0) {
      throw std::invalid_argument("SdpProblem.block_sizes[" + std::to_string(b) + "] is 0; expects a non-zero size");
    }
  }
  for (int i = 0; i < m; ++i) {
    if (!std::isfinite(c(i))) {
      throw std::invalid_argument("SdpProblem.c(" + std::to_string(i) + ") is not finite");
    }
  }
  for (int i = 0; i <= m; ++i) {
    for (const SdpEntry& e : F[i].entries) {
      std::ostringstream os;
      os << "SdpProblem F_" << i << " entry (block " << e.block + 1 << ", " << e.row + 1 << ", " << e.col + 1 << ")";
      if (e.block < 0 || e.block >= num_blocks()) throw std::invalid_argument(os.str() + ": block out of range");
      const int n = std::abs(block_sizes[e.block]);
      if (e.row < 0 || e.col < 0 || e.row >= n || e.col >= n) {
        throw std::invalid_argument(os.str() + ": index out of range for a block of size " + std::to_string(n));
      }
      if (e.row > e.col) throw std::invalid_argument(os.str() + ": expects row ≤ col (upper triangle)");
      if (block_sizes[e.block] < 0 && e.row != e.col) {
        throw std::invalid_argument(os.str() + ": off-diagonal entry in a diagonal block");
      }
      if (!std::isfinite(e.value)) throw std::invalid_argument(os.str() + ": value is not finite");
    }
  }
}

Eigen::MatrixXd SdpProblem::DenseBlock(int i, int b) const {
  const int n = std::abs(block_sizes[b]);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  for (const SdpEntry& e : F[i].entries) {
    if (e.block != b) continue;
    M(e.row, e.col) += e.value;
    if (e.row != e.col) M(e.col, e.row) += e.value;
  }
  return M;
}

std::vector<Eigen::MatrixXd> SdpProblem::EvaluateLinear(const Eigen::Ref<const Eigen::VectorXd>& d) const {
  std::vector<Eigen::MatrixXd> out;
  for (int s : block_sizes) out.push_back(Eigen::MatrixXd::Zero(std::abs(s), std::abs(s)));
  for (int i = 1; i <= num_variables(); ++i) {
    const double di = d(i - 1);
    if (di == 0.0) continue;
    for (const SdpEntry& e : F[i].entries) {
      out[e.block](e.row, e.col) += di * e.value;
      if (e.row != e.col) out[e.block](e.col, e.row) += di * e.value;
    }
  }
  return out;
}

std::vector<Eigen::MatrixXd> SdpProblem::EvaluateF(const Eigen::Ref<const Eigen::VectorXd>& y) const {
  std::vector<Eigen::MatrixXd> out = EvaluateLinear(y);
  for (const SdpEntry& e : F[0].entries) {
    out[e.block](e.row, e.col) -= e.value;
    if (e.row != e.col) out[e.block](e.col, e.row) -= e.value;
  }
  return out;
}

double SdpProblem::InnerProduct(int i, const std::vector<Eigen::MatrixXd>& X) const {
  double s = 0.0;
  for (const SdpEntry& e : F[i].entries) {
    const Eigen::MatrixXd& B = X[e.block];
    s += e.row == e.col ? e.value * B(e.row, e.row) : e.value * (B(e.row, e.col) + B(e.col, e.row));
  }
  return s;
}

double MinEigenvalue(const std::vector<Eigen::MatrixXd>& blocks) {
  double lo = std::numeric_limits<double>::infinity();
  for (const Eigen::MatrixXd& B : blocks) {
    if (B.size() == 0) continue;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (B + B.transpose()), Eigen::EigenvaluesOnly);
    lo = std::min(lo, es.eigenvalues()(0));
  }
  return lo;
}

bool DimacsErrors::Within(double tol, double tol_cone) const {
  return err[0] <= tol && err[1] <= tol_cone && err[2] <= tol && err[3] <= tol_cone && std::abs(err[4]) <= tol &&
         std::abs(err[5]) <= tol;
}

DimacsErrors ComputeDimacsErrors(const SdpProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& y,
                                 const std::vector<Eigen::MatrixXd>& Z, const std::vector<Eigen::MatrixXd>& X) {
  const int m = problem.num_variables();
  DimacsErrors d;
  const double c1 = 1.0 + problem.c.lpNorm<1>();
  double f0_1 = 0.0;
  for (const SdpEntry& e : problem.F[0].entries) f0_1 += (e.row == e.col ? 1.0 : 2.0) * std::abs(e.value);
  f0_1 += 1.0;
  Eigen::VectorXd r(m);
  for (int i = 1; i <= m; ++i) r(i - 1) = problem.InnerProduct(i, X) - problem.c(i - 1);
  d.err[0] = r.norm() / c1;
  d.err[1] = std::max(0.0, -MinEigenvalue(X)) / c1;
  std::vector<Eigen::MatrixXd> Fy = problem.EvaluateF(y);
  double res = 0.0;
  for (size_t b = 0; b < Fy.size(); ++b) res += (Fy[b] - Z[b]).squaredNorm();
  d.err[2] = std::sqrt(res) / f0_1;
  d.err[3] = std::max(0.0, -MinEigenvalue(Z)) / f0_1;
  const double pobj = problem.c.dot(y);
  const double dobj = problem.InnerProduct(0, X);
  const double denom = 1.0 + std::abs(pobj) + std::abs(dobj);
  d.err[4] = (pobj - dobj) / denom;
  double xz = 0.0;
  for (size_t b = 0; b < X.size(); ++b) xz += (X[b].array() * Z[b].array()).sum();
  d.err[5] = xz / denom;
  return d;
}

}  // namespace concord::design
