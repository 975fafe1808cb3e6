// `concord simulate` on the Chapter 3 scenarios (issue 7 item 4) through the
// built tool, with horizons shortened by --set so that the suite stays short
// (the full-horizon figures are in the resolution of issue 7):
//  * problems/data/thesis_ch3.yaml (four manipulators (3.49), Section 3.5);
//  * problems/data/ch3_third_order.yaml (n = 3: the general-order code runs).
// summary.json is checked for the keys the issue lists and against what the
// run wrote next to it: events.csv (one line per trigger instant) gives the
// event counts and the minimum inter-event time independently of the
// summary, and periodic_updates is N·(⌊T/Ts⌋ + 1) by definition.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/checkers.h"

namespace concord {
namespace {

using testing::RunConcord;
using testing::SourcePath;

std::filesystem::path OutDir(const std::string& name) {
  return testing::ScratchFolder("chapter3", name);  // this process's own: tests run in parallel
}

// agent (1-based) -> trigger instants, from events.csv ("t_s,agent").
std::map<int, std::vector<double>> ReadEvents(const std::filesystem::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::map<int, std::vector<double>> events;
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t_s,agent");
  while (std::getline(in, line)) {
    std::istringstream row(line);
    double agent = 0;
    char comma = 0;
    double t = 0;
    row >> t >> comma >> agent;
    EXPECT_TRUE(row && comma == ',') << line;
    events[static_cast<int>(agent)].push_back(t);
  }
  return events;
}

struct Expectation {
  int agents;
  double horizon_s;
  double max_final_disagreement;
};

nlohmann::json SimulateAndCheck(const std::string& file, const std::string& tag, const Expectation& e) {
  const std::filesystem::path dir = OutDir(tag);
  std::ostringstream horizon;
  horizon << e.horizon_s;
  const auto r = RunConcord("simulate " + SourcePath("problems/data/" + file) + " --out " + dir.string() +
                            " --json --set time.horizon_s=" + horizon.str());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  const nlohmann::json j = nlohmann::json::parse(r.out);  // stdout is exactly one JSON object
  std::ifstream written(dir / "summary.json");
  EXPECT_TRUE(written.good());
  if (written.good()) {
    EXPECT_EQ(j, nlohmann::json::parse(written));
  }
  std::printf("%s: final_output_disagreement %.3g (from %.3g), events %s = %d vs %d periodic, min inter-event %.3g s\n",
              tag.c_str(), j["final_output_disagreement"].get<double>(), j["initial_output_disagreement"].get<double>(),
              j["events_per_agent"].dump().c_str(), j["total_events"].get<int>(), j["periodic_updates"].get<int>(),
              j["min_inter_event_time_s"].get<double>());

  for (const char* k : {"final_output_disagreement", "events_per_agent", "periodic_updates", "min_inter_event_time_s",
                        "finite", "all_signals_finite", "status"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["status"], "completed");
  EXPECT_TRUE(j["finite"].get<bool>());
  EXPECT_DOUBLE_EQ(j["t_reached_s"].get<double>(), e.horizon_s);

  // Leaderless consensus: the outputs that started e.g. 0.9 apart agree.
  EXPECT_LT(j["final_output_disagreement"].get<double>(), e.max_final_disagreement);
  EXPECT_LT(j["final_output_disagreement"].get<double>(), 0.01 * j["initial_output_disagreement"].get<double>());

  // Periodic sampling at Ts: N·(⌊T/Ts⌋ + 1) updates (t = 0, Ts, …, T).
  const double ts = j["periodic_period_s"].get<double>();
  const long periodic = e.agents * (static_cast<long>(std::floor(e.horizon_s / ts + 1e-9)) + 1);
  EXPECT_EQ(j["periodic_updates"].get<long>(), periodic);

  // Events against the log.
  const std::map<int, std::vector<double>> events = ReadEvents(dir / "events.csv");
  EXPECT_EQ(j["events_per_agent"].size(), static_cast<std::size_t>(e.agents));
  if (j["events_per_agent"].size() != static_cast<std::size_t>(e.agents)) return j;
  double min_gap = std::numeric_limits<double>::infinity();
  long total = 0;
  for (int i = 0; i < e.agents; ++i) {
    const auto it = events.find(i + 1);
    const std::size_t logged = it == events.end() ? 0 : it->second.size();
    EXPECT_EQ(j["events_per_agent"][i].get<std::size_t>(), logged) << "agent " << i + 1;
    total += static_cast<long>(logged);
    if (it == events.end()) continue;
    const std::vector<double>& t = it->second;
    EXPECT_TRUE(std::is_sorted(t.begin(), t.end()));
    for (std::size_t k = 1; k < t.size(); ++k) min_gap = std::min(min_gap, t[k] - t[k - 1]);
    EXPECT_GE(t.front(), 0.0);
    EXPECT_LE(t.back(), e.horizon_s);
  }
  EXPECT_EQ(j["total_events"].get<long>(), total);
  // Far fewer updates than periodic sampling, and no Zeno behaviour.
  EXPECT_LT(total, periodic / 10);
  EXPECT_GT(j["min_inter_event_time_s"].get<double>(), 0.0);
  EXPECT_NEAR(j["min_inter_event_time_s"].get<double>(), min_gap, 1e-12 * e.horizon_s);

  for (const char* f : {"states.csv", "inputs.csv", "estimates.csv", "events.csv", "fig3_4_states.svg",
                        "fig3_5_theta_psi.svg", "fig3_6_D_p.svg", "fig3_7_inputs.svg", "fig3_8_events.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
    if (std::filesystem::exists(dir / f)) {
      EXPECT_GT(std::filesystem::file_size(dir / f), 100u) << f;
    }
  }
  return j;
}

TEST(Chapter3Cli, ThesisScenarioReachesConsensusWithFewEvents) {
  // 10 s of the 40 s of the file (the disagreement is then about 2e-3).
  const nlohmann::json j = SimulateAndCheck("thesis_ch3.yaml", "thesis_ch3", {4, 10.0, 0.01});
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["order_n"].get<int>(), 2);
  // Section 3.5's hysteresis parameters break c_i > H_i (after (3.2)) for
  // every agent: c = (0.5, 0.6, 0.4, 0.7), H = (1, 1, 0.9, 0.8).
  EXPECT_FALSE(j["hysteresis_assumption_holds"].get<bool>());
  EXPECT_EQ(j["hysteresis_c_greater_than_H"], nlohmann::json::array({false, false, false, false}));
}

TEST(Chapter3Cli, ThirdOrderExampleRuns) {
  // n = 3: (3.24) and (3.37) with the tuning functions of order 3.
  const nlohmann::json j = SimulateAndCheck("ch3_third_order.yaml", "third_order", {3, 10.0, 0.02});
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["order_n"].get<int>(), 3);
  EXPECT_TRUE(j["hysteresis_assumption_holds"].get<bool>());
}

TEST(Chapter3Cli, BadInputExitsWithTwo) {
  const std::filesystem::path dir = OutDir("bad");
  const auto r = RunConcord("simulate " + SourcePath("problems/data/thesis_ch3.yaml") + " --out " + dir.string() +
                            " --set controller.epsilon=1.5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("controller.epsilon"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace concord
