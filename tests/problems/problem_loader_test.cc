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
std::string LoadText6() { return ReadFile(SourcePath("problems/data/thesis_ch6.yaml")); }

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

// Every shipped scenario loads and validates.
TEST(ProblemLoader, EveryShippedScenarioLoads) {
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(SourcePath("problems/data"))) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    ++count;
    const Problem p = LoadProblemFile(e.path().string());
    EXPECT_GE(p.num_agents(), 1);
    EXPECT_GT(p.time.steps, 0);
    EXPECT_EQ(static_cast<int>(p.agents[0].x0.size()), p.state_dim);
  }
  EXPECT_GE(count, 7);
}

TEST(ProblemLoader, ThesisScenarioFacts) {
  const Problem ch3 = LoadProblemFile(SourcePath("problems/data/thesis_ch3.yaml"));
  EXPECT_EQ(ch3.num_agents(), 4);
  EXPECT_TRUE(ch3.graph.directed());
  EXPECT_TRUE(ch3.graph.IsStronglyConnected());
  EXPECT_DOUBLE_EQ(ch3.agents[2].parameters["hysteresis_c"].get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(ch3.agents[2].parameters["gravity"].get<double>(), 9.8);  // shared
  EXPECT_GE(ch3.time.horizon_s, 30.0);
  const Problem ch5 = LoadProblemFile(SourcePath("problems/data/thesis_ch5_case2.yaml"));
  EXPECT_EQ(ch5.input_dim, 3);
  EXPECT_EQ(ch5.state_dim, 4);
  ASSERT_TRUE(ch5.leader.has_value());
  EXPECT_NEAR(ch5.leader->Evaluate(M_PI / 2)(0), 1.5, 1e-12);  // 1.5 sin t
  EXPECT_NEAR(ch5.leader->Evaluate(0.0, 1)(1), 1.5, 1e-12);    // d/dt at 0 = 1.5
  EXPECT_NEAR(ch5.controller["zeta0"].get<double>(), 3.1 * M_PI, 1e-12);
  const Problem ch6 = LoadProblemFile(SourcePath("problems/data/thesis_ch6.yaml"));
  EXPECT_TRUE(ch6.graph.HasSpanningTreeFromLeader());
  EXPECT_EQ(ch6.time.steps, 3000);
  EXPECT_DOUBLE_EQ(JsonToMatrix(ch6.design["Q"])(2, 2), 1.0);
}

// One malformed variant per validation rule: the message names the field
// path and the rule.
struct Malformed {
  const char* name;
  const char* from;  // text in thesis_ch2.yaml ("" = the whole file is replaced by `to`)
  const char* to;
  const char* expect;  // substring of the message
};

const Malformed kMalformed[] = {
    {"yaml_syntax", "steps: 100", "steps: [100", "YAML syntax error"},
    {"empty", "", "", "empty document"},
    {"not_a_mapping", "", "- 1\n- 2\n", "top level: expected a mapping"},
    {"duplicate_key", "  step_s: 0.1 ", "  step_s: 0.1\n  step_s: 0.2\n ", "time.step_s: duplicate key"},
    {"missing_required", "name: thesis_ch2\n", "", "name: missing required field"},
    {"unknown_field", "  steps: 100", "  steps: 100\n  stepz: 3", "time.stepz: unknown field"},
    {"wrong_type", "steps: 100", "steps: many", "time.steps: expected an integer"},
    {"wrong_type_bool", "directed: false", "directed: 3", "graph.directed: expected true or false"},
    {"wrong_matrix_size", "B:  [[0.0], [0.12]]", "B:  [[0.0], [0.12], [0.3]]", "model.B: expected 2 rows"},
    {"ragged_matrix", "A:  [[-0.91, 0.65], [0.0, -0.73]]", "A:  [[-0.91, 0.65], [0.0]]",
     "model.A[1]: every row must have the same length"},
    {"wrong_vector_size", "x0: [-0.290, 0.581]", "x0: [-0.290, 0.581, 0.3]",
     "agents[2].x0: expected 2 numbers (n = 2, from model.A), got 3"},
    {"nan", "x0: [0.810, -0.645]", "x0: [.nan, -0.645]", "agents[3].x0[0]: must be a finite number"},
    {"inf", "phi: 1.0 ", "phi: .inf ", "controller.phi: must be a finite number"},
    {"negative_step", "step_s: 0.1", "step_s: -0.1", "time.step_s: must be > 0, got -0.1"},
    {"negative_horizon", "steps: 100", "horizon_s: -5", "time.horizon_s: must be > 0"},
    {"zero_steps", "steps: 100", "steps: 0", "time.steps: must be in [1, 1e+08], got 0"},
    {"both_steps_and_horizon", "steps: 100", "steps: 100\n  horizon_s: 10", "time: give exactly one of steps"},
    {"disconnected_graph", "[3, 4], [4, 5], [5, 0]]", "[3, 4]]", "needs an undirected connected graph"},
    {"directed_for_ch2", "directed: false", "directed: true", "graph.directed: controller kind"},
    {"unknown_kind", "kind: ismc_event_triggered", "kind: pid", "controller.kind: must be one of"},
    {"bad_edge_index", "[5, 0]]", "[5, 6]]", "graph.edges[5]: to must be an agent index in [0, 5]"},
    {"zero_scale", "scales: [0.5, 0.8, 0.4, 0.3, 0.6, 0.9]", "scales: [0.5, 0.8, 0.0, 0.3, 0.6, 0.9]",
     "controller.scales[2]: scales must be non-zero"},
    {"quoted_number", "phi: 1.0 ", "phi: \"1.0\" ", "controller.phi: expected a number (not a quoted string)"},
    {"truncated", "", "", "missing required field"},  // built below: the first 40% of the file
};

std::string Variant(const Malformed& m) {
  const std::string good = Ch2();
  const std::string name = m.name;
  if (name == "empty") return "# nothing but a comment\n";
  if (name == "not_a_mapping") return m.to;
  if (name == "truncated") {
    // Cut at the start of the line that begins the agents section: later
    // required sections (agents, graph, controller) are missing.
    return good.substr(0, good.find("\nagents:"));
  }
  return Replace(good, m.from, m.to);
}

class MalformedFile : public ::testing::TestWithParam<Malformed> {};

TEST_P(MalformedFile, LibraryMessageNamesTheField) {
  const Malformed& m = GetParam();
  const std::string msg = ErrorOf(Variant(m));
  EXPECT_NE(msg.find(m.expect), std::string::npos) << m.name << ": " << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
}

INSTANTIATE_TEST_SUITE_P(Rules, MalformedFile, ::testing::ValuesIn(kMalformed),
                         [](const ::testing::TestParamInfo<Malformed>& info) { return std::string(info.param.name); });

TEST(ProblemLoader, YamlSyntaxErrorHasItsLine) {
  const std::string text = Replace(Ch2(), "steps: 100", "steps: [100");
  const std::string msg = ErrorOf(text);
  // yaml-cpp reports the flow sequence at the line where it cannot go on; it
  // must be a line of this file (file:LINE:COL).
  EXPECT_TRUE(std::regex_search(msg, std::regex(R"(test\.yaml:[0-9]+:[0-9]+: YAML syntax error)"))) << msg;
}

TEST(ProblemLoader, NonSymmetricMatrixRejected) {
  const std::string text =
      Replace(LoadText6(), "Q: [[0.05, 0, 0, 0], [0, 0.05, 0, 0]", "Q: [[0.05, 0.3, 0, 0], [0, 0.05, 0, 0]");
  const std::string msg = ErrorOf(text);
  EXPECT_NE(msg.find("design.Q: must be symmetric, got [0][1] = 0.3 but [1][0] = 0"), std::string::npos) << msg;
}

TEST(ProblemLoader, LeaderSpanningTreeRequired) {
  const std::string text = Replace(LoadText6(), "b: [1, 1]", "b: [0, 0]");
  const std::string msg = ErrorOf(text);
  EXPECT_NE(msg.find("graph.b: controller kind 'lqr_zbf_qp' needs a leader"), std::string::npos) << msg;
  const std::string ch4 = ReadFile(SourcePath("problems/data/thesis_ch4.yaml"));
  // Agent 3 hears nobody: no spanning tree from the leader.
  const std::string msg4 =
      ErrorOf(Replace(ch4, "edges: [[0, 1], [0, 2], [1, 3], [2, 3]]", "edges: [[0, 1], [0, 2], [3, 1]]"));
  EXPECT_NE(msg4.find("no spanning tree rooted at the leader"), std::string::npos) << msg4;
}

TEST(ProblemLoader, StronglyConnectedRequiredForChapter3) {
  const std::string ch3 = ReadFile(SourcePath("problems/data/thesis_ch3.yaml"));
  const std::string msg = ErrorOf(Replace(ch3, "generator: complete", "generator: path"));
  EXPECT_NE(msg.find("needs a strongly connected graph"), std::string::npos) << msg;
}

TEST(ProblemLoader, MissingPerAgentParameter) {
  const std::string ch3 = ReadFile(SourcePath("problems/data/thesis_ch3.yaml"));
  const std::string msg = ErrorOf(Replace(ch3, "inertia_M: 0.8, ", ""));
  EXPECT_NE(msg.find("agents[2].inertia_M: missing required model parameter"), std::string::npos) << msg;
}

TEST(ProblemLoader, SetSemantics) {
  // An optional field absent from the file may be set.
  const Problem p = LoadProblemString(Ch2(), {"controller.gain=thesis", "model.delay_rounding=floor"}, "t");
  EXPECT_EQ(p.controller["gain"].get<std::string>(), "thesis");
  EXPECT_EQ(p.agents[0].parameters["delay_rounding"].get<std::string>(), "floor");
  // Per-agent override of a shared model parameter.
  const Problem q = LoadProblemString(Ch2(), {"agents[1].B=[[0.0], [0.5]]"}, "t");
  EXPECT_DOUBLE_EQ(JsonToMatrix(q.agents[1].parameters["B"])(1, 0), 0.5);
  EXPECT_DOUBLE_EQ(JsonToMatrix(q.agents[0].parameters["B"])(1, 0), 0.12);
  // steps replaces horizon_s and vice versa.
  EXPECT_EQ(LoadProblemString(Ch2(), {"time.horizon_s=2.5"}, "t").time.steps, 25);
  const std::string ch6 = LoadText6();
  EXPECT_EQ(LoadProblemString(ch6, {"time.steps=7"}, "t").time.steps, 7);
  // A whole matrix entry by index.
  EXPECT_DOUBLE_EQ(JsonToMatrix(LoadProblemString(Ch2(), {"model.A[0][1]=0.7"}, "t").model["A"])(0, 1), 0.7);
  // Unknown paths, bad indices, malformed overrides and values that break the schema.
  EXPECT_NE(ErrorOf(Ch2(), {"design.epsilonn=0.5"}).find("--set design.epsilonn=0.5: unknown field 'design.epsilonn'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Ch2(), {"foo=1"}).find("unknown field 'foo'"), std::string::npos);
  EXPECT_NE(ErrorOf(Ch2(), {"agents[9].x0=[1, 2]"}).find("index 9 out of range (agents has 6 entries)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Ch2(), {"design.epsilon"}).find("expected path=value"), std::string::npos);
  EXPECT_NE(ErrorOf(Ch2(), {"agents[x].x0=1"}).find("malformed path"), std::string::npos);
  const std::string neg = ErrorOf(Ch2(), {"design.epsilon=-1"});
  EXPECT_NE(neg.find("(--set design.epsilon=-1): design.epsilon: must be ≥ 0, got -1"), std::string::npos) << neg;
  EXPECT_NE(ErrorOf(Ch2(), {"agents[2].x0=[1, 2, 3]"}).find("agents[2].x0: expected 2 numbers"), std::string::npos);
}

TEST(ProblemLoader, EveryMalformedVariantExitsTwoThroughTheTool) {
  const std::filesystem::path dir = std::filesystem::path(CONCORD_BINARY_DIR) / "problems_loader_test_tmp";
  std::filesystem::create_directories(dir);
  int checked = 0;
  for (const Malformed& m : kMalformed) {
    const std::filesystem::path file = dir / (std::string(m.name) + ".yaml");
    std::ofstream(file) << Variant(m);
    const auto r = RunConcord("inspect " + file.string());
    EXPECT_EQ(r.exit_code, 2) << m.name << ": " << r.err;
    EXPECT_NE(r.err.find(m.expect), std::string::npos) << m.name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << m.name;
    ++checked;
  }
  EXPECT_EQ(checked, 24);
  const auto unknown = RunConcord("inspect " + SourcePath("problems/data/thesis_ch2.yaml") + " --set design.nope=1");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("unknown field 'design.nope'"), std::string::npos) << unknown.err;
}

// Chapter code extends validation by registering a kind; the core is untouched.
const bool kTestKind = [] {
  ControllerKind k;
  k.name = "test_only_kind";
  k.chapter = 0;
  k.title = "registered by the test";
  k.graph_requirement = GraphRequirement::kNone;
  k.controller.Number("gain", "a gain").Positive().Required();
  k.controller.Int("order", "an order").Min(1).Default(3);
  k.design.Bool("fast", "a design flag").Default(false);
  RegisterControllerKind(std::move(k));
  RegisterDesigner("test_only_kind", [](const DesignRequest& r) {
    DesignOutcome out;
    out.exit_code = 0;
    out.report = {{"gain_times_two", 2.0 * r.problem->controller["gain"].get<double>()}};
    return out;
  });
  return true;
}();

TEST(ScenarioRegistry, RegisteredKindValidatesAndDispatches) {
  const std::string base = Replace(Replace(Ch2(), "kind: ismc_event_triggered", "kind: test_only_kind\n  gain: 1.5"),
                                   "design:\n", "unused_design:\n");
  // The Chapter 2 controller fields are unknown to this kind.
  EXPECT_NE(ErrorOf(base).find("controller.scales: unknown field"), std::string::npos) << ErrorOf(base);
  std::string text = base;
  for (const char* key : {"  scales:", "  epsilon: 0.8 ",
                          "  Omega:", "  phi:", "  disturbance_bound:", "  thesis_K:", "  thesis_gamma:"}) {
    const size_t at = text.find(key, text.find("kind: test_only_kind"));
    ASSERT_NE(at, std::string::npos) << key;
    text.erase(at, text.find('\n', at) - at + 1);
  }
  text = text.substr(0, text.find("unused_design:"));
  const Problem p = LoadProblemString(text, {}, "t");
  EXPECT_EQ(p.controller["order"].get<int>(), 3);
  EXPECT_FALSE(p.design["fast"].get<bool>());  // absent section: the kind's defaults
  const Designer* d = FindDesigner("test_only_kind");
  ASSERT_NE(d, nullptr);
  DesignRequest req;
  req.problem = &p;
  EXPECT_DOUBLE_EQ((*d)(req).report["gain_times_two"].get<double>(), 3.0);
  EXPECT_EQ(FindSimulator("test_only_kind"), nullptr);
  EXPECT_NE(ErrorOf(text, {"controller.gain=0"}).find("controller.gain: must be > 0, got 0"), std::string::npos);
  EXPECT_NE(ErrorOf(text, {"design.slow=1"}).find("unknown field 'design.slow' for controller kind 'test_only_kind'"),
            std::string::npos);
}

}  // namespace
}  // namespace concord::problems
