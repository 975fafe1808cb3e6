#include "concord/models/robotic_manipulator.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace concord::models {

Status RoboticManipulatorParameters::Validate() const {
  for (double v : {inertia, mass, length, gravity, disturbance_gain}) {
    if (!std::isfinite(v)) return Status::kInvalidInput;
  }
  if (inertia <= 0.0 || mass < 0.0 || length < 0.0) return Status::kInvalidInput;
  return Status::kSolved;
}

RoboticManipulatorParameters ThesisManipulatorParameters(int agent) {
  static constexpr double kM[] = {1.1, 0.9, 0.8, 1.0};
  static constexpr double km[] = {0.5, 0.6, 0.4, 0.6};
  static constexpr double kl[] = {0.85, 0.80, 0.90, 0.75};
  if (agent < 0 || agent > 3) {
    throw std::out_of_range("ThesisManipulatorParameters expects agent 0…3, got " + std::to_string(agent));
  }
  RoboticManipulatorParameters p;
  p.inertia = kM[agent];
  p.mass = km[agent];
  p.length = kl[agent];
  return p;
}

RoboticManipulator::RoboticManipulator(const RoboticManipulatorParameters& parameters)
    : ContinuousAgent(2, 1), p_(parameters) {
  if (p_.Validate() != Status::kSolved) {
    std::ostringstream msg;
    msg << "RoboticManipulatorParameters: expects finite values with inertia > 0, mass ≥ 0, length ≥ 0; got M = "
        << p_.inertia << ", m = " << p_.mass << ", l = " << p_.length << ", g = " << p_.gravity
        << ", disturbance_gain = " << p_.disturbance_gain;
    throw std::invalid_argument(msg.str());
  }
}

void RoboticManipulator::DoDerivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& u,
                                      Eigen::Ref<Eigen::VectorXd> xdot) const {
  // (3.49)
  const double d = p_.disturbance_gain * std::cos(t) * x(1);
  xdot(0) = x(1);
  xdot(1) = u(0) / p_.inertia - p_.mass / (2.0 * p_.inertia) * p_.length * p_.gravity * std::sin(x(0)) + d;
}

}  // namespace concord::models
