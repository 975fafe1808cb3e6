// Phase I always ends with an answer (issue 22): the exported
// Chapter 2 LMIs (2.19) over the grid ε ∈ {0, 0.1, …, 0.9, 0.999999} ×
// τ_M ∈ {0.1, 0.2, …, 1} (ε = 1 itself is outside Theorem 2.1, ε < 1: the
// grid ends at the ε search's upper end), and the analysis LMIs of the gains
// a design search visited (Section 2.4 data, search at (ε, τ_M) = (0, 1) and
// (0.8, 1), 12 evaluations each), solved by the SDP solver and compared with
// the verdicts of CSDP 6.2 and SDPA 7.3 on the same files
// (tests/design/data/chapter2_grid/references.tsv; the commands that produced
// the files and the verdicts are in README.md there).
//  * Each file is first checked to be the problem the code builds today
//    (BuildLmi219 / BuildAnalysisLmi lowered, bit for bit after the 17-digit
//    round trip), so the references apply to what the design solves.
//  * On every file the verdict is an answer: optimal, inaccurate (with a
//    strictly feasible y), primal_infeasible or ill_posed (on the boundary
//    of feasibility at the solver's precision); never numerical_failure or
//    iteration_limit.
//  * Every claim is re-checked with dense linear algebra here, independent
//    of the solver: an `optimal` must have F(y) positive definite and
//    DIMACS errors ≤ 1e-7; an `inaccurate` F(y) positive definite; a
//    certificate of infeasibility X must pass the rule in the original
//    problem's terms (X ⪰ 0, tr X = 1, F_0•X > 0, ‖F_i•X‖ ≤ 1e-8 F_0•X).
//  * Where CSDP and SDPA agree (optimal or infeasible), our verdict must be
//    theirs, an optimum within 1e-6 (relative) of CSDP's objective.
//  * Where the references fail or disagree (most of the grid: CSDP stuck,
//    SDPA pdINF) the count of each of our verdicts is printed; README.md
//    beside the data explains them (ill_posed: the (2.19) files' phase-I
//    optimum is the strict margin 1e-8 itself, below what a certificate can
//    show in double precision).
// CONCORD_WRITE_CHAPTER2_GRID=DIR writes the files into DIR instead.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "concord/design/sdp_solver.h"
#include "concord/design/sdpa_format.h"
#include "concord/design/theorem_2_1.h"
#include "concord/design/theorem_2_1_analysis.h"
#include "concord/design/theorem_2_1_search.h"
#include "concord/models/chemical_reactor.h"
#include "support/checkers.h"
#include "support/section_2_4_data.h"

namespace concord::design {
namespace {

using testdata::Section24;

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

std::vector<double> GridEpsilons() {
  std::vector<double> e;
  for (int k = 0; k < 10; ++k) e.push_back(k / 10.0);
  e.push_back(0.999999);
  return e;
}

std::string GridFile(double eps, double tau) { return "lmi219_eps" + Num(eps) + "_tau" + Num(tau) + ".dat-s"; }

// The two design searches whose visited gains give the analysis LMIs.
struct SearchCase {
  double eps, tau;
};
const SearchCase kSearches[] = {{0.0, 1.0}, {0.8, 1.0}};
constexpr int kSearchEvaluations = 12;

std::string AnalysisFile(const SearchCase& s, int k) {
  char b[16];
  std::snprintf(b, sizeof b, "%02d", k);
  return "analysis_eps" + Num(s.eps) + "_tau" + Num(s.tau) + "_k" + b + ".dat-s";
}

std::vector<Eigen::MatrixXd> SearchedGains(const SearchCase& s) {
  const Theorem21Data d = Section24(s.eps, s.tau);
  const Eigen::MatrixXd thesis_K = (Eigen::MatrixXd(1, 2) << -0.3525, 0.1705).finished();
  GainSearchOptions o;
  o.max_evaluations = kSearchEvaluations;
  return SearchTheorem21Gain(d, {thesis_K, SpectralRadiusStartGain(d)}, o).evaluated_gains;
}

std::string Dir() { return testing::SourcePath("tests/design/data/chapter2_grid/"); }

struct Reference {
  std::string csdp, sdpa;  // optimal | infeasible | <solver's own word>
  double csdp_objective = NAN, sdpa_objective = NAN;
};

std::map<std::string, Reference> ReadReferences() {
  std::map<std::string, Reference> refs;
  std::ifstream in(Dir() + "references.tsv");
  EXPECT_TRUE(in.good()) << "cannot read " << Dir() << "references.tsv";
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    std::string file, csdp, cobj, sdpa, sobj;
    is >> file >> csdp >> cobj >> sdpa >> sobj;
    if (file == "file") continue;
    Reference r{csdp, sdpa, cobj == "-" ? NAN : std::stod(cobj), sobj == "-" ? NAN : std::stod(sobj)};
    refs[file] = r;
  }
  return refs;
}

bool SameProblem(const SdpProblem& a, const SdpProblem& b) {
  if (a.block_sizes != b.block_sizes || a.c != b.c || a.F.size() != b.F.size()) return false;
  for (size_t i = 0; i < a.F.size(); ++i) {
    const auto& x = a.F[i].entries;
    const auto& y = b.F[i].entries;
    if (x.size() != y.size()) return false;
    for (size_t k = 0; k < x.size(); ++k) {
      if (x[k].block != y[k].block || x[k].row != y[k].row || x[k].col != y[k].col || x[k].value != y[k].value)
        return false;
    }
  }
  return true;
}

// Dense re-check of an `optimal` claim: F(y) ≻ 0, X ⪰ 0 and DIMACS err1,
// err5, err6 ≤ 1e-7, recomputed without the solver's helpers.
std::string RecheckOptimal(const SdpProblem& p, const SdpResult& r) {
  const int m = p.num_variables();
  double f0x = 0.0, xz = 0.0, lmin_Z = INFINITY, lmin_X = INFINITY;
  Eigen::VectorXd res(m);
  for (int b = 0; b < p.num_blocks(); ++b) {
    Eigen::MatrixXd Z = -p.DenseBlock(0, b);
    for (int i = 1; i <= m; ++i) Z += r.y(i - 1) * p.DenseBlock(i, b);
    lmin_Z = std::min(lmin_Z, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Z).eigenvalues()(0));
    lmin_X = std::min(lmin_X, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(r.X[b]).eigenvalues()(0));
    f0x += (p.DenseBlock(0, b).array() * r.X[b].array()).sum();
    xz += (Z.array() * r.X[b].array()).sum();
  }
  for (int i = 1; i <= m; ++i) {
    double s = 0.0;
    for (int b = 0; b < p.num_blocks(); ++b) s += (p.DenseBlock(i, b).array() * r.X[b].array()).sum();
    res(i - 1) = s - p.c(i - 1);
  }
  const double pobj = p.c.dot(r.y), denom = 1.0 + std::abs(pobj) + std::abs(f0x);
  std::ostringstream why;
  if (!(lmin_Z > 0.0)) why << " λ_min(F(y)) = " << lmin_Z;
  if (!(lmin_X >= -1e-12)) why << " λ_min(X) = " << lmin_X;
  if (!(res.norm() / (1.0 + p.c.lpNorm<1>()) <= 1e-7)) why << " err1 = " << res.norm() / (1.0 + p.c.lpNorm<1>());
  if (!(std::abs(pobj - f0x) / denom <= 1e-7)) why << " err5 = " << (pobj - f0x) / denom;
  if (!(std::abs(xz) / denom <= 1e-7)) why << " err6 = " << xz / denom;
  return why.str();
}

// Dense re-check of a certificate of primal infeasibility: X ⪰ 0, tr X = 1,
// F_0•X > 0, ‖(F_i•X)_i‖ ≤ 1e-8 F_0•X.
std::string RecheckCertificate(const SdpProblem& p, const SdpResult& r) {
  const int m = p.num_variables();
  const auto& X = r.primal_infeasibility_certificate;
  if (static_cast<int>(X.size()) != p.num_blocks()) return " certificate has the wrong number of blocks";
  double trace = 0.0, f0x = 0.0, lmin = INFINITY;
  for (int b = 0; b < p.num_blocks(); ++b) {
    trace += X[b].trace();
    f0x += (p.DenseBlock(0, b).array() * X[b].array()).sum();
    lmin = std::min(lmin, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(X[b]).eigenvalues()(0));
  }
  Eigen::VectorXd fx(m);
  for (int i = 1; i <= m; ++i) {
    double s = 0.0;
    for (int b = 0; b < p.num_blocks(); ++b) s += (p.DenseBlock(i, b).array() * X[b].array()).sum();
    fx(i - 1) = s;
  }
  std::ostringstream why;
  if (!(std::abs(trace - 1.0) <= 1e-9)) why << " tr X = " << trace;
  if (!(lmin >= 0.0)) why << " λ_min(X) = " << lmin;
  if (!(f0x > 0.0)) why << " F_0•X = " << f0x;
  if (!(fx.norm() <= 1e-8 * f0x)) why << " ‖F_i•X‖ = " << fx.norm() << " > 1e-8 F_0•X = " << 1e-8 * f0x;
  return why.str();
}

struct Tally {
  int agreed = 0;                                  // both references definite and equal: asserted
  std::map<std::string, int> undecided_by_status;  // references fail or disagree: our status word → count
};

// A returned primal point is strictly feasible: F(y) ≻ 0 by dense eigenvalues.
std::string RecheckPoint(const SdpProblem& p, const SdpResult& r) {
  if (r.y.size() != p.num_variables()) return " no primal point";
  double lmin = INFINITY;
  for (int b = 0; b < p.num_blocks(); ++b) {
    Eigen::MatrixXd Z = -p.DenseBlock(0, b);
    for (int i = 1; i <= p.num_variables(); ++i) Z += r.y(i - 1) * p.DenseBlock(i, b);
    lmin = std::min(lmin, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Z).eigenvalues()(0));
  }
  std::ostringstream why;
  if (!(lmin > 0.0)) why << " λ_min(F(y)) = " << lmin;
  return why.str();
}

// Every verdict is an answer whose claim passes the dense re-check; where
// CSDP and SDPA agree on `optimal` or `infeasible`, it must be theirs. Where
// they fail or disagree there is no reference verdict: ours is counted.
void CheckAgainstReferences(const std::string& file, const SdpProblem& p, const Reference& ref, Tally& tally) {
  const SdpResult r = SolveSdp(p);
  std::printf("[chapter2 grid] %-34s csdp %-11s sdpa %-11s | %s\n", file.c_str(), ref.csdp.c_str(), ref.sdpa.c_str(),
              r.Summary().c_str());
  const bool agreed = ref.csdp == ref.sdpa && (ref.csdp == "optimal" || ref.csdp == "infeasible");
  switch (r.status) {
    case Status::kSolved:
      EXPECT_EQ(RecheckOptimal(p, r), "") << file << ": the optimal claim fails the independent re-check";
      break;
    case Status::kSolvedInaccurate:
      EXPECT_EQ(RecheckPoint(p, r), "") << file << ": the inaccurate point is not strictly feasible";
      break;
    case Status::kPrimalInfeasible:
      EXPECT_EQ(RecheckCertificate(p, r), "") << file << ": the certificate fails the independent re-check";
      break;
    case Status::kIllPosed:
      EXPECT_NE(r.message.find("boundary of feasibility"), std::string::npos) << file << ": " << r.message;
      EXPECT_TRUE(r.primal_infeasibility_certificate.empty()) << file;
      break;
    default:
      ADD_FAILURE() << file << ": no answer: " << r.Summary();
  }
  if (agreed) {
    ++tally.agreed;
    if (ref.csdp == "optimal") {
      ASSERT_EQ(r.status, Status::kSolved) << file << ": " << r.Summary();
      EXPECT_NEAR(r.primal_objective, ref.csdp_objective, 1e-6 * std::max(1.0, std::abs(ref.csdp_objective))) << file;
    } else {
      ASSERT_EQ(r.status, Status::kPrimalInfeasible) << file << ": " << r.Summary();
    }
  } else {
    ++tally.undecided_by_status[std::string(StatusName(r.status))];
  }
}

void PrintTally(const Tally& t) {
  std::printf("[chapter2 grid] %d files with a reference verdict (asserted); without one:", t.agreed);
  for (const auto& [word, n] : t.undecided_by_status) std::printf(" %s %d", word.c_str(), n);
  std::printf("\n");
}

bool WriteMode(std::string* dir) {
  const char* w = std::getenv("CONCORD_WRITE_CHAPTER2_GRID");
  if (w == nullptr) return false;
  *dir = std::string(w) + "/";
  return true;
}

TEST(ChapterTwoGrid, Lmi219VerdictsEqualTheReferences) {
  std::string out;
  const bool write = WriteMode(&out);
  const auto refs = write ? std::map<std::string, Reference>{} : ReadReferences();
  int count = 0;
  Tally tally;
  for (double eps : GridEpsilons()) {
    for (int t = 1; t <= 10; ++t) {
      const double tau = t / 10.0;
      const Theorem21Data d = Section24(eps, tau);
      const std::string file = GridFile(eps, tau);
      if (write) {
        ExportLmi219Sdpa(d, out + file);
        continue;
      }
      const SdpProblem p = ReadSdpaFile(Dir() + file);
      ASSERT_TRUE(SameProblem(p, BuildLmi219(d).Lower())) << file << " is not the LMI the code builds";
      ASSERT_TRUE(refs.count(file)) << file << " has no reference verdict";
      CheckAgainstReferences(file, p, refs.at(file), tally);
      ++count;
    }
  }
  if (!write) {
    EXPECT_EQ(count, 110);
    // references.tsv: CSDP and SDPA agree on 6 of the 110 (2.19) files.
    EXPECT_EQ(tally.agreed, 6);
    PrintTally(tally);
  }
}

TEST(ChapterTwoGrid, AnalysisLmisOfASearchEqualTheReferences) {
  std::string out;
  const bool write = WriteMode(&out);
  const auto refs = write ? std::map<std::string, Reference>{} : ReadReferences();
  Tally tally;
  for (const SearchCase& s : kSearches) {
    const Theorem21Data d = Section24(s.eps, s.tau);
    // The visited gains are recorded in the files' comment lines; the files
    // are checked against the model at those gains.
    if (write) {
      const std::vector<Eigen::MatrixXd> gains = SearchedGains(s);
      for (size_t k = 0; k < gains.size(); ++k) {
        std::ostringstream comment;
        comment.precision(17);
        comment << "concord: analysis LMI of Theorem 2.1 (theorem_2_1_analysis.h), minimise gamma^2; eps=" << s.eps
                << " tau_M=" << s.tau << " K=" << gains[k](0, 0) << " " << gains[k](0, 1) << " (evaluation " << k
                << " of a 12-evaluation gain search)";
        WriteSdpaFile(BuildAnalysisLmi(d, gains[k]).Lower(), out + AnalysisFile(s, static_cast<int>(k)), comment.str());
      }
      continue;
    }
    for (int k = 0; k < kSearchEvaluations; ++k) {
      const std::string file = AnalysisFile(s, k);
      std::ifstream in(Dir() + file);
      ASSERT_TRUE(in.good()) << "missing " << file;
      std::string first;
      std::getline(in, first);
      const size_t at = first.find(" K=");
      ASSERT_NE(at, std::string::npos) << file;
      std::istringstream ks(first.substr(at + 3));
      Eigen::MatrixXd K(1, 2);
      ks >> K(0, 0) >> K(0, 1);
      const SdpProblem p = ReadSdpaFile(Dir() + file);
      ASSERT_TRUE(SameProblem(p, BuildAnalysisLmi(d, K).Lower())) << file << " is not the LMI the code builds";
      ASSERT_TRUE(refs.count(file)) << file << " has no reference verdict";
      CheckAgainstReferences(file, p, refs.at(file), tally);
    }
  }
  if (!write) {
    // references.tsv: CSDP and SDPA agree on all 24 analysis files.
    EXPECT_EQ(tally.agreed, 24);
    PrintTally(tally);
  }
}

}  // namespace
}  // namespace concord::design
