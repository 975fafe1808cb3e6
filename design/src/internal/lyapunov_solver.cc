#include "internal/lyapunov_solver.h"

#include <Eigen/Dense>
#include <vector>

#include "internal/schur_reorder.h"

namespace concord::design::internal {
namespace {

// Solves the small system (si·sj ≤ 4 unknowns) for Y (si×sj):
// continuous: Tiiᵀ Y + Y Tjj = F; discrete: Tiiᵀ Y Tjj − Y = F.
bool SolveSmall(const Eigen::Ref<const Eigen::MatrixXd>& Tii, const Eigen::Ref<const Eigen::MatrixXd>& Tjj,
                const Eigen::Ref<const Eigen::MatrixXd>& F, bool discrete, Eigen::Ref<Eigen::MatrixXd> Y) {
  const int si = static_cast<int>(Tii.rows()), sj = static_cast<int>(Tjj.rows());
  if (si == 1 && sj == 1) {
    const double d = discrete ? Tii(0, 0) * Tjj(0, 0) - 1.0 : Tii(0, 0) + Tjj(0, 0);
    if (d == 0.0) return false;
    Y(0, 0) = F(0, 0) / d;
    return true;
  }
  // vec(Tiiᵀ Y) = (I ⊗ Tiiᵀ) vec Y; vec(Y Tjj) = (Tjjᵀ ⊗ I) vec Y;
  // vec(Tiiᵀ Y Tjj) = (Tjjᵀ ⊗ Tiiᵀ) vec Y.
  const int s = si * sj;
  Eigen::Matrix4d K = Eigen::Matrix4d::Zero();
  for (int b = 0; b < sj; ++b)
    for (int a = 0; a < sj; ++a)
      for (int r = 0; r < si; ++r)
        for (int c = 0; c < si; ++c) {
          double v;
          if (discrete) {
            v = Tjj(a, b) * Tii(c, r) - ((a == b && r == c) ? 1.0 : 0.0);
          } else {
            v = (a == b ? Tii(c, r) : 0.0) + (r == c ? Tjj(a, b) : 0.0);
          }
          K(b * si + r, a * si + c) = v;
        }
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  for (int b = 0; b < sj; ++b)
    for (int r = 0; r < si; ++r) rhs(b * si + r) = F(r, b);
  // No rank test: a relative pivot threshold rejects well-separated blocks of
  // badly scaled forms (CAREX 4.4, ‖T‖ ~ 1e11, has 2×2 blocks with entries of
  // very different size). Only an exactly zero pivot or a non-finite solution
  // counts as singular; the Newton step that uses Z is checked by its residual.
  Eigen::FullPivLU<Eigen::MatrixXd> lu(K.topLeftCorner(s, s));
  if (lu.matrixLU().diagonal().cwiseAbs().minCoeff() == 0.0) return false;
  const Eigen::VectorXd x = lu.solve(rhs.head(s));
  if (!x.allFinite()) return false;
  for (int b = 0; b < sj; ++b)
    for (int r = 0; r < si; ++r) Y(r, b) = x(b * si + r);
  return true;
}

}  // namespace

bool SolveQuasiTriangularLyapunov(const Eigen::Ref<const Eigen::MatrixXd>& T,
                                  const Eigen::Ref<const Eigen::MatrixXd>& C, Eigen::MatrixXd* Z) {
  const int n = static_cast<int>(T.rows());
  Z->setZero(n, n);
  const std::vector<int> starts = SchurBlockStarts(T);
  Eigen::MatrixXd F;
  for (int cj : starts) {
    const int sj = SchurBlockSize(T, cj);
    // Column block j: Tᵀ Z_j + Z_j T_jj = C_j − Z_{<j} T_{<j,j}.
    F = C.middleCols(cj, sj);
    if (cj > 0) F.noalias() -= Z->leftCols(cj) * T.block(0, cj, cj, sj);
    for (int ri : starts) {
      const int si = SchurBlockSize(T, ri);
      Eigen::MatrixXd rhs = F.middleRows(ri, si);
      if (ri > 0) rhs.noalias() -= T.block(0, ri, ri, si).transpose() * Z->block(0, cj, ri, sj);
      if (!SolveSmall(T.block(ri, ri, si, si), T.block(cj, cj, sj, sj), rhs, false, Z->block(ri, cj, si, sj)))
        return false;
    }
  }
  return true;
}

bool SolveQuasiTriangularStein(const Eigen::Ref<const Eigen::MatrixXd>& T, const Eigen::Ref<const Eigen::MatrixXd>& C,
                               Eigen::MatrixXd* Z) {
  const int n = static_cast<int>(T.rows());
  Z->setZero(n, n);
  const std::vector<int> starts = SchurBlockStarts(T);
  Eigen::MatrixXd F, W;
  for (int cj : starts) {
    const int sj = SchurBlockSize(T, cj);
    const Eigen::MatrixXd Tjj = T.block(cj, cj, sj, sj);
    // Column block j: Tᵀ Z_j Tjj − Z_j = C_j − Tᵀ Z_{<j} T_{<j,j}.
    F = C.middleCols(cj, sj);
    if (cj > 0) {
      W.noalias() = Z->leftCols(cj) * T.block(0, cj, cj, sj);
      F.noalias() -= T.transpose() * W;
    }
    for (int ri : starts) {
      const int si = SchurBlockSize(T, ri);
      Eigen::MatrixXd rhs = F.middleRows(ri, si);
      if (ri > 0) rhs.noalias() -= (T.block(0, ri, ri, si).transpose() * Z->block(0, cj, ri, sj)) * Tjj;
      if (!SolveSmall(T.block(ri, ri, si, si), Tjj, rhs, true, Z->block(ri, cj, si, sj))) return false;
    }
  }
  return true;
}

bool SolveContinuousLyapunov(const Eigen::Ref<const Eigen::MatrixXd>& F, const Eigen::Ref<const Eigen::MatrixXd>& C,
                             Eigen::MatrixXd* X) {
  Eigen::MatrixXd T, U;
  if (!ComputeRealSchur(F, &T, &U)) return false;
  const Eigen::MatrixXd Ct = U.transpose() * C * U;
  Eigen::MatrixXd Z;
  if (!SolveQuasiTriangularLyapunov(T, Ct, &Z)) return false;
  *X = U * Z * U.transpose();
  *X = 0.5 * (*X + X->transpose()).eval();
  return true;
}

bool SolveDiscreteLyapunov(const Eigen::Ref<const Eigen::MatrixXd>& F, const Eigen::Ref<const Eigen::MatrixXd>& C,
                           Eigen::MatrixXd* X) {
  Eigen::MatrixXd T, U;
  if (!ComputeRealSchur(F, &T, &U)) return false;
  const Eigen::MatrixXd Ct = U.transpose() * C * U;
  Eigen::MatrixXd Z;
  if (!SolveQuasiTriangularStein(T, Ct, &Z)) return false;
  *X = U * Z * U.transpose();
  *X = 0.5 * (*X + X->transpose()).eval();
  return true;
}

}  // namespace concord::design::internal
