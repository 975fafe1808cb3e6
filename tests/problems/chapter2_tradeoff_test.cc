// Chapter 2's trade-off (design.objective = max_epsilon | front) on the
// Section 2.4 data, through the command line:
//  * max_epsilon at τ_M = 1 certifies ε ≥ 0.1. The reference is the issue's
//    measurement on the previous code: `--set design.epsilon=0.1` certified
//    K ≈ [1.006 −2.544] with the default min-γ search, so ε = 0.1 is
//    certifiable; a search for the largest ε must do at least as well. Its
//    gains file re-checks through the reader, and the closed loop with it
//    transmits fewer than 94 % of steps (the ε = 0.1 run) while the
//    periodic one transmits all.
//  * the front, on a coarse grid: every point's certificate re-checks; ε_max is
//    non-increasing in τ_M (a larger delay bound never certifies a larger ε;
//    the search caps each point by the previous one); γ(ε) comes with the
//    simulated transmission ratio; the selected design is the knee.
//  * every point is exported (`--export-sdpa DIR`) and `concord sdp` re-solves
//    one of them to the designer's γ².

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "concord/gains/gains_file.h"
#include "support/checkers.h"

namespace {

namespace fs = std::filesystem;
using concord::testing::RunConcord;
using concord::testing::SourcePath;
using nlohmann::json;

fs::path Scratch(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("concord_ch2_tradeoff_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string Problem() { return SourcePath("problems/data/thesis_ch2.yaml"); }

TEST(Chapter2Tradeoff, MaxEpsilonCertifiesAtLeastTheMeasuredThresholdAndSavesTransmissions) {
  const fs::path dir = Scratch("max_epsilon");
  const auto d = RunConcord("design " + Problem() + " --set design.objective=max_epsilon --json -o " +
                            (dir / "gains.json").string() + " --export-sdpa " + (dir / "sdpa").string());
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const json rep = json::parse(d.out);
  EXPECT_EQ(rep["objective"], "max_epsilon");
  const json& m = rep["max_epsilon"];
  std::printf("max_epsilon: epsilon %s gamma %s, %s SDP solves; simulation %s\n", m["epsilon"].dump().c_str(),
              m["gamma"].dump().c_str(), m["sdp_solves"].dump().c_str(), m["simulation"].dump().c_str());
  EXPECT_GE(m["epsilon"].get<double>(), 0.1);
  EXPECT_EQ(m["tau_max"].get<double>(), 1.0);
  EXPECT_TRUE(m["certificate"]["passed"].get<bool>());
  EXPECT_EQ(rep["selected"]["epsilon"], m["epsilon"]);

  // The gains file: read back certified, at the same ε.
  const auto read = concord::gains::ReadIsmcGainsFile((dir / "gains.json").string());
  ASSERT_TRUE(read.certified()) << read.message;
  EXPECT_EQ(read.gains.epsilon, m["epsilon"].get<double>());

  // Simulated with it: certified, fewer transmissions than the 94 % of the ε = 0.1 run.
  const auto s = RunConcord("simulate " + Problem() + " --gains " + (dir / "gains.json").string() + " --out " +
                            (dir / "sim").string() + " --json");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const json sim = json::parse(s.out);
  EXPECT_TRUE(sim["certified"].get<bool>());
  EXPECT_LT(sim["transmission_ratio"].get<double>(), 0.94);
  EXPECT_EQ(sim["periodic"]["transmission_ratio"].get<double>(), 1.0);
  EXPECT_EQ(sim["transmission_ratio"], m["simulation"]["transmission_ratio"]);

  // The exported point re-solved by `concord sdp`: the same γ² (the designer's analysis solve).
  ASSERT_TRUE(fs::exists(dir / "sdpa" / "lmi_2_19.dat-s"));
  ASSERT_TRUE(fs::exists(dir / "sdpa" / "max_epsilon.dat-s"));
  const auto sdp = RunConcord("sdp --json " + (dir / "sdpa" / "max_epsilon.dat-s").string());
  ASSERT_EQ(sdp.exit_code, 0) << sdp.err;
  const json j = json::parse(sdp.out);
  EXPECT_EQ(j["status"], "optimal");
  const double g2 = m["gamma"].get<double>() * m["gamma"].get<double>();
  EXPECT_NEAR(j["objective"].get<double>(), g2, 1e-6 * (1.0 + g2));
}

TEST(Chapter2Tradeoff, FrontIsCertifiedNonIncreasingInTauAndSelectsTheKnee) {
  const auto d = RunConcord("design " + Problem() +
                            " --set design.objective=front --set design.front_tau_max=[0.5,1.0]"
                            " --set design.front_epsilon_points=2 --set design.front_evaluations=8 --json");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const json rep = json::parse(d.out);
  const json& f = rep["front"];
  ASSERT_EQ(f["over_tau"].size(), 2u);
  EXPECT_EQ(f["tau_grid"], json::parse("[0.5, 1.0]"));
  double previous = 1.0;
  for (const json& p : f["over_tau"]) {
    std::printf("tau %s: epsilon_max %s gamma %s ratio %s\n", p["tau_max"].dump().c_str(), p["epsilon"].dump().c_str(),
                p["gamma"].dump().c_str(), p["simulation"]["transmission_ratio"].dump().c_str());
    ASSERT_TRUE(p["certificate"]["passed"].get<bool>()) << p.dump();
    // Non-increasing within the search's relative tolerance 1e-3 (the cap).
    EXPECT_LE(p["epsilon"].get<double>(), previous * (1.0 + 1e-3) + 1e-12);
    previous = p["epsilon"].get<double>();
    EXPECT_GT(p["epsilon"].get<double>(), 0.0);
    EXPECT_LE(p["simulation"]["transmission_ratio"].get<double>(), 1.0);
  }
  const json& along = f["along_epsilon"]["points"];
  ASSERT_EQ(along.size(), 2u);
  for (const json& p : along) {
    ASSERT_TRUE(p["certificate"]["passed"].get<bool>()) << p.dump();
    EXPECT_TRUE(p["simulation"]["certified"].get<bool>());
  }
  // γ(ε) is non-decreasing (a gain certified at ε certifies every smaller ε
  // with the same γ), to the solver's accuracy.
  EXPECT_LE(along[0]["gamma"].get<double>(), along[1]["gamma"].get<double>() * (1.0 + 1e-6));
  ASSERT_TRUE(f["knee"].is_number_integer());
  const json& knee = along[f["knee"].get<int>()];
  EXPECT_EQ(rep["selected"]["epsilon"], knee["epsilon"]);
  EXPECT_TRUE(rep["selected"]["certificate"]["passed"].get<bool>());
}

}  // namespace
