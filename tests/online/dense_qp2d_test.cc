// The per-agent QP (6.24) solver against brute-force enumeration of active
// sets (support/qp2d_enumeration.h, shared with fuzz/fuzz_dense_qp2d.cc).
#include "concord/online/dense_qp2d.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "concord/online/sparse_qp.h"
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

// Degenerate vertices: several half-planes through a corner of the box and
// u_nom beyond it, so the optimum is the corner with more active constraints
// than the two the method records. The KKT residual must still certify it
// (the box sides the corner lies on take their share), as enumeration does.
TEST(DenseQp2d, KktResidualCertifiesDegenerateCorners) {
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int corners = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Instance q;
    q.box = {0.3 + 2 * u01(rng), 0.3 + 2 * u01(rng)};
    const double sx = u01(rng) < 0.5 ? -1.0 : 1.0;
    const double sy = u01(rng) < 0.5 ? -1.0 : 1.0;
    const Eigen::Vector2d corner(sx * q.box.x(), sy * q.box.y());
    const double ux = corner.x() + sx * 2 * u01(rng);
    const double uy = corner.y() + sy * 2 * u01(rng);
    q.u_nom = {ux, uy};
    const int through = 1 + static_cast<int>(3 * u01(rng));
    for (int k = 0; k < through; ++k) {
      const double ang = 2 * M_PI * u01(rng);
      const double len = 0.05 + 3 * u01(rng);
      q.a.emplace_back(len * std::cos(ang), len * std::sin(ang));
      q.b.push_back(q.a.back().dot(corner));  // the line passes through the corner
    }
    const DenseQp2dResult r = SolveDenseQp2d(q.u_nom, q.a, q.b, q.box);
    const auto ref = Enumerate(q, 0.0, 1e-11);
    ASSERT_EQ(ref.has_value(), r.status == Status::kSolved) << "trial " << trial;
    if (!ref) continue;
    EXPECT_LE((r.u - *ref).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + ref->norm())) << "trial " << trial;
    EXPECT_LE(r.kkt_residual, 1e-12 * (1.0 + q.u_nom.norm())) << "trial " << trial << " u " << r.u.transpose();
    if ((r.u - corner).lpNorm<Eigen::Infinity>() <= 1e-12) ++corners;
  }
  std::printf("degenerate corners: %d optima at the corner\n", corners);
  EXPECT_GE(corners, 500);
}

// A corner found in the shipped crowd (problems/data/ch6_crowd.yaml, agent
// 192 near t = 2 s): its velocity barriers pin lo ≈ 0 on both coordinates,
// six pair rows pass within 1e-13 of that corner, and the optimum is the
// corner. The method recorded a pair row and one side; on those two alone
// the multipliers come out with the wrong sign (KKT residual 30.5 before the
// corner's other side was taken into account). The residual must certify
// the point, and the point must be the interior-point solver's answer.
TEST(DenseQp2d, KktResidualOfACrowdCorner) {
  const Eigen::Vector2d u_nom(-0.26816457922696746, -0.89210366668598429),
      lo(1.1102230246251565e-14, -2.7755575615628914e-14), hi(1, 1);
  const std::vector<std::array<double, 3>> rows = {
      {-0.73448260624314943, -0.35485537517960486, 3.9512557755724549},
      {-0.55979855473228068, -1.4705795600073919, 13.651474711276231},
      {-1.0633629384256271, 0.34837505702766691, 0.26151378336553338},
      {-1.5191114539955057, 0.0077252866864054859, 7.8442459742804447},
      {-0.77238578270123448, 0.42235374308250329, 0.53725815899475982},
      {0.99319120029354424, -1.1407377126976757, 11.185166142985073},
      {0.8086720777735944, -0.54263197010765873, 5.2379216551899157},
      {0.4515314765623919, -1.4888464664870931, 9.2576749385732704},
      {-0.17510384818732178, -0.52006191938820612, 0.1583823359416954},
      {0.18225916884732318, -0.38482448485308529, 0.51691125793928017},
      {-0.35701997658780882, -1.3251718190393462, 5.6598471515521638},
      {-0.15355435066431766, -1.718539727225022, 3.1458717436627031},
      {-0.2263675241529568, 0.70020658075441933, 0.42831983824300085},
      {0.32859303000764906, 0.59690173317077644, 9.4024073258484328e-14},
      {0.54412375456839512, 0.69797598059248411, 1.394315574663715e-13},
      {0.66722855544927306, 0.019543566860578121, 1.9448792498244673e-15},
      {1.0660932250935864, 0.54267122571887061, 1.294296054296967e-13},
      {1.2158365018980386, 0.78393749283191827, 1.9762497629768075e-13},
      {1.5784484046606404, -0.57995082095728945, 8.1212257269186967},
      {1.6179696884279462, -0.22130166449121891, 5.6106987720728627},
      {1.5933496589452156, 0.30303201010710934, 1.3165284061083721e-13},
  };
  std::vector<Eigen::Vector2d> a;
  std::vector<double> b;
  for (const auto& r : rows) a.emplace_back(r[0], r[1]), b.push_back(r[2]);
  const DenseQp2dResult r = SolveDenseQp2d(u_nom, a, b, lo, hi, DenseQp2dOptions{});
  ASSERT_EQ(r.status, Status::kSolved);
  EXPECT_LE(r.kkt_residual, 1e-12);
  EXPECT_LE((r.u - lo).lpNorm<Eigen::Infinity>(), 1e-12);
  // The same QP by the interior-point solver (rows and bounds as rows of A).
  SparseQpProblem p;
  p.P.resize(2, 2);
  p.P.setIdentity();
  p.q = -u_nom;
  const int m = static_cast<int>(rows.size());
  std::vector<Eigen::Triplet<double>> t;
  p.l.resize(m + 2);
  p.u.resize(m + 2);
  for (int k = 0; k < m; ++k) {
    t.emplace_back(k, 0, a[k].x());
    t.emplace_back(k, 1, a[k].y());
    p.l[k] = -std::numeric_limits<double>::infinity();
    p.u[k] = b[k];
  }
  for (int c = 0; c < 2; ++c) t.emplace_back(m + c, c, 1.0), p.l[m + c] = lo[c], p.u[m + c] = hi[c];
  p.A.resize(m + 2, 2);
  p.A.setFromTriplets(t.begin(), t.end());
  SparseQpOptions tight;
  tight.tolerance = 1e-11;
  SparseQpSolver ipm(tight);
  const SparseQpResult ref = ipm.Solve(p);
  ASSERT_EQ(ref.status, Status::kSolved) << ref.Summary();
  EXPECT_LE((ref.x - r.u).lpNorm<Eigen::Infinity>(), 1e-6);
  // ref.objective = ½‖x‖² − û·x = ½‖x − û‖² − ½‖û‖².
  EXPECT_LE(std::abs(0.5 * (r.u - u_nom).squaredNorm() - (ref.objective + 0.5 * u_nom.squaredNorm())), 1e-9);
}

// A hint changes the path, not the optimum: random QPs solved with their
// own final rows as the hint (the best case), with random rows, with indices
// out of range, repeated, or rows that are not violated — each against the
// unhinted solve and enumeration; non-finite data still gives kInvalidInput.
TEST(DenseQp2d, HintsGiveTheSameOptimum) {
  std::mt19937_64 rng(20261223);
  std::uniform_int_distribution<int> pick(-3, 40);
  int hinted = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Instance q = RandomInstance(rng, 30);
    const int m = static_cast<int>(q.a.size());
    std::vector<double> ax(m), ay(m);
    for (int k = 0; k < m; ++k) ax[k] = q.a[k].x(), ay[k] = q.a[k].y();
    const HalfPlanes rows(ax, ay, q.b);
    const DenseQp2dResult plain = SolveDenseQp2d(q.u_nom, rows, q.box);
    DenseQp2dHint hints[3];
    hints[0] = DenseQp2dHint::From(plain);
    hints[1].row[0] = pick(rng), hints[1].row[1] = pick(rng), hints[1].count = 2;
    hints[2].row[0] = hints[2].row[1] = m > 0 ? m - 1 : 0, hints[2].count = 2;  // repeated
    for (const DenseQp2dHint& h : hints) {
      const DenseQp2dResult r = SolveDenseQp2d(q.u_nom, rows, q.box, h, DenseQp2dOptions{});
      ASSERT_EQ(r.status, plain.status) << "trial " << trial;
      if (plain.status != Status::kSolved) continue;
      EXPECT_LE((r.u - plain.u).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + plain.u.norm())) << "trial " << trial;
      EXPECT_LE(r.kkt_residual, 1e-12 * (1.0 + q.u_nom.norm())) << "trial " << trial;
      hinted += h.count > 0;
    }
  }
  EXPECT_GT(hinted, 1500);  // solved QPs solved with a non-empty hint (2185 with this seed)
  // Non-finite data behind a good hint is still refused.
  std::vector<double> ax = {1.0, std::nan("")}, ay = {0.0, 1.0}, b = {0.5, 1.0};
  DenseQp2dHint h;
  h.row[0] = 0, h.count = 1;
  const DenseQp2dResult r =
      SolveDenseQp2d(Eigen::Vector2d(2.0, 0.0), HalfPlanes(ax, ay, b), Eigen::Vector2d(1.0, 1.0), h, {});
  EXPECT_EQ(r.status, Status::kInvalidInput);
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
