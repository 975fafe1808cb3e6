#pragma once
// `concord reproduce`: every scenario in a problems folder — load, validate,
// the inspect facts, then every registered section for its controller kind
// (design, simulation, extra report sections). Kinds with nothing registered
// are listed as "not implemented yet (issue #N)"; no placeholder results.
// Writes DIR/index.html (a table of every scenario with its verdict and
// headline numbers), DIR/<name>/index.html (one page per scenario, opening
// with the verdicts on its thesis claims: scenario_page.h) and
// DIR/summary.json.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace concord::problems {

class ProgressReporter;

struct ReproduceOptions {
  std::filesystem::path out_dir = "results";  // created when absent
  std::filesystem::path problems_dir;         // "" = DefaultProblemsDir()
  std::vector<std::string> sets;              // --set overrides applied to every scenario
  std::vector<std::string> only;              // scenario file stems to run, each possibly "a,b" (empty = all);
                                              // an unknown name is InputError (exit 2)
  ProgressReporter* progress = nullptr;
};

struct ReproduceResult {
  int exit_code = 1;            // 0 when every scenario loaded and every section that ran returned 0
  nlohmann::json summary;       // also written to out_dir/summary.json
  int scenarios = 0;            // files found
  int loaded = 0;               // files that loaded and validated
  int sections_run = 0;         // design / simulation / report sections that ran
  int sections_failed = 0;      // of those, exit code ≠ 0
  int not_implemented = 0;      // sections listed as not implemented yet
  bool interrupted = false;     // a SIGINT stopped it (interrupt.h): the scenarios after it did not run
  std::string Summary() const;  // one line
};

// The shipped scenarios: the first of $CONCORD_PROBLEMS_DIR,
// <executable>/../share/concord/problems (installed), CONCORD_SOURCE_DIR/problems/data
// (source tree) that exists. Throws std::runtime_error when none does.
std::filesystem::path DefaultProblemsDir();

// The *.yaml / *.yml / *.json files of a folder, sorted by name.
std::vector<std::filesystem::path> ScenarioFiles(const std::filesystem::path& dir);

ReproduceResult RunReproduce(const ReproduceOptions& options);

}  // namespace concord::problems
