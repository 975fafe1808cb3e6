#include "concord/models/mimo_nonsquare_agent.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace concord::models {

Status MimoNonsquareAgentParameters::Validate() const {
  if (gain_sign != 1.0 && gain_sign != -1.0) return Status::kInvalidInput;
  if (!std::isfinite(disturbance_gain)) return Status::kInvalidInput;
  return Status::kSolved;
}

MimoNonsquareAgent::MimoNonsquareAgent(const MimoNonsquareAgentParameters& parameters)
    : ContinuousAgent(4, 3), p_(parameters) {
  if (p_.Validate() != Status::kSolved) {
    std::ostringstream msg;
    msg << "MimoNonsquareAgentParameters: expects gain_sign = ±1 and a finite disturbance_gain; got gain_sign = "
        << p_.gain_sign << ", disturbance_gain = " << p_.disturbance_gain;
    throw std::invalid_argument(msg.str());
  }
}

Eigen::Matrix<double, 2, 3> MimoNonsquareAgent::ControlGain(double t) const {
  const double a = 2.0 + 0.2 * std::sin(t);
  Eigen::Matrix<double, 2, 3> g;
  g << a, 1.0, 0.0,  //
      0.0, a, 1.0;
  return p_.gain_sign * g;
}

Eigen::Vector2d MimoNonsquareAgent::Drift(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return {0.2 * x(0) * x(0) + 0.2 * x(1) + std::sin(x(2)), std::tanh(0.5 * x(3)) + std::cos(x(0))};
}

Eigen::Vector2d MimoNonsquareAgent::Disturbance(double t) const {
  return p_.disturbance_gain * Eigen::Vector2d(1.2 * std::cos(t), std::sin(t));
}

void MimoNonsquareAgent::DoDerivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& u,
                                      Eigen::Ref<Eigen::VectorXd> xdot) const {
  // Section 5.4, case 2
  xdot(0) = x(2);
  xdot(1) = x(3);
  xdot.tail<2>() = ControlGain(t) * u + Drift(x) + Disturbance(t);
}

}  // namespace concord::models
