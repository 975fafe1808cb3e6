// The runner's part of the scenario skeleton (scenario_runner.h), in
// process: many cases one after another with nothing leaking between them,
// recording to memory (no files), and the report section reusing the
// simulation's run.

#include "concord/problems/scenario_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "concord/problems/input_error.h"
#include "concord/problems/problem_loader.h"
#include "concord/problems/progress_reporter.h"
#include "concord/problems/recorder.h"
#include "concord/problems/scenario.h"
#include "concord/problems/scenario_registry.h"
#include "support/checkers.h"

namespace {

using namespace concord::problems;

Problem Load(const std::string& name, std::vector<std::string> sets) {
  return LoadProblemFile(concord::testing::SourcePath("problems/data/" + name + ".yaml"), sets);
}

nlohmann::json WithoutTimings(nlohmann::json s) {
  s.erase("wall_time_s");
  s.erase("qp_time_us_mean");
  s.erase("qp_time_us_p99");
  if (s.contains("design")) s.erase("design");
  return s;
}

nlohmann::json RunInMemory(const Problem& p, MemoryRecorder* recorder) {
  const ScenarioKind* kind = FindScenario(p.controller_kind);
  EXPECT_NE(kind, nullptr) << p.controller_kind;
  ScenarioRequest r;
  r.problem = &p;
  r.recorder = recorder;
  return RunScenario(*kind, r).summary;
}

// Cases of three chapters (sampled, continuous with failure location,
// continuous with events), A B C A B C: the second round equals the first.
TEST(ScenarioRunner, ManyCasesInOneProcessShareNothing) {
  const std::vector<Problem> cases = {
      Load("thesis_ch6", {"time.horizon_s=2"}),
      Load("thesis_ch4_compliant", {"time.horizon_s=2"}),
      Load("ch3_third_order", {"time.horizon_s=2"}),
  };
  std::vector<nlohmann::json> first;
  for (const Problem& p : cases) {
    MemoryRecorder m;
    first.push_back(WithoutTimings(RunInMemory(p, &m)));
    EXPECT_TRUE(first.back().at("completed").get<bool>()) << p.name;
  }
  for (size_t i = 0; i < cases.size(); ++i) {
    MemoryRecorder m;
    EXPECT_EQ(WithoutTimings(RunInMemory(cases[i], &m)), first[i]) << cases[i].name;
  }
}

TEST(ScenarioRunner, MemoryRecorderKeepsTheSeriesAndWritesNoFile) {
  const Problem p = Load("thesis_ch6", {"time.horizon_s=1"});
  MemoryRecorder m(/*figures=*/true);
  const nlohmann::json s = RunInMemory(p, &m);
  ASSERT_TRUE(m.tables().count("states"));
  const TimeSeriesTable& states = m.tables().at("states");
  EXPECT_EQ(states.columns.front(), "t_s");
  // One row per control instant (csv_every = 1) and the last one: 100 + 1.
  EXPECT_EQ(states.rows.size(), static_cast<size_t>(p.time.steps + 1));
  EXPECT_EQ(states.rows.back().front(), p.time.horizon_s);
  EXPECT_TRUE(m.figure_series().count("fig6_6_plane"));
  EXPECT_EQ(m.summary(), s);
  EXPECT_EQ(s.at("files").size(), m.files().size());
  EXPECT_FALSE(std::filesystem::exists("summary.json"));
}

TEST(ScenarioRunner, SharedHeaderOfAFailedRun) {
  // The printed faults of Section 4.4: an output reaches its bound, located in time.
  const Problem p = Load("thesis_ch4", {});
  MemoryRecorder m;
  const nlohmann::json s = RunInMemory(p, &m);
  for (const std::string& key : SummaryHeaderKeys()) EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_FALSE(s["completed"].get<bool>());
  EXPECT_FALSE(s["finite"].get<bool>());
  ASSERT_TRUE(s["failure"].is_object());
  EXPECT_EQ(s["status"], s["failure"]["status"]);
  EXPECT_GT(s["failure"]["time_s"].get<double>(), 5.0);  // the faults start at 5 s
  EXPECT_EQ(s["t_reached_s"], s["failure"]["time_s"]);
  EXPECT_FALSE(s["failure"]["reason"].get<std::string>().empty());
  EXPECT_LT(s["t_reached_s"].get<double>(), s["horizon_s"].get<double>());
}

// The report section takes the simulation section's summary: it does not run
// the scenario again (no run folder of its own for the nominal case), and
// its metrics are the simulation's numbers.
TEST(ScenarioRunner, ReportSectionReusesTheSimulation) {
  const Problem p = Load("thesis_ch6", {"time.horizon_s=1"});
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "concord_report_reuse";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  MemoryRecorder m;
  const nlohmann::json simulated = RunInMemory(p, &m);
  const std::vector<ReportSectionProvider> sections = FindReportSections(p.controller_kind);
  ASSERT_EQ(sections.size(), 1u);
  ReportContext ctx;
  ctx.problem = &p;
  ctx.scenario_dir = dir;
  ctx.simulation_summary = &simulated;
  ProgressReporter quiet(false);
  ctx.progress = &quiet;
  const ReportSection sec = sections.front().run(ctx);
  EXPECT_EQ(sec.exit_code, 0);
  EXPECT_EQ(sec.metrics.at("min_barrier"), simulated.at("min_barrier"));
  EXPECT_FALSE(std::filesystem::exists(dir / "nominal")) << "the nominal case ran a second time";
  EXPECT_NE(std::find(sec.links.begin(), sec.links.end(), "simulation/index.html"), sec.links.end());
}

// Gains from memory go through the same reader as a file: accepted when
// certified, refused (InputError) when tampered.
TEST(ScenarioRunner, GainsFromTextAreReadLikeAFile) {
  const Problem p = Load("thesis_ch6", {"time.horizon_s=1"});
  std::ifstream in(concord::testing::SourcePath("tests/gains/data/thesis_ch6_gains.json"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ScenarioRequest r;
  r.problem = &p;
  r.gains_text = text;
  MemoryRecorder m;
  r.recorder = &m;
  const ScenarioOutcome ok = RunScenario(*FindScenario(p.controller_kind), r);
  EXPECT_EQ(ok.exit_code, 0);
  EXPECT_EQ(ok.summary.at("gains_source"), "text");
  nlohmann::json j = nlohmann::json::parse(text);
  j["gains"]["c"] = 0.25;  // below c_min = 0.5
  r.gains_text = j.dump();
  MemoryRecorder m2;
  r.recorder = &m2;
  EXPECT_THROW(RunScenario(*FindScenario(p.controller_kind), r), InputError);
}

}  // namespace
