// The sparse (CHOLMOD) QP solver on the Maros–Mészáros subset in
// tests/data/maros (objectives compared with optimal.tsv, read here) and
// against the exact dense 2-D solver on small separable instances.
#include "concord/online/sparse_qp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include "concord/online/dense_qp2d.h"
#include "support/checkers.h"
#include "support/mmqp_reader.h"
#include "support/stacked_qp2d.h"

namespace concord::online {
namespace {

class MarosTest : public ::testing::TestWithParam<std::string> {};

TEST_P(MarosTest, ObjectiveAndFeasibility) {
  const std::string name = GetParam();
  const auto opt = concord::testing::ReadMarosOptimal();
  ASSERT_EQ(opt.size(), 20u) << "optimal.tsv should list the 20 instances";
  ASSERT_TRUE(opt.count(name)) << name;
  const SparseQpProblem p = concord::testing::ReadMmqp(concord::testing::DataPath("maros/" + name + ".qp"));
  SparseQpSolver solver;
  const SparseQpResult r = solver.Solve(p);
  std::printf("%-10s %s\n", name.c_str(), r.Summary().c_str());
  EXPECT_EQ(r.status, Status::kSolved) << r.message;
  const double ref = opt.at(name);
  EXPECT_LE(std::abs(r.objective - ref), 1e-6 * std::max(1.0, std::abs(ref)))
      << name << ": objective " << r.objective << " vs " << ref;
  EXPECT_LE(r.primal_residual, 1e-8 * (1.0 + p.u.cwiseAbs().cwiseMin(1e20).maxCoeff())) << name;
}

INSTANTIATE_TEST_SUITE_P(MarosMeszaros, MarosTest,
                         ::testing::Values("HS21", "HS35", "HS35MOD", "HS51", "HS52", "HS53", "HS76", "HS118",
                                           "GENHS28", "QAFIRO", "QADLITTL", "DUALC1", "CVXQP1_S", "QPCBLEND",
                                           "QSHARE1B", "AUG3DC", "TAME", "ZECEVIC2", "DUAL1", "LOTSCHD"));

// N independent 2-D QPs stacked into one sparse QP (block-diagonal P = I,
// each agent's half-planes on its own two columns) must reproduce the exact
// dense solutions.
TEST(SparseQp, StackedSeparableQpsMatchDenseSolver) {
  const int N = 40;
  const concord::testing::StackedQp2d stacked = concord::testing::MakeStackedQp2d(7, N, 6, false);
  ASSERT_TRUE(stacked.dense_solved);
  const SparseQpProblem& p = stacked.qp;
  const std::vector<Eigen::Vector2d>& dense = stacked.dense;
  SparseQpSolver solver;
  const auto r = solver.Solve(p);
  ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
  for (int i = 0; i < N; ++i) {
    EXPECT_LE((r.x.segment<2>(2 * i) - dense[i]).lpNorm<Eigen::Infinity>(), 1e-7) << "agent " << i;
  }
  // The same problem again reuses the symbolic analysis and agrees.
  SparseQpWarmStart warm{r.x, r.y};
  const auto r2 = solver.Solve(p, &warm);
  EXPECT_TRUE(r2.analysis_reused);
  EXPECT_EQ(r2.status, Status::kSolved) << r2.Summary();
  EXPECT_LE((r2.x - r.x).lpNorm<Eigen::Infinity>(), 1e-7);
}

TEST(SparseQp, CarryRowMultipliersMatchesRowsByPattern) {
  // Previous rows: {0,1}, {2,3}, {0,1} (a second row with that pattern), {1}.
  Eigen::SparseMatrix<double> a_prev(4, 4), a_new(4, 4);
  std::vector<Eigen::Triplet<double>> t = {{0, 0, 1.0},  {0, 1, 2.0}, {1, 2, 1.0}, {1, 3, 1.0},
                                           {2, 0, -1.0}, {2, 1, 0.5}, {3, 1, 1.0}};
  a_prev.setFromTriplets(t.begin(), t.end());
  // New rows: {2,3}, {0,1}, {0,2} (new), {0,1}; row {1} is gone.
  t = {{0, 2, 3.0}, {0, 3, 1.0}, {1, 0, 1.0}, {1, 1, 1.0}, {2, 0, 1.0}, {2, 2, 1.0}, {3, 0, 2.0}, {3, 1, 2.0}};
  a_new.setFromTriplets(t.begin(), t.end());
  const Eigen::VectorXd y_prev = (Eigen::VectorXd(4) << 10.0, 20.0, 30.0, 40.0).finished();
  const Eigen::VectorXd y = CarryRowMultipliers(a_prev, y_prev, a_new);
  ASSERT_EQ(y.size(), 4);
  EXPECT_EQ(y[0], 20.0);
  EXPECT_EQ(y[1], 10.0);  // first {0,1} row to the first
  EXPECT_EQ(y[2], 0.0);   // no such row before
  EXPECT_EQ(y[3], 30.0);  // second to the second
}

// A chain of agents coupled by pair rows like the centralized ZBF-QP, whose
// pair set changes from one solve to the next: the persistent solver (ordering
// reused, METIS or AMD, warm start carried by CarryRowMultipliers) must agree
// with a fresh solver per problem (its own ordering, cold start).
TEST(SparseQp, ChangingPatternsWithReusedOrderingAgreeWithFreshSolves) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int N = 60;
  for (const auto ordering : {SparseQpOptions::Ordering::kAmd, SparseQpOptions::Ordering::kMetis}) {
    SparseQpOptions opt;
    opt.ordering = ordering;
    SparseQpSolver persistent(opt);
    SparseQpResult prev;
    Eigen::SparseMatrix<double> prev_a;
    int reused = 0;
    for (int step = 0; step < 6; ++step) {
      SparseQpProblem p;
      p.P.resize(2 * N, 2 * N);
      p.P.setIdentity();
      p.q.resize(2 * N);
      for (int k = 0; k < 2 * N; ++k) p.q[k] = 2 * u01(rng) - 1;
      std::vector<Eigen::Triplet<double>> t;
      std::vector<double> l, u;
      int row = 0;
      for (int i = 0; i + 1 < N; ++i) {
        for (int j = i + 1; j < std::min(N, i + 4); ++j) {
          if (u01(rng) < 0.3) continue;  // this pair is out of range this step
          const double ang = 2 * M_PI * u01(rng);
          const Eigen::Vector2d d(std::cos(ang), std::sin(ang));
          t.emplace_back(row, 2 * i, -d.x());
          t.emplace_back(row, 2 * i + 1, -d.y());
          t.emplace_back(row, 2 * j, d.x());
          t.emplace_back(row, 2 * j + 1, d.y());
          l.push_back(-std::numeric_limits<double>::infinity());
          u.push_back(0.05 + 0.2 * u01(rng));
          ++row;
        }
      }
      for (int k = 0; k < 2 * N; ++k) {
        t.emplace_back(row++, k, 1.0);
        l.push_back(-1.0);
        u.push_back(1.0);
      }
      p.A.resize(row, 2 * N);
      p.A.setFromTriplets(t.begin(), t.end());
      p.l = Eigen::Map<Eigen::VectorXd>(l.data(), row);
      p.u = Eigen::Map<Eigen::VectorXd>(u.data(), row);
      SparseQpSolver fresh;
      const SparseQpResult ref = fresh.Solve(p);
      ASSERT_EQ(ref.status, Status::kSolved) << ref.Summary();
      SparseQpResult r;
      if (step == 0) {
        r = persistent.Solve(p);
      } else {
        const SparseQpWarmStart w{prev.x, CarryRowMultipliers(prev_a, prev.y, p.A)};
        r = persistent.Solve(p, &w);
        reused += r.ordering_reused;
      }
      ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
      EXPECT_LE(std::abs(r.objective - ref.objective), 1e-8 * (1.0 + std::abs(ref.objective))) << "step " << step;
      // P = I: each point within a gap ε of the optimum is within √(2ε) of it
      // (ε ≈ tolerance·(1 + |f|) = 1e-9·(1 + |f|)), so the two agree to ~1e-4.
      EXPECT_LE((r.x - ref.x).norm(), 2.0 * std::sqrt(2e-9 * (1.0 + std::abs(ref.objective)))) << "step " << step;
      EXPECT_LE(r.primal_residual, 1e-8);
      prev = r;
      prev_a = p.A;
    }
    EXPECT_EQ(reused, 5);  // every later step changed the pattern and kept the ordering
  }
}

TEST(SparseQp, DetectsPrimalInfeasibility) {
  // x ≥ 1 and x ≤ −1.
  SparseQpProblem p;
  p.P.resize(1, 1);
  p.P.insert(0, 0) = 1.0;
  p.q = Eigen::VectorXd::Zero(1);
  p.A.resize(2, 1);
  p.A.insert(0, 0) = 1.0;
  p.A.insert(1, 0) = 1.0;
  p.l = Eigen::Vector2d(1.0, -std::numeric_limits<double>::infinity());
  p.u = Eigen::Vector2d(std::numeric_limits<double>::infinity(), -1.0);
  SparseQpSolver solver;
  const auto r = solver.Solve(p);
  EXPECT_EQ(r.status, Status::kPrimalInfeasible) << r.Summary();
}

TEST(SparseQp, DetectsDualInfeasibility) {
  // minimise −x subject to x ≥ 0 (P = 0): unbounded.
  SparseQpProblem p;
  p.P.resize(1, 1);
  p.q = -Eigen::VectorXd::Ones(1);
  p.A.resize(1, 1);
  p.A.insert(0, 0) = 1.0;
  p.l = Eigen::VectorXd::Zero(1);
  p.u = Eigen::VectorXd::Constant(1, std::numeric_limits<double>::infinity());
  SparseQpSolver solver;
  const auto r = solver.Solve(p);
  EXPECT_EQ(r.status, Status::kDualInfeasible) << r.Summary();
}

TEST(SparseQp, RejectsBadSizes) {
  SparseQpProblem p;
  p.P.resize(2, 2);
  p.q = Eigen::VectorXd::Zero(3);
  SparseQpSolver solver;
  const auto r = solver.Solve(p);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("q"), std::string::npos);
}

}  // namespace
}  // namespace concord::online
