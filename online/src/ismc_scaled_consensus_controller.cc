#include "concord/online/ismc_scaled_consensus_controller.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace concord::online {
namespace {

std::string Size(const Eigen::MatrixXd& X) { return std::to_string(X.rows()) + "×" + std::to_string(X.cols()); }

// The parts of the options that the sliding surface and the trigger check.
IntegralSlidingSurfaceOptions SurfaceOptions(const IsmcScaledConsensusOptions& o) {
  IntegralSlidingSurfaceOptions so;
  so.A = o.model.A;
  so.A_d = o.model.A_d;
  so.B = o.model.B;
  so.M = o.M;
  so.K = o.K;
  so.update = o.surface_update;
  so.mb_identity_tolerance = o.mb_identity_tolerance;
  return so;
}

IsmcEventTriggerOptions TriggerOptions(const IsmcScaledConsensusOptions& o) {
  IsmcEventTriggerOptions to;
  to.Psi = o.Psi;
  to.epsilon = o.epsilon;
  to.periodic = o.periodic;
  return to;
}

}  // namespace

Status IsmcScaledConsensusOptions::Validate(std::string* why) const {
  const IsmcScaledConsensusOptions& o = *this;
  const Eigen::Index n = o.model.A.rows();
  const Eigen::Index m = o.model.B.cols();
  const auto fail = [why](std::string text) {
    if (why != nullptr) *why = "IsmcScaledConsensusOptions." + text;
    return Status::kInvalidInput;
  };
  if (n == 0 || o.model.A.cols() != n)
    return fail("model.A: expects a non-empty square matrix, got " + Size(o.model.A));
  if (o.model.D.rows() != n || o.model.D.cols() == 0 || !o.model.D.allFinite()) {
    return fail("model.D: expects " + std::to_string(n) + "×p (p ≥ 1) and finite, got " + Size(o.model.D));
  }
  if (o.Omega.rows() != m || o.Omega.cols() != m || !o.Omega.allFinite()) {
    return fail("Omega: expects size " + std::to_string(m) + "×" + std::to_string(m) + " and finite, got " +
                Size(o.Omega));
  }
  if (!std::isfinite(o.boundary_layer) || o.boundary_layer <= 0.0) {
    return fail("boundary_layer: φ must be finite and > 0, got " + std::to_string(o.boundary_layer));
  }
  if (!std::isfinite(o.disturbance_bound) || o.disturbance_bound < 0.0) {
    return fail("disturbance_bound: ω̄ must be finite and ≥ 0, got " + std::to_string(o.disturbance_bound));
  }
  if (o.scales.size() == 0 || !o.scales.allFinite() || (o.scales.array() == 0.0).any()) {
    return fail("scales: expects N ≥ 1 finite non-zero α_i, got " + std::to_string(o.scales.size()) + " values");
  }
  if (o.agent_index < 0 || o.agent_index >= o.scales.size()) {
    return fail("agent_index: expects 0 ≤ i < N = " + std::to_string(o.scales.size()) + ", got " +
                std::to_string(o.agent_index));
  }
  if (o.max_delay_steps < 0) return fail("max_delay_steps: must be ≥ 0, got " + std::to_string(o.max_delay_steps));
  std::string inner;
  if (SurfaceOptions(o).Validate(&inner) != Status::kSolved) return fail("model/M/K: " + inner);
  if (TriggerOptions(o).Validate(&inner) != Status::kSolved) return fail("Psi/epsilon: " + inner);
  return Status::kSolved;
}

Status IsmcScaledConsensusController::Setup(const IsmcScaledConsensusOptions& o) {
  MarkSetUp(false);
  if (o.Validate(&message_) != Status::kSolved) return Status::kInvalidInput;
  const Eigen::Index n = o.model.A.rows();
  const Eigen::Index m = o.model.B.cols();
  if (surface_.Setup(SurfaceOptions(o)) != Status::kSolved || trigger_.Setup(TriggerOptions(o)) != Status::kSolved) {
    message_ = "IsmcScaledConsensusOptions: " + surface_.message() + trigger_.message();  // not reached: validated
    return Status::kInvalidInput;
  }
  const Eigen::MatrixXd MD = o.M * o.model.D;
  rho_ = o.disturbance_bound * Eigen::JacobiSVD<Eigen::MatrixXd>(MD).singularValues()(0);  // ρ_i = ω̄‖MD‖₂
  options_ = o;
  history_ = Eigen::MatrixXd::Zero(n, o.max_delay_steps + 1);
  c_ = Eigen::VectorXd::Zero(n);
  sat_ = Eigen::VectorXd::Zero(m);
  work_ = Eigen::VectorXd::Zero(m);
  delay_steps_ = 0;
  SetSizes(static_cast<int>(n), static_cast<int>(m), static_cast<int>(n), 0);
  message_.clear();
  MarkSetUp(true);
  Reset();
  return Status::kSolved;
}

void IsmcScaledConsensusController::Reset() {
  k_ = -1;
  observed_ = false;
  transmitted_ = false;
  head_ = 0;
  history_.setZero();
  c_.setZero();
  trigger_.Reset();
}

Status IsmcScaledConsensusController::SetDelay(double delay) {
  if (!std::isfinite(delay) || delay < 0.0) return Status::kInvalidInput;
  delay_steps_ = models::RoundDelay(delay, options_.delay_rounding, options_.max_delay_steps);  // cannot throw here
  return Status::kSolved;
}

Eigen::Ref<const Eigen::VectorXd> IsmcScaledConsensusController::Delayed(int d) const {
  const int cap = static_cast<int>(history_.cols());
  d = std::clamp(d, 0, cap - 1);
  return history_.col((head_ - d + cap) % cap);
}

void IsmcScaledConsensusController::ObserveUnchecked(const Eigen::Ref<const Eigen::VectorXd>& x) {
  ++k_;
  if (k_ == 0) {
    for (Eigen::Index c = 0; c < history_.cols(); ++c) history_.col(c) = x;  // φ ≡ x_i(0)
    head_ = 0;
    surface_.Reset(x);
    trigger_.Reset();
  } else {
    head_ = (head_ + 1) % static_cast<int>(history_.cols());
    history_.col(head_) = x;
  }
  transmitted_ = trigger_.Update(x);  // (2.10)
  observed_ = true;
}

Status IsmcScaledConsensusController::Observe(const double* x) {
  if (!is_set_up() || x == nullptr || observed_) return Status::kInvalidInput;
  const Eigen::Map<const Eigen::VectorXd> xv(x, state_size());
  if (!xv.allFinite()) return Status::kInvalidInput;
  ObserveUnchecked(xv);
  return Status::kSolved;
}

Status IsmcScaledConsensusController::DoStep(const AgentInputs& in, Eigen::Ref<Eigen::VectorXd> u) {
  const int n = state_size();
  const Eigen::Map<const Eigen::VectorXd> x(in.state, n);
  if (observed_) {
    if (x != history_.col(head_)) {  // Step() must complete the step Observe() began
      SafeInput(u);
      return Status::kInvalidInput;
    }
  } else {
    ObserveUnchecked(x);
  }
  observed_ = false;

  // c_i(k) = Σ_j a_ij (α_i/α_j x̂_j − x̂_i)   (2.28)
  const double alpha_i = options_.scales(options_.agent_index);
  const Eigen::VectorXd& xhat_i = trigger_.held();
  c_.setZero();
  for (const NeighbourMessage& msg : in.neighbours) {
    if (msg.index < 0 || msg.index >= options_.scales.size() || msg.index == options_.agent_index) {
      SafeInput(u);
      return Status::kInvalidInput;
    }
    const Eigen::Map<const Eigen::VectorXd> xhat_j(msg.data, n);
    c_ += msg.weight * ((alpha_i / options_.scales(msg.index)) * xhat_j - xhat_i);
  }

  surface_.Update(x, Delayed(delay_steps_), c_, transmitted_);  // (2.4) / (2.29)
  const Eigen::VectorXd& s = surface_.s();

  // sat(s) = s/φ if ‖s‖ ≤ φ, sign(s) otherwise
  const double phi = options_.boundary_layer;
  if (s.norm() <= phi) {
    sat_ = s / phi;
  } else {
    for (Eigen::Index r = 0; r < s.size(); ++r) sat_(r) = s(r) > 0.0 ? 1.0 : (s(r) < 0.0 ? -1.0 : 0.0);
  }
  u.noalias() = options_.K * c_;  // (2.28)
  work_.noalias() = options_.Omega * s;
  u -= work_;
  u -= rho_ * sat_;
  return Status::kSolved;
}

}  // namespace concord::online
