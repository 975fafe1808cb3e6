// `concord inspect`, `design`, `simulate`, `reproduce` through the built tool:
// exit codes, the JSON contract, dispatch by controller kind.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "concord/problems/problem_format.h"
#include "support/checkers.h"

namespace concord {
namespace {

using testing::RunConcord;
using testing::SourcePath;

TEST(Inspect, ThesisCh2RingSpectrumJson) {
  const auto r = RunConcord("inspect " + SourcePath("problems/data/thesis_ch2.yaml") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // exactly one object
  EXPECT_EQ(j["agents"].get<int>(), 6);
  EXPECT_FALSE(j["directed"].get<bool>());
  EXPECT_EQ(j["state_dim"].get<int>(), 2);
  EXPECT_EQ(j["input_dim"].get<int>(), 1);
  const double expected[] = {0, 1, 1, 3, 3, 4};  // Fig. 2.1 ring: 2 − 2cos(2πk/6)
  ASSERT_EQ(j["laplacian_eigenvalues"].size(), 6u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(j["laplacian_eigenvalues"][i][0].get<double>(), expected[i], 1e-12);
    EXPECT_EQ(j["laplacian_eigenvalues"][i][1].get<double>(), 0.0);
  }
  EXPECT_FALSE(j.contains("pinned_laplacian_eigenvalues"));  // no leader in Chapter 2
  EXPECT_TRUE(j["checks"]["connected"].get<bool>());
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(Inspect, LeaderScenarioHasPinnedSpectrum) {
  const auto r = RunConcord("inspect " + SourcePath("problems/data/thesis_ch4.yaml") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["directed"].get<bool>());
  EXPECT_TRUE(j["checks"]["spanning_tree_from_leader"].get<bool>());
  // L + B for 0→1, 0→2, 1→3, 2→3 with b = (1, 0, 0, 0) is lower triangular
  // with diagonal (1, 1, 1, 2): eigenvalues 1, 1, 1, 2.
  const double expected[] = {1, 1, 1, 2};
  ASSERT_EQ(j["pinned_laplacian_eigenvalues"].size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(j["pinned_laplacian_eigenvalues"][i][0].get<double>(), expected[i], 1e-12);
  // L: in-degrees (0, 1, 1, 2) on the diagonal of a lower-triangular matrix.
  const double lap[] = {0, 1, 1, 2};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(j["laplacian_eigenvalues"][i][0].get<double>(), lap[i], 1e-12);
}

TEST(Inspect, TextOutputAndSetAndErrors) {
  const auto r = RunConcord("inspect " + SourcePath("problems/data/thesis_ch2.yaml") +
                            " --set graph.generator=complete" + " --set 'graph.edges=~'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("eig(L)     0, 6, 6, 6, 6, 6"), std::string::npos) << r.out;  // K6: 0 and N (×5)
  const auto missing = RunConcord("inspect /nonexistent/problem.yaml");
  EXPECT_TRUE(concord::testing::IsBadInputAnswer(missing, "", /*json=*/false));  // a missing input is bad input
  EXPECT_NE(missing.err.find("cannot read the problem file"), std::string::npos) << missing.err;
}

TEST(Design, DispatchByKindOrNotImplemented) {
  // thesis_ch3's method designs nothing offline: no designer is registered for it.
  const auto r = RunConcord("design " + SourcePath("problems/data/thesis_ch3.yaml") + " --json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("concord design: controller kind 'adaptive_backstepping_event_triggered' has no designer yet"),
            std::string::npos)
      << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"].get<std::string>(), "not_implemented");
  const auto bad = RunConcord("design " + SourcePath("problems/data/thesis_ch3.yaml") + " --set controller.kk=1");
  EXPECT_EQ(bad.exit_code, 2);
}

TEST(Simulate, BadInputBeforeDispatch) {
  const auto r = RunConcord("simulate " + SourcePath("problems/data/thesis_ch2.yaml") +
                            " --out /tmp/concord_unused --set time.step_s=-1 --json");
  EXPECT_TRUE(concord::testing::IsBadInputAnswer(r, "time.step_s"));
  EXPECT_NE(r.err.find("time.step_s: must be > 0, got -1"), std::string::npos) << r.err;
  const auto noout = RunConcord("simulate " + SourcePath("problems/data/thesis_ch2.yaml") + " --json");
  EXPECT_TRUE(concord::testing::IsBadInputAnswer(noout, "command line"));  // --out is required
}

TEST(Reproduce, WritesIndexAndSummaryForEveryScenario) {
  // A folder with one fast scenario (Chapter 3 cut to 0.05 s) and one
  // invalid file, so the test stays fast and independent of the chapters'
  // run times; the full run is `concord reproduce`.
  namespace fs = std::filesystem;
  const fs::path root = fs::path(CONCORD_BINARY_DIR) / "reproduce_test_tmp";
  fs::remove_all(root);
  fs::create_directories(root / "problems");
  fs::copy_file(SourcePath("problems/data/thesis_ch3.yaml"), root / "problems" / "thesis_ch3.yaml");
  std::ofstream(root / "problems" / "broken.yaml") << "name: broken\ntime: {step_s: -1, steps: 3}\n";
  const auto r = RunConcord("reproduce --problems " + (root / "problems").string() + " --out " +
                            (root / "out").string() + " --set time.horizon_s=0.05 --json");
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  EXPECT_EQ(r.exit_code, 1);  // broken.yaml does not load
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["counts"]["scenarios"].get<int>(), 2);
  EXPECT_EQ(j["counts"]["loaded"].get<int>(), 1);
  EXPECT_TRUE(fs::exists(root / "out" / "index.html"));
  EXPECT_TRUE(fs::exists(root / "out" / "summary.json"));
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(root / "out" / "summary.json"));
  ASSERT_EQ(s["scenarios"].size(), 2u);
  EXPECT_EQ(s["scenarios"][0]["file"].get<std::string>(), "broken.yaml");
  EXPECT_EQ(s["scenarios"][0]["status"].get<std::string>(), "invalid");
  EXPECT_NE(s["scenarios"][0]["error"].get<std::string>().find("time.step_s: must be > 0"), std::string::npos);
  const nlohmann::json& ch3 = s["scenarios"][1];
  EXPECT_EQ(ch3["inspect"]["agents"].get<int>(), 4);
  EXPECT_EQ(ch3["sections"][0]["title"].get<std::string>(), "design");
  EXPECT_EQ(ch3["sections"][0]["status"].get<std::string>(), "not_applicable");
  std::stringstream html;
  html << std::ifstream(root / "out" / "index.html").rdbuf();
  EXPECT_NE(html.str().find("thesis_ch3"), std::string::npos);
  EXPECT_NE(html.str().find("broken"), std::string::npos);
}

TEST(ProblemFormatDoc, ContainsTheGeneratedReference) {
  std::stringstream doc;
  doc << std::ifstream(SourcePath("docs/problem_format.md")).rdbuf();
  const std::string reference = problems::ProblemFormatReference();
  EXPECT_NE(doc.str().find(reference), std::string::npos)
      << "docs/problem_format.md is out of date: regenerate its reference part with "
         "`concord inspect --format-reference`";
  // Every scenario field appears in it.
  for (const char* field : {"`time.step_s`", "`graph.b`", "`controller.epsilon`", "`design.tau_max`",
                            "`controller.offsets`", "`model.hysteresis_c`", "`leader.frequency_rad_s`"})
    EXPECT_NE(reference.find(field), std::string::npos) << field;
}

}  // namespace
}  // namespace concord
