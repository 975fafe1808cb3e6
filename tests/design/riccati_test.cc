// CARE/DARE solvers against the 80 public cases in tests/data/riccati/
// (CAREX/DAREX v2.0 from SLICOT BB01AD/BB02AD, scipy's test_solvers.py
// cases). Thresholds come from reference_solver_runs.tsv (scipy 1.10.1 and
// Octave 7.3 + control 3.4, i.e. SLICOT), read here, never copied by hand:
// relative residual ≤ max(1e-10, better reference), error against X_ref ≤
// max(1e-8, better reference); carex_2.6 and scipy_care_case19 ≤ 1e-8; every
// real case ends kSolved.
// Residuals are recomputed here from the equations, independently of the
// solver's own evaluation.

#include "concord/design/riccati.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "support/checkers.h"

namespace concord::design {
namespace {

using Mat = Eigen::MatrixXd;
using concord::testing::DataPath;
using concord::testing::RunConcord;

bool IsComplex(const nlohmann::json& j) {
  if (j.is_object()) return true;
  if (j.is_array())
    for (const auto& e : j)
      if (IsComplex(e)) return true;
  return false;
}

Mat ToMatrix(const nlohmann::json& j) {
  Mat M(j.size(), j[0].size());
  for (size_t i = 0; i < j.size(); ++i)
    for (size_t k = 0; k < j[0].size(); ++k) M(i, k) = j[i][k].get<double>();
  return M;
}

struct Case {
  std::string name, kind;
  bool complex = false;
  Mat A, B, Q, R, S, E, X_ref;
};

Case LoadCase(const std::string& name) {
  std::ifstream in(DataPath("riccati/" + name + ".json"));
  nlohmann::json j;
  in >> j;
  Case c;
  c.name = name;
  c.kind = j.at("kind").get<std::string>();
  for (const char* k : {"A", "B", "Q", "R", "S", "E"})
    if (j.contains(k) && IsComplex(j[k])) c.complex = true;
  if (c.complex) return c;
  c.A = ToMatrix(j["A"]);
  c.B = ToMatrix(j["B"]);
  c.Q = ToMatrix(j["Q"]);
  c.R = ToMatrix(j["R"]);
  if (j.contains("S")) c.S = ToMatrix(j["S"]);
  if (j.contains("E")) c.E = ToMatrix(j["E"]);
  if (j.contains("X_ref")) c.X_ref = ToMatrix(j["X_ref"]);
  return c;
}

// Best (smallest) value each reference solver reached, per case.
struct Reference {
  double best_rel_residual = std::numeric_limits<double>::infinity();
  double best_rel_error = std::numeric_limits<double>::infinity();
};

std::map<std::string, Reference> LoadReferences() {
  std::map<std::string, Reference> refs;
  std::ifstream in(DataPath("riccati/reference_solver_runs.tsv"));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("name\t", 0) == 0) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '\t')) f.push_back(cell);
    // name kind n m has_X_ref Xref_rel_residual_F solver status time rel_residual rel_err
    if (f.size() < 10 || f[7] != "ok") continue;
    Reference& r = refs[f[0]];
    r.best_rel_residual = std::min(r.best_rel_residual, std::stod(f[9]));
    if (f.size() > 10 && !f[10].empty()) r.best_rel_error = std::min(r.best_rel_error, std::stod(f[10]));
  }
  return refs;
}

// Residuals written out from the equations (independent of the solver),
// evaluated in long double so that the evaluation's own rounding (up to 1e-9
// relative in double for CAREX 2.2, cond(R) = 4e8) does not mask the solution's.
using LMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

double CareResidual(const Case& c, const Mat& Xd) {
  const Eigen::Index n = c.A.rows(), m = c.B.cols();
  const LMat A = c.A.cast<long double>(), B = c.B.cast<long double>(), Q = c.Q.cast<long double>(),
             R = c.R.cast<long double>(), X = Xd.cast<long double>();
  const LMat E = c.E.size() ? LMat(c.E.cast<long double>()) : LMat::Identity(n, n);
  const LMat S = c.S.size() ? LMat(c.S.cast<long double>()) : LMat::Zero(n, m);
  const LMat M = E.transpose() * X * B + S;
  const LMat res = A.transpose() * X * E + E.transpose() * X * A - M * R.partialPivLu().solve(M.transpose()) + Q;
  return static_cast<double>(res.norm() / X.norm());
}

double DareResidual(const Case& c, const Mat& Xd) {
  const Eigen::Index n = c.A.rows(), m = c.B.cols();
  const LMat A = c.A.cast<long double>(), B = c.B.cast<long double>(), Q = c.Q.cast<long double>(),
             R = c.R.cast<long double>(), X = Xd.cast<long double>();
  const LMat E = c.E.size() ? LMat(c.E.cast<long double>()) : LMat::Identity(n, n);
  const LMat S = c.S.size() ? LMat(c.S.cast<long double>()) : LMat::Zero(n, m);
  const LMat M = A.transpose() * X * B + S;
  const LMat Rt = R + B.transpose() * X * B;
  const LMat res = A.transpose() * X * A - E.transpose() * X * E - M * Rt.partialPivLu().solve(M.transpose()) + Q;
  return static_cast<double>(res.norm() / X.norm());
}

std::vector<std::string> CaseNames() {
  std::vector<std::string> names;
  const std::filesystem::path dir = std::filesystem::path(CONCORD_DATA_DIR) / "riccati";
  if (!std::filesystem::exists(dir)) return names;  // RiccatiData.AllCasesPresent fails loudly
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(RiccatiData, AllCasesPresent) {
  DataPath("riccati/reference_solver_runs.tsv");
  EXPECT_EQ(CaseNames().size(), 80u);
  EXPECT_EQ(LoadReferences().size(), 80u);
}

class RiccatiCaseTest : public ::testing::TestWithParam<std::string> {};

TEST_P(RiccatiCaseTest, AccurateAsTheBetterReference) {
  const Case c = LoadCase(GetParam());
  if (c.complex) {
    // Three scipy DARE cases are complex: rejected as bad input (exit 2).
    const auto out = RunConcord("riccati '" + DataPath("riccati/" + c.name + ".json") + "' --json");
    EXPECT_TRUE(testing::IsBadInputAnswer(out));
    EXPECT_NE(out.err.find("complex matrices are not supported"), std::string::npos) << out.err;
    return;
  }
  const auto refs = LoadReferences();
  ASSERT_TRUE(refs.count(c.name)) << c.name << " missing from reference_solver_runs.tsv";
  const Reference& ref = refs.at(c.name);
  const bool discrete = c.kind == "dare";
  const RiccatiResult r = discrete ? SolveDiscreteAlgebraicRiccati(c.A, c.B, c.Q, c.R, c.S, c.E)
                                   : SolveContinuousAlgebraicRiccati(c.A, c.B, c.Q, c.R, c.S, c.E);
  SCOPED_TRACE(r.Summary());
  const bool hard = c.name == "carex_2.6" || c.name == "scipy_care_case19";
  // kSolved means: relative residual ≤ RiccatiOptions::rel_residual_tolerance
  // (default 1e-8, the issue's goal for the two hard cases) or backward error
  // ≤ 1e-13. The tighter per-case bounds are asserted below.
  EXPECT_EQ(r.status, Status::kSolved) << StatusName(r.status);
  ASSERT_EQ(r.X.rows(), c.A.rows());
  const double rel_res = discrete ? DareResidual(c, r.X) : CareResidual(c, r.X);
  // CAREX 2.2 (cond(R) = 4e8) is measured here like every case, in long
  // double; scipy's 4.8e-10 in the table is its double evaluation (the exact
  // residual of scipy's X is 6.2e-10: tests/design/data/carex_2_2_exact_residual.py).
  const double bound = hard ? 1e-8 : std::max(1e-10, ref.best_rel_residual);
  EXPECT_LE(rel_res, bound) << "better reference " << ref.best_rel_residual;
  // The solver's own (double) figure meets the bound too.
  EXPECT_LE(r.rel_residual, bound);
  EXPECT_LE((r.X - r.X.transpose()).norm(), 1e-14 * r.X.norm());
  // Stabilising: closed-loop spectrum computed here from the returned gain.
  const Eigen::Index n = c.A.rows();
  const Mat E = c.E.size() ? c.E : Mat::Identity(n, n);
  const Mat S = c.S.size() ? c.S : Mat::Zero(n, c.B.cols());
  const Mat K =
      discrete ? Mat((c.R + c.B.transpose() * r.X * c.B).fullPivLu().solve(c.B.transpose() * r.X * c.A + S.transpose()))
               : Mat(c.R.llt().solve(c.B.transpose() * r.X * E + S.transpose()));
  const Eigen::VectorXcd eig = E.fullPivLu().solve(c.A - c.B * K).eigenvalues();
  if (discrete) {
    EXPECT_LT(eig.cwiseAbs().maxCoeff(), 1.0);
    EXPECT_NEAR(eig.cwiseAbs().maxCoeff(), r.closed_loop_spectral_radius, 1e-8);
  } else {
    EXPECT_LT(eig.real().maxCoeff(), 0.0);
    EXPECT_NEAR(eig.real().maxCoeff(), r.closed_loop_spectral_abscissa,
                1e-8 * std::max(1.0, std::abs(r.closed_loop_spectral_abscissa)));
  }
  if (c.X_ref.size()) {
    const double err = (r.X - c.X_ref).norm() / c.X_ref.norm();
    EXPECT_LE(err, std::max(1e-8, ref.best_rel_error)) << "better reference " << ref.best_rel_error;
  }
}

INSTANTIATE_TEST_SUITE_P(Public, RiccatiCaseTest, ::testing::ValuesIn(CaseNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string s = info.param;
                           std::replace(s.begin(), s.end(), '.', '_');
                           return s;
                         });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(RiccatiCaseTest);

// The status follows the documented tolerances: CAREX 2.6 comes out with a
// long-double residual of about 9e-10 (backward error about 1e-16); asking
// for 1e-12 with the backward-error test switched off turns the same
// solution into kSolvedInaccurate, and the message says why.
TEST(RiccatiStatus, FollowsTolerances) {
  const Case c = LoadCase("carex_2.6");
  const RiccatiResult r = SolveContinuousAlgebraicRiccati(c.A, c.B, c.Q, c.R);
  ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
  ASSERT_GT(r.rel_residual, 1e-12) << r.Summary();
  RiccatiOptions strict;
  strict.rel_residual_tolerance = 1e-12;
  strict.rel_residual_target = 1e-12;
  strict.backward_error_tolerance = 0.0;
  const RiccatiResult s = SolveContinuousAlgebraicRiccati(c.A, c.B, c.Q, c.R, strict);
  EXPECT_EQ(s.status, Status::kSolvedInaccurate) << s.Summary();
  EXPECT_LE(s.rel_residual, 1e-8) << s.Summary();
  EXPECT_NE(s.message.find("relative residual"), std::string::npos) << s.message;
  RiccatiOptions bad;
  bad.balance_first_ratio = 0.5;
  std::string msg;
  EXPECT_EQ(bad.Validate(&msg), Status::kInvalidInput);
  EXPECT_NE(msg.find("balance_first_ratio"), std::string::npos) << msg;
}

// An unstable mode that B cannot reach: no K moves it, so no stabilising
// solution exists.
TEST(RiccatiFailure, UnreachableUnstableModeCare) {
  Mat A(2, 2), B(2, 1), Q = Mat::Identity(2, 2), R = Mat::Identity(1, 1);
  A << 1.0, 0.0, 0.0, -1.0;  // mode e1, eigenvalue +1, unreachable
  B << 0.0, 1.0;
  const RiccatiResult r = SolveContinuousAlgebraicRiccati(A, B, Q, R);
  EXPECT_EQ(r.status, Status::kNoStabilizingSolution) << r.Summary();
}

TEST(RiccatiFailure, UnreachableUnstableModeDare) {
  Mat A(2, 2), B(2, 1), Q = Mat::Identity(2, 2), R = Mat::Identity(1, 1);
  A << 2.0, 0.0, 0.0, 0.5;  // mode e1, eigenvalue 2 (outside the unit circle), unreachable
  B << 0.0, 1.0;
  const RiccatiResult r = SolveDiscreteAlgebraicRiccati(A, B, Q, R);
  EXPECT_EQ(r.status, Status::kNoStabilizingSolution) << r.Summary();
}

TEST(RiccatiFailure, UnreachableUnstableModeCommandLine) {
  const std::string path = ::testing::TempDir() + "riccati_unreachable.json";
  std::ofstream(path) << R"({"kind": "care", "n": 2, "m": 1, "A": [[1, 0], [0, -1]], "B": [[0], [1]],
                            "Q": [[1, 0], [0, 1]], "R": [[1]]})";
  const auto out = RunConcord("riccati '" + path + "' --json");
  EXPECT_EQ(out.exit_code, 0) << out.err;  // a definite answer
  const auto j = nlohmann::json::parse(out.out);
  EXPECT_EQ(j.at("status"), "no_stabilizing_solution");
}

// Chapter 6, (6.25)–(6.27): planar double integrator, Q = diag(0.05, 0.05,
// 1, 1), R = I. Each axis decouples into ẍ = u with q₁ = 0.05, q₂ = 1, r = 1,
// whose LQR gain is k₁ = √q₁ = 0.2236068, k₂ = √(q₂ + 2√q₁) = 1.2030019
// (docs/thesis_notes.md: checked independently; matches the thesis).
TEST(RiccatiThesis, Chapter6Gain) {
  Mat A = Mat::Zero(4, 4), B = Mat::Zero(4, 2);
  A.topRightCorner(2, 2).setIdentity();
  B.bottomRows(2).setIdentity();
  const Mat Q = Eigen::Vector4d(0.05, 0.05, 1.0, 1.0).asDiagonal();
  const RiccatiResult r = SolveContinuousAlgebraicRiccati(A, B, Q, Mat::Identity(2, 2));
  ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
  Mat K_thesis(2, 4);
  K_thesis << 0.2236068, 0, 1.2030019, 0, 0, 0.2236068, 0, 1.2030019;
  EXPECT_TRUE(concord::testing::MatricesNear(r.K, K_thesis, 1e-6));
  EXPECT_NEAR(r.K(0, 0), std::sqrt(0.05), 1e-14);
  EXPECT_NEAR(r.K(0, 2), std::sqrt(1.0 + 2.0 * std::sqrt(0.05)), 1e-14);
}

TEST(RiccatiInput, RejectsBadData) {
  Mat A = Mat::Identity(2, 2), B = Mat::Ones(2, 1), Q = Mat::Identity(2, 2), R = Mat::Identity(1, 1);
  Mat Qn = Q;
  Qn(0, 1) = 0.5;
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message([&] { (void)SolveContinuousAlgebraicRiccati(A, B, Qn, R); }).find("expects Q symmetric"),
            std::string::npos);
  EXPECT_NE(message([&] { (void)SolveContinuousAlgebraicRiccati(A, B, Q, -R); }).find("R positive definite"),
            std::string::npos);
  EXPECT_NE(
      message([&] { (void)SolveContinuousAlgebraicRiccati(A, B, Q, Mat::Zero(1, 1)); }).find("R positive definite"),
      std::string::npos);
  EXPECT_NE(message([&] { (void)SolveDiscreteAlgebraicRiccati(A, B, Q, -R); }).find("R positive semidefinite"),
            std::string::npos);
  EXPECT_NE(
      message([&] { (void)SolveContinuousAlgebraicRiccati(A, Mat::Ones(3, 1), Q, R); }).find("expects B of size 2×m"),
      std::string::npos);
  EXPECT_NE(message([&] {
              (void)SolveContinuousAlgebraicRiccati(A, B, Mat::Identity(3, 3), R);
            }).find("expects Q of size 2×2, got 3×3"),
            std::string::npos);
  EXPECT_NE(message([&] {
              (void)SolveDiscreteAlgebraicRiccati(A, B, Q, R, Mat(), Mat::Zero(2, 2));
            }).find("expects E nonsingular"),
            std::string::npos);
  // A singular R is allowed for the DARE (DAREX 1.1 has R = 0).
  EXPECT_EQ(SolveDiscreteAlgebraicRiccati(0.5 * A, B, Q, Mat::Zero(1, 1)).status, Status::kSolved);
}

TEST(RiccatiCommandLine, SolvesCaseAndPrintsContract) {
  const auto out = RunConcord("riccati '" + DataPath("riccati/carex_1.1.json") + "' --json");
  ASSERT_EQ(out.exit_code, 0) << out.err;
  const auto j = nlohmann::json::parse(out.out);
  EXPECT_EQ(j.at("status"), "solved");
  for (const char* key : {"X", "rel_residual", "closed_loop_spectral_abscissa", "solve_time_s"})
    EXPECT_TRUE(j.contains(key)) << key;
  // carex_1.1 has the closed form X = [2 1; 1 2] (Laub 1979, Ex. 1).
  EXPECT_NEAR(j["X"][0][0].get<double>(), 2.0, 1e-14);
  EXPECT_NEAR(j["X"][0][1].get<double>(), 1.0, 1e-14);
  EXPECT_LE(j["rel_residual"].get<double>(), 1e-14);

  const auto d = RunConcord("riccati '" + DataPath("riccati/darex_1.1.json") + "' --json");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  EXPECT_TRUE(nlohmann::json::parse(d.out).contains("closed_loop_spectral_radius"));
}

TEST(RiccatiCommandLine, SizeFieldsMustAgree) {
  const std::string path = ::testing::TempDir() + "riccati_bad_n.json";
  std::ofstream(path) << R"({"kind": "care", "n": 3, "m": 1, "A": [[0, 1], [0, 0]], "B": [[0], [1]],
                            "Q": [[1, 0], [0, 1]], "R": [[1]], "X_ref": "ignored", "notes": "metadata"})";
  const auto out = RunConcord("riccati '" + path + "' --json");
  EXPECT_TRUE(testing::IsBadInputAnswer(out, "n"));
  EXPECT_NE(out.err.find("'n'"), std::string::npos) << out.err;

  const std::string path2 = ::testing::TempDir() + "riccati_bad_q.json";
  std::ofstream(path2) << R"({"kind": "care", "A": [[0, 1], [0, 0]], "B": [[0], [1]],
                             "Q": [[1, 0.5], [0, 1]], "R": [[1]]})";
  const auto q = RunConcord("riccati '" + path2 + "'");
  EXPECT_TRUE(testing::IsBadInputAnswer(q, "", /*json=*/false));
  EXPECT_NE(q.err.find("symmetric"), std::string::npos) << q.err;
}

// Bad input: exit status 2, one JSON object naming the field under --json,
// and a one-line message on stderr that names the field and the rule.
TEST(RiccatiCommandLine, BadInputNamesFieldAndRule) {
  const std::string base = R"("A": [[0, 1], [0, 0]], "Q": [[1, 0], [0, 1]])";
  struct Case {
    std::string text, expected, field;
  };
  const std::vector<Case> cases = {
      // The solvers' own preconditions name the matrix in the message; the field is the file.
      {R"({"kind": "care", )" + base + R"(, "B": [[0], [1]], "R": [[-1]]})", "R positive definite", "riccati_bad_0"},
      {R"({"kind": "dare", )" + base + R"(, "B": [[0], [1]], "R": [[-1]]})", "R positive semidefinite",
       "riccati_bad_1"},
      {R"({"kind": "care", )" + base + R"(, "B": [[0], [1], [2]], "R": [[1]]})", "expects B of size n×m = 2×1", "B"},
      {R"({"kind": "care", )" + base + R"(, "B": [[0], [1]], "R": [[1, 0], [0, 1]]})", "expects R of size m×m = 1×1",
       "R"},
      {R"({"kind": "care", "A": [[0, 1], [0, 0]], "B": [[0], [1]], "R": [[1]]})", "missing field 'Q'", "Q"},
      {R"({"kind": "lyap", )" + base + R"(, "B": [[0], [1]], "R": [[1]]})", "field 'kind'", "kind"},
      {R"({"kind": "care", )" + base + R"(, "B": [[0], [1]], "R": [[1]], "m": 2})", "'m'", "m"},
      {R"({"kind": "care", )" + base + R"(, "B": [[0], ["x"]], "R": [[1]]})", "field 'B[1][0]'", "B[1][0]"},
      // An object that is no complex number is not called one.
      {R"({"kind": "care", )" + base + R"(, "B": {"rows": 2}, "R": [[1]]})", "expects a non-empty list of rows", "B"},
  };
  int k = 0;
  for (const Case& c : cases) {
    const std::string path = ::testing::TempDir() + "riccati_bad_" + std::to_string(k++) + ".json";
    std::ofstream(path) << c.text;
    const auto out = RunConcord("riccati '" + path + "' --json");
    EXPECT_TRUE(testing::IsBadInputAnswer(out, c.field)) << c.text;
    EXPECT_NE(out.err.find(c.expected), std::string::npos) << c.expected << " not in: " << out.err;
  }
}

}  // namespace
}  // namespace concord::design
