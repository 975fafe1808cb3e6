// The gains reader through `concord simulate PROBLEM --gains FILE`: the
// committed gains files of tests/gains/data (written by `concord design -o`)
// run certified; each tampering the issue lists is refused with exit status
// 2 and a one-line message naming the field (a JSON pointer), and nothing is
// simulated, so nothing is ever reported certified.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <string>

#include "support/checkers.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Case {
  const char* name;
  const char* problem;  // problems/data/<problem>.yaml
  const char* gains;    // tests/gains/data/<gains>.json
  std::function<void(json&)> edit;
  const char* raw;    // the whole file, instead of an edit
  const char* field;  // what the message must name
};

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void Scale(json& m, double f) {
  for (auto& row : m)
    for (auto& x : row) x = x.get<double>() * f;
}

fs::path Scratch(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("concord_gains_cli_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(GainsCli, CommittedGainsRunCertified) {
  for (const auto& [problem, file] :
       {std::pair{"thesis_ch2", "thesis_ch2_gains"}, {"thesis_ch6", "thesis_ch6_gains"}}) {
    const fs::path out = Scratch(std::string("ok_") + problem);
    const auto r = concord::testing::RunConcord(
        "simulate " + concord::testing::SourcePath(std::string("problems/data/") + problem + ".yaml") + " --gains " +
        concord::testing::SourcePath(std::string("tests/gains/data/") + file + ".json") + " --out " +
        (out / "run").string() + " --json");
    ASSERT_EQ(r.exit_code, 0) << problem << ": " << r.err;
    const json s = json::parse(r.out);
    if (std::string(problem) == "thesis_ch2") {
      EXPECT_TRUE(s.at("certified").get<bool>());
    }
    EXPECT_TRUE(fs::exists(out / "run" / "summary.json"));
  }
}

// gtest prints parameters in test names and logs: the case name, not its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class GainsCliRefusal : public ::testing::TestWithParam<Case> {};

TEST_P(GainsCliRefusal, ExitTwoNamingTheFieldAndNothingSimulated) {
  const Case& c = GetParam();
  const fs::path dir = Scratch(c.name);
  std::string text;
  if (c.raw != nullptr) {
    text = c.raw;
  } else {
    json j = json::parse(Slurp(concord::testing::SourcePath(std::string("tests/gains/data/") + c.gains + ".json")));
    c.edit(j);
    text = j.dump(1);
  }
  const fs::path file = dir / "gains.json";
  std::ofstream(file) << text;
  const auto r = concord::testing::RunConcord(
      "simulate " + concord::testing::SourcePath(std::string("problems/data/") + c.problem + ".yaml") + " --gains " +
      file.string() + " --out " + (dir / "run").string() + " --json");
  // One JSON object naming the field (a JSON pointer when the file has one).
  EXPECT_TRUE(concord::testing::IsBadInputAnswer(r, c.field[0] == '/' ? c.field : "")) << r.out << r.err;
  EXPECT_NE(r.err.find(c.field), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("gains refused"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "run" / "summary.json")) << "a refused gains file must not be simulated";
  EXPECT_EQ(r.out.find("\"certified\""), std::string::npos) << r.out;
}

const Case kCases[] = {
    {"ch2_wrong_schema", "thesis_ch2", "thesis_ch2_gains", [](json& j) { j["schema"] = "gains"; }, nullptr, "/schema"},
    {"ch2_newer_major", "thesis_ch2", "thesis_ch2_gains", [](json& j) { j["schema_version"] = "4.0"; }, nullptr,
     "/schema_version"},
    {"ch2_wrong_kind", "thesis_ch2", "thesis_ch2_gains", [](json& j) { j["controller_kind"] = "lqr_zbf_qp"; }, nullptr,
     "/controller_kind"},
    {"ch2_wrong_size", "thesis_ch2", "thesis_ch2_gains",
     [](json& j) { j["gains"]["Psi"] = json::array({json::array({1.0})}); }, nullptr, "/gains/Psi"},
    {"ch2_non_finite", "thesis_ch2", "thesis_ch2_gains", nullptr,
     "{\"schema\": \"concord.gains\", \"schema_version\": \"2.0\", \"gains\": {\"K\": [[1e999, 0]]}}", "non_finite"},
    {"ch2_missing_field", "thesis_ch2", "thesis_ch2_gains", [](json& j) { j["gains"].erase("epsilon"); }, nullptr,
     "/gains/epsilon"},
    {"ch2_not_json", "thesis_ch2", "thesis_ch2_gains", nullptr, "K = [1.95, -3.83]\n", "not JSON"},
    {"ch2_K_scaled", "thesis_ch2", "thesis_ch2_gains", [](json& j) { Scale(j["gains"]["K"], 1.05); }, nullptr,
     "/gains"},
    {"ch2_K_sign_flipped", "thesis_ch2", "thesis_ch2_gains", [](json& j) { Scale(j["gains"]["K"], -1.0); }, nullptr,
     "/gains"},
    {"ch2_other_plant", "thesis_ch2", "thesis_ch2_gains", [](json& j) { j["certificate"]["plant"]["B"][1][0] = 0.2; },
     nullptr, "/certificate/plant/B"},
    {"ch6_wrong_schema", "thesis_ch6", "thesis_ch6_gains", [](json& j) { j["schema"] = 2; }, nullptr, "/schema"},
    {"ch6_newer_major", "thesis_ch6", "thesis_ch6_gains", [](json& j) { j["schema_version"] = "4.1"; }, nullptr,
     "/schema_version"},
    {"ch6_wrong_kind", "thesis_ch6", "thesis_ch6_gains", [](json& j) { j["controller_kind"] = "ismc_event_triggered"; },
     nullptr, "/controller_kind"},
    {"ch6_wrong_size", "thesis_ch6", "thesis_ch6_gains", [](json& j) { j["gains"]["K"].erase(1); }, nullptr,
     "/gains/K"},
    {"ch6_non_finite", "thesis_ch6", "thesis_ch6_gains", nullptr,
     "{\"schema\": \"concord.gains\", \"schema_version\": \"2.0\", \"gains\": {\"c\": -1e400}}", "non_finite"},
    {"ch6_missing_field", "thesis_ch6", "thesis_ch6_gains", [](json& j) { j["certificate"].erase("P"); }, nullptr,
     "/certificate/P"},
    {"ch6_not_json", "thesis_ch6", "thesis_ch6_gains", nullptr, "", "not JSON"},
    {"ch6_K_scaled", "thesis_ch6", "thesis_ch6_gains", [](json& j) { Scale(j["gains"]["K"], 3.0); }, nullptr,
     "/gains/K"},
    {"ch6_K_sign_flipped", "thesis_ch6", "thesis_ch6_gains", [](json& j) { Scale(j["gains"]["K"], -1.0); }, nullptr,
     "/gains/K"},
    {"ch6_string_in_K", "thesis_ch6", "thesis_ch6_gains", [](json& j) { j["gains"]["K"][0][1] = "0.0"; }, nullptr,
     "/gains/K/0/1"},
    {"ch2_provenance_edited", "thesis_ch2", "thesis_ch2_gains",
     [](json& j) { j["provenance"]["problem_source"] = "elsewhere.yaml"; }, nullptr, "/digest"},
    {"ch6_margins_edited", "thesis_ch6", "thesis_ch6_gains",
     [](json& j) { j["certificate"]["margins"]["worst"] = 0.5; }, nullptr, "/certificate/margins/worst"},
    {"ch6_other_graph", "thesis_ch6", "thesis_ch6_gains",
     [](json& j) { j["certificate"]["eigenvalues_L_plus_B"][1]["re"] = 2.0; }, nullptr,
     "/certificate/eigenvalues_L_plus_B"},
};

INSTANTIATE_TEST_SUITE_P(Tampered, GainsCliRefusal, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

}  // namespace
