// The private building blocks of the Riccati solvers: real Schur reordering
// (design/src/internal/schur_reorder) and the Bartels–Stewart Lyapunov and
// Stein solvers (design/src/internal/lyapunov_solver). Seeded random
// matrices; tolerances scaled by machine epsilon and the matrix norm.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "design/src/internal/lyapunov_solver.h"
#include "design/src/internal/schur_reorder.h"

namespace concord::design::internal {
namespace {

using Mat = Eigen::MatrixXd;
constexpr double kEps = std::numeric_limits<double>::epsilon();

Mat RandomMatrix(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> d(0.0, 1.0);
  Mat M(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) M(i, j) = d(gen);
  return M;
}

class SchurReorderTest : public ::testing::TestWithParam<int> {};

TEST_P(SchurReorderTest, MovesLeftHalfPlaneFirstAndKeepsTheSimilarity) {
  const int n = GetParam();
  const Mat M = RandomMatrix(n, 1234u + n);
  Mat T, U;
  ASSERT_TRUE(ComputeRealSchur(M, &T, &U));
  const Eigen::VectorXcd before = M.eigenvalues();
  const int expected = static_cast<int>((before.real().array() < 0.0).count());
  const SchurReorderResult r = ReorderSchur(T, U, [](double re, double) { return re < 0.0; });
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.num_selected, expected);
  const double scale = M.norm();
  EXPECT_LE((U * T * U.transpose() - M).norm(), 100 * n * kEps * scale);
  EXPECT_LE((U.transpose() * U - Mat::Identity(n, n)).norm(), 100 * n * kEps);
  EXPECT_LE(r.max_swap_error, 100 * kEps);
  // Quasi-triangular: nothing below the subdiagonal, no two consecutive
  // subdiagonal entries; the selected blocks first.
  for (int j = 0; j < n; ++j)
    for (int i = j + 2; i < n; ++i) EXPECT_EQ(T(i, j), 0.0);
  int i = 0;
  for (int start : SchurBlockStarts(T)) {
    double re, im;
    SchurBlockEigenvalue(T, start, &re, &im);
    EXPECT_EQ(re < 0.0, start < r.num_selected) << "block at " << start;
    i = start;
  }
  (void)i;
  // The eigenvalues are preserved.
  Eigen::VectorXcd after = T.eigenvalues();
  auto key = [](const std::complex<double>& a, const std::complex<double>& b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  };
  std::vector<std::complex<double>> x(before.data(), before.data() + n), y(after.data(), after.data() + n);
  std::sort(x.begin(), x.end(), key);
  std::sort(y.begin(), y.end(), key);
  for (int k = 0; k < n; ++k) EXPECT_LE(std::abs(x[k] - y[k]), 1e-10 * scale) << k;
}

INSTANTIATE_TEST_SUITE_P(Sizes, SchurReorderTest, ::testing::Values(5, 12, 40, 90));

TEST(SchurSwap, TwoByTwoBlocksSwapBothWays) {
  // A complex pair (−1 ± 2i) behind a real eigenvalue 3, and the reverse.
  Mat T(3, 3);
  T << 3.0, 1.0, 2.0, 0.0, -1.0, 4.0, 0.0, -1.0, -1.0;
  Mat U = Mat::Identity(3, 3);
  const Mat M = T;
  const double err = SwapSchurBlocks(T, U, 0, 1, 2);
  EXPECT_LE(err, 10 * kEps);
  EXPECT_EQ(SchurBlockSize(T, 0), 2);
  EXPECT_NEAR(T(2, 2), 3.0, 1e-14);
  double re, im;
  SchurBlockEigenvalue(T, 0, &re, &im);
  EXPECT_NEAR(re, -1.0, 1e-14);
  EXPECT_NEAR(im, 2.0, 1e-14);
  EXPECT_LE((U * T * U.transpose() - M).norm(), 10 * kEps * M.norm());
  const double err2 = SwapSchurBlocks(T, U, 0, 2, 1);
  EXPECT_LE(err2, 10 * kEps);
  EXPECT_NEAR(T(0, 0), 3.0, 1e-14);
  EXPECT_LE((U * T * U.transpose() - M).norm(), 10 * kEps * M.norm());
}

class LyapunovTest : public ::testing::TestWithParam<int> {};

TEST_P(LyapunovTest, ContinuousAndDiscreteResiduals) {
  const int n = GetParam();
  Mat F = RandomMatrix(n, 77u + n);
  const double abscissa = F.eigenvalues().real().maxCoeff();
  F -= (abscissa + 1.0) * Mat::Identity(n, n);  // Hurwitz
  Mat C = RandomMatrix(n, 99u + n);
  C = (C + C.transpose()).eval();
  Mat X;
  ASSERT_TRUE(SolveContinuousLyapunov(F, C, &X));
  EXPECT_LE((F.transpose() * X + X * F - C).norm(), 1e3 * n * kEps * (F.norm() * X.norm() + C.norm()));
  const double radius = F.eigenvalues().cwiseAbs().maxCoeff();
  const Mat Fd = F / (1.5 * radius);  // Schur stable
  ASSERT_TRUE(SolveDiscreteLyapunov(Fd, C, &X));
  EXPECT_LE((Fd.transpose() * X * Fd - X - C).norm(), 1e3 * n * kEps * (X.norm() + C.norm()));
}

INSTANTIATE_TEST_SUITE_P(Sizes, LyapunovTest, ::testing::Values(1, 2, 7, 30, 80));

TEST(Lyapunov, SingularEquationIsReported) {
  Mat F = Mat::Zero(2, 2);  // λ_i + λ_j = 0
  Mat X;
  EXPECT_FALSE(SolveContinuousLyapunov(F, Mat::Identity(2, 2), &X));
  EXPECT_FALSE(SolveDiscreteLyapunov(Mat::Identity(2, 2), Mat::Identity(2, 2), &X));  // λ_i λ_j = 1
}

}  // namespace
}  // namespace concord::design::internal
