// The distributed ZBF-QP (6.15)–(6.24): the CBF condition ḣ + γh³ ≥ −tol for
// the controller's output on random scenes, with ḣ computed independently
// (central finite difference of h along ṗ = v, v̇ = u); the neighbour grid
// against all pairs; the corrected (6.23) radius; the centralized QP's
// objective ≤ the stacked per-agent objective; the nominal law (6.3).
#include "concord/online/zbf_qp_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <set>
#include <vector>

#include "concord/online/lqr_consensus_controller.h"
#include "concord/online/neighbour_grid.h"
#include "concord/online/zbf.h"
#include "support/allocation_counter.h"

namespace concord::online {
namespace {

struct Scene {
  std::vector<Eigen::Vector2d> p, v, u_nom;
};

// The benchmark scene of issue 6: grid of spacing 0.3 m with ±0.05 m jitter,
// |v|∞ ≤ 0.02 m/s, u_nom = mean_j(p_j − p_i) + 0.5(g − p_i)/max(1, ‖g − p_i‖) − 2v_i.
Scene GridScene(int side, double spacing, double vmax, std::uint64_t seed, double radius) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jit(-0.05, 0.05), vel(-vmax, vmax);
  Scene s;
  for (int a = 0; a < side; ++a)
    for (int b = 0; b < side; ++b) {
      s.p.emplace_back(a * spacing + jit(rng), b * spacing + jit(rng));
      s.v.emplace_back(vel(rng), vel(rng));
    }
  const int n = static_cast<int>(s.p.size());
  const Eigen::Vector2d g = Eigen::Vector2d::Constant(0.5 * (side - 1) * spacing);
  s.u_nom.resize(n);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    int cnt = 0;
    for (int j = 0; j < n; ++j)
      if (j != i && (s.p[j] - s.p[i]).norm() <= radius) mean += s.p[j] - s.p[i], ++cnt;
    if (cnt > 0) mean /= cnt;
    const Eigen::Vector2d to_goal = g - s.p[i];
    s.u_nom[i] = mean + 0.5 * to_goal / std::max(1.0, to_goal.norm()) - 2.0 * s.v[i];
  }
  return s;
}

// ḣ by central differences along the double-integrator flow with input u.
double HdotNumeric(const Eigen::Vector2d& pi, const Eigen::Vector2d& vi, const Eigen::Vector2d& ui,
                   const Eigen::Vector2d& pj, const Eigen::Vector2d& vj, const Eigen::Vector2d& uj, double asum,
                   double D) {
  const double e = 1e-6;
  auto h = [&](double t) {
    return BarrierValue(pi + t * vi + 0.5 * t * t * ui, vi + t * ui, pj + t * vj + 0.5 * t * t * uj, vj + t * uj, asum,
                        D);
  };
  return (h(e) - h(-e)) / (2 * e);
}

TEST(Zbf, CorrectedNeighbourRadiusMatchesNotes) {
  // docs/thesis_notes.md: about 4.98 m with α = 1, β = 0.5, γ = 0.1, D_s = 0.1:
  // 0.1 + (∛40 + 1)²/4 = 4.98497...
  const double r = NeighbourRadius(0.1, 1.0, 1.0, 0.5, 0.5, 0.1);
  EXPECT_NEAR(r, 0.1 + std::pow(std::cbrt(40.0) + 1.0, 2) / 4.0, 1e-14);
  EXPECT_NEAR(r, 4.985, 5e-3);
}

TEST(Zbf, PairTermsSatisfyTheZbfIdentity) {
  // With −Δpᵀ(u_i − u_j) = b_ij exactly, ḣ + γh³ = 0 (the constraint is tight).
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2d pi(u(rng), u(rng)), pj(3 + u(rng), u(rng)), vi(u(rng), u(rng)), vj(u(rng), u(rng));
    const double asum = 2.0, D = 0.1, gamma = 0.1;
    const ZbfPair z = ComputeZbfPair(pi, vi, pj, vj, asum, D, gamma);
    ASSERT_FALSE(z.inside_margin);
    // u_i along −Δp with −Δpᵀu_i = b, u_j = 0.
    const Eigen::Vector2d ui = -z.dp * (z.b / z.dp.squaredNorm());
    const double hdot = HdotNumeric(pi, vi, ui, pj, vj, Eigen::Vector2d::Zero(), asum, D);
    EXPECT_NEAR(hdot + gamma * std::pow(z.h, 3), 0.0, 1e-6 * (1 + std::abs(hdot))) << k;
    EXPECT_NEAR(z.h, BarrierValue(pi, vi, pj, vj, asum, D), 1e-14);
  }
}

TEST(NeighbourGrid, MatchesAllPairs) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  std::vector<Eigen::Vector2d> pts(3000);
  for (auto& p : pts) p = {u(rng), u(rng)};
  NeighbourGrid grid;
  ASSERT_TRUE(grid.Setup(3000, 1.3));
  ASSERT_TRUE(grid.Build(pts));
  long found = 0, expected = 0;
  for (int i = 0; i < 3000; ++i) {
    std::set<int> got;
    grid.ForEachNeighbour(i, 1.3, [&](int j, double d) {
      got.insert(j);
      EXPECT_NEAR(d, (pts[j] - pts[i]).norm(), 1e-12);
    });
    std::set<int> ref;
    for (int j = 0; j < 3000; ++j)
      if (j != i && (pts[j] - pts[i]).norm() <= 1.3) ref.insert(j);
    EXPECT_EQ(got, ref) << i;
    found += got.size();
    expected += ref.size();
  }
  EXPECT_EQ(found, expected);
  EXPECT_GT(expected, 10000);  // the scene is dense enough to matter
}

// The grid's two tables (the dense rectangle of cells and the hashed one, here
// forced by one far point) visit the same neighbours in the same order with
// the same distances, to the bit: cell by cell over the 3×3 block (x outer),
// by index within a cell, d = √‖p_j − p_i‖².
TEST(NeighbourGrid, DenseAndHashedTablesVisitTheSameWay) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  const int n = 3000;
  const double cell = 1.3;
  std::vector<Eigen::Vector2d> dense_pts(n);
  for (auto& p : dense_pts) p = {u(rng), u(rng)};
  std::vector<Eigen::Vector2d> hashed_pts = dense_pts;
  hashed_pts.emplace_back(1e6, -1e6);  // the rectangle of cells is now far too large for the dense table
  NeighbourGrid dense, hashed;
  ASSERT_TRUE(dense.Setup(n, cell));
  ASSERT_TRUE(hashed.Setup(n + 1, cell));
  ASSERT_TRUE(dense.Build(dense_pts));
  ASSERT_TRUE(hashed.Build(hashed_pts));
  using Visits = std::vector<std::pair<int, double>>;
  for (int i = 0; i < n; ++i) {
    Visits a, b, ref;
    dense.ForEachNeighbour(i, cell, [&](int j, double d) { a.emplace_back(j, d); });
    hashed.ForEachNeighbour(i, cell, [&](int j, double d) { b.emplace_back(j, d); });
    const auto coord = [&](double x) { return static_cast<long long>(std::floor(x / cell)); };
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int j = 0; j < n; ++j) {
          if (j == i || coord(dense_pts[j].x()) != coord(dense_pts[i].x()) + dx ||
              coord(dense_pts[j].y()) != coord(dense_pts[i].y()) + dy)
            continue;
          const double d2 = (dense_pts[j] - dense_pts[i]).squaredNorm();
          if (d2 <= cell * cell) ref.emplace_back(j, std::sqrt(d2));
        }
    ASSERT_EQ(a, ref) << i;
    ASSERT_EQ(b, ref) << i;
  }
}

ZbfQpOptions BenchOptions(int n) {
  ZbfQpOptions o;
  o.safety_distance_m = 0.1;
  o.gamma = 0.1;
  o.alpha.assign(n, 1.0);
  o.beta.assign(n, 0.5);
  o.sensing_radius_m = 0.75;
  o.allow_short_radius = true;  // the benchmark scene of the issue fixes 0.75 m
  o.velocity_barrier_gain_per_s = 10.0;
  return o;
}

TEST(ZbfQpController, CbfConditionHoldsOnRandomScenes) {
  int checked = 0, active = 0, scenes_with_fallback = 0, repaired = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Scene s = GridScene(12, 0.3, 0.03, seed, 0.75);
    const int n = static_cast<int>(s.p.size());
    // Random nominal inputs up to the box: many pairs would violate (6.18).
    std::mt19937_64 rng(1000 + seed);
    std::uniform_real_distribution<double> un(-1.0, 1.0);
    for (int i = 0; i < n; ++i) s.u_nom[i] = {un(rng), un(rng)};
    ZbfQpController ctrl;
    ZbfQpOptions o = BenchOptions(n);
    ASSERT_EQ(ctrl.Setup(n, o), Status::kSolved) << ctrl.message();
    std::vector<Eigen::Vector2d> u(n);
    const Status st = ctrl.Step(s.p, s.v, s.u_nom, u);
    ASSERT_NE(st, Status::kInvalidInput);
    if (st == Status::kPrimalInfeasible) ++scenes_with_fallback;
    repaired += ctrl.stats().repaired;
    EXPECT_LE(ctrl.stats().max_kkt_residual, 1e-12);
    for (int i = 0; i < n; ++i) {
      EXPECT_LE(u[i].lpNorm<Eigen::Infinity>(), o.alpha[i]);
      for (int j = i + 1; j < n; ++j) {
        if ((s.p[i] - s.p[j]).norm() > 0.75) continue;
        if (ctrl.fell_back()[i] || ctrl.fell_back()[j]) continue;
        const double h = BarrierValue(s.p[i], s.v[i], s.p[j], s.v[j], 2.0, 0.1);
        const double hdot = HdotNumeric(s.p[i], s.v[i], u[i], s.p[j], s.v[j], u[j], 2.0, 0.1);
        const double cond = hdot + 0.1 * h * h * h;  // (6.18)
        EXPECT_GE(cond, -1e-6 * (1.0 + std::abs(hdot))) << "pair " << i << "," << j;
        ++checked;
        // Would the nominal input have violated it? Count active pairs.
        const double hdot_nom = HdotNumeric(s.p[i], s.v[i], s.u_nom[i], s.p[j], s.v[j], s.u_nom[j], 2.0, 0.1);
        if (hdot_nom + 0.1 * h * h * h < -1e-6) ++active;
      }
      // Velocity barrier: u_c ≤ k(β − v_c), −u_c ≤ k(β + v_c).
      if (!ctrl.fell_back()[i]) {
        for (int c = 0; c < 2; ++c) {
          EXPECT_LE(u[i][c], 10.0 * (0.5 - s.v[i][c]) + 1e-12);
          EXPECT_LE(-u[i][c], 10.0 * (0.5 + s.v[i][c]) + 1e-12);
        }
      }
    }
  }
  std::printf("pairs checked %d, nominal-violating pairs %d, scenes with a fallback %d, agents repaired %d\n", checked,
              active, scenes_with_fallback, repaired);
  EXPECT_GT(checked, 5000);
  EXPECT_GT(active, 100);  // the nominal input violates (6.18) often: the QP does work
}

// Agent 1 at rest between agents 0 and 2, which approach it at 0.5 m/s from
// both sides 0.794 m away. Each pair needs a separating acceleration of about
// 0.44 m/s² in total; split (6.22) gives agent 1 half of each, in opposite
// directions, so its own QP has no feasible point — but 0 and 2 can brake
// alone. The repair must find exactly the centralized QP's answer (the group
// is all three agents) and meet (6.18) for both pairs.
TEST(ZbfQpController, NeighbourhoodRepairResolvesASqueeze) {
  const std::vector<Eigen::Vector2d> p = {{-0.794, 0.0}, {0.0, 0.0}, {0.794, 0.0}};
  const std::vector<Eigen::Vector2d> v = {{0.5, 0.0}, {0.0, 0.0}, {-0.5, 0.0}};
  const std::vector<Eigen::Vector2d> u_nom(3, Eigen::Vector2d::Zero());
  ZbfQpOptions o = BenchOptions(3);
  o.sensing_radius_m = 0.0;  // the corrected (6.23) radius, ≈ 4.98 m
  o.allow_short_radius = false;
  o.repair = ZbfRepair::kNone;
  ZbfQpController plain;
  ASSERT_EQ(plain.Setup(3, o), Status::kSolved) << plain.message();
  std::vector<Eigen::Vector2d> u(3);
  EXPECT_EQ(plain.Step(p, v, u_nom, u), Status::kPrimalInfeasible);
  EXPECT_EQ(plain.stats().infeasible, 1);
  EXPECT_EQ(plain.stats().fallbacks, 1);
  EXPECT_TRUE(plain.fell_back()[1]);

  o.repair = ZbfRepair::kNeighbourhood;
  ZbfQpController ctrl;
  ASSERT_EQ(ctrl.Setup(3, o), Status::kSolved) << ctrl.message();
  EXPECT_EQ(ctrl.Step(p, v, u_nom, u), Status::kSolved);
  EXPECT_EQ(ctrl.stats().infeasible, 1);
  EXPECT_EQ(ctrl.stats().repaired, 1);
  EXPECT_EQ(ctrl.stats().fallbacks, 0);
  EXPECT_EQ(ctrl.stats().repair_max_group, 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_FALSE(ctrl.fell_back()[i]);
    EXPECT_LE(u[i].lpNorm<Eigen::Infinity>(), 1.0);
  }
  for (const auto& [i, j] : {std::pair{0, 1}, std::pair{1, 2}}) {
    const double h = BarrierValue(p[i], v[i], p[j], v[j], 2.0, 0.1);
    const double hdot = HdotNumeric(p[i], v[i], u[i], p[j], v[j], u[j], 2.0, 0.1);
    EXPECT_GE(hdot + 0.1 * h * h * h, -1e-6) << "pair " << i << "," << j;
  }
  SparseQpProblem qp;
  ASSERT_TRUE(ctrl.AssembleCentralized(p, v, u_nom, qp));
  SparseQpSolver solver;
  const SparseQpResult r = solver.Solve(qp);
  ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
  double f = 0.0;
  for (int i = 0; i < 3; ++i) f += 0.5 * (u[i] - u_nom[i]).squaredNorm();
  EXPECT_NEAR(f, r.objective, 1e-7 * (1.0 + r.objective));
  EXPECT_NEAR(u[1].norm(), 0.0, 1e-6);  // the squeezed agent need not move
}

// Step() allocates nothing, on a dense random scene (many constraints, some
// per-agent QPs infeasible, so the repair and the fallback run too).
TEST(ZbfQpController, StepDoesNotAllocate) {
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    Scene s = GridScene(12, 0.3, 0.03, 3, 0.75);
    const int n = static_cast<int>(s.p.size());
    std::mt19937_64 rng(1003);
    std::uniform_real_distribution<double> un(-1.0, 1.0);
    for (int i = 0; i < n; ++i) s.u_nom[i] = {un(rng), un(rng)};
    ZbfQpController ctrl;
    ZbfQpOptions options = BenchOptions(n);
    options.threads = threads;
    ASSERT_EQ(ctrl.Setup(n, options), Status::kSolved) << ctrl.message();
    std::vector<Eigen::Vector2d> u(n);
    const long before = concord::testing::AllocationCount();
    int infeasible = 0;
    for (int k = 0; k < 5; ++k) {
      (void)ctrl.Step(s.p, s.v, s.u_nom, u);
      infeasible += ctrl.stats().infeasible;
    }
    EXPECT_EQ(concord::testing::AllocationCount() - before, 0);
    EXPECT_GT(ctrl.stats().pair_constraints, 1000);
    std::printf("infeasible per-agent QPs over 5 steps: %d\n", infeasible);
  }
}

// ZbfQpOptions::threads: the inputs, the fallback flags and the statistics are
// the same bits for any team size (on a dense scene where some per-agent QPs
// are infeasible, so the repair and the fallback run too, over steps that
// move the scene), and the count is checked.
TEST(ZbfQpController, ThreadsGiveTheSameBits) {
  const Scene start = GridScene(12, 0.3, 0.03, 3, 0.75);
  const int n = static_cast<int>(start.p.size());
  std::mt19937_64 rng(1004);
  std::uniform_real_distribution<double> un(-1.0, 1.0);
  std::vector<std::vector<Eigen::Vector2d>> nominal(6, std::vector<Eigen::Vector2d>(n));
  for (auto& step : nominal)
    for (auto& x : step) x = {un(rng), un(rng)};
  struct Trace {
    std::vector<Eigen::Vector2d> u;
    std::vector<unsigned char> fell_back;
    std::vector<double> stats;
  };
  auto run = [&](int threads) {
    Trace t;
    Scene s = start;
    ZbfQpController ctrl;
    ZbfQpOptions options = BenchOptions(n);
    options.threads = threads;
    EXPECT_EQ(ctrl.Setup(n, options), Status::kSolved) << ctrl.message();
    std::vector<Eigen::Vector2d> u(n);
    for (const auto& u_nom : nominal) {
      (void)ctrl.Step(s.p, s.v, u_nom, u);
      t.u.insert(t.u.end(), u.begin(), u.end());
      for (int i = 0; i < n; ++i) t.fell_back.push_back(ctrl.fell_back()[i] ? 1 : 0);
      const ZbfStepStats& st = ctrl.stats();
      t.stats.insert(t.stats.end(),
                     {double(st.pair_constraints), double(st.obstacle_constraints), double(st.max_neighbours),
                      double(st.inside_margin), st.min_barrier, st.min_clearance_m, st.max_kkt_residual,
                      double(st.infeasible), double(st.repaired), double(st.fallbacks)});
      for (int i = 0; i < n; ++i) s.p[i] += 0.05 * s.v[i], s.v[i] += 0.05 * u[i];
    }
    return t;
  };
  const Trace one = run(1);
  EXPECT_GT(std::count(one.fell_back.begin(), one.fell_back.end(), 0), 0);
  EXPECT_GT(one.stats[7], 0.0);  // some per-agent QPs were infeasible in the first step
  for (const int threads : {2, 3, 7, 200}) {
    const Trace t = run(threads);
    ASSERT_EQ(t.u.size(), one.u.size());
    EXPECT_EQ(std::memcmp(t.u.data(), one.u.data(), one.u.size() * sizeof(Eigen::Vector2d)), 0) << threads;
    EXPECT_EQ(t.fell_back, one.fell_back) << threads;
    EXPECT_EQ(std::memcmp(t.stats.data(), one.stats.data(), one.stats.size() * sizeof(double)), 0) << threads;
  }
  for (const int bad : {0, -1, 257}) {
    ZbfQpOptions options = BenchOptions(n);
    options.threads = bad;
    ZbfQpController ctrl;
    EXPECT_EQ(ctrl.Setup(n, options), Status::kInvalidInput);
    EXPECT_NE(ctrl.message().find("ZbfQpOptions.threads"), std::string::npos) << ctrl.message();
  }
}

// The warm start of the per-agent active sets (ZbfQpOptions::
// warm_start_active_set) changes how each QP is reached, not its optimum: a
// moving scene with random nominal inputs (infeasible QPs and repairs
// included) gives the same inputs, to rounding, with and without it, and the
// same fallback flags; the warm start is actually used (most agents keep
// their active rows from one step to the next in a smooth motion).
TEST(ZbfQpController, WarmStartGivesTheSameInputs) {
  const Scene start = GridScene(12, 0.3, 0.03, 5, 0.75);
  const int n = static_cast<int>(start.p.size());
  std::mt19937_64 rng(1005);
  std::uniform_real_distribution<double> un(-1.0, 1.0);
  std::vector<Eigen::Vector2d> base(n);
  for (auto& x : base) x = {un(rng), un(rng)};
  auto run = [&](bool warm, std::vector<unsigned char>& fell_back, int& infeasible) {
    Scene s = start;
    ZbfQpController ctrl;
    ZbfQpOptions options = BenchOptions(n);
    options.warm_start_active_set = warm;
    EXPECT_EQ(ctrl.Setup(n, options), Status::kSolved) << ctrl.message();
    std::vector<Eigen::Vector2d> u(n), all;
    for (int k = 0; k < 30; ++k) {
      std::vector<Eigen::Vector2d> u_nom = base;  // slowly turning nominal inputs
      const double c = std::cos(0.05 * k), sn = std::sin(0.05 * k);
      for (auto& x : u_nom) x = Eigen::Vector2d(c * x.x() - sn * x.y(), sn * x.x() + c * x.y());
      (void)ctrl.Step(s.p, s.v, u_nom, u);
      EXPECT_LE(ctrl.stats().max_kkt_residual, 1e-12) << "step " << k;
      infeasible += ctrl.stats().infeasible;
      all.insert(all.end(), u.begin(), u.end());
      for (int i = 0; i < n; ++i) fell_back.push_back(ctrl.fell_back()[i]);
      for (int i = 0; i < n; ++i) s.p[i] += 0.01 * s.v[i], s.v[i] += 0.01 * u[i];
    }
    return all;
  };
  std::vector<unsigned char> fb_warm, fb_cold;
  int inf_warm = 0, inf_cold = 0;
  const auto warm = run(true, fb_warm, inf_warm);
  const auto cold = run(false, fb_cold, inf_cold);
  ASSERT_EQ(warm.size(), cold.size());
  double du = 0.0;
  for (std::size_t k = 0; k < warm.size(); ++k) du = std::max(du, (warm[k] - cold[k]).lpNorm<Eigen::Infinity>());
  EXPECT_LE(du, 1e-9);
  EXPECT_EQ(fb_warm, fb_cold);
  EXPECT_EQ(inf_warm, inf_cold);
  EXPECT_GT(inf_warm, 0);  // the scene exercises infeasible QPs and the repair too
}

// constraint_neighbours() names each row's neighbour: a pair row of agent i
// and neighbour j has the normal −Δp_ij = p_j − p_i (6.24), exactly.
TEST(ZbfQpController, ConstraintNeighboursNameEachRow) {
  const Scene s = GridScene(6, 0.3, 0.03, 9, 0.75);
  const int n = static_cast<int>(s.p.size());
  ZbfQpController ctrl;
  ASSERT_EQ(ctrl.Setup(n, BenchOptions(n)), Status::kSolved);
  std::vector<Eigen::Vector2d> u(n);
  (void)ctrl.Step(s.p, s.v, s.u_nom, u);
  int rows_checked = 0;
  for (int i = 0; i < n; ++i) {
    std::span<const Eigen::Vector2d> a;
    std::span<const double> b;
    const int m = ctrl.AgentConstraints(i, s.p, s.v, a, b);
    const std::span<const int> ids = ctrl.constraint_neighbours();
    ASSERT_EQ(static_cast<int>(ids.size()), m);
    for (int k = 0; k < m; ++k) {
      ASSERT_GE(ids[k], 0);  // no obstacles in this scene
      ASSERT_NE(ids[k], i);
      EXPECT_EQ(a[k], Eigen::Vector2d(s.p[ids[k]] - s.p[i])) << "agent " << i << " row " << k;
      ++rows_checked;
    }
  }
  EXPECT_GT(rows_checked, 4 * n);
  std::span<const Eigen::Vector2d> a;
  std::span<const double> b;
  EXPECT_EQ(ctrl.AgentConstraints(-1, s.p, s.v, a, b), 0);
  EXPECT_TRUE(ctrl.constraint_neighbours().empty());
}

TEST(ZbfQpController, RejectsShortRadiusUnlessAllowed) {
  ZbfQpController ctrl;
  ZbfQpOptions o = BenchOptions(4);
  o.allow_short_radius = false;
  EXPECT_EQ(ctrl.Setup(4, o), Status::kInvalidInput);
  EXPECT_NE(ctrl.message().find("sensing_radius_m"), std::string::npos) << ctrl.message();
  o.sensing_radius_m = 0.0;  // the corrected (6.23)
  ASSERT_EQ(ctrl.Setup(4, o), Status::kSolved) << ctrl.message();
  EXPECT_NEAR(ctrl.radius(0), NeighbourRadius(0.1, 1.0, 1.0, 0.5, 0.5, 0.1), 1e-15);
  o.alpha[2] = -1.0;
  EXPECT_EQ(ctrl.Setup(4, o), Status::kInvalidInput);
  EXPECT_NE(ctrl.message().find("alpha[2]"), std::string::npos) << ctrl.message();
}

TEST(ZbfQpController, NonFiniteInputGivesBrakingAndStatus) {
  ZbfQpController ctrl;
  ZbfQpOptions o = BenchOptions(2);
  ASSERT_EQ(ctrl.Setup(2, o), Status::kSolved);
  std::vector<Eigen::Vector2d> p = {{0, 0}, {1, 0}}, v = {{0.05, 0}, {0, 0}}, un = {{0, 0}, {std::nan(""), 0}};
  std::vector<Eigen::Vector2d> u(2);
  EXPECT_EQ(ctrl.Step(p, v, un, u), Status::kInvalidInput);
  EXPECT_NEAR(u[0].x(), -0.5, 1e-15);  // −k_v v, inside the box
  EXPECT_EQ(u[1], Eigen::Vector2d::Zero());
}

TEST(ZbfQpController, ObstacleTakesNoShare) {
  // One robot heading at 0.5 m/s straight for an obstacle 1 m ahead: the
  // whole b_io constrains it, and the CBF condition holds with v_o = 0.
  ZbfQpOptions o;
  o.alpha = {1.0};
  o.beta = {0.5};
  o.obstacles = {{Eigen::Vector2d(1.0, 0.0), 0.2}};
  o.enforce_velocity_limits = false;
  ZbfQpController ctrl;
  ASSERT_EQ(ctrl.Setup(1, o), Status::kSolved) << ctrl.message();
  std::vector<Eigen::Vector2d> p = {{0, 0}}, v = {{0.5, 0}}, un = {{1.0, 0}}, u(1);
  ASSERT_EQ(ctrl.Step(p, v, un, u), Status::kSolved);
  EXPECT_EQ(ctrl.stats().obstacle_constraints, 1);
  const double D = 0.1 + 0.2;
  const double h = BarrierValue(p[0], v[0], o.obstacles[0].centre, Eigen::Vector2d::Zero(), 1.0, D);
  const double hdot =
      HdotNumeric(p[0], v[0], u[0], o.obstacles[0].centre, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), 1.0, D);
  EXPECT_GE(hdot + 0.1 * h * h * h, -1e-7);
  // The constraint is active (nominal pushes at it): tight.
  EXPECT_NEAR(hdot + 0.1 * h * h * h, 0.0, 1e-6);
  EXPECT_LT(u[0].x(), 1.0);
}

// The share rules on two agents 0.5 m apart along x, approaching (b_ij < 0).
// Expected shares from the definitions (header comment), not from the code:
// kAlphaRatio gives α_i/(α_i+α_j); kCapacity gives the same when no velocity
// barrier binds, and everything to the other agent when one is at its speed
// limit in the direction that would push the pair apart.
TEST(ZbfQpController, ShareRules) {
  auto row_b = [](ZbfShareRule rule, const std::vector<Eigen::Vector2d>& v, int agent, double beta0 = 0.5) {
    ZbfQpOptions o;
    o.alpha = {1.0, 3.0};
    o.beta = {beta0, 0.5};
    o.share_rule = rule;
    o.velocity_barrier_gain_per_s = 100.0;
    ZbfQpController ctrl;
    EXPECT_EQ(ctrl.Setup(2, o), Status::kSolved) << ctrl.message();
    const std::vector<Eigen::Vector2d> p = {{0, 0}, {0.5, 0}}, un = {{0, 0}, {0, 0}};
    std::vector<Eigen::Vector2d> u(2);
    (void)ctrl.Step(p, v, un, u);
    std::span<const Eigen::Vector2d> a;
    std::span<const double> b;
    const int rows = ctrl.AgentConstraints(agent, p, v, a, b);
    EXPECT_GE(rows, 1);
    const int other = 1 - agent;
    const ZbfPair z = ComputeZbfPair(p[agent], v[agent], p[other], v[other], 4.0, 0.1, 0.1, 1e-9);
    EXPECT_LT(z.b, 0.0);
    return b[0] / z.b;  // the share of b_ij this agent got
  };
  // Both moving slowly towards each other: no velocity barrier binds.
  const std::vector<Eigen::Vector2d> slow = {{0.2, 0}, {-0.2, 0}};
  EXPECT_NEAR(row_b(ZbfShareRule::kAlphaRatio, slow, 0), 0.25, 1e-15);
  EXPECT_NEAR(row_b(ZbfShareRule::kCapacity, slow, 0), 0.25, 1e-12);
  EXPECT_NEAR(row_b(ZbfShareRule::kCapacity, slow, 1), 0.75, 1e-12);
  // Agent 1 (v_x = −0.5) chases agent 0, which already runs away from it at
  // its limit β_0 = 0.3 m/s (v_x = −0.3): agent 0 cannot push the pair apart
  // (capacity 0) and agent 1 takes the whole constraint.
  const std::vector<Eigen::Vector2d> chase = {{-0.3, 0}, {-0.5, 0}};
  EXPECT_NEAR(row_b(ZbfShareRule::kAlphaRatio, chase, 0, 0.3), 0.25, 1e-15);
  EXPECT_NEAR(row_b(ZbfShareRule::kCapacity, chase, 0, 0.3), 0.0, 1e-15);
  EXPECT_NEAR(row_b(ZbfShareRule::kCapacity, chase, 1, 0.3), 1.0, 1e-15);
}

TEST(ZbfQpController, CentralizedObjectiveNoLargerThanStackedPerAgent) {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Scene s = GridScene(6, 0.3, 0.03, 100 + seed, 0.75);
    const int n = static_cast<int>(s.p.size());
    std::mt19937_64 rng(2000 + seed);
    std::uniform_real_distribution<double> ud(-1.0, 1.0);
    for (auto& un : s.u_nom) un = {ud(rng), ud(rng)};
    ZbfQpController ctrl;
    ASSERT_EQ(ctrl.Setup(n, BenchOptions(n)), Status::kSolved);
    std::vector<Eigen::Vector2d> u(n);
    const Status st = ctrl.Step(s.p, s.v, s.u_nom, u);
    if (st != Status::kSolved) continue;  // the comparison holds on steps without fallback
    SparseQpProblem qp;
    ASSERT_TRUE(ctrl.AssembleCentralized(s.p, s.v, s.u_nom, qp));
    SparseQpSolver solver;
    const SparseQpResult r = solver.Solve(qp);
    ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
    Eigen::VectorXd stacked(2 * n);
    double f_stacked = 0.0;
    for (int i = 0; i < n; ++i) {
      stacked.segment<2>(2 * i) = u[i];
      f_stacked += 0.5 * (u[i] - s.u_nom[i]).squaredNorm();
    }
    // The stacked solution is feasible for the centralized QP (shares sum to b_ij).
    const Eigen::VectorXd As = qp.A * stacked;
    for (Eigen::Index k = 0; k < As.size(); ++k) {
      EXPECT_LE(As[k], qp.u[k] + 1e-10 * (1 + std::abs(qp.u[k])));
      EXPECT_GE(As[k], qp.l[k] - 1e-10 * (1 + std::abs(qp.l[k])));
    }
    EXPECT_LE(r.primal_residual, 1e-8);
    EXPECT_LE(r.objective, f_stacked * (1 + 1e-8) + 1e-12);
    ++compared;
  }
  EXPECT_GE(compared, 3);
}

TEST(LqrConsensus, BracketedLawWithOffsets) {
  // Two agents, a_12 = a_21 = 1, b = (1, 0). Hand computation of (6.3) with
  // brackets: û_1 = −cK[(x̃_1 − x̃_2) + (x̃_1 − x_r)], x̃_i = x_i − δ̄_i.
  Eigen::Matrix<double, 2, 4> K;
  K << 0.2236068, 0, 1.2030019, 0, 0, 0.2236068, 0, 1.2030019;
  Eigen::MatrixXd adj(2, 2);
  adj << 0, 1, 1, 0;
  const models::Graph g = models::Graph::FromAdjacency(adj, false);
  LqrConsensusController c;
  const std::vector<Eigen::Vector2d> offsets = {{0.2, 0.0}, {-0.2, 0.0}};
  ASSERT_EQ(c.Setup(K, 2.0, g, Eigen::Vector2d(1.0, 0.0), offsets), Status::kSolved) << c.message();
  const std::vector<Eigen::Vector2d> p = {{1.0, 2.0}, {0.0, -1.0}}, v = {{0.1, 0.0}, {0.0, 0.3}};
  std::vector<Eigen::Vector2d> u(2);
  ASSERT_EQ(c.Compute(p, v, {0.5, 0.5}, {0.0, 0.0}, u), Status::kSolved);
  Eigen::Vector4d x1, x2, xr;
  x1 << 1.0 - 0.2, 2.0, 0.1, 0.0;
  x2 << 0.0 + 0.2, -1.0, 0.0, 0.3;
  xr << 0.5, 0.5, 0.0, 0.0;
  const Eigen::Vector2d u1 = -2.0 * K * ((x1 - x2) + (x1 - xr));
  const Eigen::Vector2d u2 = -2.0 * K * (x2 - x1);
  EXPECT_LE((u[0] - u1).norm(), 1e-14);
  EXPECT_LE((u[1] - u2).norm(), 1e-14);
  // At the formation (p_i = p_r + δ_i, v = 0) the input vanishes.
  const std::vector<Eigen::Vector2d> pf = {{0.7, 0.5}, {0.3, 0.5}}, vf = {{0, 0}, {0, 0}};
  ASSERT_EQ(c.Compute(pf, vf, {0.5, 0.5}, {0.0, 0.0}, u), Status::kSolved);
  EXPECT_LE(u[0].norm() + u[1].norm(), 1e-15);
}

}  // namespace
}  // namespace concord::online
