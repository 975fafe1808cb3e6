// The 50-case version of the Chapter 6 Monte-Carlo safety campaign
// (problems/data/sweeps/ch6_safety_campaign_small.yaml: N log-uniform on
// [10, 50], random starts, goals, obstacles and speed limits, both QP
// modes), run in process. The reference is the safety property the ZBF-QP
// (6.24) is built to keep — the barriers (6.15) of every pair and every
// obstacle stay non-negative, so every robot stays at least D_s from every
// other and from every obstacle — checked on every case; and the table is
// the committed one (problems/data/sweeps/results/ch6_safety_campaign_small,
// recorded with `concord sweep` on this code), byte for byte.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "concord/problems/sweep_manifest.h"
#include "concord/problems/sweep_runner.h"
#include "concord/problems/sweep_table.h"
#include "support/checkers.h"

namespace concord::problems {
namespace {

namespace fs = std::filesystem;

TEST(SafetyCampaign, FiftyRandomScenesStaySafeInBothQpModes) {
  const SweepManifest m =
      LoadSweepManifest(concord::testing::SourcePath("problems/data/sweeps/ch6_safety_campaign_small.yaml"));
  ASSERT_EQ(CaseCount(m), 50);
  const fs::path out = fs::temp_directory_path() / ("concord_campaign_test_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const SweepRunStats stats = RunSweep(m, out);
  EXPECT_EQ(stats.ran, 50);
  const SweepTableSummary table = WriteSweepTable(m, out);
  ASSERT_TRUE(table.written);
  EXPECT_EQ(table.exit_code(), 0);

  const nlohmann::json t = nlohmann::json::parse(concord::testing::ReadText(out / "results.json"));
  ASSERT_EQ(t["rows"].size(), 50u);
  int distributed = 0, centralized = 0, with_obstacles = 0;
  long robots = 0, arrived = 0;
  for (const auto& row : t["rows"]) {
    const std::string id = "case " + row["case"].dump() + " (seed " + row["seed"].dump() + ")";
    EXPECT_EQ(row["status"], "completed") << id;
    EXPECT_GE(row["min_barrier"].get<double>(), 0.0) << id;
    EXPECT_GE(row["min_clearance"].get<double>(), 0.0) << id;
    if (!row["min_barrier_obstacles"].is_null()) {
      ++with_obstacles;
      EXPECT_GE(row["min_barrier_obstacles"].get<double>(), 0.0) << id;
    }
    const int n = row["num_agents"].get<int>();
    EXPECT_GE(n, 10);
    EXPECT_LE(n, 50);
    // The speed limits β_i ≤ 0.8 m/s of the scene hold too (a small excess
    // is the sampled double integrator between steps).
    EXPECT_LE(row["max_speed_observed"].get<double>(), 0.8 * (1 + 1e-6)) << id;
    (row["qp"] == "distributed" ? distributed : centralized) += 1;
    EXPECT_EQ(row["qp"], row["seed"].get<int>() % 2 == 1 ? "distributed" : "centralized") << id;
    robots += n;
    arrived += row["arrived"].get<long>();
  }
  EXPECT_EQ(distributed, 25);
  EXPECT_EQ(centralized, 25);
  EXPECT_GE(with_obstacles, 10);
  EXPECT_GT(arrived, robots / 2);  // most robots reach their goals in 15 s

  const fs::path committed = concord::testing::SourcePath("problems/data/sweeps/results/ch6_safety_campaign_small");
  EXPECT_EQ(concord::testing::ReadText(out / "results.csv"), concord::testing::ReadText(committed / "results.csv"));
  fs::remove_all(out);
}

// The committed 1000-scene table (problems/data/sweeps/results/
// ch6_safety_campaign) against its manifest and the code: one row per case
// with the manifest's seed and QP mode, every scene safe, and the smallest
// scenes of each mode re-run here giving the very numbers in the table.
TEST(SafetyCampaign, TheCommittedThousandSceneTableIsWhatTheCodeMakes) {
  const SweepManifest m =
      LoadSweepManifest(concord::testing::SourcePath("problems/data/sweeps/ch6_safety_campaign.yaml"));
  ASSERT_EQ(CaseCount(m), 1000);
  const nlohmann::json t = nlohmann::json::parse(concord::testing::ReadText(
      concord::testing::SourcePath("problems/data/sweeps/results/ch6_safety_campaign/results.json")));
  ASSERT_EQ(t["rows"].size(), 1000u);
  std::map<std::string, int> rerun;
  for (size_t i = 0; i < 1000; ++i) {
    const auto& row = t["rows"][i];
    const SweepCase c = CaseById(m, static_cast<long>(i + 1));
    ASSERT_EQ(row["case"], c.id);
    ASSERT_EQ(row["seed"], *c.seed);
    EXPECT_EQ(row["qp"], *c.seed % 2 == 1 ? "distributed" : "centralized");
    EXPECT_EQ(row["status"], "completed");
    EXPECT_GE(row["min_barrier"].get<double>(), 0.0) << "case " << c.id;
    EXPECT_GE(row["min_clearance"].get<double>(), 0.0) << "case " << c.id;
    EXPECT_GE(row["num_agents"].get<int>(), 10);
    EXPECT_LE(row["num_agents"].get<int>(), 500);
    const std::string mode = row["qp"].get<std::string>();
    if (row["num_agents"].get<int>() > 20 || rerun[mode] >= 3) continue;
    ++rerun[mode];
    const nlohmann::ordered_json record = RunSweepCase(m, c, "test");
    const nlohmann::json& s = record["summary"];
    for (const char* key : {"num_agents", "min_barrier", "min_clearance", "fallback_steps", "repaired_agent_steps",
                            "arrived", "final_tracking_error", "max_speed_observed"})
      EXPECT_EQ(s[key], row[key]) << "case " << c.id << ": " << key;
  }
  EXPECT_EQ(rerun["distributed"], 3);
  EXPECT_EQ(rerun["centralized"], 3);
}

}  // namespace
}  // namespace concord::problems
