// ZbfRows, the one builder of the Chapter 6 rows (zbf_rows.h): the velocity
// rule (barrier clamped into the box, one interval per coordinate, never
// empty, hard in every QP), and the three QPs' rows agreeing with each other
// (per-agent shares sum to the centralized b_ij, the group rows of a lone
// agent are its per-agent rows and bounds).
#include "concord/online/zbf_rows.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "concord/online/sparse_qp.h"
#include "concord/online/zbf_qp_controller.h"

namespace concord::online {
namespace {

ZbfQpOptions Options(int n) {
  ZbfQpOptions o;
  o.alpha.assign(n, 1.0);
  o.beta.assign(n, 0.5);
  o.velocity_barrier_gain_per_s = 10.0;
  o.sensing_radius_m = 2.0;
  o.allow_short_radius = true;
  return o;
}

TEST(ZbfRows, VelocityBoundsAreTheBarrierClampedIntoTheBox) {
  // α = 1, β = 0.5, k_v = 10: the barrier binds from |v_c| > 0.4 on and asks
  // for more than the box from |v_c| > 0.6 on.
  const int n = 1;
  ZbfRows rows;
  ASSERT_EQ(rows.Setup(n, Options(n), nullptr), Status::kSolved);
  const std::vector<Eigen::Vector2d> p = {{0.0, 0.0}};
  for (const double vx : {-2.0, -0.6, -0.45, 0.0, 0.3, 0.45, 0.5, 0.6, 0.61, 2.0}) {
    const std::vector<Eigen::Vector2d> v = {{vx, 0.0}};
    ASSERT_TRUE(rows.Prepare(p, v));
    Eigen::Vector2d lo, hi;
    rows.InputBounds(0, v, lo, hi);
    const double hi_expected = std::min(1.0, std::max(-1.0, 10.0 * (0.5 - vx)));
    const double lo_expected = std::max(-1.0, std::min(1.0, -10.0 * (0.5 + vx)));
    EXPECT_DOUBLE_EQ(hi.x(), hi_expected) << vx;
    EXPECT_DOUBLE_EQ(lo.x(), lo_expected) << vx;
    EXPECT_LE(lo.x(), hi.x()) << vx;  // never empty
    EXPECT_EQ(lo.y(), -1.0);
    EXPECT_EQ(hi.y(), 1.0);
  }
  // Beyond β + α/k_v the interval is one point: full braking.
  const std::vector<Eigen::Vector2d> fast = {{2.0, -2.0}};
  ASSERT_TRUE(rows.Prepare(p, fast));
  Eigen::Vector2d lo, hi;
  rows.InputBounds(0, fast, lo, hi);
  EXPECT_EQ(lo, Eigen::Vector2d(-1.0, 1.0));
  EXPECT_EQ(hi, Eigen::Vector2d(-1.0, 1.0));
}

TEST(ZbfRows, RejectsSizesItWasNotSetUpFor) {
  ZbfRows rows;
  std::string why;
  EXPECT_EQ(rows.Setup(0, Options(0), &why), Status::kInvalidInput);
  EXPECT_NE(why.find("N ≥ 1"), std::string::npos) << why;
  EXPECT_EQ(rows.Setup(3, Options(2), &why), Status::kInvalidInput);
  ASSERT_EQ(rows.Setup(2, Options(2), &why), Status::kSolved) << why;
  const std::vector<Eigen::Vector2d> p = {{0.0, 0.0}, {1.0, 0.0}}, v(2, Eigen::Vector2d::Zero());
  EXPECT_TRUE(rows.Prepare(p, v));
  EXPECT_FALSE(rows.Prepare(std::span(p).first(1), std::span(v).first(1)));
}

TEST(ZbfRows, TheThreeQpsGetTheSameRows) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(0.0, 3.0), vel(-0.55, 0.55);
  const int n = 30;
  std::vector<Eigen::Vector2d> p(n), v(n);
  for (int i = 0; i < n; ++i) p[i] = {pos(rng), pos(rng)}, v[i] = {vel(rng), vel(rng)};
  ZbfQpOptions o = Options(n);
  o.obstacles = {{Eigen::Vector2d(1.5, 1.5), 0.2}};
  ZbfRows rows;
  ASSERT_EQ(rows.Setup(n, o, nullptr), Status::kSolved);
  ASSERT_TRUE(rows.Prepare(p, v));
  std::vector<Eigen::Triplet<double>> t;
  std::vector<double> lower, upper;
  const int m = rows.CentralizedRows(p, v, t, lower, upper);
  Eigen::SparseMatrix<double> A(m, 2 * n);
  A.setFromTriplets(t.begin(), t.end());
  const Eigen::SparseMatrix<double, Eigen::RowMajor> Ar = A;
  std::vector<Eigen::Vector2d> a(rows.max_agent_rows());
  std::vector<double> ax(rows.max_agent_rows()), ay(rows.max_agent_rows()), b(rows.max_agent_rows());
  // Agent i's rows, with the normals gathered into `a`.
  auto agent_rows = [&](int i, ZbfRowStats& stats) {
    const int k = rows.AgentRows(i, p, v, ax, ay, b, stats);
    for (int r = 0; r < k; ++r) a[r] = {ax[r], ay[r]};
    return k;
  };
  std::vector<int> local(n, -1);
  std::vector<PairwiseRow> group(4 * n + 64);
  int pairs = 0, bounded = 0;
  for (int i = 0; i < n; ++i) {
    ZbfRowStats stats;
    const int k = agent_rows(i, stats);
    Eigen::Vector2d lo, hi;
    rows.InputBounds(i, v, lo, hi);
    bounded += (lo.array() > -1.0).any() || (hi.array() < 1.0).any();
    // The group QP of agent i alone: its per-agent rows, then its bounds as rows.
    const int one[] = {i};
    local[i] = 0;
    const int g = rows.GroupRows(one, local, p, v, group);
    local[i] = -1;
    ASSERT_EQ(g, k + 4);
    for (int r = 0; r < k; ++r) {
      EXPECT_EQ(group[r].a, a[r]);
      EXPECT_EQ(group[r].b, b[r]);
      EXPECT_TRUE(group[r].tighten);
    }
    for (int c = 0; c < 2; ++c) {
      EXPECT_EQ(group[k + 2 * c].b, hi[c]);
      EXPECT_EQ(group[k + 2 * c + 1].b, -lo[c]);
      EXPECT_FALSE(group[k + 2 * c].tighten);
      // The centralized QP's bound rows, after pairs and obstacles: the same interval.
      EXPECT_EQ(lower[m - 2 * n + 2 * i + c], lo[c]);
      EXPECT_EQ(upper[m - 2 * n + 2 * i + c], hi[c]);
    }
    pairs += stats.pair_constraints;
  }
  // Each centralized pair row's b_ij is the sum of the two agents' shares.
  int checked = 0;
  for (int r = 0; r < m - 2 * n; ++r) {
    int cols[4], cnt = 0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(Ar, r); it; ++it) cols[cnt++] = it.col();
    if (cnt != 4) continue;  // an obstacle row
    const int i = cols[0] / 2, j = cols[2] / 2;
    double share_sum = 0.0;
    for (const auto& [agent, other] : {std::pair{i, j}, std::pair{j, i}}) {
      ZbfRowStats stats;
      const int k = agent_rows(agent, stats);
      const Eigen::Vector2d dp = p[agent] - p[other];
      for (int q = 0; q < k; ++q)
        if ((a[q] + dp).norm() == 0.0) share_sum += b[q];
    }
    EXPECT_NEAR(share_sum, upper[r], 1e-12 * (1.0 + std::abs(upper[r])));
    ++checked;
  }
  EXPECT_EQ(2 * checked, pairs);
  EXPECT_GT(checked, 20);
  EXPECT_GT(bounded, 5);  // the scene exercises the velocity barriers
}

// An agent squeezed between two approaching neighbours while it runs at its
// speed limit: its QP has no feasible point; the fallback relaxes the pair
// rows but keeps its bounds, so it does not speed up past β.
TEST(ZbfRows, FallbackKeepsTheVelocityBoundsHard) {
  const std::vector<Eigen::Vector2d> p = {{-0.794, 0.0}, {0.0, 0.0}, {0.794, 0.0}};
  const std::vector<Eigen::Vector2d> v = {{0.5, 0.0}, {0.0, 0.5}, {-0.5, 0.0}};
  const std::vector<Eigen::Vector2d> u_nom = {{0.0, 0.0}, {0.0, 1.0}, {0.0, 0.0}};
  ZbfQpOptions o = Options(3);
  o.sensing_radius_m = 0.0;
  o.allow_short_radius = false;
  o.repair = ZbfRepair::kNone;
  ZbfQpController ctrl;
  ASSERT_EQ(ctrl.Setup(3, o), Status::kSolved) << ctrl.message();
  std::vector<Eigen::Vector2d> u(3);
  EXPECT_EQ(ctrl.Step(p, v, u_nom, u), Status::kPrimalInfeasible);
  ASSERT_TRUE(ctrl.fell_back()[1]);
  for (int i = 0; i < 3; ++i) {
    for (int c = 0; c < 2; ++c) {
      double lo = 0.0, hi = 0.0;
      ctrl.InputBounds(i, c, v, lo, hi);
      EXPECT_GE(u[i][c], lo) << i << "," << c;
      EXPECT_LE(u[i][c], hi) << i << "," << c;
    }
  }
  EXPECT_LE(u[1].y(), 0.0);  // at β in +y: k_v(β − v_y) = 0
}

// Faster than β + α/k_v: the centralized QP is still well posed (the interval
// is the full-braking point, not empty), and so is the per-agent QP.
TEST(ZbfRows, OverspeedGivesFullBrakingNotAnEmptySet) {
  const std::vector<Eigen::Vector2d> p = {{0.0, 0.0}, {5.0, 0.0}};
  const std::vector<Eigen::Vector2d> v = {{1.0, 0.0}, {0.0, 0.0}};
  const std::vector<Eigen::Vector2d> u_nom = {{0.5, 0.0}, {0.0, 0.0}};
  ZbfQpController ctrl;
  ASSERT_EQ(ctrl.Setup(2, Options(2)), Status::kSolved) << ctrl.message();
  std::vector<Eigen::Vector2d> u(2);
  ASSERT_EQ(ctrl.Step(p, v, u_nom, u), Status::kSolved);
  EXPECT_EQ(u[0].x(), -1.0);
  SparseQpProblem qp;
  ASSERT_TRUE(ctrl.AssembleCentralized(p, v, u_nom, qp));
  EXPECT_TRUE((qp.l.array() <= qp.u.array()).all());
  SparseQpSolver solver;
  const SparseQpResult r = solver.Solve(qp);
  ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
  EXPECT_NEAR(r.x[0], -1.0, 1e-8);
}

}  // namespace
}  // namespace concord::online
