// `concord sdp FILE.dat-s [--json]`: the JSON contract, exit codes and
// malformed files (exit 2 naming the line).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/checkers.h"

namespace concord::design {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(SdpCli, JsonObjectForAnOptimum) {
  const auto out = testing::RunConcord("sdp --json " + testing::DataPath("sdplib/truss1.dat-s"));
  ASSERT_EQ(out.exit_code, 0) << out.err;
  const nlohmann::json j = nlohmann::json::parse(out.out);  // exactly one object, nothing else
  EXPECT_EQ(j.at("status"), "optimal");
  // VSDP interval for truss1: [-8.999996320, -8.999996310].
  EXPECT_NEAR(j.at("objective").get<double>(), -8.99999631, 1e-6);
  EXPECT_NEAR(j.at("dual_objective").get<double>(), -8.99999631, 1e-6);
  EXPECT_EQ(j.at("x").size(), 6u);
  ASSERT_EQ(j.at("dimacs").size(), 6u);
  for (int k = 0; k < 6; ++k) EXPECT_LE(std::abs(j.at("dimacs")[k].get<double>()), 1e-7);
  EXPECT_GT(j.at("iterations").get<int>(), 0);
  EXPECT_GE(j.at("solve_time_s").get<double>(), 0.0);
}

TEST(SdpCli, InfeasibleProblemsExitZeroWithTheirWords) {
  const auto p = testing::RunConcord("sdp --json " + testing::DataPath("sdplib/infp1.dat-s"));
  EXPECT_EQ(p.exit_code, 0) << p.err;
  EXPECT_EQ(nlohmann::json::parse(p.out).at("status"), "primal_infeasible");
  const auto d = testing::RunConcord("sdp --json " + testing::DataPath("sdplib/infd1.dat-s"));
  EXPECT_EQ(d.exit_code, 0) << d.err;
  EXPECT_EQ(nlohmann::json::parse(d.out).at("status"), "dual_infeasible");
}

TEST(SdpCli, MalformedFilesExitTwoNamingTheLine) {
  const std::string head = "1\n1\n2\n1.0\n";
  struct Case {
    std::string text, line;
  };
  const Case cases[] = {
      {"1\n1\n2\n1.0 2.0\n", "line 4"},             // wrong count
      {head + "1 1 3 1 1\n", "line 5"},             // index out of range
      {head + "1 1 1 2 1\n1 1 2 1 2\n", "line 6"},  // same entry, different values
      {head + "1 1 1 1 nan\n", "line 5"},           // NaN
  };
  int k = 0;
  for (const Case& c : cases) {
    const std::string path = WriteTemp("concord_sdp_bad" + std::to_string(k++) + ".dat-s", c.text);
    const auto out = testing::RunConcord("sdp --json " + path);
    EXPECT_TRUE(testing::IsBadInputAnswer(out, ".dat-s:" + c.line.substr(5))) << c.text;
    EXPECT_NE(out.err.find(c.line), std::string::npos) << out.err;
    std::filesystem::remove(path);
  }
  EXPECT_TRUE(testing::IsBadInputAnswer(testing::RunConcord("sdp /nonexistent.dat-s --json"), "/nonexistent.dat-s"));
}

}  // namespace
}  // namespace concord::design
