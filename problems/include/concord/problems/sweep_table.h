#pragma once
// A sweep's result table and report page (docs/sweep_format.md), built from
// the case results in a sweep folder (sweep_runner.h) and from nothing else,
// so the table is byte-identical however the cases were run: serially, in
// shards, on MPI ranks, resumed.
//
//   results.csv, results.json  one row per case, by case id: case, source,
//                              seed, the grid values, status, definite,
//                              failure, the metrics (no timings)
//   timings.csv                case, worker, wall_time_s
//   index.html                 counts by status, metric-against-parameter
//                              plots, the worst cases linked to their result
//                              and their problem file (worst/), with the
//                              command that re-runs each

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "concord/problems/sweep_manifest.h"

namespace concord::problems {

struct SweepTableSummary {
  long cases = 0;     // in the sweep
  long present = 0;   // with a result in the folder
  long definite = 0;  // with a definite answer
  std::map<std::string, long> statuses;
  std::vector<long> missing;  // ids without a result
  bool written = false;       // the table was written (every case present)
  // 0 every case definite, 1 otherwise (or cases missing).
  int exit_code() const { return written && definite == cases ? 0 : 1; }
  nlohmann::ordered_json ToJson() const;
};

// Reads every case result; when all are present, writes the table, the
// timings and the report page.
SweepTableSummary WriteSweepTable(const SweepManifest& manifest, const std::filesystem::path& out);

}  // namespace concord::problems
