#pragma once
// A sweep manifest (docs/sweep_format.md): which problems to run — scenario
// files, or a scene generator (scene_generator.h) — over which seeds and
// which grid of `--set` values, and which summary metrics go into the result
// table. Loading validates everything before any case runs: every path is
// checked against the problem schema by loading the problem with each of
// its values, so a bad manifest is an InputError naming the manifest's field
// ("MANIFEST:LINE: grid.controller.gamma[2]: …").
//
// Cases are numbered from 1, source-major, then seed, then the grid in the
// manifest's order with its last path varying fastest. A case's key (its
// source, seed and values) identifies its result file, so a sweep resumes
// and merges by key, whoever ran the case.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace concord::problems {

// One problem source: a scenario file, or a generator with its spec fields.
struct SweepSource {
  std::string label;            // the file as written in the manifest, or "generator:<kind>"
  std::filesystem::path file;   // resolved (scenario files)
  std::string text;             // the file's contents (scenario files)
  std::string generator;        // "" or ch6_swap | ch6_crowd | ch6_random
  nlohmann::ordered_json spec;  // generator fields given in the manifest (name → value)
};

// One grid axis: a `--set` path (or `generator.<field>`) and its values, as
// YAML flow text, in order.
struct SweepParameter {
  std::string path;
  std::vector<std::string> values;
};

struct SweepPlot {
  std::string x, y;  // a grid path, a metric, `seed` or `case`
  bool log_x = false;
};

struct SweepWorst {
  std::string metric;
  bool ascending = true;  // `order: ascending`: the smallest values are the worst
  int count = 10;
};

struct SweepManifest {
  std::string name;
  std::filesystem::path file;  // the manifest
  std::vector<SweepSource> sources;
  std::vector<std::uint64_t> seeds;  // empty: no seed axis
  std::string seed_path;             // where a scenario file takes the seed (`--set` path)
  std::vector<SweepParameter> grid;
  std::vector<std::string> sets;     // fixed overrides, "path=value"
  std::filesystem::path gains;       // optional gains file (resolved)
  std::vector<std::string> metrics;  // dotted paths into the run's summary
  std::vector<SweepPlot> plots;
  std::optional<SweepWorst> worst;
  // What defines the cases (sources, seeds, grid, sets, gains, metrics):
  // stored in a sweep folder so that a resumed or merged run can check it is
  // the same sweep.
  nlohmann::ordered_json definition;
};

struct SweepCase {
  long id = 0;  // 1-based
  int source = 0;
  std::optional<std::uint64_t> seed;
  std::vector<int> value_index;  // one per grid axis
};

// Reads and validates; throws InputError (exit 2) naming the field, and
// std::runtime_error when the file cannot be read.
SweepManifest LoadSweepManifest(const std::string& path);

long CaseCount(const SweepManifest& manifest);
// Case `id` (1 … CaseCount).
SweepCase CaseById(const SweepManifest& manifest, long id);

// The problem of a case: its text (the scenario file, or the generated scene)
// and the `--set` overrides (fixed sets, the seed path, the grid values).
struct CaseProblem {
  std::string text;
  std::string source_name;  // for messages
  std::vector<std::string> sets;
};
// Throws InputError when the generator cannot make the scene.
CaseProblem MakeCaseProblem(const SweepManifest& manifest, const SweepCase& c);

// {"case", "source", "seed", "parameters": {path: value}}: what identifies a
// case's result.
nlohmann::ordered_json CaseKey(const SweepManifest& manifest, const SweepCase& c);

}  // namespace concord::problems
