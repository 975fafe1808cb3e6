#include "concord/models/double_integrator.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace concord::models {

Status PlanarDoubleIntegratorParameters::Validate() const {
  if (!std::isfinite(max_speed) || max_speed <= 0.0) return Status::kInvalidInput;
  if (!std::isfinite(max_acceleration) || max_acceleration <= 0.0) return Status::kInvalidInput;
  return Status::kSolved;
}

PlanarDoubleIntegrator::PlanarDoubleIntegrator(const PlanarDoubleIntegratorParameters& parameters)
    : ContinuousAgent(4, 2), p_(parameters) {
  if (p_.Validate() != Status::kSolved) {
    std::ostringstream msg;
    msg << "PlanarDoubleIntegratorParameters: expects finite max_speed > 0 and max_acceleration > 0; got "
        << p_.max_speed << " and " << p_.max_acceleration;
    throw std::invalid_argument(msg.str());
  }
}

Eigen::Matrix4d PlanarDoubleIntegrator::A() {
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  a.topRightCorner<2, 2>().setIdentity();
  return a;
}

Eigen::Matrix<double, 4, 2> PlanarDoubleIntegrator::B() {
  Eigen::Matrix<double, 4, 2> b = Eigen::Matrix<double, 4, 2>::Zero();
  b.bottomRows<2>().setIdentity();
  return b;
}

Eigen::Matrix<double, 2, 4> PlanarDoubleIntegrator::C() {
  Eigen::Matrix<double, 2, 4> c = Eigen::Matrix<double, 2, 4>::Zero();
  c.leftCols<2>().setIdentity();
  return c;
}

bool PlanarDoubleIntegrator::WithinSpeedLimit(const Eigen::Ref<const Eigen::VectorXd>& x, double tol) const {
  return x.size() == 4 && x.tail<2>().lpNorm<Eigen::Infinity>() <= p_.max_speed + tol;
}

bool PlanarDoubleIntegrator::WithinAccelerationLimit(const Eigen::Ref<const Eigen::VectorXd>& u, double tol) const {
  return u.size() == 2 && u.lpNorm<Eigen::Infinity>() <= p_.max_acceleration + tol;
}

void PlanarDoubleIntegrator::DoDerivative(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                                          const Eigen::Ref<const Eigen::VectorXd>& u,
                                          Eigen::Ref<Eigen::VectorXd> xdot) const {
  // (6.1): ṗ = v, v̇ = u
  xdot.head<2>() = x.tail<2>();
  xdot.tail<2>() = u;
}

}  // namespace concord::models
