#include "concord/models/ode.h"

#include <sstream>

namespace concord::models {

std::string_view IntegrationStopName(IntegrationStop stop) {
  switch (stop) {
    case IntegrationStop::kReachedEnd:
      return "reached_end";
    case IntegrationStop::kStoppedByObserver:
      return "stopped_by_observer";
    case IntegrationStop::kStepSizeUnderflow:
      return "step_size_underflow";
    case IntegrationStop::kNonFiniteState:
      return "non_finite_state";
    case IntegrationStop::kMaxSteps:
      return "max_steps";
  }
  return "unknown";
}

std::string IntegrationResult::Summary() const {
  std::ostringstream out;
  out << StatusName(status) << " (" << IntegrationStopName(stop) << ") at t = " << t_reached << " s after " << steps
      << " steps, " << rhs_evaluations << " f evaluations";
  if (jacobian_evaluations > 0) out << ", " << jacobian_evaluations << " Jacobians";
  if (!message.empty()) out << ": " << message;
  return out.str();
}

}  // namespace concord::models
