#pragma once
// The runner's part of the scenario skeleton (scenario.h): one run of a
// registered scenario kind on a problem.
//
//  1. The offline gains, when the kind uses them: read from `gains_path` (or
//     `gains_text`) through the one gains reader (a refused file is
//     InputError, exit 2), or
//     designed in process exactly as `concord design` would (a design with
//     no certified gains ends the run with status `no_certified_design`).
//  2. A fresh Scenario from the kind, configured from the problem and gains.
//  3. The loop: sampled steps, or the closed-loop integrator
//     (models/closed_loop_integration.h), with progress on the reporter;
//     a SIGINT (interrupt.h) stops it at the next step with status
//     `interrupted`, and steps 4 and 5 record what ran.
//  4. The summary: the chapter's metrics under the shared header
//     (docs/results_format.md) —
//       scenario, chapter, controller_kind, status, completed, finite,
//       horizon_s, t_reached_s, wall_time_s,
//       failure: null, or {status, time_s, agent (1-based, null), reason}
//     — plus `design` (the in-process design's report) and `gains_source`.
//  5. The chapter's time series and figures, then the summary, to the recorder.
//
// Nothing is shared between runs, so many cases can run one after another in
// one process.

#include <nlohmann/json.hpp>
#include <string>

#include "concord/problems/recorder.h"
#include "concord/problems/scenario.h"

namespace concord::problems {

class ProgressReporter;

struct ScenarioRequest {
  const Problem* problem = nullptr;
  std::string gains_path;  // "" = design in process (when the kind uses gains)
  // The gains file's contents instead of a path (read through the same
  // reader, with the same checks); used when not empty.
  std::string gains_text;
  Recorder* recorder = nullptr;          // required
  ProgressReporter* progress = nullptr;  // may be null
};

struct ScenarioOutcome {
  int exit_code = 1;  // 0: ScenarioKind::definite(summary)
  nlohmann::json summary;
  std::string text;  // one line
};

// Throws InputError for bad input (problem, gains file); run-time failures
// of the closed loop are in the summary, never exceptions.
ScenarioOutcome RunScenario(const ScenarioKind& kind, const ScenarioRequest& request);

// The problem-only checks of the problem's scenario kind (ScenarioKind::check),
// if one is registered; throws InputError as Configure would. The loader runs
// it on every problem it loads.
void CheckScenarioProblem(const Problem& p);

// A run's failure as the header writes it: null, or {status, time_s, agent
// (1-based, or null), reason}.
nlohmann::json RunFailureJson(const std::optional<models::RunFailure>& failure);

// The keys of the shared summary header, in order.
const std::vector<std::string>& SummaryHeaderKeys();

}  // namespace concord::problems
