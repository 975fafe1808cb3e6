// `concord-mpi sweep` (distributed/mpi_sweep.h) on 2 and 3 ranks, on
// loopback only (mpirun --oversubscribe on a two-core machine; as root with
// OMPI_ALLOW_RUN_AS_ROOT): the table, the JSON table and the report page are
// the same bytes as the serial `concord sweep`'s; every rank ran cases (the
// dynamic hand-out); a rerun finds everything done; a bad manifest is exit 2
// from every rank, with one answer.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "support/checkers.h"

namespace {

namespace fs = std::filesystem;
using concord::testing::RunCommand;
using concord::testing::RunConcord;

std::string MpiRun(int ranks, const std::string& arguments) {
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  return std::string("'") + CONCORD_MPIEXEC + "' -np " + std::to_string(ranks) +
         " --oversubscribe --mca btl self,vader,tcp --mca btl_tcp_if_include lo --mca oob_tcp_if_include lo '" +
         CONCORD_MPI_TOOL + "' " + arguments;
}

class MpiSweep : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("concord_mpi_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    manifest_ = (dir_ / "manifest.yaml").string();
    // Sixteen scenes of 10 … 40 robots in both QP modes: uneven run times.
    std::ofstream(manifest_) << "name: mpi\n"
                                "generator: {kind: ch6_random, min_agents: 10, max_agents: 40, horizon_s: 4, qp: "
                                "alternate}\nseeds: {first: 1, count: 16}\n"
                                "metrics: [num_agents, qp, min_barrier, min_clearance, fallback_steps, arrived]\n"
                                "worst: {metric: min_clearance, count: 3}\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string manifest_;
};

TEST_F(MpiSweep, TwoAndThreeRanksWriteTheSerialTable) {
  const auto serial = RunConcord("sweep " + manifest_ + " --out " + (dir_ / "serial").string());
  ASSERT_EQ(serial.exit_code, 0) << serial.err << serial.out;
  for (int ranks : {2, 3}) {
    const fs::path out = dir_ / ("np" + std::to_string(ranks));
    const auto r = RunCommand(MpiRun(ranks, "sweep " + manifest_ + " --out " + out.string() + " --json"));
    ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
    const nlohmann::json j = nlohmann::json::parse(r.out);  // one object: rank 0 speaks
    EXPECT_EQ(j["ranks"], ranks);
    EXPECT_EQ(j["ran"], 16);
    for (const char* file : {"results.csv", "results.json", "index.html"})
      EXPECT_EQ(concord::testing::ReadText(out / file), concord::testing::ReadText(dir_ / "serial" / file))
          << file << " on " << ranks << " ranks";
    // The cases were spread over every rank.
    std::set<std::string> workers;
    std::istringstream timings(concord::testing::ReadText(out / "timings.csv"));
    std::string line;
    std::getline(timings, line);
    while (std::getline(timings, line))
      workers.insert(line.substr(line.find(',') + 1, line.rfind(',') - line.find(',') - 1));
    EXPECT_EQ(workers.size(), static_cast<size_t>(ranks)) << concord::testing::ReadText(out / "timings.csv");
    // A rerun finds every case done.
    const auto again = RunCommand(MpiRun(ranks, "sweep " + manifest_ + " --out " + out.string() + " --json"));
    ASSERT_EQ(again.exit_code, 0) << again.err;
    EXPECT_EQ(nlohmann::json::parse(again.out)["ran"], 0);
  }
}

TEST_F(MpiSweep, ABadManifestIsOneAnswerWithExitTwo) {
  std::ofstream(manifest_) << "name: mpi\ngenerator: {kind: ch6_random}\nseeds: [1, one]\nmetrics: [min_barrier]\n";
  const auto r = RunCommand(MpiRun(2, "sweep " + manifest_ + " --out " + (dir_ / "bad").string() + " --json"));
  EXPECT_EQ(r.exit_code, 2) << r.err << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // exactly one object
  EXPECT_EQ(j["status"], "invalid_input");
  EXPECT_EQ(j["field"], "seeds[1]");
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

}  // namespace
