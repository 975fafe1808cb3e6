#include "concord/problems/sweep_runner.h"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "concord/io/atomic_file.h"
#include "concord/io/output_folder.h"
#include "concord/problems/input_error.h"
#include "concord/problems/problem_loader.h"
#include "concord/problems/progress_reporter.h"
#include "concord/problems/recorder.h"
#include "concord/problems/scenario.h"
#include "concord/problems/scenario_runner.h"

namespace concord::problems {
namespace {

using ordered = nlohmann::ordered_json;
namespace fs = std::filesystem;

constexpr const char* kSchema = "concord.sweep";
constexpr const char* kVersion = "1";

ordered ReadJsonFile(const fs::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot read the " + what);
  try {
    return ordered::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + ": not a " + what + " (" + e.what() + ")");
  }
}

std::string Duration(double s) {
  char buf[32];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  return buf;
}

// A completed run's summary must hold every metric (a misspelt metric is
// bad input, found at the first case that ran).
void CheckMetrics(const SweepManifest& m, const ordered& record) {
  const ordered& summary = record.at("summary");
  if (!summary.is_object() || !summary.value("completed", false)) return;
  for (size_t k = 0; k < m.metrics.size(); ++k) {
    bool found = false;
    SummaryValue(summary, m.metrics[k], &found);
    if (!found) {
      std::string keys;
      for (const auto& [key, value] : summary.items()) keys += (keys.empty() ? "" : ", ") + key;
      throw InputError::At("metrics[" + std::to_string(k) + "]",
                           m.file.string() + ": metrics[" + std::to_string(k) + "]: '" + m.metrics[k] +
                               "' is not in the summary of case " +
                               std::to_string(record.at("key").at("case").get<long>()) + " (its keys: " + keys + ")");
    }
  }
}

}  // namespace

nlohmann::json SummaryValue(const nlohmann::json& summary, const std::string& path, bool* found) {
  const nlohmann::json* cur = &summary;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (cur->is_null() && cur != &summary) {  // e.g. failure.status when failure is null
      if (found) *found = true;
      return nullptr;
    }
    if (!cur->is_object() || !cur->contains(key)) {
      if (found) *found = false;
      return nullptr;
    }
    cur = &(*cur)[key];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (found) *found = true;
  return *cur;
}

void PrepareSweepFolder(const SweepManifest& m, const fs::path& out) {
  io::CreateOutputFolder(out / "cases", "sweep folder");
  const ordered expected = {
      {"schema", kSchema}, {"version", kVersion}, {"cases", CaseCount(m)}, {"definition", m.definition}};
  const fs::path file = out / "sweep.json";
  if (!fs::exists(file)) {
    io::WriteFileAtomically(file, expected.dump(2) + "\n");
    return;
  }
  const ordered there = ReadJsonFile(file, "sweep folder's sweep.json");
  if (there == expected) return;
  std::string what = "its definition";
  if (there.is_object() && there.contains("definition") && there["definition"].is_object())
    for (const auto& [key, value] : m.definition.items())
      if (!there["definition"].contains(key) || there["definition"][key] != value) {
        what = "its " + key;
        break;
      }
  throw InputError::At("--out", "--out " + out.string() + ": the folder holds another sweep (" + what +
                                    " differs from " + m.file.string() +
                                    "); use another folder, or remove it to start again");
}

fs::path CaseResultPath(const fs::path& out, long id) {
  char name[32];
  std::snprintf(name, sizeof name, "case_%06ld.json", id);
  return out / "cases" / name;
}

std::optional<nlohmann::ordered_json> ReadCaseResult(const SweepManifest& m, const fs::path& out, const SweepCase& c) {
  const fs::path file = CaseResultPath(out, c.id);
  if (!fs::exists(file)) return std::nullopt;
  ordered record = ReadJsonFile(file, "case result");
  if (!record.is_object() || !record.contains("key") || !record.contains("status") || !record.contains("summary") ||
      !record.contains("definite") || !record["definite"].is_boolean() || !record["status"].is_string())
    throw InputError(file.string() + ": not a case result (expected key, status, definite, summary)");
  if (record["key"] != CaseKey(m, c))
    throw InputError(file.string() + ": holds another case (key " + record["key"].dump() + ", expected " +
                     CaseKey(m, c).dump() + ")");
  return record;
}

nlohmann::ordered_json RunSweepCase(const SweepManifest& m, const SweepCase& c, const std::string& worker) {
  const auto t0 = std::chrono::steady_clock::now();
  ordered record = {{"key", CaseKey(m, c)}, {"status", ""}, {"definite", false}, {"message", ""}, {"summary", nullptr}};
  try {
    const CaseProblem p = MakeCaseProblem(m, c);
    const Problem problem = LoadProblemString(p.text, p.sets, p.source_name);
    const ScenarioKind* kind = FindScenario(problem.controller_kind);
    if (kind == nullptr) {
      record["status"] = "not_implemented";
      record["message"] = "controller kind '" + problem.controller_kind + "' has no scenario";
    } else {
      MemoryRecorder recorder(false);
      ScenarioRequest request;
      request.problem = &problem;
      request.gains_path = m.gains.string();
      request.recorder = &recorder;
      const ScenarioOutcome outcome = RunScenario(*kind, request);
      record["status"] = outcome.summary.value("status", std::string("unknown"));
      record["definite"] = outcome.exit_code == 0;
      record["message"] = outcome.text;
      record["summary"] = outcome.summary;
    }
  } catch (const std::invalid_argument& e) {  // InputError included
    record["status"] = "invalid_input";
    record["message"] = e.what();
  } catch (const std::exception& e) {
    record["status"] = "error";
    record["message"] = e.what();
  }
  record["timing"] = {{"wall_time_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()},
                      {"worker", worker}};
  return record;
}

void WriteCaseResult(const fs::path& out, long id, const nlohmann::ordered_json& record) {
  io::WriteFileAtomically(CaseResultPath(out, id), record.dump(1) + "\n");
}

int ShardOf(long id, int count) {
  if (count <= 1) return 1;
  std::uint64_t z = static_cast<std::uint64_t>(id) + 0x9e3779b97f4a7c15ULL;  // SplitMix64
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return 1 + static_cast<int>(z % static_cast<std::uint64_t>(count));
}

std::vector<long> PendingCases(const SweepManifest& m, const fs::path& out, int shard_index, int shard_count) {
  std::vector<long> pending;
  const long n = CaseCount(m);
  for (long id = 1; id <= n; ++id)
    if (ShardOf(id, shard_count) == shard_index && !ReadCaseResult(m, out, CaseById(m, id))) pending.push_back(id);
  return pending;
}

long RunPendingCases(const SweepManifest& m, const fs::path& out, const std::vector<long>& pending,
                     const std::function<long()>& next, const std::string& worker, ProgressReporter* progress,
                     const std::function<bool()>& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  long ran = 0;
  if (progress) progress->Begin("sweep " + m.name);
  while (true) {
    if (stop && stop()) break;
    const long index = next();
    if (index < 0 || index >= static_cast<long>(pending.size())) break;
    const SweepCase c = CaseById(m, pending[index]);
    ordered record = RunSweepCase(m, c, worker);
    // A case cut short by SIGINT is not a result: it runs again on resume.
    if (stop && stop() && record["status"] == "interrupted") break;
    WriteCaseResult(out, c.id, record);
    ++ran;
    CheckMetrics(m, record);
    if (progress) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double done = static_cast<double>(index + 1) / static_cast<double>(pending.size());
      // index + 1 cases of the pending list are taken, by every worker together.
      const double eta = elapsed / static_cast<double>(index + 1) * static_cast<double>(pending.size() - index - 1);
      progress->Update(done, "case " + std::to_string(c.id) + " " + record["status"].get<std::string>() + ", " +
                                 std::to_string(index + 1) + "/" + std::to_string(pending.size()) + ", ETA " +
                                 Duration(eta));
    }
  }
  if (progress) progress->End(std::to_string(ran) + " cases run");
  return ran;
}

SweepRunStats RunSweep(const SweepManifest& m, const fs::path& out, int shard_index, int shard_count,
                       ProgressReporter* progress, const std::function<bool()>& stop) {
  PrepareSweepFolder(m, out);
  const std::vector<long> pending = PendingCases(m, out, shard_index, shard_count);
  SweepRunStats stats;
  const long n = CaseCount(m);
  for (long id = 1; id <= n; ++id) stats.in_shard += ShardOf(id, shard_count) == shard_index ? 1 : 0;
  stats.already_done = stats.in_shard - static_cast<long>(pending.size());
  long counter = 0;
  stats.ran = RunPendingCases(
      m, out, pending, [&counter] { return counter++; }, "serial", progress, stop);
  return stats;
}

long MergeSweepFolders(const SweepManifest& m, const fs::path& out, const std::vector<fs::path>& shards) {
  PrepareSweepFolder(m, out);
  long copied = 0;
  for (const fs::path& shard : shards) {
    if (!fs::is_directory(shard / "cases"))
      throw InputError("--merge " + shard.string() + ": not a sweep folder (no cases/ in it)");
    // The shard must be of this sweep (its sweep.json), as its cases are.
    if (fs::exists(shard / "sweep.json") && fs::absolute(shard) != fs::absolute(out)) {
      const ordered there = ReadJsonFile(shard / "sweep.json", "shard's sweep.json");
      if (!there.is_object() || there.value("definition", ordered()) != m.definition)
        throw InputError("--merge " + shard.string() + ": a shard of another sweep (its sweep.json differs from " +
                         m.file.string() + ")");
    }
    const long n = CaseCount(m);
    for (long id = 1; id <= n; ++id) {
      const SweepCase c = CaseById(m, id);
      const std::optional<ordered> record = ReadCaseResult(m, shard, c);
      if (!record) continue;
      const std::optional<ordered> mine = ReadCaseResult(m, out, c);
      if (mine) {
        ordered a = *mine, b = *record;
        a.erase("timing");
        b.erase("timing");
        if (a != b)
          throw InputError("--merge " + shard.string() + ": case " + std::to_string(id) +
                           " differs from the one already in " + out.string());
        continue;
      }
      WriteCaseResult(out, id, *record);
      ++copied;
    }
  }
  return copied;
}

std::pair<int, int> ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  auto number = [&](const std::string& s, int* v) {
    if (s.empty() || s.size() > 6) return false;
    for (char ch : s)
      if (ch < '0' || ch > '9') return false;
    *v = std::stoi(s);
    return true;
  };
  int i = 0, n = 0;
  if (slash == std::string::npos || !number(text.substr(0, slash), &i) || !number(text.substr(slash + 1), &n) ||
      n < 1 || i < 1 || i > n)
    throw InputError("--shard", "expected i/n with 1 ≤ i ≤ n (e.g. 2/8, as a Slurm array task of 8)", text);
  return {i, n};
}

}  // namespace concord::problems
