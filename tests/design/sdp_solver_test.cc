// The SDP barrier solver against SDPLIB 1.2 (tests/data/sdplib): VSDP's
// rigorous bounds, the CSDP/SDPA runs in reference_solver_runs.tsv, and
// certificates of infeasibility re-checked here with dense linear algebra.
#include "concord/design/sdp_solver.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "concord/design/sdpa_format.h"
#include "support/checkers.h"

namespace concord::design {
namespace {

std::vector<std::vector<std::string>> ReadTsv(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '\t')) f.push_back(cell);
    rows.push_back(f);
  }
  return rows;
}

double ParseBound(const std::string& s) {
  if (s == "inf") return INFINITY;
  if (s == "-inf") return -INFINITY;
  return std::stod(s);
}

struct Reference {
  double vsdp_lower = -INFINITY, vsdp_upper = INFINITY;
  std::map<std::string, std::vector<std::string>> runs;  // solver → row of reference_solver_runs.tsv
};

const std::map<std::string, Reference>& References() {
  static const std::map<std::string, Reference> refs = [] {
    std::map<std::string, Reference> r;
    const auto opt = ReadTsv(testing::DataPath("sdplib/optimal_values.tsv"));
    for (const auto& row : opt) {
      if (row.size() < 9 || row[0] == "name") continue;
      r[row[0]].vsdp_lower = ParseBound(row[7]);
      r[row[0]].vsdp_upper = ParseBound(row[8]);
    }
    const auto runs = ReadTsv(testing::DataPath("sdplib/reference_solver_runs.tsv"));
    for (const auto& row : runs) {
      if (row.size() < 24 || row[0] == "name") continue;
      r[row[0]].runs[row[5]] = row;
    }
    return r;
  }();
  return refs;
}

// Independent checks of a result (dense, not using the solver's helpers).
struct Check {
  double err1, err5, err6, lmin_X, lmin_Z;
  double norm_Z;  // max_b ‖Z_b‖₂
};
Check Recheck(const SdpProblem& p, const SdpResult& r) {
  Check c{};
  const int m = p.num_variables();
  Eigen::VectorXd res(m);
  double f0x = 0.0, xz = 0.0;
  c.lmin_X = c.lmin_Z = INFINITY;
  c.norm_Z = 0.0;
  std::vector<Eigen::MatrixXd> Z(p.num_blocks());
  for (int b = 0; b < p.num_blocks(); ++b) {
    Z[b] = -p.DenseBlock(0, b);
    for (int i = 1; i <= m; ++i) Z[b] += r.y(i - 1) * p.DenseBlock(i, b);
    f0x += (p.DenseBlock(0, b).array() * r.X[b].array()).sum();
    xz += (Z[b].array() * r.X[b].array()).sum();
    c.lmin_X = std::min(c.lmin_X, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(r.X[b]).eigenvalues()(0));
    const Eigen::VectorXd ez = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Z[b]).eigenvalues();
    c.lmin_Z = std::min(c.lmin_Z, ez(0));
    c.norm_Z = std::max(c.norm_Z, ez.cwiseAbs().maxCoeff());
  }
  for (int i = 1; i <= m; ++i) {
    double s = 0.0;
    for (int b = 0; b < p.num_blocks(); ++b) s += (p.DenseBlock(i, b).array() * r.X[b].array()).sum();
    res(i - 1) = s - p.c(i - 1);
  }
  const double pobj = p.c.dot(r.y);
  const double denom = 1.0 + std::abs(pobj) + std::abs(f0x);
  c.err1 = res.norm() / (1.0 + p.c.lpNorm<1>());
  c.err5 = (pobj - f0x) / denom;
  c.err6 = xz / denom;
  return c;
}

// Relative distance of `value` from the VSDP interval (both sides finite),
// else from the CSDP primal objective (README: "How to judge an objective").
double RelativeError(const std::string& name, double value, std::string* against) {
  const Reference& ref = References().at(name);
  if (std::isfinite(ref.vsdp_lower) && std::isfinite(ref.vsdp_upper)) {
    *against = "VSDP interval";
    const double d = value < ref.vsdp_lower   ? ref.vsdp_lower - value
                     : value > ref.vsdp_upper ? value - ref.vsdp_upper
                                              : 0.0;
    return d / std::max(1.0, std::abs(value));
  }
  const double csdp = std::stod(ref.runs.at("csdp")[11]);
  *against = "CSDP pobj";
  return std::abs(value - csdp) / std::max(1.0, std::abs(csdp));
}

class WellPosed : public ::testing::TestWithParam<std::string> {};

TEST_P(WellPosed, OptimalWithinOneMillionthOfTheReference) {
  const std::string name = GetParam();
  const SdpProblem p = ReadSdpaFile(testing::DataPath("sdplib/" + name + ".dat-s"));
  const SdpResult r = SolveSdp(p);
  std::printf("[sdplib] %-9s %s\n", name.c_str(), r.Summary().c_str());
  ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
  std::string against;
  const double rel = RelativeError(name, r.primal_objective, &against);
  EXPECT_LE(rel, 1e-6) << name << " objective " << r.primal_objective << " vs " << against;
  // DIMACS errors recomputed here, independently of the solver.
  const Check c = Recheck(p, r);
  std::printf("[sdplib] %-9s recheck: λmin(X) %.3g, λmin(Z) %.3g, ‖Z‖₂ %.3g\n", name.c_str(), c.lmin_X, c.lmin_Z,
              c.norm_Z);
  EXPECT_LE(c.err1, 1e-7);
  EXPECT_LE(std::abs(c.err5), 1e-7);
  EXPECT_LE(std::abs(c.err6), 1e-7);
  EXPECT_GE(c.lmin_X, -1e-12);
  // Z = Σ y_i F_i − F_0 recomputed from the returned y: positive definite
  // up to the rounding of that sum (the solver's own iterate is interior; gpp100
  // gives λ_min = −1.9e-11 in the sanitizer build, whose code rounds differently).
  EXPECT_GT(c.lmin_Z, -1e-13 * std::max(1.0, c.norm_Z)) << "λ_min(Z) " << c.lmin_Z << ", ‖Z‖₂ " << c.norm_Z;
  EXPECT_NEAR(c.err1, r.dimacs.err[0], 1e-9);
  EXPECT_NEAR(c.err5, r.dimacs.err[4], 1e-9);
}

// The well-posed instances of the issue that reach `optimal` (all run in
// CI; none was moved to the benchmark).
INSTANTIATE_TEST_SUITE_P(Sdplib, WellPosed,
                         ::testing::Values("control1", "control2", "control3", "control4", "truss1", "truss2", "truss3",
                                           "truss4", "truss5", "truss6", "truss7", "truss8", "theta1", "theta2",
                                           "mcp100", "qap5", "gpp100", "arch0"));

class PrimalInfeasible : public ::testing::TestWithParam<std::string> {};

TEST_P(PrimalInfeasible, CertificateChecksOut) {
  const SdpProblem p = ReadSdpaFile(testing::DataPath("sdplib/" + GetParam() + ".dat-s"));
  const SdpResult r = SolveSdp(p);
  std::printf("[sdplib] %-9s %s\n", GetParam().c_str(), r.Summary().c_str());
  ASSERT_EQ(r.status, Status::kPrimalInfeasible) << r.Summary();
  ASSERT_EQ(static_cast<int>(r.primal_infeasibility_certificate.size()), p.num_blocks());
  // X ⪰ 0, tr X = 1, F_0•X > 0 and F_i•X = 0: then Σ y_i F_i − F_0 ⪰ 0 would
  // give 0 ≤ (Σ y_i F_i − F_0)•X = −F_0•X < 0.
  const auto& X = r.primal_infeasibility_certificate;
  double trace = 0.0, f0x = 0.0, lmin = INFINITY;
  for (int b = 0; b < p.num_blocks(); ++b) {
    trace += X[b].trace();
    f0x += (p.DenseBlock(0, b).array() * X[b].array()).sum();
    lmin = std::min(lmin, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(X[b]).eigenvalues()(0));
  }
  Eigen::VectorXd fx(p.num_variables());
  for (int i = 1; i <= p.num_variables(); ++i) {
    double s = 0.0;
    for (int b = 0; b < p.num_blocks(); ++b) s += (p.DenseBlock(i, b).array() * X[b].array()).sum();
    fx(i - 1) = s;
  }
  EXPECT_NEAR(trace, 1.0, 1e-9);
  EXPECT_GE(lmin, 0.0);
  EXPECT_GT(f0x, 1e-3);
  EXPECT_LE(fx.norm(), 1e-8 * f0x) << "F_i•X residual";
}
INSTANTIATE_TEST_SUITE_P(Sdplib, PrimalInfeasible, ::testing::Values("infp1", "infp2"));

class DualInfeasible : public ::testing::TestWithParam<std::string> {};

TEST_P(DualInfeasible, CertificateChecksOut) {
  const SdpProblem p = ReadSdpaFile(testing::DataPath("sdplib/" + GetParam() + ".dat-s"));
  const SdpResult r = SolveSdp(p);
  std::printf("[sdplib] %-9s %s\n", GetParam().c_str(), r.Summary().c_str());
  ASSERT_EQ(r.status, Status::kDualInfeasible) << r.Summary();
  const Eigen::VectorXd& d = r.dual_infeasibility_certificate;
  ASSERT_EQ(d.size(), p.num_variables());
  // Σ d_i F_i ⪰ 0 with cᵀd < 0: any dual-feasible X would give
  // 0 ≤ (Σ d_i F_i)•X = cᵀd < 0.
  EXPECT_NEAR(p.c.dot(d), -1.0, 1e-9);
  double lmin = INFINITY, norm = 0.0;
  for (int b = 0; b < p.num_blocks(); ++b) {
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(std::abs(p.block_sizes[b]), std::abs(p.block_sizes[b]));
    for (int i = 1; i <= p.num_variables(); ++i) D += d(i - 1) * p.DenseBlock(i, b);
    lmin = std::min(lmin, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(D).eigenvalues()(0));
    norm += D.squaredNorm();
  }
  EXPECT_GE(lmin, -1e-8 * std::sqrt(norm)) << "λ_min(Σ d_i F_i) = " << lmin << ", ‖·‖_F = " << std::sqrt(norm);
}
INSTANTIATE_TEST_SUITE_P(Sdplib, DualInfeasible, ::testing::Values("infd1", "infd2"));

// hinf1–15 are ill-posed: the solver must never claim `optimal` with DIMACS
// errors above the tolerance; what it reports is printed beside CSDP/SDPA.
TEST(SdplibHinf, NeverOptimalAboveToleranceAndComparedWithReferenceRuns) {
  std::printf("%-7s %-18s %-15s %-15s %-9s | %-26s %-15s | %-12s %-15s\n", "name", "concord", "objective", "max|err|",
              "newton", "csdp status", "csdp pobj", "sdpa status", "sdpa pobj");
  for (int k = 1; k <= 15; ++k) {
    const std::string name = "hinf" + std::to_string(k);
    const SdpProblem p = ReadSdpaFile(testing::DataPath("sdplib/" + name + ".dat-s"));
    const SdpResult r = SolveSdp(p);
    double worst = 0.0;
    if (r.dimacs_valid) {
      for (int e = 0; e < 6; ++e) worst = std::max(worst, std::abs(r.dimacs.err[e]));
    }
    const auto& runs = References().at(name).runs;
    const auto csdp = runs.count("csdp") ? runs.at("csdp") : std::vector<std::string>(24, "-");
    const auto sdpa = runs.count("sdpa") ? runs.at("sdpa") : std::vector<std::string>(24, "-");
    std::printf("%-7s %-18s %-15.8g %-15.3g %-9d | %-26s %-15s | %-12s %-15s\n", name.c_str(),
                std::string(StatusName(r.status)).c_str(), r.primal_objective, worst, r.iterations, csdp[6].c_str(),
                csdp[11].c_str(), sdpa[6].c_str(), sdpa[11].c_str());
    if (r.status == Status::kSolved) {
      ASSERT_TRUE(r.dimacs_valid);
      EXPECT_LE(r.dimacs.err[0], 1e-7) << name;
      EXPECT_LE(r.dimacs.err[1], 1e-12) << name;
      EXPECT_LE(r.dimacs.err[2], 1e-7) << name;
      EXPECT_LE(r.dimacs.err[3], 1e-12) << name;
      EXPECT_LE(std::abs(r.dimacs.err[4]), 1e-7) << name;
      EXPECT_LE(std::abs(r.dimacs.err[5]), 1e-7) << name;
      // An optimum is a primal-feasible point: its objective can't be below VSDP's verified lower bound.
      const Reference& ref = References().at(name);
      if (std::isfinite(ref.vsdp_lower)) {
        EXPECT_GE(r.primal_objective, ref.vsdp_lower * (1 - 1e-6)) << name;
      }
      const Check c = Recheck(p, r);
      EXPECT_LE(c.err1, 1e-7) << name;
      EXPECT_LE(std::abs(c.err5), 1e-7) << name;
    }
    if (r.y.size() == p.num_variables()) {
      // Whatever the status, a returned primal point is strictly feasible.
      const Check c = Recheck(p, r);
      EXPECT_GT(c.lmin_Z, 0.0) << name;
    }
  }
}

// A Chapter 2 analysis LMI (ε = 0, τ_M = 1) whose strictly feasible points
// are far from the phase-I centre under a loose trace bound: phase I once
// ended numerical_failure here while CSDP solves it. The reference is CSDP's
// γ² (recorded in the file's comment lines).
TEST(SdpSolver, ChapterTwoAnalysisLmiMatchesCsdp) {
  const SdpProblem p = ReadSdpaFile(testing::SourcePath("tests/design/data/chapter2_analysis_lmi_eps0_tau1.dat-s"));
  const SdpResult r = SolveSdp(p);
  std::printf("[chapter2] %s (phase-I restarts %d)\n", r.Summary().c_str(), r.phase1_restarts);
  ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
  const double csdp_gamma2 = 0.1161627855586380847;
  EXPECT_NEAR(r.primal_objective, csdp_gamma2, 1e-6 * csdp_gamma2);
  EXPECT_NEAR(r.y(12), csdp_gamma2, 1e-6 * csdp_gamma2);
  // Strictly feasible: every block of F(y) positive definite by its eigenvalues.
  for (const Eigen::MatrixXd& Z : r.Z) {
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Z, Eigen::EigenvaluesOnly).eigenvalues()(0), 0.0);
  }
}

TEST(SdpSolver, RejectsBadOptionsAndProblems) {
  SdpProblem p;
  p.block_sizes = {2};
  p.c = Eigen::VectorXd::Ones(1);
  p.F.resize(2);
  p.F[1].entries.push_back({0, 0, 0, 1.0});
  p.F[1].entries.push_back({0, 1, 1, 1.0});
  SdpSolverOptions o;
  o.step_fraction = 1.5;
  EXPECT_THROW(SolveSdp(p, o), std::invalid_argument);
  SdpProblem bad = p;
  bad.F[1].entries.push_back({0, 2, 2, 1.0});
  EXPECT_THROW(SolveSdp(bad), std::invalid_argument);
}

TEST(SdpSolver, TinyAnalyticProblem) {
  // minimise y1 + y2 s.t. [y1 1; 1 y2] ⪰ 0: optimum y1 = y2 = 1, value 2;
  // dual X = [1 −1; −1 1] (F_0 • X = 2).
  SdpProblem p;
  p.block_sizes = {2};
  p.c = Eigen::Vector2d(1.0, 1.0);
  p.F.resize(3);
  p.F[0].entries.push_back({0, 0, 1, -1.0});
  p.F[1].entries.push_back({0, 0, 0, 1.0});
  p.F[2].entries.push_back({0, 1, 1, 1.0});
  const SdpResult r = SolveSdp(p);
  ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
  EXPECT_NEAR(r.primal_objective, 2.0, 1e-7);
  EXPECT_NEAR(r.y(0), 1.0, 1e-4);
  EXPECT_NEAR(r.y(1), 1.0, 1e-4);
  EXPECT_NEAR(r.X[0](0, 1), -1.0, 1e-6);
}

// Phase I on LMIs on the boundary of feasibility always ends with an answer,
// never a breakdown.
//  * weakly feasible: diag(y, 0) ⪰ 0 for every y ≥ 0, never ≻ 0, and no X
//    certifies infeasibility (F_0 = 0): kIllPosed, with both sides' evidence
//    in the message;
//  * weakly infeasible: [y 1; 1 0] ⪰ 0 has no solution (det = −1) while
//    λ_min → 0 as y → ∞. Approximate certificates exist for every tolerance
//    (X = [a b; b c] with b² = ac gives F_1•X / F_0•X = √(a/c)/2 → 0), so
//    phase I may prove "no y with ‖y‖₂ < 1/tol"; either answer is allowed,
//    and a certificate must pass the re-check.
TEST(SdpSolver, BoundaryLmisEndWithAnAnswer) {
  SdpProblem weakly_feasible;
  weakly_feasible.block_sizes = {-2};
  weakly_feasible.c = Eigen::VectorXd::Ones(1);
  weakly_feasible.F.resize(2);
  weakly_feasible.F[1].entries.push_back({0, 0, 0, 1.0});
  {
    const SdpResult r = SolveSdp(weakly_feasible);
    std::printf("[boundary] weakly feasible: %s\n", r.Summary().c_str());
    EXPECT_EQ(r.status, Status::kIllPosed) << r.Summary();
    EXPECT_NE(r.message.find("boundary of feasibility"), std::string::npos) << r.message;
    EXPECT_TRUE(r.primal_infeasibility_certificate.empty());
    EXPECT_EQ(r.y.size(), 0);
  }
  SdpProblem weakly_infeasible;
  weakly_infeasible.block_sizes = {2};
  weakly_infeasible.c = Eigen::VectorXd::Ones(1);
  weakly_infeasible.F.resize(2);
  weakly_infeasible.F[0].entries.push_back({0, 0, 1, -1.0});
  weakly_infeasible.F[1].entries.push_back({0, 0, 0, 1.0});
  {
    const SdpResult r = SolveSdp(weakly_infeasible);
    std::printf("[boundary] weakly infeasible: %s\n", r.Summary().c_str());
    ASSERT_TRUE(r.status == Status::kPrimalInfeasible || r.status == Status::kIllPosed) << r.Summary();
    if (r.status == Status::kPrimalInfeasible) {
      ASSERT_EQ(r.primal_infeasibility_certificate.size(), 1u);
      const Eigen::MatrixXd& X = r.primal_infeasibility_certificate[0];
      EXPECT_NEAR(X.trace(), 1.0, 1e-12);
      EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(X).eigenvalues()(0), 0.0);
      const double f0x = -2.0 * X(0, 1);  // F_0 = −[0 1; 1 0]
      EXPECT_GT(f0x, 0.0);
      EXPECT_LE(std::abs(X(0, 0)), 1e-8 * f0x);
    }
  }
  // With a strict margin the same LMI is infeasible by the margin: diag(y, 0)
  // ⪰ 0.5 I has the certificate X = diag(0, 1).
  SdpProblem with_margin = weakly_feasible;
  with_margin.F[0].entries = {{0, 0, 0, 0.5}, {0, 1, 1, 0.5}};
  const SdpResult r = SolveSdp(with_margin);
  ASSERT_EQ(r.status, Status::kPrimalInfeasible) << r.Summary();
  ASSERT_EQ(r.primal_infeasibility_certificate.size(), 1u);
  const Eigen::MatrixXd& X = r.primal_infeasibility_certificate[0];
  EXPECT_NEAR(X.trace(), 1.0, 1e-12);
  EXPECT_LE(std::abs(X(0, 0)), 1e-8 * 0.5 * X(1, 1));
  EXPECT_GE(X.diagonal().minCoeff(), 0.0);
}

}  // namespace
}  // namespace concord::design
