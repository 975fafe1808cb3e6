#pragma once
// A sweep's cases as plain `concord simulate` runs: each case's problem file
// (the scenario file or the generated scene, as text) and the command line
// that runs it with the case's `--set` overrides — for the report page's
// worst cases, and for running the cases with another job runner (GNU
// parallel, a Slurm array of single runs; bench/sweep_throughput.sh).

#include <filesystem>
#include <string>

#include "concord/problems/sweep_manifest.h"

namespace concord::problems {

struct ExportedCase {
  std::string problem_file;  // relative to the export folder: problems/case_*.json (or .yaml)
  std::string command;       // "concord simulate PROBLEM_FILE --set … --out runs/case_*"
};

// Writes the case's problem file under `dir`/`subfolder` and returns it with
// its command (paths relative to `dir`; `tool` names the executable).
ExportedCase ExportCase(const SweepManifest& manifest, const SweepCase& c, const std::filesystem::path& dir,
                        const std::string& subfolder, const std::string& tool = "concord");

// Every case: DIR/problems/case_*.{yaml,json} and DIR/commands.txt, one
// command per line in case order (each prints its summary with --json into
// runs/case_*.json). Returns the number of cases.
long ExportSweepCases(const SweepManifest& manifest, const std::filesystem::path& dir, const std::string& tool);

}  // namespace concord::problems
