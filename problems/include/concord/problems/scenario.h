#pragma once
// One scenario skeleton for every chapter: a chapter implements its part —
// configuration from the problem and the gains, the closed loop (a sampled
// step, or a continuous right-hand side with events), what it records, its
// metrics and figures, and the variants its report runs beside the nominal
// case — and the runner (scenario_runner.h) owns the rest: the gains
// (through the one reader), progress on a terminal, the loop itself with the
// failure located (time, agent, reason), the results writer, and the shared
// summary header (docs/results_format.md).
//
// One registration, RegisterScenario(), serves `concord simulate` and the
// scenario's section of `concord reproduce`; the report reuses the
// simulation's run, so no scenario runs twice.

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "concord/gains/gains.h"
#include "concord/models/closed_loop_integration.h"
#include "concord/models/run_status.h"
#include "concord/problems/problem.h"
#include "concord/problems/recorder.h"
#include "concord/problems/report_value.h"

namespace concord::problems {

// What the runner configures a scenario with.
struct ScenarioInputs {
  const Problem* problem = nullptr;
  // The certified offline gains, read and re-checked by the gains reader,
  // when the scenario kind uses them (else null).
  const gains::IsmcGains* ismc_gains = nullptr;
  const gains::LqrConsensusGains* lqr_consensus_gains = nullptr;
  std::string gains_source;  // the gains file, or "design_in_process"
};

// What the runner measured (the chapter's metrics may read it).
struct RunRecord {
  bool completed = false;
  double horizon_s = 0.0;
  double t_reached_s = 0.0;
  double wall_time_s = 0.0;
  std::optional<models::RunFailure> failure;
  long steps_done = 0;                              // sampled loops
  models::ClosedLoopIntegrationResult integration;  // continuous loops
};

class SampledScenario;
class ContinuousScenario;

// The chapter's part. A fresh object serves one run: nothing carries over
// between runs (the runner makes one per run with ScenarioKind::make).
class Scenario {
 public:
  virtual ~Scenario() = default;
  // Reads the problem (and the gains); throws InputError for bad input.
  virtual void Configure(const ScenarioInputs& inputs) = 0;
  // The chapter's summary keys (the runner adds the shared header).
  virtual nlohmann::json Metrics(const RunRecord& run) const = 0;
  // Every recorded signal finite (the header's `finite` also needs the horizon reached).
  virtual bool SignalsFinite() const = 0;
  // Time series (CSV) and figures.
  virtual void Write(Recorder& out, const RunRecord& run) const = 0;

  virtual SampledScenario* sampled() { return nullptr; }
  virtual ContinuousScenario* continuous() { return nullptr; }
};

// A sampled closed loop: Step(k) advances t_k = k·T to t_{k+1}.
class SampledScenario : public Scenario {
 public:
  SampledScenario* sampled() final { return this; }
  virtual long steps() const = 0;
  // A failure stops the run there.
  virtual std::optional<models::RunFailure> Step(long k) = 0;
  // After the loop (steps_done = steps() when completed), e.g. the last sample.
  virtual void Finish(long /*steps_done*/) {}
};

// A continuous closed loop for the one closed-loop integrator.
class ContinuousScenario : public Scenario, public models::ClosedLoopSystem {
 public:
  ContinuousScenario* continuous() final { return this; }
  virtual Eigen::VectorXd InitialState() = 0;
  // Everything but `progress`, which the runner sets.
  virtual models::ClosedLoopIntegrationOptions IntegrationOptions() const = 0;
  // After the integration (e.g. to record the last finite state of a run that stopped early).
  virtual void AfterIntegration(const models::ClosedLoopIntegrationResult& /*result*/) {}
};

// A variant the report runs beside the nominal case (faults off, a flipped sign).
struct ScenarioVariant {
  std::string name;     // its sub-folder and the prefix of its metrics, e.g. "without_faults"
  std::string caption;  // e.g. "Without faults"
  std::function<Problem(const Problem&)> apply;
};

enum class OfflineGains { kNone, kIsmc, kLqrConsensus };

struct ScenarioKind {
  std::string controller_kind;  // e.g. "lqr_zbf_qp"
  std::string report_title;     // e.g. "LQR consensus with ZBF-QP safety"
  OfflineGains gains = OfflineGains::kNone;
  // Whether this problem runs with the offline gains (default: gains ≠ kNone).
  std::function<bool(const Problem&)> uses_gains;
  std::function<std::unique_ptr<Scenario>()> make;
  // The checks of Configure that need the problem alone (not the gains), run
  // when a problem is loaded, so that inspect and design refuse what simulate
  // would (CheckScenarioProblem). Default: Configure itself, for a kind that
  // uses no offline gains; nothing for one that does.
  std::function<void(const Problem&)> check;
  // One line from the summary (printed by `concord simulate`, shown in the report).
  std::function<std::string(const nlohmann::json& summary)> text;
  // Exit status 0 of `concord simulate` (default: the horizon was reached
  // with every signal finite).
  std::function<bool(const nlohmann::json& summary)> definite;
  // A definite finding for the report (default: `definite`).
  std::function<bool(const nlohmann::json& summary)> report_finding;
  // The report: the summary keys in its table, the nominal run's name and
  // caption (used as a prefix when variants run), the variants, and an
  // optional paragraph (HTML) before the runs.
  std::vector<std::string> report_metrics;
  // The numbers a scenario page shows first, formatted (report_value.h),
  // with their names and equations; paths into {design, simulation, inspect}.
  std::vector<KeyNumber> report_key_numbers;
  std::string nominal_name = "nominal";
  std::string nominal_caption = "As given";
  std::function<std::vector<ScenarioVariant>(const Problem&)> variants;
  // (problem, nominal summary, the design report or null)
  std::function<std::string(const Problem&, const nlohmann::json& summary, const nlohmann::json* design)> report_notes;
  // Figures of the design (e.g. Chapter 2's front), written into `dir`; their
  // names relative to it.
  std::function<std::vector<std::string>(const Problem&, const nlohmann::json* design,
                                         const std::filesystem::path& dir)>
      report_figures;
};

// Registers the kind's simulator and report section (scenario_registry.h).
bool RegisterScenario(ScenarioKind kind);
const ScenarioKind* FindScenario(const std::string& controller_kind);

}  // namespace concord::problems
