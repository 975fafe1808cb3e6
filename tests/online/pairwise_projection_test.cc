// The pairwise projection (dense interior-point method) against an
// independent solver: our sparse interior-point QP (sparse_qp.h, CHOLMOD, a
// different formulation and linear algebra) on the same random problems —
// objectives within 1e-7 relative, every row met — and the
// closed-form projection onto one half-plane; an empty polyhedron must not
// be reported feasible; bad rows are rejected.
#include "concord/online/pairwise_projection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "concord/online/sparse_qp.h"

namespace concord::online {
namespace {

double RowValue(const PairwiseRow& r, const std::vector<Eigen::Vector2d>& u) {
  return r.a.dot(u[r.i]) + (r.j >= 0 ? r.c.dot(u[r.j]) : 0.0);
}

TEST(PairwiseProjection, OneHalfPlaneIsTheClosedFormProjection) {
  const std::vector<Eigen::Vector2d> nominal = {{1.0, 2.0}, {-0.5, 0.25}};
  const std::vector<PairwiseRow> rows = {{0, 1, {1.0, 1.0}, {-2.0, 0.5}, -1.0}};
  std::vector<Eigen::Vector2d> u(2);
  PairwiseProjector proj;
  ASSERT_EQ(proj.Setup(2, 1), Status::kSolved);
  const PairwiseProjectionResult r = proj.Solve(nominal, rows, u);
  ASSERT_EQ(r.status, Status::kSolved);
  // Projection of (û_0, û_1) onto {wᵀx ≤ b}: x = û − (wᵀû − b)/‖w‖² w.
  Eigen::Vector4d w(1.0, 1.0, -2.0, 0.5), x0(1.0, 2.0, -0.5, 0.25);
  const Eigen::Vector4d x = x0 - (w.dot(x0) + 1.0) / w.squaredNorm() * w;
  EXPECT_NEAR((u[0] - x.head<2>()).norm() + (u[1] - x.tail<2>()).norm(), 0.0, 1e-8);
  EXPECT_LE(r.max_violation, 0.0);
}

TEST(PairwiseProjection, MatchesTheInteriorPointQpOnRandomProblems) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  int solved = 0, max_iterations = 0;
  double worst_rel = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 6;
    const int m = 2 + static_cast<int>(rng() % 12);
    std::vector<Eigen::Vector2d> nominal(n);
    for (auto& x : nominal) x = {2 * uni(rng), 2 * uni(rng)};
    // A known interior point keeps the problem feasible: rows are drawn and
    // b set so that x_feas meets them with a random slack ≥ 0.05.
    std::vector<Eigen::Vector2d> x_feas(n);
    for (auto& x : x_feas) x = {0.5 * uni(rng), 0.5 * uni(rng)};
    std::vector<PairwiseRow> rows;
    for (int k = 0; k < m; ++k) {
      PairwiseRow r;
      r.i = static_cast<int>(rng() % n);
      r.j = (rng() % 3 == 0) ? -1 : static_cast<int>((r.i + 1 + rng() % (n - 1)) % n);
      r.a = {uni(rng), uni(rng)};
      if (r.j >= 0) r.c = -r.a;  // the ZBF pair shape: −Δpᵀu_i + Δpᵀu_j
      r.b = RowValue(r, x_feas) + 0.05 + 0.5 * (uni(rng) + 1.0);
      rows.push_back(r);
    }
    for (int i = 0; i < n; ++i)  // the box |u_c| ≤ 1
      for (int c = 0; c < 2; ++c) {
        Eigen::Vector2d e = Eigen::Vector2d::Zero();
        e[c] = 1.0;
        rows.push_back({i, -1, e, Eigen::Vector2d::Zero(), 1.0});
        rows.push_back({i, -1, -e, Eigen::Vector2d::Zero(), 1.0});
      }
    std::vector<Eigen::Vector2d> u(n);
    PairwiseProjector proj;
    ASSERT_EQ(proj.Setup(n, static_cast<int>(rows.size())), Status::kSolved);
    const PairwiseProjectionResult r = proj.Solve(nominal, rows, u);
    ASSERT_EQ(r.status, Status::kSolved) << "trial " << trial << " iterations " << r.iterations;
    max_iterations = std::max(max_iterations, r.iterations);
    for (const PairwiseRow& row : rows) EXPECT_LE(RowValue(row, u), row.b);
    double f = 0.0;
    for (int i = 0; i < n; ++i) f += 0.5 * (u[i] - nominal[i]).squaredNorm();

    SparseQpProblem qp;
    qp.P.resize(2 * n, 2 * n);
    qp.P.setIdentity();
    qp.q.resize(2 * n);
    qp.r = 0.0;
    for (int i = 0; i < n; ++i) qp.q.segment<2>(2 * i) = -nominal[i], qp.r += 0.5 * nominal[i].squaredNorm();
    std::vector<Eigen::Triplet<double>> t;
    qp.l.resize(static_cast<Eigen::Index>(rows.size()));
    qp.u.resize(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const PairwiseRow& row = rows[k];
      const int kk = static_cast<int>(k);
      t.emplace_back(kk, 2 * row.i, row.a.x());
      t.emplace_back(kk, 2 * row.i + 1, row.a.y());
      if (row.j >= 0) t.emplace_back(kk, 2 * row.j, row.c.x()), t.emplace_back(kk, 2 * row.j + 1, row.c.y());
      qp.l[kk] = -INFINITY;
      qp.u[kk] = row.b;
    }
    qp.A.resize(static_cast<Eigen::Index>(rows.size()), 2 * n);
    qp.A.setFromTriplets(t.begin(), t.end());
    SparseQpSolver solver;
    const SparseQpResult ref = solver.Solve(qp);
    ASSERT_EQ(ref.status, Status::kSolved) << ref.Summary();
    const double rel = std::abs(f - ref.objective) / std::max(1e-3, std::abs(ref.objective));
    worst_rel = std::max(worst_rel, rel);
    EXPECT_LE(rel, 1e-7) << "trial " << trial << ": " << f << " vs " << ref.objective;
    ++solved;
  }
  std::printf("random problems %d, worst relative objective difference %.3g, most iterations %d\n", solved, worst_rel,
              max_iterations);
}

TEST(PairwiseProjection, EmptyPolyhedronIsNotReportedFeasible) {
  // u_0x − u_1x ≤ −1 and u_1x − u_0x ≤ −1 cannot both hold.
  const std::vector<Eigen::Vector2d> nominal = {{0.0, 0.0}, {0.0, 0.0}};
  const std::vector<PairwiseRow> rows = {{0, 1, {1.0, 0.0}, {-1.0, 0.0}, -1.0}, {1, 0, {1.0, 0.0}, {-1.0, 0.0}, -1.0}};
  std::vector<Eigen::Vector2d> u(2);
  PairwiseProjector proj;
  ASSERT_EQ(proj.Setup(2, 2), Status::kSolved);
  const PairwiseProjectionResult r = proj.Solve(nominal, rows, u);
  EXPECT_NE(r.status, Status::kSolved);
  EXPECT_NE(r.status, Status::kSolvedInaccurate);
  EXPECT_GT(r.max_violation, 0.0);
}

TEST(PairwiseProjection, RejectsBadRows) {
  const std::vector<Eigen::Vector2d> nominal = {{0.0, 0.0}, {0.0, 0.0}};
  std::vector<Eigen::Vector2d> u(2);
  PairwiseProjector proj;
  ASSERT_EQ(proj.Setup(2, 1), Status::kSolved);
  for (const PairwiseRow& bad : {PairwiseRow{2, -1, {1.0, 0.0}, {}, 0.0}, PairwiseRow{0, 0, {1.0, 0.0}, {}, 0.0},
                                 PairwiseRow{0, -1, {0.0, 0.0}, {}, 0.0}, PairwiseRow{0, 1, {NAN, 0.0}, {}, 0.0}}) {
    const std::vector<PairwiseRow> rows = {bad};
    EXPECT_EQ(proj.Solve(nominal, rows, u).status, Status::kInvalidInput);
  }
  // More agents or rows than reserved.
  const std::vector<Eigen::Vector2d> three(3, Eigen::Vector2d::Zero());
  std::vector<Eigen::Vector2d> u3(3);
  EXPECT_EQ(proj.Solve(three, {}, u3).status, Status::kInvalidInput);
}

}  // namespace
}  // namespace concord::online
