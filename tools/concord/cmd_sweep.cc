// concord sweep MANIFEST.yaml --out DIR [--shard i/n] [--json]
// concord sweep MANIFEST.yaml --out DIR --merge SHARD_DIR... [--json]
// concord sweep MANIFEST.yaml --out DIR --export-cases
// Runs a sweep's cases in this process (problems/sweep_runner.h), resuming
// what DIR already holds, and writes the result table and the report page
// (problems/sweep_table.h, docs/sweep_format.md). Exit status: 0 every case
// has a definite answer, 1 some have not (the table is still complete) or
// cases are missing, 2 a bad manifest.

#include <iostream>
#include <memory>

#include "command.h"
#include "concord/problems/input_error.h"
#include "concord/problems/interrupt.h"
#include "concord/problems/progress_reporter.h"
#include "concord/problems/sweep_export.h"
#include "concord/problems/sweep_manifest.h"
#include "concord/problems/sweep_runner.h"
#include "concord/problems/sweep_table.h"

namespace concord::tool {
namespace {

struct SweepArgs {
  std::string manifest;
  std::string out;
  std::string shard;
  std::vector<std::string> merge;
  bool export_cases = false;
};

// Whether every case of the shard has a definite answer in DIR.
bool ShardDefinite(const problems::SweepManifest& m, const std::string& out, int index, int count) {
  for (long id = 1; id <= problems::CaseCount(m); ++id) {
    if (problems::ShardOf(id, count) != index) continue;
    const auto record = problems::ReadCaseResult(m, out, problems::CaseById(m, id));
    if (!record || !(*record)["definite"].get<bool>()) return false;
  }
  return true;
}

const bool kRegistered = RegisterCommand(
    {"sweep", 45, [](CLI::App& app, CommonOptions& common) {
       auto* sub = app.add_subcommand(
           "sweep", "Run a sweep manifest's cases (scenarios × seeds × grid); write the result table and report");
       sub->add_flag("--json", common.json, "Print one JSON object on stdout and nothing else");
       auto args = std::make_shared<SweepArgs>();
       sub->add_option("MANIFEST", args->manifest, "sweep manifest (YAML, docs/sweep_format.md)")->required();
       sub->add_option("--out", args->out, "sweep folder (case results, results.csv/json, index.html)")->required();
       sub->add_option("--shard", args->shard,
                       "run shard i of n only (a fixed pseudo-random split of the case ids), e.g. 2/8");
       sub->add_option("--merge", args->merge, "join these shard folders into --out, then write the table")
           ->expected(1, -1);
       sub->add_flag("--export-cases", args->export_cases,
                     "Run nothing: write every case's problem file (DIR/problems/) and its `concord simulate` "
                     "command (DIR/commands.txt), for another job runner");
       return std::function<int()>([args, &common]() -> int {
         if (!args->shard.empty() && !args->merge.empty())
           throw problems::InputError("--merge", "cannot be combined with --shard", args->shard);
         const problems::SweepManifest m = problems::LoadSweepManifest(args->manifest);
         nlohmann::ordered_json report = {{"sweep", m.name}, {"cases", problems::CaseCount(m)}, {"out", args->out}};
         if (args->export_cases) {
           const long n = problems::ExportSweepCases(m, args->out, "concord");
           report["exported"] = n;
           if (common.json)
             std::cout << report.dump() << '\n';
           else
             std::cout << "sweep " << m.name << ": " << n << " cases written to " << args->out
                       << "/commands.txt (run them from that folder)\n";
           return 0;
         }
         std::string line = "sweep " + m.name + ": ";
         int index = 1, count = 1;
         if (!args->merge.empty()) {
           std::vector<std::filesystem::path> shards(args->merge.begin(), args->merge.end());
           const long copied = problems::MergeSweepFolders(m, args->out, shards);
           report["merged"] = copied;
           line += std::to_string(copied) + " case results merged from " + std::to_string(shards.size()) + " folders";
         } else {
           if (!args->shard.empty()) std::tie(index, count) = problems::ParseShard(args->shard);
           problems::InstallInterruptHandler();  // SIGINT: stop after the running case; the finished ones stay
           problems::ProgressReporter progress = problems::ProgressReporter::Automatic(common.json);
           const problems::SweepRunStats stats =
               problems::RunSweep(m, args->out, index, count, &progress, problems::InterruptRequested);
           report["shard"] = std::to_string(index) + "/" + std::to_string(count);
           report["in_shard"] = stats.in_shard;
           report["already_done"] = stats.already_done;
           report["ran"] = stats.ran;
           line += (count > 1 ? "shard " + std::to_string(index) + "/" + std::to_string(count) + " " : "") + "ran " +
                   std::to_string(stats.ran) + " cases (" + std::to_string(stats.already_done) + " already done)";
         }
         const problems::SweepTableSummary table = problems::WriteSweepTable(m, args->out);
         report["table"] = table.ToJson();
         int exit_code = table.exit_code();
         if (table.written) {
           line += "; " + std::to_string(table.cases) + " cases, " + std::to_string(table.definite) +
                   " with a definite answer (";
           bool first = true;
           for (const auto& [status, n] : table.statuses) {
             line += (first ? "" : ", ") + status + " " + std::to_string(n);
             first = false;
           }
           line += "); table " + (std::filesystem::path(args->out) / "results.csv").string();
         } else {
           line += "; " + std::to_string(table.present) + " of " + std::to_string(table.cases) + " cases in " +
                   args->out + ", no table yet";
           if (count > 1) {
             line += " (join the shards: concord sweep " + args->manifest + " --out DIR --merge SHARD_DIR...)";
             exit_code = ShardDefinite(m, args->out, index, count) ? 0 : 1;
           } else {
             line += " (first missing: case " + std::to_string(table.missing.front()) + ")";
           }
         }
         if (problems::InterruptRequested()) {
           report["interrupted"] = true;
           line += "; interrupted: run the same command to resume";
           exit_code = 1;
         }
         report["exit_status"] = exit_code;
         if (common.json)
           std::cout << report.dump() << '\n';
         else
           std::cout << line << '\n';
         return exit_code;
       });
     }});

}  // namespace
}  // namespace concord::tool
