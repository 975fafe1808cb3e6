// The active-set projection solver (projection_qp.h) and the component split
// (sparse_qp_components.h), against independent references:
//  * the committed centralized ZBF-QP scenes (tests/data/zbf_centralized) and
//    cvxopt's solutions of them, recorded with make_reference.py beside them;
//  * the exact 2-D solver (dense_qp2d.h, itself checked against enumeration)
//    on stacked separable problems;
//  * the Maros–Mészáros instances whose P is diagonal and positive
//    (tests/data/maros/optimal.tsv);
//  * the KKT conditions, re-checked here from x and y alone;
//  * the whole problem against its components, on random multi-group scenes.
#include "concord/online/projection_qp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "concord/online/dense_qp2d.h"
#include "concord/online/sparse_qp_components.h"
#include "concord/online/zbf_qp_controller.h"
#include "support/checkers.h"
#include "support/mmqp_reader.h"
#include "support/stacked_qp2d.h"

namespace concord::online {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// KKT residuals of (x, y) for ½xᵀDx + qᵀx s.t. l ≤ Ax ≤ u, from the data alone.
struct Kkt {
  double stationarity = 0.0;     // ‖Dx + q + Aᵀy‖∞
  double violation = 0.0;        // max violation of l ≤ Ax ≤ u
  double wrong_sign = 0.0;       // largest multiplier of the wrong sign (or at an infinite bound)
  double complementarity = 0.0;  // max_r |y_r|·(distance of a_rᵀx from the bound y_r pushes against)
};

Kkt CheckKkt(const SparseQpProblem& p, const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  Kkt k;
  const Eigen::SparseMatrix<double> P = p.P.selfadjointView<Eigen::Upper>();
  k.stationarity = (P * x + p.q + p.A.transpose() * y).lpNorm<Eigen::Infinity>();
  const Eigen::VectorXd ax = p.A * x;
  for (Eigen::Index r = 0; r < ax.size(); ++r) {
    k.violation = std::max({k.violation, ax[r] - p.u[r], p.l[r] - ax[r]});
    if (y[r] > 0.0) {
      if (!std::isfinite(p.u[r]))
        k.wrong_sign = std::max(k.wrong_sign, y[r]);
      else
        k.complementarity = std::max(k.complementarity, y[r] * std::abs(p.u[r] - ax[r]));
    } else if (y[r] < 0.0) {
      if (!std::isfinite(p.l[r]))
        k.wrong_sign = std::max(k.wrong_sign, -y[r]);
      else
        k.complementarity = std::max(k.complementarity, -y[r] * std::abs(ax[r] - p.l[r]));
    }
  }
  return k;
}

::testing::AssertionResult ExactKkt(const SparseQpProblem& p, const ProjectionQpResult& r, double tol) {
  if (r.x.size() != p.P.rows() || r.y.size() != p.A.rows())
    return ::testing::AssertionFailure() << "x or y has the wrong size";
  const Kkt k = CheckKkt(p, r.x, r.y);
  if (k.stationarity <= tol && k.violation <= tol && k.wrong_sign == 0.0 && k.complementarity <= tol)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "stationarity " << k.stationarity << ", violation " << k.violation
                                       << ", wrong-sign multiplier " << k.wrong_sign << ", complementarity "
                                       << k.complementarity << " (tolerance " << tol << ")";
}

std::vector<double> ReadColumn(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<double> v;
  for (double t; in >> t;) v.push_back(t);
  return v;
}

struct Reference {
  std::string name, status;
  double objective = 0.0, gap = 0.0;
};

std::vector<Reference> ReadReferences() {
  std::ifstream in(testing::DataPath("zbf_centralized/reference.tsv"));
  EXPECT_TRUE(in.good());
  std::vector<Reference> refs;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    Reference r;
    int iterations = 0;
    double violation = 0.0;
    ss >> r.name >> r.status >> iterations >> r.objective >> violation >> r.gap;
    refs.push_back(r);
  }
  return refs;
}

// The committed scenes: our exact point against cvxopt's (an interior point
// at abstol 1e-11: its objective is good to about its gap, its x to roughly
// the square root of that in the directions the objective barely curves).
TEST(ProjectionQp, CommittedZbfScenesMatchCvxopt) {
  const std::vector<Reference> refs = ReadReferences();
  ASSERT_EQ(refs.size(), 6u) << "reference.tsv should list the 6 committed scenes";
  for (const Reference& ref : refs) {
    SCOPED_TRACE(ref.name);
    const SparseQpProblem p = testing::ReadMmqp(testing::DataPath("zbf_centralized/" + ref.name + ".qp"));
    const std::vector<double> x_ref = ReadColumn(testing::DataPath("zbf_centralized/" + ref.name + ".x"));
    ASSERT_EQ(static_cast<Eigen::Index>(x_ref.size()), p.P.rows());
    ProjectionQpSolver solver;
    const ProjectionQpResult r = solver.Solve(p);
    ASSERT_EQ(r.status, Status::kSolved) << r.message;
    EXPECT_TRUE(r.used_interior_point);  // a cold start finds the active set by the interior point
    EXPECT_TRUE(ExactKkt(p, r, 1e-12));
    EXPECT_LE(std::abs(r.objective - ref.objective), 1e-9 * (1.0 + std::abs(ref.objective)) + ref.gap)
        << "ours " << r.objective << ", cvxopt " << ref.objective;
    const Eigen::VectorXd xr = Eigen::Map<const Eigen::VectorXd>(x_ref.data(), x_ref.size());
    EXPECT_LE((r.x - xr).lpNorm<Eigen::Infinity>(), 1e-4);
    // Warm from its own answer: one sweep confirms it, no interior point.
    const SparseQpWarmStart warm{r.x, r.y};
    const ProjectionQpResult again = solver.Solve(p, &warm);
    ASSERT_EQ(again.status, Status::kSolved) << again.message;
    EXPECT_FALSE(again.used_interior_point);
    EXPECT_EQ(again.active_set_iterations, 1);
    EXPECT_LE((again.x - r.x).lpNorm<Eigen::Infinity>(), 1e-13);
  }
}

// N independent 2-D QPs (D = I, half-planes and a box per agent) stacked:
// the exact dense solver's answers, to rounding.
TEST(ProjectionQp, StackedSeparableQpsMatchDenseSolver) {
  const int N = 60;
  const testing::StackedQp2d stacked = testing::MakeStackedQp2d(17, N, 8, true);
  ASSERT_TRUE(stacked.dense_solved);
  const SparseQpProblem& p = stacked.qp;
  const std::vector<Eigen::Vector2d>& dense = stacked.dense;
  ProjectionQpSolver solver;
  const ProjectionQpResult r = solver.Solve(p);
  ASSERT_EQ(r.status, Status::kSolved) << r.message;
  EXPECT_TRUE(ExactKkt(p, r, 1e-12));
  for (int i = 0; i < N; ++i)
    EXPECT_LE((r.x.segment<2>(2 * i) - dense[i]).lpNorm<Eigen::Infinity>(), 1e-12) << "agent " << i;
  // The components are the agents.
  const SparseQpComponents comp = FindSparseQpComponents(p);
  EXPECT_EQ(comp.count, N);
}

// The Maros–Mészáros instances with a diagonal positive P, against their
// published optima; the others must be refused with a message naming P.
TEST(ProjectionQp, MarosMeszarosWithDiagonalHessian) {
  const auto optimal = testing::ReadMarosOptimal();
  ASSERT_EQ(optimal.size(), 20u);
  int solved = 0, refused = 0;
  for (const auto& [name, ref] : optimal) {
    SCOPED_TRACE(name);
    const SparseQpProblem p = testing::ReadMmqp(testing::DataPath("maros/" + name + ".qp"));
    bool diagonal = true;
    for (int j = 0; j < p.P.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(p.P, j); it; ++it)
        if ((it.row() != j && it.value() != 0.0) || (it.row() == j && !(it.value() > 0.0))) diagonal = false;
    Eigen::VectorXd diag = Eigen::VectorXd::Zero(p.P.rows());
    for (int j = 0; j < p.P.outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(p.P, j); it; ++it)
        if (it.row() == j) diag[j] += it.value();
    if (diag.size() > 0 && diag.minCoeff() <= 0.0) diagonal = false;
    ProjectionQpSolver solver;
    const ProjectionQpResult r = solver.Solve(p);
    if (!diagonal) {
      EXPECT_EQ(r.status, Status::kInvalidInput);
      EXPECT_NE(r.message.find("SparseQpProblem.P("), std::string::npos) << r.message;
      ++refused;
      continue;
    }
    ASSERT_EQ(r.status, Status::kSolved) << r.message;
    EXPECT_LE(std::abs(r.objective - ref), 1e-6 * std::max(1.0, std::abs(ref)))
        << "objective " << r.objective << " vs " << ref;
    const Kkt k = CheckKkt(p, r.x, r.y);
    EXPECT_LE(k.violation, 1e-8 * (1.0 + p.u.cwiseAbs().cwiseMin(1e20).maxCoeff()));
    EXPECT_EQ(k.wrong_sign, 0.0);
    ++solved;
  }
  std::printf("Maros–Mészáros with diagonal P > 0: %d solved, %d refused (P not diagonal positive)\n", solved, refused);
  EXPECT_GE(solved, 3);  // HS21, HS118, AUG3DC, ... (the count depends only on the committed files)
}

// Agents of `groups` clusters 100 m apart (out of each other's sensing
// radius): the centralized QP splits into one QP per cluster.
struct GroupScene {
  std::vector<Eigen::Vector2d> p, v, u_nom;
};

GroupScene MakeGroups(int groups, int side, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jit(-0.05, 0.05), vel(-0.03, 0.03), un(-1.0, 1.0);
  GroupScene s;
  for (int g = 0; g < groups; ++g)
    for (int a = 0; a < side; ++a)
      for (int b = 0; b < side; ++b) {
        s.p.emplace_back(100.0 * g + 0.3 * a + jit(rng), 0.3 * b + jit(rng));
        s.v.emplace_back(vel(rng), vel(rng));
        s.u_nom.emplace_back(un(rng), un(rng));
      }
  return s;
}

ZbfQpOptions GroupOptions(int n) {
  ZbfQpOptions o;
  o.alpha.assign(n, 1.0);
  o.beta.assign(n, 0.5);
  o.sensing_radius_m = 0.75;
  o.allow_short_radius = true;
  return o;
}

TEST(ProjectionQp, ComponentSplitEqualsWholeProblem) {
  int scenes = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const int groups = 2 + static_cast<int>(seed % 4);
    const GroupScene s = MakeGroups(groups, 4 + static_cast<int>(seed % 3), 300 + seed);
    const int n = static_cast<int>(s.p.size());
    ZbfQpController ctrl;
    ASSERT_EQ(ctrl.Setup(n, GroupOptions(n)), Status::kSolved) << ctrl.message();
    SparseQpProblem qp;
    ASSERT_TRUE(ctrl.AssembleCentralized(s.p, s.v, s.u_nom, qp));
    const SparseQpComponents comp = FindSparseQpComponents(qp);
    ASSERT_GE(comp.count, groups);  // a cluster may itself fall apart, never two merge
    // Every row lies in one component with all of its variables.
    for (int r = 0; r < qp.A.rows(); ++r) ASSERT_GE(comp.row_component[r], 0);
    ProjectionQpSolver whole_solver;
    const ProjectionQpResult whole = whole_solver.Solve(qp);
    ASSERT_EQ(whole.status, Status::kSolved) << whole.message;
    ProjectionQpSolver part_solver;
    const SparseQpResult split =
        SolveByComponents(qp, comp, [&](const SparseQpProblem& part) { return part_solver.Solve(part); });
    ASSERT_EQ(split.status, Status::kSolved) << split.message;
    EXPECT_LE((split.x - whole.x).lpNorm<Eigen::Infinity>(), 1e-12);
    EXPECT_LE(std::abs(split.objective - whole.objective), 1e-12 * (1.0 + std::abs(whole.objective)));
    const Kkt k = CheckKkt(qp, split.x, split.y);
    EXPECT_LE(k.stationarity, 1e-12);
    EXPECT_LE(k.violation, 1e-12);
    EXPECT_EQ(k.wrong_sign, 0.0);
    // The interior-point solver on the whole problem (its own tolerance, 1e-9).
    SparseQpSolver ipm;
    const SparseQpResult ref = ipm.Solve(qp);
    ASSERT_EQ(ref.status, Status::kSolved) << ref.Summary();
    EXPECT_LE(std::abs(ref.objective - whole.objective), 1e-8 * (1.0 + std::abs(whole.objective)));
    ++scenes;
  }
  EXPECT_EQ(scenes, 8);
}

TEST(ProjectionQp, ConstantRowsAreCheckedBySplit) {
  SparseQpProblem p;
  p.P.resize(2, 2);
  p.P.setIdentity();
  p.q = Eigen::Vector2d(-1.0, -1.0);
  p.A.resize(2, 2);
  p.A.insert(0, 0) = 1.0;  // row 0: x0 ≤ 0.5; row 1: no entry, 0 ∈ [l, u] is asked
  p.l = Eigen::Vector2d(-kInf, 1.0);
  p.u = Eigen::Vector2d(0.5, 2.0);
  const SparseQpComponents comp = FindSparseQpComponents(p);
  EXPECT_EQ(comp.count, 2);
  EXPECT_EQ(comp.row_component[1], -1);
  ProjectionQpSolver solver;
  const SparseQpResult r = SolveByComponents(p, comp, [&](const SparseQpProblem& part) { return solver.Solve(part); });
  EXPECT_EQ(r.status, Status::kPrimalInfeasible);
  EXPECT_NE(r.message.find("row 1"), std::string::npos) << r.message;
  p.l[1] = -1.0;  // now 0 ∈ [−1, 2]: solved, x = (0.5, 1)
  const SparseQpResult ok = SolveByComponents(p, comp, [&](const SparseQpProblem& part) { return solver.Solve(part); });
  ASSERT_EQ(ok.status, Status::kSolved) << ok.message;
  EXPECT_NEAR(ok.x[0], 0.5, 1e-15);
  EXPECT_NEAR(ok.x[1], 1.0, 1e-15);
  EXPECT_NEAR(ok.objective, 0.5 * 0.25 - 0.5 + 0.5 - 1.0, 1e-15);
}

// Dependent held rows (a row repeated, and a pair row implied by the two
// agents' boxes) and a non-identity diagonal D: exact by the KKT test.
TEST(ProjectionQp, DegenerateActiveSetsAndScaledHessian) {
  SparseQpProblem p;
  p.P.resize(4, 4);
  const Eigen::Vector4d d(1.0, 3.0, 0.5, 2.0);
  for (int j = 0; j < 4; ++j) p.P.insert(j, j) = d[j];
  p.q = -d.cwiseProduct(Eigen::Vector4d(2.0, 2.0, -2.0, 1.0));  // nominal (2, 2, −2, 1)
  std::vector<Eigen::Triplet<double>> t;
  // rows 0,1: x0 + x1 ≤ 1 twice; row 2: −x0 + x2 ≤ 0; rows 3–6: boxes |x_j| ≤ 1
  t = {{0, 0, 1.0}, {0, 1, 1.0}, {1, 0, 1.0}, {1, 1, 1.0}, {2, 0, -1.0},
       {2, 2, 1.0}, {3, 0, 1.0}, {4, 1, 1.0}, {5, 2, 1.0}, {6, 3, 1.0}};
  p.A.resize(7, 4);
  p.A.setFromTriplets(t.begin(), t.end());
  p.l = (Eigen::VectorXd(7) << -kInf, -kInf, -kInf, -1, -1, -1, -1).finished();
  p.u = (Eigen::VectorXd(7) << 1, 1, 0, 1, 1, 1, 1).finished();
  ProjectionQpSolver solver;
  const ProjectionQpResult r = solver.Solve(p);
  ASSERT_EQ(r.status, Status::kSolved) << r.message;
  EXPECT_TRUE(ExactKkt(p, r, 1e-12));
  // By hand: x3 = 1 (its nominal, on its bound with multiplier 0), x2 = −1
  // (box), and on x0 + x1 ≤ 1 the line's optimum x1 = 1.25 breaks the box,
  // so x1 = 1 and x0 = min(2, 0) = 0 (multipliers 2 on the pair row, 1 on
  // the box of x1).
  EXPECT_LE((r.x - Eigen::Vector4d(0.0, 1.0, -1.0, 1.0)).lpNorm<Eigen::Infinity>(), 1e-14) << r.x.transpose();
  // Against the interior point (its x3 sits √μ inside the degenerate bound).
  SparseQpOptions tight;
  tight.tolerance = 1e-11;
  SparseQpSolver ipm(tight);
  const SparseQpResult ref = ipm.Solve(p);
  ASSERT_EQ(ref.status, Status::kSolved);
  EXPECT_LE(std::abs(ref.objective - r.objective), 1e-9);
  EXPECT_LE((ref.x - r.x).lpNorm<Eigen::Infinity>(), 1e-5);
  // Warm from both duplicate rows held: the same point.
  Eigen::VectorXd y = Eigen::VectorXd::Zero(7);
  y[0] = y[1] = 1.0;
  const SparseQpWarmStart warm{r.x, y};
  const ProjectionQpResult w = solver.Solve(p, &warm);
  ASSERT_EQ(w.status, Status::kSolved) << w.message;
  EXPECT_TRUE(ExactKkt(p, w, 1e-12));
  EXPECT_LE((w.x - r.x).lpNorm<Eigen::Infinity>(), 1e-12);
}

// A warm start with random signs, on a committed scene: the same answer.
TEST(ProjectionQp, BadWarmStartStillGivesTheProjection) {
  const SparseQpProblem p = testing::ReadMmqp(testing::DataPath("zbf_centralized/zbf_centralized_n40.qp"));
  ProjectionQpSolver solver;
  const ProjectionQpResult cold = solver.Solve(p);
  ASSERT_EQ(cold.status, Status::kSolved) << cold.message;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ud(-1.0, 1.0);
  Eigen::VectorXd y(p.A.rows()), x(p.P.rows());
  for (Eigen::Index r = 0; r < y.size(); ++r) y[r] = ud(rng);
  for (Eigen::Index j = 0; j < x.size(); ++j) x[j] = ud(rng);
  const SparseQpWarmStart warm{x, y};
  const ProjectionQpResult r = solver.Solve(p, &warm);
  ASSERT_EQ(r.status, Status::kSolved) << r.message;
  EXPECT_TRUE(ExactKkt(p, r, 1e-12));
  EXPECT_LE((r.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-12);
  // A warm start of the wrong size is not used (and harms nothing).
  const SparseQpWarmStart wrong{Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(2)};
  const ProjectionQpResult r2 = solver.Solve(p, &wrong);
  ASSERT_EQ(r2.status, Status::kSolved);
  EXPECT_LE((r2.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-12);
}

TEST(ProjectionQp, EmptyPolyhedronIsPrimalInfeasible) {
  SparseQpProblem p;
  p.P.resize(2, 2);
  p.P.setIdentity();
  p.q = Eigen::Vector2d::Zero();
  std::vector<Eigen::Triplet<double>> t = {{0, 0, 1.0}, {0, 1, 1.0}, {1, 0, 1.0}, {2, 1, 1.0}};
  p.A.resize(3, 2);
  p.A.setFromTriplets(t.begin(), t.end());
  p.l = Eigen::Vector3d(3.0, -1.0, -1.0);  // x0 + x1 ≥ 3 with |x0|, |x1| ≤ 1
  p.u = Eigen::Vector3d(kInf, 1.0, 1.0);
  ProjectionQpSolver solver;
  const ProjectionQpResult r = solver.Solve(p);
  EXPECT_EQ(r.status, Status::kPrimalInfeasible) << r.message;
  EXPECT_TRUE(r.used_interior_point);
  ProjectionQpOptions no_fallback;
  no_fallback.use_fallback = false;
  ProjectionQpSolver alone(no_fallback);
  const ProjectionQpResult r2 = alone.Solve(p);
  EXPECT_NE(r2.status, Status::kSolved);
  EXPECT_FALSE(r2.used_interior_point);
  EXPECT_NE(r2.message.find("ProjectionQp:"), std::string::npos);
}

TEST(ProjectionQp, BadInputIsRefusedWithItsReason) {
  SparseQpProblem p;
  p.P.resize(2, 2);
  p.P.insert(0, 0) = 1.0;
  p.P.insert(0, 1) = 0.5;  // off the diagonal
  p.P.insert(1, 1) = 1.0;
  p.q = Eigen::Vector2d::Zero();
  p.A.resize(1, 2);
  p.A.insert(0, 0) = 1.0;
  p.l = Eigen::VectorXd::Constant(1, -1.0);
  p.u = Eigen::VectorXd::Constant(1, 1.0);
  ProjectionQpSolver solver;
  ProjectionQpResult r = solver.Solve(p);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("SparseQpProblem.P(0, 1)"), std::string::npos) << r.message;
  p.P.coeffRef(0, 1) = 0.0;
  p.P.coeffRef(1, 1) = 0.0;  // a zero diagonal entry
  r = solver.Solve(p);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("SparseQpProblem.P(1, 1)"), std::string::npos) << r.message;
  p.P.coeffRef(1, 1) = 1.0;
  p.q[1] = std::nan("");
  r = solver.Solve(p);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("SparseQpProblem.q"), std::string::npos) << r.message;
  p.q[1] = 0.0;
  p.l[0] = 2.0;  // l > u
  r = solver.Solve(p);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("row 0"), std::string::npos) << r.message;
  p.l[0] = -1.0;
  EXPECT_EQ(solver.Solve(p).status, Status::kSolved);
}

TEST(ProjectionQp, OptionsAreCheckedWithTheirField) {
  auto refused = [](ProjectionQpOptions o, const std::string& field) {
    std::string why;
    EXPECT_EQ(o.Validate(&why), Status::kInvalidInput) << field;
    EXPECT_NE(why.find("ProjectionQpOptions." + field), std::string::npos) << why;
    ProjectionQpSolver solver(o);
    SparseQpProblem p;
    p.P.resize(1, 1);
    p.P.insert(0, 0) = 1.0;
    p.q = Eigen::VectorXd::Zero(1);
    p.A.resize(0, 1);
    const ProjectionQpResult r = solver.Solve(p);
    EXPECT_EQ(r.status, Status::kInvalidInput);
    EXPECT_NE(r.message.find(field), std::string::npos) << r.message;
  };
  ProjectionQpOptions o;
  EXPECT_EQ(o.Validate(), Status::kSolved);
  o.tolerance = 0.0;
  refused(o, "tolerance");
  o = {};
  o.crossover_tolerance = std::nan("");
  refused(o, "crossover_tolerance");
  o = {};
  o.max_iterations = -1;
  refused(o, "max_iterations");
  o = {};
  o.max_crossover_sweeps = -2;
  refused(o, "max_crossover_sweeps");
  o = {};
  o.regularization = -1.0;
  refused(o, "regularization");
  o = {};
  o.start_multiplier_threshold = kInf;
  refused(o, "start_multiplier_threshold");
  o = {};
  o.max_refinement_steps = -1;
  refused(o, "max_refinement_steps");
  o = {};
  o.fallback.step_fraction = 1.5;
  refused(o, "fallback");
}

}  // namespace
}  // namespace concord::online
