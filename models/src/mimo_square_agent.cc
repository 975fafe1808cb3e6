#include "concord/models/mimo_square_agent.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace concord::models {

Status MimoSquareAgentParameters::Validate() const {
  if (gain_sign != 1.0 && gain_sign != -1.0) return Status::kInvalidInput;
  if (!std::isfinite(disturbance_gain)) return Status::kInvalidInput;
  return Status::kSolved;
}

MimoSquareAgent::MimoSquareAgent(const MimoSquareAgentParameters& parameters) : ContinuousAgent(4, 2), p_(parameters) {
  if (p_.Validate() != Status::kSolved) {
    std::ostringstream msg;
    msg << "MimoSquareAgentParameters: expects gain_sign = ±1 and a finite disturbance_gain; got gain_sign = "
        << p_.gain_sign << ", disturbance_gain = " << p_.disturbance_gain;
    throw std::invalid_argument(msg.str());
  }
}

Eigen::Matrix2d MimoSquareAgent::ControlGain(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::Matrix2d g = Eigen::Matrix2d::Zero();
  g(0, 0) = p_.gain_sign * (1.0 + x(0) * x(0));
  g(1, 1) = p_.gain_sign * (1.0 + x(1) * x(1));
  return g;
}

Eigen::Vector2d MimoSquareAgent::Drift(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return {x(0) * x(2) + x(2) * x(2), x(2) * x(3)};
}

Eigen::Vector2d MimoSquareAgent::Disturbance(double t) const {
  return p_.disturbance_gain * Eigen::Vector2d(0.2 * std::cos(0.4 * t), 0.1 * std::sin(0.3 * t));
}

void MimoSquareAgent::DoDerivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                   const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> xdot) const {
  // Section 5.4, case 1
  xdot(0) = x(2);
  xdot(1) = x(3);
  xdot.tail<2>() = ControlGain(x) * u + Drift(x) + Disturbance(t);
}

}  // namespace concord::models
