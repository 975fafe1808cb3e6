// The per-agent QP (6.24) solver against brute-force enumeration of active
// sets (support/qp2d_enumeration.h, shared with fuzz/fuzz_dense_qp2d.cc).
#include "concord/online/dense_qp2d.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "support/qp2d_enumeration.h"

namespace concord::online {
namespace {

using Instance = concord::testing::Qp2dInstance;

std::optional<Eigen::Vector2d> Enumerate(const Instance& q, double shift, double tol) {
  return concord::testing::EnumerateQp2d(q, shift, tol);
}
double EnumerateMinimalSlack(const Instance& q) { return concord::testing::EnumerateQp2dMinimalSlack(q); }

Instance RandomInstance(std::mt19937_64& rng, int max_rows) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Instance q;
  q.u_nom = {6 * u01(rng) - 3, 6 * u01(rng) - 3};
  q.box = {0.3 + 2 * u01(rng), 0.3 + 2 * u01(rng)};
  const int m = static_cast<int>(u01(rng) * (max_rows + 1));
  for (int k = 0; k < m; ++k) {
    const double ang = 2 * M_PI * u01(rng);
    const double len = 0.05 + 3 * u01(rng);
    q.a.emplace_back(len * std::cos(ang), len * std::sin(ang));
    q.b.push_back(len * (2.3 * u01(rng) - 0.7));  // offset in [−0.7, 1.6] along the unit normal
  }
  return q;
}

TEST(DenseQp2d, MatchesEnumerationOnRandomQps) {
  std::mt19937_64 rng(20261213);
  int feasible = 0, infeasible = 0, checked_slack = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    const Instance q = RandomInstance(rng, 30);
    const DenseQp2dResult r = SolveDenseQp2d(q.u_nom, q.a, q.b, q.box);
    const auto ref = Enumerate(q, 0.0, 1e-11);
    ASSERT_EQ(ref.has_value(), r.status == Status::kSolved) << "trial " << trial << " m=" << q.a.size();
    if (ref) {
      ++feasible;
      const double f = 0.5 * (r.u - q.u_nom).squaredNorm();
      const double f_ref = 0.5 * (*ref - q.u_nom).squaredNorm();
      EXPECT_LE(std::abs(f - f_ref), 1e-12 * (1.0 + f_ref)) << "trial " << trial;
      EXPECT_LE((r.u - *ref).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + ref->norm())) << "trial " << trial;
      EXPECT_LE(r.kkt_residual, 1e-12 * (1.0 + q.u_nom.norm())) << "trial " << trial;
      EXPECT_LE(r.max_violation, 1e-12 * (1.0 + q.u_nom.norm())) << "trial " << trial;
      EXPECT_FALSE(r.fell_back);
    } else {
      ++infeasible;
      EXPECT_EQ(r.status, Status::kPrimalInfeasible);
      EXPECT_TRUE(r.fell_back);
      EXPECT_GT(r.slack, 0.0);
      // The box stays hard in the fallback.
      EXPECT_LE(r.u.cwiseAbs().x(), q.box.x());
      EXPECT_LE(r.u.cwiseAbs().y(), q.box.y());
      if (q.a.size() <= 16) {
        ++checked_slack;
        const double s_ref = EnumerateMinimalSlack(q);
        EXPECT_NEAR(r.slack, s_ref, 1e-11 * (1.0 + s_ref)) << "trial " << trial;
        // Every shifted half-plane holds at the returned point.
        for (std::size_t k = 0; k < q.a.size(); ++k) {
          EXPECT_LE(q.a[k].dot(r.u) - q.b[k], r.slack * q.a[k].norm() + 1e-11) << "trial " << trial;
        }
      }
    }
  }
  // Both classes must be well represented, else the test proves little.
  std::printf("feasible %d infeasible %d slack-checked %d\n", feasible, infeasible, checked_slack);
  EXPECT_GT(feasible, 1500);
  EXPECT_GT(infeasible, 1500);
  EXPECT_GT(checked_slack, 300);
}

// Up to 60 rows (the solver keeps at most 24 working rows before it
// continues in index order): same reference, fewer trials (enumeration is O(m³)).
TEST(DenseQp2d, MatchesEnumerationWithManyRows) {
  std::mt19937_64 rng(424242);
  int feasible = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Instance q = RandomInstance(rng, 60);
    const DenseQp2dResult r = SolveDenseQp2d(q.u_nom, q.a, q.b, q.box);
    const auto ref = Enumerate(q, 0.0, 1e-11);
    ASSERT_EQ(ref.has_value(), r.status == Status::kSolved) << "trial " << trial << " m=" << q.a.size();
    if (!ref) continue;
    ++feasible;
    const double f = 0.5 * (r.u - q.u_nom).squaredNorm();
    const double f_ref = 0.5 * (*ref - q.u_nom).squaredNorm();
    EXPECT_LE(std::abs(f - f_ref), 1e-12 * (1.0 + f_ref)) << "trial " << trial;
    EXPECT_LE(r.kkt_residual, 1e-12 * (1.0 + q.u_nom.norm())) << "trial " << trial;
  }
  EXPECT_GT(feasible, 40);
}

// The rows as three arrays (HalfPlanes, the controller's layout) run the
// same algorithm: the same bits as Vector2d rows, feasible or not, with the
// symmetric box and with general bounds.
TEST(DenseQp2d, ArrayRowsGiveTheSameBitsAsVectorRows) {
  std::mt19937_64 rng(77);
  int infeasible = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Instance q = RandomInstance(rng, 40);
    std::vector<double> ax, ay;
    for (const Eigen::Vector2d& a : q.a) ax.push_back(a.x()), ay.push_back(a.y());
    const HalfPlanes rows(ax, ay, q.b);
    const Eigen::Vector2d lower(-q.box.x(), -0.5 * q.box.y());
    for (int bounds = 0; bounds < 2; ++bounds) {
      const DenseQp2dResult r =
          bounds == 0 ? SolveDenseQp2d(q.u_nom, q.a, q.b, q.box) : SolveDenseQp2d(q.u_nom, q.a, q.b, lower, q.box, {});
      const DenseQp2dResult s =
          bounds == 0 ? SolveDenseQp2d(q.u_nom, rows, q.box) : SolveDenseQp2d(q.u_nom, rows, lower, q.box, {});
      ASSERT_EQ(r.status, s.status) << "trial " << trial;
      EXPECT_EQ(r.u, s.u) << "trial " << trial;
      EXPECT_EQ(r.slack, s.slack) << "trial " << trial;
      EXPECT_EQ(r.kkt_residual, s.kkt_residual) << "trial " << trial;
      EXPECT_EQ(r.active[0], s.active[0]) << "trial " << trial;
      EXPECT_EQ(r.active[1], s.active[1]) << "trial " << trial;
      infeasible += r.status != Status::kSolved;
    }
  }
  EXPECT_GT(infeasible, 500);
  const std::vector<double> two = {1.0, 2.0}, one = {1.0};
  EXPECT_EQ(SolveDenseQp2d({0.0, 0.0}, HalfPlanes(two, one, two), {1.0, 1.0}).status, Status::kInvalidInput);
}

TEST(DenseQp2d, UnconstrainedAndBoxOnly) {
  const std::vector<Eigen::Vector2d> a;
  const std::vector<double> b;
  auto r = SolveDenseQp2d({0.3, -0.2}, a, b, {1.0, 1.0});
  EXPECT_EQ(r.status, Status::kSolved);
  EXPECT_EQ(r.num_active, 0);
  EXPECT_EQ(r.u, Eigen::Vector2d(0.3, -0.2));
  r = SolveDenseQp2d({3.0, -2.0}, a, b, {1.0, 0.5});
  EXPECT_EQ(r.status, Status::kSolved);
  EXPECT_EQ(r.u, Eigen::Vector2d(1.0, -0.5));
  EXPECT_EQ(r.num_active, 2);
  EXPECT_EQ(r.kkt_residual, 0.0);
}

TEST(DenseQp2d, SingleHalfPlaneIsAProjection) {
  // u_x + u_y ≤ 1 from u_nom = (1, 1): projection (0.5, 0.5), λ = 0.5.
  const std::vector<Eigen::Vector2d> a = {{1.0, 1.0}};
  const std::vector<double> b = {1.0};
  const auto r = SolveDenseQp2d({1.0, 1.0}, a, b, {5.0, 5.0});
  EXPECT_EQ(r.status, Status::kSolved);
  EXPECT_NEAR(r.u.x(), 0.5, 1e-16);
  EXPECT_NEAR(r.u.y(), 0.5, 1e-16);
  EXPECT_EQ(r.active[0], 0);
}

TEST(DenseQp2d, InfeasibleFallbackIsTheMinimalSlackPoint) {
  // u_x ≥ 1 and u_x ≤ −1 (normals ±x): s* = 1, point u_x = 0, u_y = u_nom_y.
  const std::vector<Eigen::Vector2d> a = {{-1.0, 0.0}, {1.0, 0.0}};
  const std::vector<double> b = {-1.0, -1.0};
  const auto r = SolveDenseQp2d({0.4, 0.3}, a, b, {2.0, 2.0});
  EXPECT_EQ(r.status, Status::kPrimalInfeasible);
  EXPECT_TRUE(r.fell_back);
  EXPECT_NEAR(r.slack, 1.0, 1e-12);
  EXPECT_NEAR(r.u.x(), 0.0, 1e-12);
  EXPECT_NEAR(r.u.y(), 0.3, 1e-12);
  EXPECT_NEAR(r.max_violation, 1.0, 1e-12);
}

TEST(DenseQp2d, InvalidInputIsFlaggedAndSafe) {
  const std::vector<Eigen::Vector2d> a = {{1.0, 0.0}};
  const std::vector<double> b = {std::nan("")};
  const auto r = SolveDenseQp2d({3.0, 0.0}, a, b, {1.0, 1.0});
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_EQ(r.u, Eigen::Vector2d(1.0, 0.0));
  const auto r2 = SolveDenseQp2d({std::nan(""), 0.0}, {}, {}, {1.0, 1.0});
  EXPECT_EQ(r2.status, Status::kInvalidInput);
  EXPECT_EQ(r2.u, Eigen::Vector2d::Zero());
}

}  // namespace
}  // namespace concord::online
