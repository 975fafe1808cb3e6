#include "concord/models/strict_feedback_plant.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace concord::models {

StrictFeedbackPlant::StrictFeedbackPlant(int order, Regressor regressor, Eigen::VectorXd theta, double b,
                                         Disturbance disturbance)
    : ContinuousAgent(order >= 1 ? order : 1, 1),
      regressor_(std::move(regressor)),
      theta_(std::move(theta)),
      b_(b),
      disturbance_(std::move(disturbance)) {
  if (order < 1) throw std::invalid_argument("StrictFeedbackPlant: expects order >= 1, got " + std::to_string(order));
  if (!regressor_) throw std::invalid_argument("StrictFeedbackPlant: expects a regressor");
  if (theta_.size() > kMaxParameters) {
    throw std::invalid_argument("StrictFeedbackPlant: expects theta of size <= " + std::to_string(kMaxParameters) +
                                ", got " + std::to_string(theta_.size()));
  }
  if (!theta_.allFinite()) throw std::invalid_argument("StrictFeedbackPlant: expects theta finite");
  if (!(std::isfinite(b_) && b_ != 0.0)) throw std::invalid_argument("StrictFeedbackPlant: expects b finite and != 0");
}

void StrictFeedbackPlant::DoDerivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                       const Eigen::Ref<const Eigen::VectorXd>& u,
                                       Eigen::Ref<Eigen::VectorXd> xdot) const {
  const int n = order();
  double phi[kMaxParameters];
  for (int q = 1; q <= n; ++q) {
    regressor_(q, x.data(), phi);
    double s = 0.0;
    for (int r = 0; r < theta_.size(); ++r) s += phi[r] * theta_[r];
    xdot[q - 1] = (q < n ? x[q] : b_ * u[0] + (disturbance_ ? disturbance_(t, x) : 0.0)) + s;  // (3.1)
  }
}

}  // namespace concord::models
