#include "concord/online/ismc_event_trigger.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

namespace concord::online {

Status IsmcEventTrigger::Setup(const IsmcEventTriggerOptions& options) {
  set_up_ = false;
  const Eigen::Index n = options.Psi.rows();
  if (n == 0 || options.Psi.cols() != n) {
    message_ = "IsmcEventTriggerOptions.Psi: expects a non-empty square matrix, got " + std::to_string(n) + "×" +
               std::to_string(options.Psi.cols());
    return Status::kInvalidInput;
  }
  if (!options.Psi.allFinite()) {
    message_ = "IsmcEventTriggerOptions.Psi: has a non-finite entry";
    return Status::kInvalidInput;
  }
  const double asym = (options.Psi - options.Psi.transpose()).cwiseAbs().maxCoeff();
  if (asym > 1e-12 * std::max(1.0, options.Psi.cwiseAbs().maxCoeff())) {
    message_ = "IsmcEventTriggerOptions.Psi: must be symmetric, max |Ψ − Ψᵀ| = " + std::to_string(asym);
    return Status::kInvalidInput;
  }
  Eigen::LLT<Eigen::MatrixXd> llt(options.Psi);
  if (llt.info() != Eigen::Success) {
    message_ = "IsmcEventTriggerOptions.Psi: must be positive definite (Cholesky failed)";
    return Status::kInvalidInput;
  }
  if (!std::isfinite(options.epsilon) || options.epsilon < 0.0 || options.epsilon >= 1.0) {
    message_ = "IsmcEventTriggerOptions.epsilon: must satisfy 0 ≤ ε < 1, got " + std::to_string(options.epsilon);
    return Status::kInvalidInput;
  }
  options_ = options;
  held_ = Eigen::VectorXd::Zero(n);
  e_ = Eigen::VectorXd::Zero(n);
  psi_e_ = Eigen::VectorXd::Zero(n);
  psi_x_ = Eigen::VectorXd::Zero(n);
  message_.clear();
  set_up_ = true;
  Reset();
  return Status::kSolved;
}

void IsmcEventTrigger::Reset() {
  held_.setZero();
  events_ = 0;
  updates_ = 0;
  last_f_ = 0.0;
}

double IsmcEventTrigger::Function(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (events_ == 0) return -std::numeric_limits<double>::infinity();
  e_.noalias() = held_ - x;  // e_i(k) = x_i(k_l) − x_i(k)
  psi_e_.noalias() = options_.Psi * e_;
  psi_x_.noalias() = options_.Psi * x;
  return e_.dot(psi_e_) - options_.epsilon * x.dot(psi_x_);  // (2.10)
}

bool IsmcEventTrigger::Update(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (!set_up_ || x.size() != held_.size()) return false;
  ++updates_;
  last_f_ = Function(x);
  const bool fire = events_ == 0 || options_.periodic || last_f_ > 0.0;
  if (fire) {
    held_ = x;
    ++events_;
  }
  return fire;
}

}  // namespace concord::online
