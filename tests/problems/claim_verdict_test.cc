// The thesis' claims as data (thesis_claim.h) and their verdicts
// (claim_verdict.h): the schema refuses malformed claims, each relation
// judges as its definition says, and the shipped Chapter 2 and Chapter 6
// claims come out as independent computations say they must.

#include "concord/problems/claim_verdict.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "concord/problems/input_error.h"
#include "concord/problems/problem_loader.h"
#include "concord/problems/thesis_claim.h"
#include "support/checkers.h"

namespace concord::problems {
namespace {

using concord::testing::SourcePath;
using nlohmann::json;

ThesisClaim Claim(json printed, ClaimRelation relation, double tolerance, const std::string& path) {
  ThesisClaim c;
  c.id = "claim_under_test_here";
  c.section = "section_of_the_test";
  c.statement = "a claim for the test";
  c.printed = std::move(printed);
  c.relation = relation;
  c.tolerance = tolerance;
  c.concord = path;
  return c;
}

TEST(FindAtPath, KeysAndIndices) {
  const json run = {{"simulation", {{"K", {{1.0, 2.0}, {3.0, 4.0}}}, {"agents", {{{"ok", true}}}}}}};
  ASSERT_NE(FindAtPath(run, "simulation.K[1][0]"), nullptr);
  EXPECT_EQ(FindAtPath(run, "simulation.K[1][0]")->get<double>(), 3.0);
  EXPECT_TRUE(FindAtPath(run, "simulation.agents[0].ok")->get<bool>());
  EXPECT_EQ(FindAtPath(run, "simulation.K[2]"), nullptr);
  EXPECT_EQ(FindAtPath(run, "design.K"), nullptr);
  EXPECT_EQ(FindAtPath(run, "simulation.K[x]"), nullptr);
}

TEST(JudgeClaim, EqualsWithinToleranceEntryByEntry) {
  const json run = {{"simulation", {{"K", {{0.22360679, 0.0}, {0.0, 1.2030019}}}}}};
  const json printed = {{0.2236, 0.0}, {0.0, 1.2030}};
  const ClaimVerdict ok = JudgeClaim(Claim(printed, ClaimRelation::kEquals, 5e-5, "simulation.K"), run);
  EXPECT_EQ(ok.verdict, Verdict::kReproduced) << ok.reason;
  // The largest difference is |0.22360679 − 0.2236| = 6.79e-6, at [0][0].
  EXPECT_NE(ok.reason.find("6.79e-06 at [0][0]"), std::string::npos) << ok.reason;
  const ClaimVerdict tight = JudgeClaim(Claim(printed, ClaimRelation::kEquals, 1e-6, "simulation.K"), run);
  EXPECT_EQ(tight.verdict, Verdict::kRefuted) << tight.reason;
  // Another shape is not comparable, never refuted.
  const ClaimVerdict shape = JudgeClaim(Claim(json{{0.2236, 0.0}}, ClaimRelation::kEquals, 1, "simulation.K"), run);
  EXPECT_EQ(shape.verdict, Verdict::kNotComparable) << shape.reason;
}

TEST(JudgeClaim, BoundsApplyToEveryEntryAndStrictBoundsExcludeEquality) {
  const json run = {{"simulation", {{"r", {0.5, 0.99, 1.0}}, {"m", 0.0}}}};
  EXPECT_EQ(JudgeClaim(Claim(1.0, ClaimRelation::kAtMost, 0, "simulation.r"), run).verdict, Verdict::kReproduced);
  const ClaimVerdict below = JudgeClaim(Claim(1.0, ClaimRelation::kBelow, 0, "simulation.r"), run);
  EXPECT_EQ(below.verdict, Verdict::kRefuted);
  EXPECT_NE(below.reason.find("[2] = 1 ≥ 1"), std::string::npos) << below.reason;
  EXPECT_EQ(JudgeClaim(Claim(0.0, ClaimRelation::kAtLeast, 0, "simulation.m"), run).verdict, Verdict::kReproduced);
  EXPECT_EQ(JudgeClaim(Claim(0.0, ClaimRelation::kAbove, 0, "simulation.m"), run).verdict, Verdict::kRefuted);
  EXPECT_EQ(JudgeClaim(Claim(0.1, ClaimRelation::kAtLeast, 0.1, "simulation.m"), run).verdict, Verdict::kReproduced);
}

TEST(JudgeClaim, PremisesRefuteOrLeaveOpen) {
  ThesisClaim c = Claim(0.17, ClaimRelation::kEquals, 0.005, "design.lmi.gamma");
  c.premises.push_back({"design.lmi.status", "feasible", {"infeasible"}});
  const ClaimVerdict refuted = JudgeClaim(c, {{"design", {{"lmi", {{"status", "infeasible"}, {"gamma", nullptr}}}}}});
  EXPECT_EQ(refuted.verdict, Verdict::kRefuted);
  EXPECT_EQ(refuted.evidence["design.lmi.status"], "infeasible");
  const ClaimVerdict open = JudgeClaim(c, {{"design", {{"lmi", {{"status", "iteration_limit"}}}}}});
  EXPECT_EQ(open.verdict, Verdict::kNotComparable);
  const ClaimVerdict absent = JudgeClaim(c, {{"simulation", json::object()}});
  EXPECT_EQ(absent.verdict, Verdict::kNotComparable);
  const ClaimVerdict feasible = JudgeClaim(c, {{"design", {{"lmi", {{"status", "feasible"}, {"gamma", 0.1712}}}}}});
  EXPECT_EQ(feasible.verdict, Verdict::kReproduced) << feasible.reason;
}

TEST(JudgeClaim, ShortRunsAndYesNoClaims) {
  ThesisClaim c = Claim(true, ClaimRelation::kEquals, 0, "simulation.ok");
  c.min_horizon_s = 30;
  EXPECT_EQ(JudgeClaim(c, {{"simulation", {{"ok", true}, {"horizon_s", 2.0}}}}).verdict, Verdict::kNotComparable);
  EXPECT_EQ(JudgeClaim(c, {{"simulation", {{"ok", true}, {"horizon_s", 30.0}}}}).verdict, Verdict::kReproduced);
  EXPECT_EQ(JudgeClaim(c, {{"simulation", {{"ok", false}, {"horizon_s", 30.0}}}}).verdict, Verdict::kRefuted);
  EXPECT_EQ(JudgeClaim(c, {{"simulation", {{"ok", 1.0}, {"horizon_s", 30.0}}}}).verdict, Verdict::kNotComparable);
}

TEST(ScenarioVerdict, RefutedDominatesThenOpen) {
  ClaimVerdict a, b;
  a.verdict = Verdict::kReproduced;
  b.verdict = Verdict::kNotComparable;
  EXPECT_EQ(ScenarioVerdictWord({}), "no_claims");
  EXPECT_EQ(ScenarioVerdictWord({a}), "reproduced");
  EXPECT_EQ(ScenarioVerdictWord({a, b}), "not_comparable");
  b.verdict = Verdict::kRefuted;
  EXPECT_EQ(ScenarioVerdictWord({a, b}), "refuted");
}

// The schema and the checks it cannot state: exit 2 material, naming the field.
TEST(ThesisClaims, MalformedClaimsAreBadInputNamingTheField) {
  const std::string file = SourcePath("problems/data/thesis_ch6.yaml");
  const auto field_of = [&](const std::string& set) {
    try {
      (void)LoadProblemFile(file, {set});
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(loaded)");
  };
  EXPECT_EQ(field_of("thesis_claims[0].colour=red"), "thesis_claims[0].colour");  // unknown field
  EXPECT_EQ(field_of("thesis_claims[0].value=1"), "thesis_claims[0].value");      // value and matrix
  EXPECT_EQ(field_of("thesis_claims[1].concord=foo.bar"), "thesis_claims[1].concord");
  EXPECT_EQ(field_of("thesis_claims[1].id=lqr_gain_6_27"), "thesis_claims[1].id");  // not unique
  EXPECT_EQ(field_of("thesis_claims[1].relation=near"), "thesis_claims[1].relation");
  EXPECT_EQ(field_of("thesis_claims[1].tolerance=-1"), "thesis_claims[1].tolerance");
  EXPECT_EQ(field_of("thesis_claims[1].relation=above"), "(loaded)");  // tolerance 0
  EXPECT_EQ(field_of("thesis_claims[0].relation=above"), "thesis_claims[0].tolerance");
  EXPECT_EQ(field_of("thesis_claims[2]={id: x, section: '6.4', statement: s, value: 1}"),
            "thesis_claims[2].concord");  // required
}

// Section 2.4's printed K against an independent computation: the spectral
// radius of A − λBK for the printed (2.31) A, B and the ring's largest
// eigenvalue λ = 4 (Fig. 2.1), computed here with Eigen from the file alone.
TEST(ThesisClaims, Chapter2PrintedGainIsRefutedByItsSpectralRadius) {
  const Problem p = LoadProblemFile(SourcePath("problems/data/thesis_ch2.yaml"), {});
  const std::vector<ThesisClaim> claims = ThesisClaimsOf(p);
  ASSERT_EQ(claims.size(), 3u);
  const Eigen::MatrixXd A = JsonToMatrix(p.model["A"]), B = JsonToMatrix(p.model["B"]);
  Eigen::MatrixXd K(1, 2);
  K << -0.3525, 0.1705;  // printed in Section 2.4
  const auto radius = [&](double lambda) {
    return Eigen::EigenSolver<Eigen::MatrixXd>(A - lambda * B * K).eigenvalues().cwiseAbs().maxCoeff();
  };
  const json radii = {radius(1.0), radius(4.0)};
  EXPECT_NEAR(radii[1].get<double>(), 1.196, 5e-4);
  const json run = {{"design", {{"thesis", {{"spectral_radius_A_minus_lambda_BK", radii}, {"lambdas", {1.0, 4.0}}}}}}};
  const ThesisClaim* stable = nullptr;
  for (const ThesisClaim& c : claims)
    if (c.id == "printed_gain_stable") stable = &c;
  ASSERT_NE(stable, nullptr);
  const ClaimVerdict v = JudgeClaim(*stable, run);
  EXPECT_EQ(v.verdict, Verdict::kRefuted);
  EXPECT_NE(v.reason.find("1.196"), std::string::npos) << v.reason;
  EXPECT_NE(v.reason.find("(lambdas = 4)"), std::string::npos) << v.reason;  // named by its eigenvalue
  // The γ and K claims presume a feasible (2.19) and say so.
  for (const ThesisClaim& c : claims)
    if (c.id != "printed_gain_stable") {
      ASSERT_EQ(c.premises.size(), 1u) << c.id;
      EXPECT_EQ(c.premises[0].path, "design.lmi_2_19.status");
    }
}

// Section 6.4's (6.27) against the closed form of the scalar double
// integrator's CARE with q_p = 0.05, q_v = 1, r = 1: k_p = √q_p,
// k_v = √(q_v + 2 k_p) (docs/thesis_notes.md, "Chapter 6 LQR gain").
TEST(ThesisClaims, Chapter6GainIsReproducedByTheClosedForm) {
  const Problem p = LoadProblemFile(SourcePath("problems/data/thesis_ch6.yaml"), {});
  const std::vector<ThesisClaim> claims = ThesisClaimsOf(p);
  ASSERT_FALSE(claims.empty());
  ASSERT_EQ(claims[0].id, "lqr_gain_6_27");
  const double kp = std::sqrt(0.05), kv = std::sqrt(1.0 + 2.0 * kp);
  const json K = {{kp, 0.0, kv, 0.0}, {0.0, kp, 0.0, kv}};
  const ClaimVerdict v = JudgeClaim(claims[0], {{"simulation", {{"K", K}}}});
  EXPECT_EQ(v.verdict, Verdict::kReproduced) << v.reason;
  // A gain off by 1e-3 in one entry is refuted.
  json off = K;
  off[1][3] = kv + 1e-3;
  EXPECT_EQ(JudgeClaim(claims[0], {{"simulation", {{"K", off}}}}).verdict, Verdict::kRefuted);
}

}  // namespace
}  // namespace concord::problems
