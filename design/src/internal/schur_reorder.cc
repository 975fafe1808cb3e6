#include "internal/schur_reorder.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace concord::design::internal {

int SchurBlockSize(const Eigen::Ref<const Eigen::MatrixXd>& T, int i) {
  return (i + 1 < T.rows() && T(i + 1, i) != 0.0) ? 2 : 1;
}

std::vector<int> SchurBlockStarts(const Eigen::Ref<const Eigen::MatrixXd>& T) {
  std::vector<int> starts;
  for (int i = 0; i < T.rows(); i += SchurBlockSize(T, i)) starts.push_back(i);
  return starts;
}

void SchurBlockEigenvalue(const Eigen::Ref<const Eigen::MatrixXd>& T, int i, double* re, double* im) {
  if (SchurBlockSize(T, i) == 1) {
    *re = T(i, i);
    *im = 0.0;
    return;
  }
  const double a = T(i, i), b = T(i, i + 1), c = T(i + 1, i), d = T(i + 1, i + 1);
  const double half_diff = 0.5 * (a - d);
  const double disc = half_diff * half_diff + b * c;
  *re = 0.5 * (a + d);
  *im = disc < 0.0 ? std::sqrt(-disc) : 0.0;
}

double SwapSchurBlocks(Eigen::MatrixXd& T, Eigen::MatrixXd& U, int k, int p, int q) {
  const int n = static_cast<int>(T.rows());
  const int s = p + q;
  const double local_norm = T.block(k, k, s, s).norm();
  if (p == 1 && q == 1) {
    const double t11 = T(k, k), t22 = T(k + 1, k + 1);
    const double f = T(k, k + 1), g = t22 - t11;
    const double r = std::hypot(f, g);
    if (r == 0.0) return 0.0;  // identical 1×1 blocks and no coupling: nothing to swap
    const double cs = f / r, sn = g / r;
    Eigen::Matrix2d G;
    G << cs, -sn, sn, cs;  // first column ∝ [t12; t22 − t11], the eigenvector of t22
    T.block(k, k, 2, n - k) = G.transpose() * T.block(k, k, 2, n - k);
    T.block(0, k, k + 2, 2) = T.block(0, k, k + 2, 2) * G;
    U.middleCols(k, 2) = U.middleCols(k, 2) * G;
    const double err = std::abs(T(k + 1, k)) / std::max(local_norm, std::numeric_limits<double>::min());
    T(k + 1, k) = 0.0;
    T(k, k) = t22;
    T(k + 1, k + 1) = t11;
    return err;
  }
  // Sylvester equation T11 X − X T22 = −T12 through its Kronecker form
  // (I_q ⊗ T11 − T22ᵀ ⊗ I_p) vec X = −vec T12 (at most 4×4).
  const Eigen::MatrixXd T11 = T.block(k, k, p, p);
  const Eigen::MatrixXd T12 = T.block(k, k + p, p, q);
  const Eigen::MatrixXd T22 = T.block(k + p, k + p, q, q);
  Eigen::MatrixXd kron = Eigen::MatrixXd::Zero(p * q, p * q);
  for (int j = 0; j < q; ++j) {
    kron.block(j * p, j * p, p, p) += T11;
    for (int l = 0; l < q; ++l) kron.block(j * p, l * p, p, p) -= T22(l, j) * Eigen::MatrixXd::Identity(p, p);
  }
  Eigen::VectorXd rhs(p * q);
  for (int j = 0; j < q; ++j) rhs.segment(j * p, p) = -T12.col(j);
  // No rank test: in badly scaled forms (CAREX 4.4: ‖T‖ ~ 1e11) a relative
  // pivot threshold declares well-separated blocks singular. Only an exactly
  // singular system or a non-finite solution rejects the swap; the backward
  // error below measures its quality.
  Eigen::FullPivLU<Eigen::MatrixXd> lu(kron);
  if (!(lu.maxPivot() > 0.0) || lu.matrixLU().diagonal().cwiseAbs().minCoeff() == 0.0)
    return std::numeric_limits<double>::infinity();
  const Eigen::VectorXd x = lu.solve(rhs);
  if (!x.allFinite()) return std::numeric_limits<double>::infinity();
  Eigen::MatrixXd Z(s, q);
  for (int j = 0; j < q; ++j) Z.col(j).head(p) = x.segment(j * p, p);
  Z.bottomRows(q).setIdentity();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(Z);
  const Eigen::MatrixXd Qm = qr.householderQ() * Eigen::MatrixXd::Identity(s, s);
  T.block(k, k, s, n - k) = Qm.transpose() * T.block(k, k, s, n - k);
  T.block(0, k, k + s, s) = T.block(0, k, k + s, s) * Qm;
  U.middleCols(k, s) = U.middleCols(k, s) * Qm;
  const double err = T.block(k + q, k, p, q).norm() / std::max(local_norm, std::numeric_limits<double>::min());
  T.block(k + q, k, p, q).setZero();
  // A block of size 2 that came out with real eigenvalues stays a 2×2 block
  // (its subdiagonal entry is kept): the selection uses its real part.
  return err;
}

SchurReorderResult ReorderSchur(Eigen::MatrixXd& T, Eigen::MatrixXd& U,
                                const std::function<bool(double re, double im)>& select) {
  SchurReorderResult result;
  const int n = static_cast<int>(T.rows());
  int ks = 0;  // rows [0, ks) hold the selected blocks
  int i = 0;
  while (i < n) {
    const int size = SchurBlockSize(T, i);
    double re = 0.0, im = 0.0;
    SchurBlockEigenvalue(T, i, &re, &im);
    if (select(re, im)) {
      int pos = i;
      while (pos > ks) {
        const int prev = (pos - 2 >= ks && T(pos - 1, pos - 2) != 0.0) ? 2 : 1;
        const double err = SwapSchurBlocks(T, U, pos - prev, prev, size);
        ++result.num_swaps;
        if (!std::isfinite(err)) {
          result.num_selected = ks;
          return result;
        }
        result.max_swap_error = std::max(result.max_swap_error, err);
        pos -= prev;
      }
      ks += size;
    }
    i += size;
  }
  result.num_selected = ks;
  result.ok = true;
  return result;
}

bool ComputeRealSchur(const Eigen::Ref<const Eigen::MatrixXd>& M, Eigen::MatrixXd* T, Eigen::MatrixXd* U) {
  Eigen::RealSchur<Eigen::MatrixXd> schur(M, /*computeU=*/true);
  if (schur.info() != Eigen::Success) {  // Eigen's default is 40 iterations per row
    schur.setMaxIterations(400 * std::max<Eigen::Index>(1, M.rows()));
    schur.compute(M, /*computeU=*/true);
    if (schur.info() != Eigen::Success) return false;
  }
  *T = schur.matrixT();
  *U = schur.matrixU();
  const int n = static_cast<int>(T->rows());
  for (int j = 0; j < n; ++j)
    for (int i = j + 2; i < n; ++i) (*T)(i, j) = 0.0;
  // A proper real Schur form has no two consecutive nonzero subdiagonal entries.
  for (int i = 0; i + 2 < n; ++i)
    if ((*T)(i + 1, i) != 0.0 && (*T)(i + 2, i + 1) != 0.0) return false;
  return true;
}

}  // namespace concord::design::internal
