// Theorem 2.1 (Chapter 2): LMI (2.19), its independent certificate check, the
// exact analysis condition for a fixed K, and the failure mode.
//  * Section 2.4 data, ε = 0, τ_M = 0.5: γ_min against CSDP on an independent
//    numpy formulation (tests/design/data/theorem_2_1_reference.{py,tsv}) and
//    the 0.97168, to 1e-4 relative; the ε = 0 reduced form and the
//    as-printed form agree.
//  * A small system where (2.19) is feasible at ε > 0: certificate passes,
//    K = F P̃⁻¹ and Ψ = P̃⁻¹Ψ̃P̃⁻¹ relations, γ agrees with `concord sdp` on
//    the exported SDPA file, and the exact analysis condition at that K
//    gives γ_a ≤ γ (the implication stated in theorem_2_1_analysis.h).
//  * Section 2.4 at ε = 0.8, τ_M = 1 (the thesis' values): (2.19) has no
//    strictly feasible point (ill_posed: on the boundary of feasibility at
//    the strict margin), no gain.

#include "concord/design/theorem_2_1.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "concord/design/theorem_2_1_analysis.h"
#include "concord/models/chemical_reactor.h"
#include "support/checkers.h"
#include "support/section_2_4_data.h"

namespace concord::design {
namespace {

using testdata::Section24;

// γ from the committed CSDP run (columns: epsilon tau_M gamma2 gamma exit).
double ReferenceGamma() {
  std::ifstream f(testing::SourcePath("tests/design/data/theorem_2_1_reference.tsv"));
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    double eps, tau, g2, g;
    int code;
    is >> eps >> tau >> g2 >> g >> code;
    if (eps == 0.0 && tau == 0.5 && code == 0) return g;
  }
  ADD_FAILURE() << "reference row eps=0 tau=0.5 missing";
  return std::nan("");
}

TEST(Theorem21, SectionTwoFourEpsilonZeroMatchesTheCsdpReference) {
  const Lmi219Result r = SolveLmi219(Section24(0.0, 0.5));
  std::printf("%s\n", r.Summary().c_str());
  ASSERT_TRUE(r.certified()) << r.Summary();
  const double ref_csdp = ReferenceGamma();
  std::printf("gamma = %.8f, CSDP (printed form) %.8f, issue 0.97168\n", r.gamma, ref_csdp);
  EXPECT_NEAR(r.gamma / ref_csdp, 1.0, 1e-4);
  EXPECT_NEAR(r.gamma / 0.97168, 1.0, 1e-4);
  EXPECT_TRUE(r.certificate.passed);
  for (double e : r.certificate.min_eigenvalues) EXPECT_GT(e, 0.0);
  EXPECT_EQ(r.K.rows(), 1);
  EXPECT_EQ(r.K.cols(), 2);
}

TEST(Theorem21, AsPrintedFormHasTheSameInfimumAtEpsilonZero) {
  // (2.19) exactly as printed (with the e row, Ψ̃ → ∞ at the infimum): the solver
  // may stop at `inaccurate`, but its objective must approach the same γ².
  Theorem21Options o;
  o.drop_event_row_at_zero_epsilon = false;
  const Lmi219Result r = SolveLmi219(Section24(0.0, 0.5), o);
  std::printf("as printed: %s\n", r.Summary().c_str());
  ASSERT_TRUE(std::isfinite(r.gamma2)) << r.Summary();
  EXPECT_NEAR(std::sqrt(r.gamma2) / ReferenceGamma(), 1.0, 1e-4);
}

Theorem21Data SmallCase() {
  Theorem21Data d;
  d.A = (Eigen::MatrixXd(2, 2) << 0.6, 0.2, 0.0, 0.5).finished();
  d.Ad = (Eigen::MatrixXd(2, 2) << 0.05, 0.0, 0.02, 0.05).finished();
  d.B = (Eigen::MatrixXd(2, 1) << 0.0, 1.0).finished();
  d.D = (Eigen::MatrixXd(2, 1) << 0.1, 0.2).finished();
  d.M = PseudoInverseM(d.B);
  d.lambdas = {1.0, 2.0};  // e.g. a path of three agents has 1 and 3; any two positive values work
  d.epsilon = 0.1;
  d.tau_max = 1.0;
  return d;
}

TEST(Theorem21, SmallFeasibleCaseCertificateAndAgreementWithConcordSdp) {
  const Theorem21Data d = SmallCase();
  const Lmi219Result r = SolveLmi219(d);
  std::printf("small case: %s\n", r.Summary().c_str());
  ASSERT_TRUE(r.certified()) << r.Summary();
  // Independent check, recomputed here once more from the returned variables.
  const LmiCertificate c = CheckLmi219(d, r.variables);
  EXPECT_TRUE(c.passed);
  for (double lambda : d.lambdas) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(-AssembleLmi219(d, r.variables, lambda));
    EXPECT_GT(es.eigenvalues()(0), 0.0) << "λ = " << lambda;
  }
  EXPECT_TRUE(testing::MatricesNear(r.K * r.variables.Pt, r.variables.F, 1e-9));  // Fᵀ = P̃Kᵀ
  EXPECT_TRUE(testing::MatricesNear(r.variables.Pt * r.Psi * r.variables.Pt, r.variables.Psit, 1e-9));  // Ψ̃ = P̃ΨP̃
  EXPECT_NEAR(r.gamma * r.gamma, r.gamma2, 1e-12);

  // The same SDP through `concord sdp` on the exported file.
  const std::string path = (std::filesystem::temp_directory_path() / "concord_theorem_2_1_small.dat-s").string();
  ExportLmi219Sdpa(d, path);
  const auto out = testing::RunConcord("sdp --json " + path);
  ASSERT_EQ(out.exit_code, 0) << out.err;
  const nlohmann::json j = nlohmann::json::parse(out.out);
  EXPECT_EQ(j["status"], "optimal");
  std::printf("concord sdp objective %.10g vs design gamma^2 %.10g\n", j["objective"].get<double>(), r.gamma2);
  EXPECT_NEAR(j["objective"].get<double>(), r.gamma2, 1e-6 * (1.0 + r.gamma2));
  std::filesystem::remove(path);

  // (2.19) ⇒ the exact analysis condition at K = F P̃⁻¹ with the same γ, so γ_a(K) ≤ γ.
  const AnalysisResult a = SolveAnalysisLmi(d, r.K);
  std::printf("analysis at the (2.19) gain: %s\n", a.Summary().c_str());
  ASSERT_TRUE(a.certified());
  EXPECT_LE(a.gamma, r.gamma * (1.0 + 1e-6));
  // ... and the (2.19) point mapped to original variables satisfies it too (P = P̃⁻¹, X = P X̃ P).
  AnalysisVariables v;
  v.P = r.P;
  v.Q = r.P * r.variables.Qt * r.P;
  v.R = r.P * r.variables.Rt * r.P;
  v.Z = r.P * r.variables.Zt * r.P;
  v.Psi = r.Psi;
  v.gamma2 = r.gamma2 * (1.0 + 1e-6);
  const LmiCertificate mapped = CheckAnalysisLmi(d, r.K, v);
  EXPECT_TRUE(mapped.passed) << "worst " << mapped.worst;
}

// At the thesis' ε = 0.8, τ_M = 1, (2.19) has no strictly feasible point:
// phase I's optimum t (least t with F(y) + t I ⪰ 0) converges to the strict
// margin 1e-8 itself, so the LMI without the margin is on the boundary of
// feasibility and none meets the margin. A certificate X would need
// ‖(F_i•X)_i‖ ≤ 1e-8 F_0•X with F_0•X ≈ 1e-8 (tr X = 1), below the rounding
// of F_i•X: the verdict is ill_posed, with both sides' evidence (until issue
// 22 it was primal_infeasible on a certificate that failed that re-check by
// rounding: λ_min(X) = −1.1e-18, tests/design/data/chapter2_grid/README.md).
TEST(Theorem21, ThesisThresholdAndDelayHaveNoStrictlyFeasiblePoint) {
  const Theorem21Data d = Section24(0.8, 1.0);
  const Lmi219Result r = SolveLmi219(d);
  std::printf("eps 0.8 tau 1: %s\n", r.Summary().c_str());
  EXPECT_EQ(r.status, Status::kIllPosed) << r.sdp.message;
  EXPECT_FALSE(r.certified());
  EXPECT_EQ(r.K.size(), 0);
  EXPECT_EQ(r.Psi.size(), 0);
  EXPECT_TRUE(r.sdp.primal_infeasibility_certificate.empty());
  EXPECT_EQ(r.sdp.y.size(), 0);
  EXPECT_NE(r.sdp.message.find("boundary of feasibility"), std::string::npos) << r.sdp.message;
}

TEST(Theorem21, RejectsBadData) {
  Theorem21Data d = SmallCase();
  d.epsilon = 1.0;
  EXPECT_THROW(SolveLmi219(d), std::invalid_argument);
  d = SmallCase();
  d.M(0, 1) = 2.0;  // M B ≠ I
  EXPECT_THROW(SolveLmi219(d), std::invalid_argument);
  d = SmallCase();
  d.lambdas = {0.0};
  EXPECT_THROW(SolveLmi219(d), std::invalid_argument);
  d = SmallCase();
  d.Ad = Eigen::MatrixXd::Zero(2, 3);
  EXPECT_THROW(SolveLmi219(d), std::invalid_argument);
}

}  // namespace
}  // namespace concord::design
