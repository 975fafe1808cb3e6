#include "concord/online/agent_controller.h"

#include <cmath>

namespace concord::online {
namespace {

bool AllFinite(const double* p, int n) {
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(p[k])) return false;
  }
  return true;
}

}  // namespace

void AgentController::SetSizes(int state_size, int input_size, int message_size, int leader_size) {
  state_size_ = state_size;
  input_size_ = input_size;
  message_size_ = message_size;
  leader_size_ = leader_size;
}

Status AgentController::Step(const AgentInputs& in, Eigen::Ref<Eigen::VectorXd> u) {
  if (u.size() != input_size_) return Status::kInvalidInput;  // cannot even write a safe input
  bool ok = set_up_ && in.state != nullptr && std::isfinite(in.time_s) && AllFinite(in.state, state_size_);
  for (const NeighbourMessage& m : in.neighbours) {
    if (!ok) break;
    ok = m.data != nullptr && std::isfinite(m.weight) && m.weight >= 0.0 && AllFinite(m.data, message_size_);
  }
  if (ok && in.leader_weight != 0.0) {
    ok = std::isfinite(in.leader_weight) && in.leader_weight > 0.0 &&
         (leader_size_ == 0 || (in.leader != nullptr && AllFinite(in.leader, leader_size_)));
  }
  if (!ok) {
    SafeInput(u);
    return Status::kInvalidInput;
  }
  const Status s = DoStep(in, u);
  if (!u.allFinite()) {
    SafeInput(u);
    return Status::kNumericalFailure;
  }
  return s;
}

}  // namespace concord::online
