// The Chapter 6 scenario runner (problems/src/chapter6_scenario.cc): the
// Section 6.4 scenario (two robots, two static obstacles) and a circle swap
// of N = 100 robots. Safety over the whole run — min_barrier ≥ 0 and
// min_clearance ≥ 0, sampled at every control step and at the integrator's
// sub-steps in between — and arrival within the stated goal tolerance.
//
// The scenarios are written inline (the shipped problems/data/*ch6*.yaml
// files belong to the problems issue); their numbers are the thesis' where
// it gives them (x_i(0), α = 1, β = 0.5, D_s = 0.1, γ = 0.1, Q, R of
// (6.25)–(6.26)) and stated choices otherwise (obstacles, set-point,
// offsets, graph, T = 0.01 s).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "concord/problems/input_error.h"
#include "concord/problems/problem_loader.h"
#include "concord/problems/scenario_registry.h"
#include "support/checkers.h"

namespace concord::problems {
namespace {

const char* kDesign =
    "design:\n"
    "  Q: [[0.05, 0, 0, 0], [0, 0.05, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n"
    "  R: [[1, 0], [0, 1]]\n";

std::string ThesisScenario(const std::string& extra_controller = "") {
  std::ostringstream y;
  y << "name: test_thesis_ch6\nchapter: 6\n"
    << "time: {step_s: 0.01, horizon_s: 40}\n"
    << "model: {kind: double_integrator, max_acceleration: 1.0, max_speed: 0.5}\n"
    << "agents:\n  - x0: [0.52, 0.95, 0, 0]\n  - x0: [-0.40, 1.64, 0, 0]\n"
    << "graph: {directed: false, edges: [[0, 1]], b: [1, 1]}\n"
    << "leader: {kind: setpoint, value: [0, 0, 0, 0]}\n"
    << "controller:\n  kind: lqr_zbf_qp\n  safety_distance: 0.1\n  gamma: 0.1\n"
    << "  offsets: [[0.15, 0], [-0.15, 0]]\n"
    // CHOICE: each obstacle sits next to a robot's straight path to its goal.
    << "  obstacles: [{position: [0.36, 0.50], radius: 0.1}, {position: [-0.30, 0.80], radius: 0.1}]\n"
    << "  goal_tolerance: 0.05\n"
    << extra_controller << kDesign;
  return y.str();
}

nlohmann::json Simulate(const Problem& p, const std::string& tag) {
  const Simulator* sim = FindSimulator("lqr_zbf_qp");
  EXPECT_NE(sim, nullptr);
  SimulateRequest r;
  r.problem = &p;
  r.out_dir = std::filesystem::temp_directory_path() / ("concord_ch6_test_" + tag);
  std::filesystem::create_directories(r.out_dir);
  const SimulateOutcome out = (*sim)(r);
  std::printf("%s\n", out.text.c_str());
  EXPECT_EQ(out.exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(r.out_dir / "summary.json"));
  EXPECT_TRUE(std::filesystem::exists(r.out_dir / "states.csv"));
  return out.summary;
}

TEST(Chapter6Scenario, ThesisScenarioIsSafeAndArrives) {
  for (const char* qp : {"distributed", "centralized"}) {
    const Problem p = LoadProblemString(ThesisScenario(), {std::string("controller.qp=") + qp});
    const nlohmann::json s = Simulate(p, std::string("thesis_") + qp);
    EXPECT_GE(s["min_barrier"].get<double>(), 0.0) << qp;
    EXPECT_GE(s["min_clearance"].get<double>(), 0.0) << qp;
    EXPECT_EQ(s["arrived"].get<int>(), 2) << qp;
    EXPECT_LE(s["final_tracking_error"].get<double>(), 0.05) << qp;
    EXPECT_LE(s["max_speed_observed"].get<double>(), 0.5 * (1 + 1e-9)) << qp;
    // The obstacles matter: some barrier became active (h well below its start).
    EXPECT_LT(s["min_barrier_obstacles"].get<double>(), 0.5) << qp;
    // The gain is the one of (6.27) (docs/thesis_notes.md: 0.2236068, 1.2030019).
    EXPECT_NEAR(s["K"][0][0].get<double>(), 0.2236068, 1e-6);
    EXPECT_NEAR(s["K"][0][2].get<double>(), 1.2030019, 1e-6);
  }
}

// The shipped scenario problems/data/thesis_ch6.yaml (its obstacles, set-point
// and offsets are the problems issue's choices), both QP forms.
TEST(Chapter6Scenario, ShippedThesisScenario) {
  for (const char* qp : {"distributed", "centralized"}) {
    const Problem p = LoadProblemFile(concord::testing::SourcePath("problems/data/thesis_ch6.yaml"),
                                      {std::string("controller.qp=") + qp});
    const nlohmann::json s = Simulate(p, std::string("shipped_") + qp);
    EXPECT_GE(s["min_barrier"].get<double>(), 0.0) << qp;
    EXPECT_GE(s["min_clearance"].get<double>(), 0.0) << qp;
    EXPECT_EQ(s["arrived"].get<int>(), 2) << qp;
    EXPECT_EQ(s["qp_infeasible_steps"].get<int>(), 0) << qp;
  }
}

// Refused when the problem is loaded (ScenarioKind::check), so inspect and
// design refuse it as simulate does.
TEST(Chapter6Scenario, UnsafeStartIsBadInput) {
  std::string y = ThesisScenario();
  const std::string from = "  - x0: [-0.40, 1.64, 0, 0]";
  y.replace(y.find(from), from.size(), "  - x0: [0.55, 0.95, 0, 0]");
  try {
    LoadProblemString(y);
    ADD_FAILURE() << "an unsafe start loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "agents[*].x0");
    EXPECT_NE(std::string(e.what()).find("inside the unsafe set"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(LoadProblemString(y, {"controller.allow_unsafe_start=true"}));
}

TEST(Chapter6Scenario, ShortSensingRadiusIsBadInputUnlessAllowed) {
  try {
    LoadProblemString(ThesisScenario("  sensing_radius: 1.0\n"));
    ADD_FAILURE() << "a short sensing radius loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "controller.sensing_radius") << e.what();
  }
  EXPECT_NO_THROW(LoadProblemString(ThesisScenario("  sensing_radius: 1.0\n  allow_short_radius: true\n")));
}

// The circle swap of 100 robots, problems/data/ch6_swap_n100.yaml
// (generated by problems/data/generate_ch6_scenarios.py; γ = 1, corrected
// (6.23) radius 1.77 m), over 60 s: with the centralized QP (6.19)–(6.21)
// every robot arrives within the scenario's 0.1 m and the run is safe at
// every control step and sub-step. Safety is what the barrier guarantees
// whenever the QP is solved; the steps where the sparse solver stopped at its
// iteration limit apply the per-agent inputs and are counted, never hidden.
TEST(Chapter6Scenario, CircleSwapOfHundredRobotsIsSafeWithTheCentralizedQp) {
  const Problem p = LoadProblemFile(concord::testing::SourcePath("problems/data/ch6_swap_n100.yaml"),
                                    {"controller.qp=centralized", "time.horizon_s=60"});
  const nlohmann::json s = Simulate(p, "swap100_centralized");
  EXPECT_GE(s["min_barrier"].get<double>(), 0.0);
  EXPECT_GE(s["min_clearance"].get<double>(), 0.0);
  EXPECT_EQ(s["arrived"].get<int>(), 100);
  EXPECT_EQ(s["qp_infeasible_steps"].get<int>(), 0);
  EXPECT_EQ(s["fallback_steps"].get<int>(), s["centralized_failures"].get<int>());
  EXPECT_TRUE(s["completed"].get<bool>());
}

// The same swap with the distributed controller (per-agent QPs (6.24), the
// capacity share rule, and the neighbourhood repair of zbf_qp_controller.h for
// agents whose own QP has no feasible point), over the shipped 160 s: safe at
// every control step and sub-step, no agent left on the minimal-slack
// fallback, every robot within 0.1 m of its goal (measured: all 100 from
// 140 s on; 95 at 120 s, the old horizon). Without the repair
// (controller.repair = none) the split leaves squeezed agents on the
// fallback and the run is not safe: min_clearance < 0 is asserted too, so the
// test shows what the repair changes (measured: −0.08 m, 2595 steps with an
// infeasible QP, before the repair existed).
TEST(Chapter6Scenario, CircleSwapOfHundredRobotsIsSafeWithTheDistributedQp) {
  const Problem p =
      LoadProblemFile(concord::testing::SourcePath("problems/data/ch6_swap_n100.yaml"), {"controller.qp=distributed"});
  const nlohmann::json s = Simulate(p, "swap100_distributed");
  EXPECT_GE(s["min_barrier"].get<double>(), 0.0);
  EXPECT_GE(s["min_clearance"].get<double>(), 0.0);
  EXPECT_GT(s["qp_infeasible_steps"].get<int>(), 0);   // squeezes happen ...
  EXPECT_GT(s["repaired_agent_steps"].get<int>(), 0);  // ... and are repaired
  EXPECT_EQ(s["fallback_steps"].get<int>(), 0);
  EXPECT_EQ(s["arrived"].get<int>(), 100);
  EXPECT_TRUE(s["completed"].get<bool>());

  const Problem plain = LoadProblemFile(concord::testing::SourcePath("problems/data/ch6_swap_n100.yaml"),
                                        {"controller.qp=distributed", "controller.repair=none", "time.horizon_s=60"});
  const nlohmann::json t = Simulate(plain, "swap100_distributed_no_repair");
  EXPECT_GT(t["fallback_steps"].get<int>(), 0);
  EXPECT_EQ(t["repaired_agent_steps"].get<int>(), 0);
  EXPECT_LT(t["min_clearance"].get<double>(), 0.0);
}

// `concord simulate` on the shipped thesis scenario through the CLI: exit 0,
// --json prints the summary with the keys issue 6 lists, and the files are
// written.
TEST(Chapter6Scenario, CliSimulateThesisScenario) {
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "concord_ch6_cli";
  std::filesystem::remove_all(out);
  const auto r =
      concord::testing::RunConcord("simulate '" + concord::testing::SourcePath("problems/data/thesis_ch6.yaml") +
                                   "' --out '" + out.string() + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(r.out);
  for (const char* key : {"min_barrier", "min_clearance", "qp_infeasible_steps", "fallback_steps",
                          "final_tracking_error", "arrived", "qp_time_us_mean", "qp_time_us_p99"})
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_GE(s["min_clearance"].get<double>(), 0.0);
  for (const char* f : {"summary.json", "states.csv", "barrier.csv", "fig6_4_x.svg", "fig6_5_y.svg", "fig6_6_plane.svg",
                        "fig6_7_barrier.svg"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  // Bad input through the CLI: an unknown share rule is exit 2 naming the field.
  const auto bad =
      concord::testing::RunConcord("simulate '" + concord::testing::SourcePath("problems/data/thesis_ch6.yaml") +
                                   "' --out '" + out.string() + "' --set controller.share_rule=fair");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("share_rule"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace concord::problems
