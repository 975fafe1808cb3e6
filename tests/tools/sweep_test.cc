// `concord sweep` through the tool (docs/sweep_format.md): the table is the
// same bytes serially, in two shards merged, and in two shards sharing one
// folder; a sweep killed with SIGKILL resumes without running a finished
// case again and ends with the same table; a case that fails is a row with
// its status (exit 1); a bad manifest is exit 2 naming the field.

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "support/checkers.h"

namespace {

namespace fs = std::filesystem;
using concord::testing::IsBadInputAnswer;
using concord::testing::RunConcord;

fs::path Scratch(const std::string& name) { return concord::testing::ScratchFolder("sweep", name); }

fs::path WriteManifest(const fs::path& dir, const std::string& text) {
  const fs::path file = dir / "manifest.yaml";
  std::ofstream(file) << text;
  return file;
}

// Six short swaps: three seeds × two γ.
const char* kSwapManifest = R"(name: swap_grid
generator: {kind: ch6_swap, agents: 6, horizon_s: 4}
seeds: [3, 1, 2]
grid:
  controller.gamma: [0.5, 2.0]
metrics: [min_barrier, min_clearance, arrived, num_agents, failure.status]
worst: {metric: min_clearance, count: 2}
)";

std::map<std::string, std::string> Table(const fs::path& out) {
  return {{"results.csv", concord::testing::ReadText(out / "results.csv")},
          {"results.json", concord::testing::ReadText(out / "results.json")},
          {"index.html", concord::testing::ReadText(out / "index.html")}};
}

TEST(Sweep, SerialAndShardedRunsWriteTheSameTable) {
  const fs::path dir = Scratch("shards");
  const fs::path manifest = WriteManifest(dir, kSwapManifest);
  const auto serial = RunConcord("sweep " + manifest.string() + " --out " + (dir / "serial").string() + " --json");
  ASSERT_EQ(serial.exit_code, 0) << serial.err << serial.out;
  const nlohmann::json j = nlohmann::json::parse(serial.out);
  EXPECT_EQ(j["ran"], 6);
  EXPECT_EQ(j["table"]["definite"], 6);

  // The table: one row per case by id, seeds in the manifest's order, γ fastest.
  const std::string csv = concord::testing::ReadText(dir / "serial" / "results.csv");
  std::istringstream lines(csv);
  std::string header, row;
  std::getline(lines, header);
  EXPECT_EQ(header,
            "case,source,seed,controller.gamma,status,definite,failure,min_barrier,min_clearance,arrived,num_agents,"
            "failure.status");
  std::vector<std::string> seeds_and_gammas;
  while (std::getline(lines, row)) {
    std::vector<std::string> f;
    std::stringstream rs(row);
    for (std::string x; std::getline(rs, x, ',');) f.push_back(x);
    ASSERT_GE(f.size(), 11u) << row;
    seeds_and_gammas.push_back(f[0] + ":" + f[2] + ":" + f[3]);
    EXPECT_EQ(f[4], "completed");
    EXPECT_GE(std::stod(f[7]), 0.0) << "min barrier of case " << f[0];
    EXPECT_EQ(f[10], "6");
  }
  EXPECT_EQ(seeds_and_gammas, (std::vector<std::string>{"1:3:0.5", "2:3:2", "3:1:0.5", "4:1:2", "5:2:0.5", "6:2:2"}));
  EXPECT_EQ(concord::testing::ReadText(dir / "serial" / "results.csv").find("wall"),
            std::string::npos);  // no timings in the table
  EXPECT_NE(concord::testing::ReadText(dir / "serial" / "timings.csv").find("case,worker,wall_time_s"),
            std::string::npos);

  // Two shards in their own folders, merged.
  int ran = 0;
  for (const char* shard : {"1/2", "2/2"}) {
    const std::string out = (dir / (std::string("shard") + shard[0])).string();
    const auto r = RunConcord("sweep " + manifest.string() + " --out " + out + " --shard " + shard + " --json");
    ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
    const int n = nlohmann::json::parse(r.out)["ran"].get<int>();
    EXPECT_GE(n, 1);  // each shard has cases (the split is fixed: 3 and 3 here is not required)
    ran += n;
    EXPECT_EQ(fs::exists(fs::path(out) / "results.csv"), n == 6);  // part of a sweep has no table
  }
  EXPECT_EQ(ran, 6);
  const auto merged = RunConcord("sweep " + manifest.string() + " --out " + (dir / "merged").string() + " --merge " +
                                 (dir / "shard1").string() + " " + (dir / "shard2").string() + " --json");
  ASSERT_EQ(merged.exit_code, 0) << merged.err << merged.out;
  EXPECT_EQ(nlohmann::json::parse(merged.out)["merged"], 6);
  EXPECT_EQ(Table(dir / "merged"), Table(dir / "serial"));

  // Two shards in one folder (a shared file system): the second writes the table.
  for (const char* shard : {"2/2", "1/2"})
    ASSERT_EQ(RunConcord("sweep " + manifest.string() + " --out " + (dir / "shared").string() + " --shard " + shard)
                  .exit_code,
              0);
  EXPECT_EQ(Table(dir / "shared"), Table(dir / "serial"));

  // A second run of a finished sweep runs nothing.
  const auto again = RunConcord("sweep " + manifest.string() + " --out " + (dir / "serial").string() + " --json");
  ASSERT_EQ(again.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(again.out)["ran"], 0);
  EXPECT_EQ(nlohmann::json::parse(again.out)["already_done"], 6);
}

TEST(Sweep, AKilledSweepResumesWithoutRepeatingOrLosingACase) {
  const fs::path dir = Scratch("resume");
  const fs::path manifest = WriteManifest(dir, R"(name: resume
generator: {kind: ch6_random, min_agents: 10, max_agents: 40, horizon_s: 6, qp: alternate}
seeds: {first: 1, count: 16}
metrics: [min_barrier, min_clearance, num_agents, qp]
)");
  const fs::path out = dir / "out";
  const std::string pid_file = (dir / "pid").string();
  ASSERT_EQ(std::system(("('" + std::string(CONCORD_TOOL) + "' sweep " + manifest.string() + " --out " + out.string() +
                         " >/dev/null 2>&1 & echo $! > " + pid_file + ")")
                            .c_str()),
            0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const pid_t pid = std::stoi(concord::testing::ReadText(pid_file));
  // Kill it once a few cases are written (and before it ends).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  auto count = [&] {
    long n = 0;
    if (fs::exists(out / "cases"))
      for (const auto& e : fs::directory_iterator(out / "cases")) n += e.path().extension() == ".json" ? 1 : 0;
    return n;
  };
  while (count() < 4 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const long before = count();
  ASSERT_GE(before, 4);
  ASSERT_LT(before, 16) << "the sweep ended before it was killed; the test needs more cases";
  std::map<fs::path, std::string> written;
  for (const auto& e : fs::directory_iterator(out / "cases"))
    if (e.path().extension() == ".json") written[e.path()] = concord::testing::ReadText(e.path());

  const auto resumed = RunConcord("sweep " + manifest.string() + " --out " + out.string() + " --json");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err << resumed.out;
  const nlohmann::json j = nlohmann::json::parse(resumed.out);
  EXPECT_EQ(j["already_done"], before);
  EXPECT_EQ(j["ran"], 16 - before);
  EXPECT_EQ(count(), 16);
  for (const auto& [path, text] : written)
    EXPECT_EQ(concord::testing::ReadText(path), text) << path << " was run again";  // its timing would differ
  // The same table as a sweep that was never stopped.
  const auto fresh = RunConcord("sweep " + manifest.string() + " --out " + (dir / "fresh").string());
  ASSERT_EQ(fresh.exit_code, 0) << fresh.err;
  EXPECT_EQ(Table(out), Table(dir / "fresh"));
  // Nothing listed twice.
  const nlohmann::json table = nlohmann::json::parse(concord::testing::ReadText(out / "results.json"));
  ASSERT_EQ(table["rows"].size(), 16u);
  for (size_t i = 0; i < 16; ++i) EXPECT_EQ(table["rows"][i]["case"], i + 1);
}

TEST(Sweep, AFailedCaseIsARowWithItsStatus) {
  // Robots 0.4 m apart in 0.2 m² each: a small N finds room, a large N not,
  // so some seeds' scenes cannot be made (the first seed's can: it is the
  // one the manifest is checked with).
  const fs::path dir = Scratch("failed");
  const fs::path manifest = WriteManifest(dir, R"(name: crowded
generator: {kind: ch6_random, min_agents: 2, max_agents: 60, area_per_agent_m2: 0.2, max_obstacles: 0, horizon_s: 1}
seeds: [5, 1, 2, 3, 4, 6, 7, 8]
metrics: [num_agents, min_barrier]
)");
  const auto r = RunConcord("sweep " + manifest.string() + " --out " + (dir / "out").string() + " --json");
  ASSERT_EQ(r.exit_code, 1) << r.err << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["table"]["present"], 8);
  EXPECT_TRUE(j["table"]["table_written"].get<bool>());
  const nlohmann::json table = nlohmann::json::parse(concord::testing::ReadText(dir / "out" / "results.json"));
  ASSERT_EQ(table["rows"].size(), 8u);
  int failed = 0, completed = 0;
  for (const auto& row : table["rows"]) {
    if (row["status"] == "invalid_input") {
      ++failed;
      EXPECT_FALSE(row["definite"].get<bool>());
      EXPECT_NE(row["failure"].get<std::string>().find("no room"), std::string::npos) << row.dump();
      EXPECT_TRUE(row["num_agents"].is_null());
    } else {
      ++completed;
      EXPECT_EQ(row["status"], "completed");
      EXPECT_GE(row["min_barrier"].get<double>(), 0.0);
    }
  }
  EXPECT_GE(failed, 1);
  EXPECT_GE(completed, 1);
}

TEST(Sweep, BadManifestsExitTwoNamingTheField) {
  const fs::path dir = Scratch("bad");
  // "name: a", the swap generator, then `rest` (appended: GCC 12 warns
  // falsely about operator+ on string literals here, -Wrestrict).
  auto with_swap = [](const char* rest) {
    std::string text = "name: a\ngenerator: {kind: ch6_swap, agents: 4, horizon_s: 1}\n";
    text.append(rest);
    return text;
  };
  struct Case {
    std::string text, field;
  };
  const std::vector<Case> cases = {
      {with_swap("grid: {controller.gama: [1]}\nmetrics: [min_barrier]\n"), "grid.controller.gama[0]"},
      {with_swap("grid: {controller.gamma: [1, -2]}\nmetrics: [min_barrier]\n"), "grid.controller.gamma[1]"},
      {with_swap("grid: {controller.gamma: []}\nmetrics: [min_barrier]\n"), "grid.controller.gamma"},
      {with_swap("grid: {controller.gamma: {from: 1, to: 2, step: 0}}\nmetrics: [m]\n"), "grid.controller.gamma.step"},
      {with_swap("seeds: [1, x2]\nmetrics: [min_barrier]\n"), "seeds[1]"},
      {with_swap("seeds: {first: -1, count: 2}\nmetrics: [min_barrier]\n"), "seeds.first"},
      {with_swap("seeds: [4, 4]\nmetrics: [min_barrier]\n"), "seeds[1]"},
      {"name: a\ngenerator: {kind: ch6_swap, agent: 4}\nmetrics: [min_barrier]\n", "generator.agent"},
      {"name: a\ngenerator: {kind: ch6_swop}\nmetrics: [min_barrier]\n", "generator.kind"},
      {"name: a\ngenerator: {kind: ch6_swap, agents: many}\nmetrics: [min_barrier]\n", "generator.agents"},
      {with_swap("grid: {generator.agents: [4, 2.5]}\nmetrics: [min_barrier]\n"), "grid.generator.agents[1]"},
      {with_swap("metric: [min_barrier]\n"), "metric"},
      {with_swap(""), "metrics"},
      {with_swap("metrics: [min_barrier]\nworst: {metric: arrived}\n"), "worst.metric"},
      {with_swap("metrics: [min_barrier]\nplots: [{x: gamma, y: min_barrier}]\n"), "plots[0].x"},
      {"name: a\nscenarios: [missing.yaml]\nmetrics: [min_barrier]\n", "scenarios[0]"},
      {with_swap("set: {time.horizon_s: -1}\nmetrics: [min_barrier]\n"), "set.time.horizon_s"},
      {with_swap("metrics: [min_barrier\n"), ""},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    std::string name = "m";
    name += std::to_string(i);
    name += ".yaml";
    const fs::path file = dir / name;
    std::ofstream(file) << cases[i].text;
    const auto r = RunConcord("sweep " + file.string() + " --out " + (dir / "out").string() + " --json");
    EXPECT_TRUE(IsBadInputAnswer(r, cases[i].field)) << "case " << i << ":\n" << cases[i].text;
    EXPECT_FALSE(fs::exists(dir / "out" / "cases")) << "case " << i << " ran";
  }

  // A metric no summary has: found at the first case, exit 2 (its result is kept).
  const fs::path typo = dir / "typo.yaml";
  std::ofstream(typo) << with_swap("metrics: [min_barrier, min_barier]\n");
  EXPECT_TRUE(IsBadInputAnswer(RunConcord("sweep " + typo.string() + " --out " + (dir / "typo").string() + " --json"),
                               "metrics[1]"));
  // A folder of another sweep.
  const fs::path other = dir / "other.yaml";
  std::ofstream(other) << "name: b\n" << with_swap("metrics: [min_barrier]\n").substr(8);
  EXPECT_TRUE(IsBadInputAnswer(RunConcord("sweep " + other.string() + " --out " + (dir / "typo").string() + " --json"),
                               "--out"));
  // A shard outside 1 … n.
  EXPECT_TRUE(IsBadInputAnswer(
      RunConcord("sweep " + other.string() + " --out " + (dir / "o").string() + " --shard 3/2 --json"), "--shard"));
}

}  // namespace
