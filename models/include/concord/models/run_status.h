#pragma once
// How a closed-loop run ended: one list of words for every scenario and
// every loop (docs/results_format.md), and where and why it stopped early.

#include <limits>
#include <string>

namespace concord::models {

enum class RunStatus {
  kCompleted,           // the horizon was reached
  kConstraintViolated,  // a state or output constraint was reached (a located finding, not a crash)
  kNonFinite,           // a signal became non-finite (a finite-time escape)
  kIntegrationFailed,   // the integrator could not continue (step underflow, no step meets the tolerance)
  kControllerFailed,    // a controller or plant step reported a failure
  kIterationLimit,      // a step or event budget ran out (e.g. Zeno-like event bursts)
  kNoCertifiedDesign,   // the method needs certified offline gains and the design found none
  kInterrupted,         // stopped on request (SIGINT) before the horizon; what ran is recorded
};

// "completed", "constraint_violated", "non_finite", "integration_failed",
// "controller_failed", "iteration_limit", "no_certified_design", "interrupted".
const char* RunStatusWord(RunStatus s);

// Where and why a run stopped before its horizon.
struct RunFailure {
  RunStatus status = RunStatus::kControllerFailed;
  double time_s = std::numeric_limits<double>::quiet_NaN();
  int agent = -1;  // 0-based; −1 when no single agent is to blame
  std::string reason;
};

}  // namespace concord::models
