#pragma once
// Running a sweep (sweep_manifest.h) into a sweep folder:
//
//   DIR/sweep.json              the sweep's definition (a resumed or merged
//                               run must match it)
//   DIR/cases/case_NNNNNN.json  one file per finished case, written
//                               atomically: its key, status, whether the
//                               answer is definite, a message, the run's
//                               whole summary, and its timing
//   DIR/results.csv, .json      the table (sweep_table.h), written once
//                               every case is present
//
// Every case runs in process through the scenario runner
// (scenario_runner.h) with a memory recorder; a case that fails is a
// result with its status, never the end of the sweep. A case whose file is
// present is done: it is never run again (resume), and shards and MPI ranks
// only ever add files, so nothing is duplicated.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "concord/problems/sweep_manifest.h"

namespace concord::problems {

class ProgressReporter;

// Creates DIR and DIR/cases and writes DIR/sweep.json, or checks the one
// there: a folder of another sweep is an InputError naming what differs.
void PrepareSweepFolder(const SweepManifest& manifest, const std::filesystem::path& out);

std::filesystem::path CaseResultPath(const std::filesystem::path& out, long id);

// The case's result in DIR, or nullopt when absent. A file that holds
// another case (its key differs) or is not a case result is an InputError.
std::optional<nlohmann::ordered_json> ReadCaseResult(const SweepManifest& manifest, const std::filesystem::path& out,
                                                     const SweepCase& c);

// Runs one case in process and returns its result record.
nlohmann::ordered_json RunSweepCase(const SweepManifest& manifest, const SweepCase& c, const std::string& worker);

// Writes a result record atomically (a temporary file, then rename).
void WriteCaseResult(const std::filesystem::path& out, long id, const nlohmann::ordered_json& record);

// The shard (1 … count) that case `id` belongs to: a fixed pseudo-random
// function of the id (SplitMix64), so that a cost that varies periodically
// with the id (a grid's fastest axis, a QP mode alternating with the seed)
// is spread evenly over the shards, and every machine agrees on it.
int ShardOf(long id, int count);

// The ids of shard `index` of `count` whose result is not yet in DIR, in order.
std::vector<long> PendingCases(const SweepManifest& manifest, const std::filesystem::path& out, int shard_index = 1,
                               int shard_count = 1);

struct SweepRunStats {
  long in_shard = 0;      // cases of this shard (or of the whole sweep)
  long already_done = 0;  // found in DIR, not run again
  long ran = 0;           // run now
};

// Runs the `pending` cases: `next()` gives the index of the next one to run
// (a local counter serially, rank 0's counter under MPI), or a value outside
// [0, pending.size()) when there are none left. Stops early, keeping every
// finished case, when `stop()` says so (SIGINT). A metric that a completed
// case's summary does not have is an InputError naming metrics[k] (the
// case's result is kept).
long RunPendingCases(const SweepManifest& manifest, const std::filesystem::path& out, const std::vector<long>& pending,
                     const std::function<long()>& next, const std::string& worker, ProgressReporter* progress,
                     const std::function<bool()>& stop = {});

// Serial (or one shard): prepare, then run what is pending.
SweepRunStats RunSweep(const SweepManifest& manifest, const std::filesystem::path& out, int shard_index = 1,
                       int shard_count = 1, ProgressReporter* progress = nullptr,
                       const std::function<bool()>& stop = {});

// Copies the case results of shard folders into DIR (checking each against
// the manifest; the same case in two shards must agree). Returns how many
// were copied.
long MergeSweepFolders(const SweepManifest& manifest, const std::filesystem::path& out,
                       const std::vector<std::filesystem::path>& shards);

// "3/8" → {3, 8}; InputError for anything else (1 ≤ i ≤ n).
std::pair<int, int> ParseShard(const std::string& text);

// A dotted path ("failure.status") into a summary; null when absent (found
// false) or when a part of it is null (found true: failure is null, so is
// failure.status).
nlohmann::json SummaryValue(const nlohmann::json& summary, const std::string& path, bool* found = nullptr);

}  // namespace concord::problems
