#pragma once
// Registries that chapter code fills (from static registration objects in
// its own .cc files inside concord_problems, or from any linked library):
//
//  * agent model kinds  — the parameter schema of `model` / `agents[i]`;
//  * controller kinds   — the schemas of `controller` and `design`, the graph
//                         connectivity the method needs, extra checks;
//  * designers          — `concord design PROBLEM` for a controller kind;
//  * simulators         — `concord simulate PROBLEM --out DIR`;
//  * report sections    — extra sections of `concord reproduce`.
//
// Registration example (in a .cc file of the chapter):
//   const bool kRegistered = concord::problems::RegisterSimulator(
//       "lqr_zbf_qp", [](const SimulateRequest& r) { ...; return outcome; });

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "concord/problems/problem.h"
#include "concord/problems/results_writer.h"
#include "concord/problems/schema.h"

namespace concord::problems {

class ProgressReporter;

// ---- agent models --------------------------------------------------------
struct ModelKind {
  std::string name;      // e.g. "linear_delay_discrete"
  std::string equation;  // thesis equation, e.g. "(2.1)/(2.31)"
  std::string doc;       // one line
  // Parameters allowed in `model` (shared) and in each `agents[i]` entry
  // (overriding the shared value). A required parameter must be given in
  // `model` or in every agent. `x0` is added by the loader.
  Schema parameters;
  // Size of the state and the input: fixed, or a size symbol bound by the
  // parameters (e.g. "n" from A, "m" from B).
  Dim state_dim;
  Dim input_dim;
  // When set, the input size computed from the validated shared `model`
  // section (for kinds whose input size depends on a variant); overrides input_dim.
  std::function<int(const nlohmann::json& model)> input_dim_from_model;
};

// ---- controllers ---------------------------------------------------------
enum class GraphRequirement {
  kNone,
  kUndirectedConnected,     // graph.directed = false and connected
  kStronglyConnected,       // every agent reaches every other
  kSpanningTreeFromLeader,  // a leader (graph.b) and a spanning tree rooted at it
};
std::string GraphRequirementText(GraphRequirement r);

struct ControllerKind {
  std::string name;  // e.g. "ismc_event_triggered"
  int chapter = 0;
  std::string title;                     // one line, e.g. "event-triggered integral sliding-mode scaled consensus"
  std::vector<std::string> model_kinds;  // agent models it accepts (empty: any)
  GraphRequirement graph_requirement = GraphRequirement::kNone;
  bool needs_leader = false;  // the `leader` section is required
  Schema controller;          // fields of `controller` besides `kind`
  Schema design;              // fields of `design` (an empty schema: the section must be absent or {})
  int design_issue = 0;       // issue that delivers its designer ("not implemented yet (issue #N)")
  int simulate_issue = 0;     // issue that delivers its simulator
  // Extra semantic checks after validation; throw InputError naming the field.
  std::function<void(const Problem&)> check;
};

// ---- design / simulate / report -----------------------------------------
struct DesignRequest {
  const Problem* problem = nullptr;
  std::string gains_path;        // -o FILE: write the gains file there ("" = do not write)
  std::string export_sdpa_path;  // --export-sdpa FILE ("" = none); a designer may refuse it (InputError)
  bool json = false;             // the caller prints `report` as its JSON object
};
struct DesignOutcome {
  int exit_code = 1;                                 // 0 definite answer (incl. a proof of infeasibility), 1 none
  nlohmann::json report = nlohmann::json::object();  // printed with --json; summarised otherwise
  std::string text;                                  // human-readable lines (printed without --json)
  nlohmann::json gains;                              // the gains file's content (null when no design was exported)
};
using Designer = std::function<DesignOutcome(const DesignRequest&)>;

struct SimulateRequest {
  const Problem* problem = nullptr;
  std::string gains_path;                           // --gains FILE ("" = design in process, exactly as `design` would)
  std::filesystem::path out_dir;                    // results folder (created by the caller)
  SeriesFormat series_format = SeriesFormat::kCsv;  // --format: the time series as CSV or MAT files
  bool json = false;
  ProgressReporter* progress = nullptr;  // never null when called by the tool
};
struct SimulateOutcome {
  int exit_code = 1;
  nlohmann::json summary = nlohmann::json::object();  // also written as out_dir/summary.json by the simulator
  std::string text;
};
using Simulator = std::function<SimulateOutcome(const SimulateRequest&)>;

// A section of the `concord reproduce` report for one scenario.
struct ReportContext {
  const Problem* problem = nullptr;
  std::filesystem::path scenario_dir;  // DIR/<scenario name>/ (exists)
  ProgressReporter* progress = nullptr;
  // The summary of this scenario's simulation section when it ran in the same
  // report (its files are in scenario_dir/simulation/), else null: a section
  // that needs the scenario's own run as given takes it from here instead of
  // running it again.
  const nlohmann::json* simulation_summary = nullptr;
  // The design section's report and gains file when it ran (else null / "").
  const nlohmann::json* design_report = nullptr;
  std::string gains_path;
};
struct ReportSection {
  std::string title;
  int exit_code = 1;                                  // 0 ran and reached a definite answer
  nlohmann::json metrics = nlohmann::json::object();  // the table of metrics (flat: name → value)
  std::string html;                                   // body of the section (already escaped HTML)
  std::vector<std::string> figures;                   // SVG paths relative to scenario_dir
  std::vector<std::string> links;                     // other files relative to scenario_dir (CSV, JSON)
};
struct ReportSectionProvider {
  std::string title;
  std::function<ReportSection(const ReportContext&)> run;
};

bool RegisterModelKind(ModelKind kind);
bool RegisterControllerKind(ControllerKind kind);
bool RegisterDesigner(const std::string& controller_kind, Designer designer);
bool RegisterSimulator(const std::string& controller_kind, Simulator simulator);
bool RegisterReportSection(const std::string& controller_kind, ReportSectionProvider provider);

// Lookups (nullptr / empty when nothing is registered).
const ModelKind* FindModelKind(const std::string& name);
const ControllerKind* FindControllerKind(const std::string& name);
const Designer* FindDesigner(const std::string& controller_kind);
const Simulator* FindSimulator(const std::string& controller_kind);
std::vector<ReportSectionProvider> FindReportSections(const std::string& controller_kind);
std::vector<std::string> ModelKindNames();       // sorted
std::vector<std::string> ControllerKindNames();  // sorted

}  // namespace concord::problems
