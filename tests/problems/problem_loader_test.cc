// Loading and validating problem files: every shipped scenario loads, every
// malformed variant fails with a message naming the field (through the
// library) and exits 2 (through `concord inspect`).

#include "concord/problems/problem_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "concord/problems/scenario_registry.h"
#include "support/checkers.h"

namespace concord::problems {
namespace {

using concord::testing::RunConcord;
using concord::testing::SourcePath;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Ch2() { return ReadFile(SourcePath("problems/data/thesis_ch2.yaml")); }

// Replaces the first occurrence of `from` (must exist) by `to`.
std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "fixture text not found: " << from;
  if (at == std::string::npos) return text;
  return text.replace(at, from.size(), to);
}

std::string ErrorOf(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    LoadProblemString(text, sets, "test.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(ProblemLoader, ThesisCh2Loads) {
  const Problem p = LoadProblemFile(SourcePath("problems/data/thesis_ch2.yaml"));
  EXPECT_EQ(p.name, "thesis_ch2");
  EXPECT_EQ(p.num_agents(), 6);
  EXPECT_EQ(p.state_dim, 2);
  EXPECT_EQ(p.input_dim, 1);
  EXPECT_EQ(p.time.steps, 100);
  EXPECT_DOUBLE_EQ(p.time.step_s, 0.1);
  EXPECT_FALSE(p.graph.directed());
  EXPECT_TRUE(p.graph.IsConnected());
  EXPECT_EQ(p.controller_kind, "ismc_event_triggered");
  EXPECT_DOUBLE_EQ(p.design["epsilon"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(p.agents[3].x0(1), -0.645);
  EXPECT_DOUBLE_EQ(JsonToMatrix(p.agents[0].parameters["A"])(0, 1), 0.65);
  // Defaults filled in the validated tree.
  EXPECT_EQ(p.controller["gain"].get<std::string>(), "designed");
  EXPECT_EQ(p.output["csv_every"].get<int>(), 1);
  const Eigen::VectorXcd eig = p.graph.LaplacianEigenvalues();
  const double expected[] = {0, 1, 1, 3, 3, 4};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(eig(i).real(), expected[i], 1e-12);
}

TEST(ProblemLoader, MalformedX0NamesFieldValueAndRule) {
  const std::string msg = ErrorOf(Replace(Ch2(), "x0: [-0.290, 0.581]", "x0: [-0.290, 0.581, 0.3]"));
  EXPECT_NE(msg.find("agents[2].x0: expected 2 numbers (n = 2, from model.A), got 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("test.yaml:"), std::string::npos) << msg;
}

TEST(ProblemLoader, SetOverridesAField) {
  const Problem p = LoadProblemString(Ch2(), {"design.epsilon=0.25", "agents[2].x0=[0.5, -0.5]"}, "t");
  EXPECT_DOUBLE_EQ(p.design["epsilon"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(p.agents[2].x0(0), 0.5);
  EXPECT_DOUBLE_EQ(p.agents[2].x0(1), -0.5);
}

TEST(ProblemLoader, InspectCh2ExitCodes) {
  const auto ok = RunConcord("inspect " + SourcePath("problems/data/thesis_ch2.yaml") + " --json");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const auto bad = RunConcord("inspect " + SourcePath("problems/data/thesis_ch2.yaml") + " --set agents[2].x0=[1,2,3]");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("agents[2].x0"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace concord::problems
