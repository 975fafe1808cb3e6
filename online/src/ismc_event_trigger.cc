#include "concord/online/ismc_event_trigger.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "concord/models/options_check.h"

namespace concord::online {

Status IsmcEventTriggerOptions::Validate(std::string* why) const {
  models::OptionsCheck check("IsmcEventTriggerOptions", why);
  const Eigen::Index n = Psi.rows();
  check
      .Rule(n > 0 && Psi.cols() == n, "Psi", "be a non-empty square matrix",
            std::to_string(n) + "×" + std::to_string(Psi.cols()))
      .Rule(Psi.allFinite(), "Psi", "be finite", "a non-finite entry");
  if (check.ok()) {
    const double asym = (Psi - Psi.transpose()).cwiseAbs().maxCoeff();
    check.Rule(asym <= 1e-12 * std::max(1.0, Psi.cwiseAbs().maxCoeff()), "Psi", "be symmetric",
               "max |Ψ − Ψᵀ| = " + models::OptionsCheck::Format(asym));
  }
  if (check.ok()) {
    check.Rule(Eigen::LLT<Eigen::MatrixXd>(Psi).info() == Eigen::Success, "Psi", "be positive definite",
               "a failed Cholesky factorisation");
  }
  return check.InRange("epsilon", epsilon, 0.0, true, 1.0, false).status();
}

Status IsmcEventTrigger::Setup(const IsmcEventTriggerOptions& options) {
  set_up_ = false;
  if (options.Validate(&message_) != Status::kSolved) return Status::kInvalidInput;
  const Eigen::Index n = options.Psi.rows();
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
