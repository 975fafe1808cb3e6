#include "internal/dual_projection.h"

#include <cstdint>
#include <unordered_map>
#include <utility>

namespace concord::design::internal {

DualProjection::DualProjection(const SdpProblem& problem) : p_(problem) {
  const int m = problem.num_variables();
  // Gram matrix from the entries shared by F_i and F_j (an off-diagonal
  // upper-triangle entry stands for two entries of the symmetric matrix).
  std::unordered_map<std::uint64_t, std::vector<std::pair<int, double>>> at;
  for (int i = 1; i <= m; ++i) {
    for (const SdpEntry& e : problem.F[i].entries) {
      const std::uint64_t key = (static_cast<std::uint64_t>(e.block) << 42) |
                                (static_cast<std::uint64_t>(e.row) << 21) | static_cast<std::uint64_t>(e.col);
      at[key].push_back({i - 1, e.value});
    }
  }
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(m, m);
  for (const auto& [key, list] : at) {
    const bool diag = ((key >> 21) & ((1u << 21) - 1)) == (key & ((1u << 21) - 1));
    const double w = diag ? 1.0 : 2.0;
    for (const auto& [i, a] : list) {
      for (const auto& [j, b] : list) G(i, j) += w * a * b;
    }
  }
  // A tiny shift keeps linearly dependent F_i (a singular G) solvable.
  const double shift = 1e-14 * std::max(1.0, G.diagonal().maxCoeff());
  ldlt_.compute(G + shift * Eigen::MatrixXd::Identity(m, m));
  ok_ = ldlt_.info() == Eigen::Success;
}

Eigen::VectorXd DualProjection::Residual(const std::vector<Eigen::MatrixXd>& X) const {
  const int m = p_.num_variables();
  Eigen::VectorXd r(m);
  for (int i = 1; i <= m; ++i) {
    long double s = 0.0L;
    for (const SdpEntry& e : p_.F[i].entries) {
      const Eigen::MatrixXd& B = X[e.block];
      s += e.row == e.col ? static_cast<long double>(e.value) * B(e.row, e.row)
                          : static_cast<long double>(e.value) *
                                (static_cast<long double>(B(e.row, e.col)) + static_cast<long double>(B(e.col, e.row)));
    }
    r(i - 1) = static_cast<double>(s - static_cast<long double>(p_.c(i - 1)));
  }
  return r;
}

bool DualProjection::Project(std::vector<Eigen::MatrixXd>& X, int passes) const {
  if (!ok_) return false;
  const int m = p_.num_variables();
  for (int pass = 0; pass < passes; ++pass) {
    const Eigen::VectorXd lambda = ldlt_.solve(Residual(X));
    if (!lambda.allFinite()) return false;
    for (int i = 1; i <= m; ++i) {
      const double l = lambda(i - 1);
      if (l == 0.0) continue;
      for (const SdpEntry& e : p_.F[i].entries) {
        X[e.block](e.row, e.col) -= l * e.value;
        if (e.row != e.col) X[e.block](e.col, e.row) -= l * e.value;
      }
    }
  }
  return true;
}

}  // namespace concord::design::internal
