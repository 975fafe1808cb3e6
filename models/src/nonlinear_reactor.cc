#include "concord/models/nonlinear_reactor.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace concord::models {

Status NonlinearReactorParameters::Validate() const {
  for (double v : {residence_time1, residence_time2, reaction1, reaction2, volume1, volume2, recycle2, feed, f1_sine,
                   f2_x1, f2_x2}) {
    if (!std::isfinite(v)) return Status::kInvalidInput;
  }
  if (residence_time1 <= 0.0 || residence_time2 <= 0.0 || volume1 <= 0.0 || volume2 <= 0.0) {
    return Status::kInvalidInput;
  }
  return Status::kSolved;
}

NonlinearReactor::NonlinearReactor(const NonlinearReactorParameters& parameters)
    : ContinuousAgent(2, 1), p_(parameters) {
  if (p_.Validate() != Status::kSolved) {
    std::ostringstream msg;
    msg << "NonlinearReactorParameters: expects finite values with residence times and volumes > 0; got T1 = "
        << p_.residence_time1 << ", T2 = " << p_.residence_time2 << ", v1 = " << p_.volume1 << ", v2 = " << p_.volume2;
    throw std::invalid_argument(msg.str());
  }
}

void NonlinearReactor::DoDerivative(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                                    const Eigen::Ref<const Eigen::VectorXd>& u,
                                    Eigen::Ref<Eigen::VectorXd> xdot) const {
  // (4.44)
  const double f1 = p_.f1_sine * std::sin(x(0));
  const double f2 = p_.f2_x1 * x(0) + p_.f2_x2 * x(1);
  xdot(0) = -x(0) / p_.residence_time1 - p_.reaction1 * x(0) + (1.0 - p_.recycle2) / p_.volume1 * x(1) + f1;
  xdot(1) = -x(1) / p_.residence_time2 - p_.reaction2 * x(1) + p_.feed / p_.volume2 * u(0) + f2;
}

}  // namespace concord::models
