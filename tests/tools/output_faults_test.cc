// Issue 24, "nothing lost on faults", through the built tool: a results
// folder that cannot be written and a file-size limit (ulimit -f: the tool
// ignores SIGXFSZ, so the write fails with EFBIG) give exit status 1, a
// message and one JSON object, and leave no partial file (every file there
// is complete: written to a temporary file, then renamed); a SIGINT sent
// during a long `simulate` or `reproduce` leaves a consistent folder whose
// summary says `interrupted`. The same for MAT outputs (issue 17).

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "support/checkers.h"

extern char** environ;

namespace concord {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::RunCommand;
using testing::SourcePath;

fs::path Scratch(const std::string& name) {
  return testing::ScratchFolder("output_faults", name);  // this process's own
}

std::string Quote(const std::string& s) { return "'" + s + "'"; }

// No temporary file anywhere under `dir` (the atomic writer's ".NAME.tmp.PID.N").
::testing::AssertionResult NoTemporaryFiles(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos)
      return ::testing::AssertionFailure() << "partial file left: " << e.path();
  return ::testing::AssertionSuccess();
}

// Every file a summary lists is there, and the summary says how the run ended.
::testing::AssertionResult ConsistentFolder(const fs::path& dir, const std::string& status) {
  if (!fs::exists(dir / "summary.json")) return ::testing::AssertionFailure() << "no summary.json in " << dir;
  const json s = json::parse(concord::testing::ReadText(dir / "summary.json"));
  if (s.value("status", "") != status) return ::testing::AssertionFailure() << "status " << s["status"];
  for (const auto& f : s.at("files"))
    if (!fs::exists(dir / f.get<std::string>())) return ::testing::AssertionFailure() << "listed, absent: " << f;
  return NoTemporaryFiles(dir);
}

// Where a folder's permissions bind the tool. For a user other than root,
// anywhere: the tool runs as it is. Root is not bound by permissions, so the
// tool runs as nobody through setpriv; nobody may not be able to traverse
// the path of the clone (a `mktemp -d` folder is 0700), so the tool, its
// build-tree libraries and the problem file are copied into a fresh folder
// in the system's temporary directory that every user can traverse, and the
// tool finds its libraries there by LD_LIBRARY_PATH (its RUNPATH comes after).
class Unprivileged {
 public:
  Unprivileged(const fs::path& scratch, const fs::path& problem) {
    if (::geteuid() != 0) {
      tool_ = CONCORD_TOOL;
      problem_ = problem;
      outputs_ = scratch;
      return;
    }
    std::string pattern = (fs::temp_directory_path() / "concord-output-faults.XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + pattern);
    staging_ = pattern;
    const fs::perms traversable = fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                  fs::perms::others_read | fs::perms::others_exec;
    fs::permissions(staging_, traversable);
    const fs::path tool(CONCORD_TOOL);
    for (const auto& e : fs::directory_iterator(tool.parent_path()))
      if (e.path().filename().string().rfind("libconcord_", 0) == 0)
        fs::copy_file(e.path(), staging_ / e.path().filename());
    tool_ = staging_ / tool.filename();
    fs::copy_file(tool, tool_);
    problem_ = staging_ / problem.filename();
    fs::copy_file(problem, problem_);
    outputs_ = staging_ / "outputs";
    fs::create_directory(outputs_);
    fs::permissions(outputs_, traversable);
    prefix_ =
        "setpriv --reuid=65534 --regid=65534 --clear-groups -- env LD_LIBRARY_PATH=" + Quote(staging_.string()) + " ";
  }
  ~Unprivileged() {
    std::error_code ignored;
    if (!staging_.empty()) fs::remove_all(staging_, ignored);
  }
  Unprivileged(const Unprivileged&) = delete;
  Unprivileged& operator=(const Unprivileged&) = delete;

  // The command line that runs the tool with `args` where permissions bind.
  std::string Command(const std::string& args) const { return prefix_ + Quote(tool_.string()) + " " + args; }
  const fs::path& Problem() const { return problem_; }
  // A folder, writable by whoever runs the tool, to make output folders in.
  const fs::path& Outputs() const { return outputs_; }

 private:
  fs::path staging_;
  fs::path tool_;
  fs::path problem_;
  fs::path outputs_;
  std::string prefix_;
};

// A folder in `as`'s outputs that its runner may read but not write.
fs::path ReadOnlyFolder(const Unprivileged& as) {
  const fs::path ro = as.Outputs() / "ro";
  fs::create_directories(ro);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
                          fs::perms::others_read | fs::perms::others_exec);
  return ro;
}

TEST(OutputFaults, ReadOnlyFolderIsExitOneAndLeavesNothing) {
  const Unprivileged as(Scratch("read_only"), SourcePath("problems/data/thesis_ch6.yaml"));
  // The runner can do what the test needs: read its problem and list its outputs.
  const auto probe = RunCommand(as.Command("inspect " + Quote(as.Problem().string()) + " --json"));
  ASSERT_EQ(probe.exit_code, 0) << probe.err;
  const fs::path ro = ReadOnlyFolder(as);
  const std::string problem = Quote(as.Problem().string());
  const auto sim = RunCommand(
      as.Command("simulate " + problem + " --set time.horizon_s=0.2 --json --out " + Quote((ro / "run").string())));
  EXPECT_TRUE(testing::IsRunTimeFaultAnswer(sim, "Permission denied"));
  const auto in_place =
      RunCommand(as.Command("simulate " + problem + " --set time.horizon_s=0.2 --json --out " + Quote(ro.string())));
  EXPECT_TRUE(testing::IsRunTimeFaultAnswer(in_place, "Permission denied"));
  const auto design = RunCommand(as.Command("design " + problem + " --json -o " + Quote((ro / "gains.json").string())));
  EXPECT_TRUE(testing::IsRunTimeFaultAnswer(design, "Permission denied"));
  EXPECT_TRUE(fs::is_empty(ro)) << "a read-only folder got a file";
  fs::permissions(ro, fs::perms::owner_all);
}

// `concord simulate thesis_ch6.yaml ARGS --json --out OUT` under a 16 KiB
// file-size limit (ulimit -f 16).
testing::CommandOutput SimulateUnderFileSizeLimit(const fs::path& out, const std::string& args) {
  return RunCommand("bash -c " +
                    Quote("ulimit -f 16; exec " + Quote(CONCORD_TOOL) + " simulate " +
                          SourcePath("problems/data/thesis_ch6.yaml") + " " + args + " --json --out " + out.string()));
}

TEST(OutputFaults, FileSizeLimitIsExitOneAndLeavesNoPartialFile) {
  const fs::path d = Scratch("file_size");
  const fs::path out = d / "run";
  // 16 KiB: the summary and the barrier series fit, the 2 s of states (about 40 KB) do not.
  const auto r = SimulateUnderFileSizeLimit(out, "--set time.horizon_s=2");
  EXPECT_TRUE(testing::IsRunTimeFaultAnswer(r, "File too large"));
  ASSERT_TRUE(fs::is_directory(out));
  EXPECT_TRUE(NoTemporaryFiles(out));
  EXPECT_FALSE(fs::exists(out / "summary.json")) << "the run's summary was written after a failed write";
  for (const auto& e : fs::directory_iterator(out)) EXPECT_LE(fs::file_size(e.path()), 16u * 1024u) << e.path();
}

// The MAT outputs (issue 17): the same faults, the same answers. A MAT file
// goes through matio, which does not check its own writes; the writer reads
// the file back before the rename (concord/mat/mat_file.h).
TEST(OutputFaults, ReadOnlyFolderIsExitOneForMatFilesAndLeavesNothing) {
  const Unprivileged as(Scratch("read_only_mat"), SourcePath("problems/data/thesis_ch6.yaml"));
  const fs::path ro = ReadOnlyFolder(as);
  const std::string problem = Quote(as.Problem().string());
  const auto sim = RunCommand(
      as.Command("simulate " + problem + " --set time.horizon_s=0.2 --format mat --json --out " + Quote(ro.string())));
  EXPECT_TRUE(testing::IsRunTimeFaultAnswer(sim, "Permission denied"));
  const auto design = RunCommand(as.Command("design " + problem + " --json -o " + Quote((ro / "gains.mat").string())));
  EXPECT_TRUE(testing::IsRunTimeFaultAnswer(design, "Permission denied"));
  EXPECT_TRUE(testing::IsRunTimeFaultAnswer(design, "gains.mat' (create)"));
  EXPECT_TRUE(fs::is_empty(ro)) << "a read-only folder got a file";
  fs::permissions(ro, fs::perms::owner_all);
}

TEST(OutputFaults, FileSizeLimitWithMatSeriesIsExitOneAndLeavesNoPartialFile) {
  const fs::path d = Scratch("file_size_mat");
  const fs::path out = d / "run";
  // 16 KiB: the barrier series fits compressed, 20 s of states (about 100 KB compressed) do not.
  const auto r = SimulateUnderFileSizeLimit(out, "--set time.horizon_s=20 --format mat");
  EXPECT_TRUE(testing::IsRunTimeFaultAnswer(r, "File too large"));
  EXPECT_TRUE(testing::IsRunTimeFaultAnswer(r, "states.mat"));
  ASSERT_TRUE(fs::is_directory(out));
  EXPECT_TRUE(NoTemporaryFiles(out));
  EXPECT_FALSE(fs::exists(out / "states.mat")) << "a truncated MAT file was renamed into place";
  EXPECT_FALSE(fs::exists(out / "summary.json")) << "the run's summary was written after a failed write";
  for (const auto& e : fs::directory_iterator(out)) EXPECT_LE(fs::file_size(e.path()), 16u * 1024u) << e.path();
}

// Starts the tool with `args` (stdout and stderr to files), sends SIGINT once
// `ready` exists and `delay` has passed, and returns its exit status.
int InterruptedRun(const std::vector<std::string>& args, const fs::path& ready, const fs::path& out,
                   const fs::path& err) {
  std::vector<std::string> all = {CONCORD_TOOL};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&io, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], &io, nullptr, argv.data(), environ) != 0) return -1;
  posix_spawn_file_actions_destroy(&io);
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(ready) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(700));  // into the loop
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(OutputFaults, SigintDuringSimulateLeavesAConsistentFolderMarkedInterrupted) {
  const fs::path d = Scratch("sigint_simulate");
  const fs::path run = d / "run";
  const int code = InterruptedRun({"simulate", SourcePath("problems/data/ch6_swap_n100.yaml"), "--set",
                                   "time.horizon_s=600", "--json", "--out", run.string()},
                                  run, d / "out.txt", d / "err.txt");
  EXPECT_EQ(code, 1) << concord::testing::ReadText(d / "err.txt");
  const json answer = json::parse(concord::testing::ReadText(d / "out.txt"));  // the one JSON object: the summary
  EXPECT_EQ(answer.at("status"), "interrupted");
  EXPECT_FALSE(answer.at("completed").get<bool>());
  EXPECT_LT(answer.at("t_reached_s").get<double>(), 600.0);
  EXPECT_TRUE(ConsistentFolder(run, "interrupted"));
  // The series end where the run stopped (the scenario records every 0.5 s).
  std::ifstream states(run / "states.csv");
  std::string line, last;
  while (std::getline(states, line)) last = line;
  const double t_last = std::stod(last.substr(0, last.find(','))), t_reached = answer.at("t_reached_s").get<double>();
  EXPECT_LE(t_last, t_reached + 1e-9);
  EXPECT_GT(t_last, t_reached - 0.5 - 1e-9);
}

TEST(OutputFaults, SigintDuringReproduceWritesTheReportMarkedInterrupted) {
  const fs::path d = Scratch("sigint_reproduce");
  fs::create_directories(d / "problems");
  fs::copy_file(SourcePath("problems/data/ch6_swap_n100.yaml"), d / "problems" / "a_swap.yaml");
  fs::copy_file(SourcePath("problems/data/thesis_ch6.yaml"), d / "problems" / "b_thesis.yaml");
  const fs::path report = d / "report";
  const int code = InterruptedRun({"reproduce", "--problems", (d / "problems").string(), "--out", report.string(),
                                   "--set", "time.horizon_s=600", "--json"},
                                  report / "ch6_swap_n100" / "simulation", d / "out.txt", d / "err.txt");
  EXPECT_EQ(code, 1) << concord::testing::ReadText(d / "err.txt");
  const json answer = json::parse(concord::testing::ReadText(d / "out.txt"));
  EXPECT_TRUE(answer.at("interrupted").get<bool>());
  const json s = json::parse(concord::testing::ReadText(report / "summary.json"));
  EXPECT_TRUE(s.at("interrupted").get<bool>());
  ASSERT_EQ(s.at("scenarios").size(), 2u);
  EXPECT_EQ(s["scenarios"][1].at("status"), "interrupted");  // not run
  EXPECT_TRUE(fs::exists(report / "index.html"));
  EXPECT_TRUE(ConsistentFolder(report / "ch6_swap_n100" / "simulation", "interrupted"));
}

}  // namespace
}  // namespace concord
