// `concord reproduce`'s report through the built tool: --only names are
// checked, every scenario gets a page that opens with its computed verdicts,
// and the verdicts agree with the thesis' printed values and with numbers
// recomputed here from the run's CSV files.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/checkers.h"

namespace concord {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::RunConcord;
using testing::SourcePath;

const nlohmann::json* Claim(const nlohmann::json& scenario, const std::string& id) {
  for (const auto& c : scenario["claims"])
    if (c["id"] == id) return &c;
  return nullptr;
}

TEST(ReproduceReport, UnknownOnlyNameIsBadInput) {
  const fs::path out = testing::ScratchFolder("reproduce_report", "unknown");
  const auto r = RunConcord("reproduce --only thesis_ch6,thesis_ch9 --out " + out.string() + " --json");
  EXPECT_TRUE(testing::IsBadInputAnswer(r, "--only")) << r.out << r.err;
  EXPECT_NE(r.err.find("thesis_ch9"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "index.html"));  // nothing ran
}

// Section 6.4 over the file's whole horizon: (6.27) printed to four decimals
// must come out, and the safety claims are judged by the run — here checked
// against the clearance recomputed from states.csv (robot–robot and
// robot–obstacle distances minus D_s = 0.1 m and the obstacles' 0.1 m radii,
// values of problems/data/thesis_ch6.yaml).
TEST(ReproduceReport, Chapter6VerdictsAgreeWithThePrintedGainAndTheRecordedPositions) {
  const fs::path out = testing::ScratchFolder("reproduce_report", "ch6");
  const auto r = RunConcord("reproduce --only thesis_ch6 --out " + out.string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["scenarios"].size(), 1u);
  const nlohmann::json& s = j["scenarios"][0];
  const nlohmann::json* gain = Claim(s, "lqr_gain_6_27");
  ASSERT_NE(gain, nullptr);
  EXPECT_EQ((*gain)["verdict"], "reproduced") << gain->dump();
  const double printed[2][4] = {{0.2236, 0, 1.2030, 0}, {0, 0.2236, 0, 1.2030}};  // (6.27)
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 4; ++k) EXPECT_NEAR((*gain)["concord"][i][k].get<double>(), printed[i][k], 5e-5);

  // The clearance at every recorded instant, from the positions alone.
  std::ifstream csv(out / "thesis_ch6" / "simulation" / "states.csv");
  std::string line;
  std::getline(csv, line);
  double min_clearance = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d obstacles[2] = {{0.47, 0.0}, {-0.30, 0.3}};
  int rows = 0;
  while (std::getline(csv, line)) {
    std::stringstream cells(line);
    std::vector<double> v;
    for (std::string cell; std::getline(cells, cell, ',');) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 13u);
    const Eigen::Vector2d p0(v[1], v[2]), p1(v[7], v[8]);
    min_clearance = std::min(min_clearance, (p0 - p1).norm() - 0.1);
    for (const Eigen::Vector2d& o : obstacles)
      min_clearance = std::min({min_clearance, (p0 - o).norm() - 0.2, (p1 - o).norm() - 0.2});
    ++rows;
  }
  ASSERT_GT(rows, 1000);
  const nlohmann::json* clearance = Claim(s, "clearance_6_4");
  ASSERT_NE(clearance, nullptr);
  // The summary's minimum also covers the sub-steps between rows: never above the rows' minimum.
  EXPECT_LE((*clearance)["concord"].get<double>(), min_clearance + 1e-12);
  EXPECT_GT(min_clearance, 0.0);
  EXPECT_EQ((*clearance)["verdict"], (*clearance)["concord"].get<double>() >= 0 ? "reproduced" : "refuted");

  // The page opens with the verdicts; the figures follow; the raw metrics are collapsed.
  const std::string page = ReadText(out / "thesis_ch6" / "index.html");
  const size_t verdicts = page.find("id=\"verdicts\""), figures = page.find("id=\"figures\""),
               numbers = page.find("id=\"numbers\""), raw = page.find("<details id=\"raw\">");
  ASSERT_NE(verdicts, std::string::npos);
  ASSERT_NE(figures, std::string::npos);
  ASSERT_NE(numbers, std::string::npos);
  ASSERT_NE(raw, std::string::npos);
  EXPECT_LT(verdicts, figures);
  EXPECT_LT(figures, numbers);
  EXPECT_LT(numbers, raw);
  EXPECT_NE(page.find("<table class=\"matrix\">"), std::string::npos);  // K as a matrix
  EXPECT_EQ(page.find("entries]"), std::string::npos);                  // never "[n entries]"
  EXPECT_NE(page.find("simulation/swarm_data.js"), std::string::npos);  // the animation
  for (const char* f : {"swarm_data.js", "swarm_player.js", "min_clearance.svg", "fig6_6_plane.svg"})
    EXPECT_TRUE(fs::exists(out / "thesis_ch6" / "simulation" / f)) << f;
  const std::string index = ReadText(out / "index.html");
  EXPECT_NE(index.find("href=\"thesis_ch6/index.html\""), std::string::npos);
  EXPECT_NE(index.find("class=\"verdict "), std::string::npos);
}

// Section 2.4: γ = 0.17 and K do not come out — (2.19) has no strictly
// feasible point at the printed ε = 0.8, τ_M = 1 (ill_posed: its phase-I
// optimum is the strict margin itself, tests/design/data/chapter2_grid) — and the printed K's largest spectral radius
// is 1.196 at λ = 4 (computed independently in tests/problems/claim_verdict_test.cc).
TEST(ReproduceReport, Chapter2ClaimsAreRefutedWithTheirEvidence) {
  const fs::path out = testing::ScratchFolder("reproduce_report", "ch2");
  const auto r =
      RunConcord("reproduce --only thesis_ch2 --set design.search_evaluations=12 --set time.steps=20 --out " +
                 out.string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(r.out)["scenarios"][0];
  EXPECT_EQ(s["verdict"], "refuted");
  const nlohmann::json* gamma = Claim(s, "gamma_2_19");
  ASSERT_NE(gamma, nullptr);
  EXPECT_EQ((*gamma)["verdict"], "refuted");
  EXPECT_EQ((*gamma)["printed"].get<double>(), 0.17);
  EXPECT_EQ((*gamma)["evidence"]["design.lmi_2_19.status"], "ill_posed");
  EXPECT_EQ((*gamma)["evidence"]["design.lmi_2_19.sdp.status"], "ill_posed");
  EXPECT_EQ((*gamma)["evidence"]["design.data.epsilon"].get<double>(), 0.8);
  EXPECT_EQ((*gamma)["evidence"]["design.data.tau_max"].get<double>(), 1.0);
  EXPECT_TRUE((*gamma)["evidence"]["design.selected.certificate.passed"].get<bool>());  // what is certified instead
  const nlohmann::json* stable = Claim(s, "printed_gain_stable");
  ASSERT_NE(stable, nullptr);
  EXPECT_EQ((*stable)["verdict"], "refuted");
  const auto& radii = (*stable)["concord"];
  EXPECT_NEAR(std::max_element(radii.begin(), radii.end())->get<double>(), 1.196, 5e-4);
  const std::string page = ReadText(out / "thesis_ch2" / "index.html");
  EXPECT_NE(page.find("1.196"), std::string::npos);
  EXPECT_NE(page.find("<table class=\"matrix\"><tr><td>-0.3525</td><td>0.1705</td></tr></table>"), std::string::npos);
}

}  // namespace
}  // namespace concord
