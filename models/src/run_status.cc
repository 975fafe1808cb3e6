#include "concord/models/run_status.h"

namespace concord::models {

const char* RunStatusWord(RunStatus s) {
  switch (s) {
    case RunStatus::kCompleted:
      return "completed";
    case RunStatus::kConstraintViolated:
      return "constraint_violated";
    case RunStatus::kNonFinite:
      return "non_finite";
    case RunStatus::kIntegrationFailed:
      return "integration_failed";
    case RunStatus::kControllerFailed:
      return "controller_failed";
    case RunStatus::kIterationLimit:
      return "iteration_limit";
    case RunStatus::kNoCertifiedDesign:
      return "no_certified_design";
    case RunStatus::kInterrupted:
      return "interrupted";
  }
  return "unknown";
}

}  // namespace concord::models
