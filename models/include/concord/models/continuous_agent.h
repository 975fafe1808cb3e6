#pragma once
// A continuous-time agent ẋ = f(t, x, u): the common face of the nonlinear
// agent models of Chapters 3–6 (robotic manipulator (3.49), reactor (4.44),
// MIMO strict-feedback agents of Section 5.4, double integrator (6.1)), so
// that simulators and the integrators (ode.h) can treat them alike.

#include <Eigen/Core>

#include "concord/models/ode.h"

namespace concord::models {

class ContinuousAgent {
 public:
  virtual ~ContinuousAgent() = default;

  int state_size() const { return state_size_; }
  int input_size() const { return input_size_; }

  // ẋ = f(t, x, u) into `xdot` (size n). Sizes are checked on every call
  // (cheap): throws std::invalid_argument "expects x of size 2, got 3".
  // Allocation-free.
  void Derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                  Eigen::Ref<Eigen::VectorXd> xdot) const;
  // Convenience form returning ẋ (allocates).
  Eigen::VectorXd Derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& u) const;

 protected:
  ContinuousAgent(int state_size, int input_size);

 private:
  virtual void DoDerivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                            const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> xdot) const = 0;

  int state_size_;
  int input_size_;
};

// ẋ = f(t, x, u(t)) as an OdeRhs, with the input read at every call from
// `*input` (size m; held constant by the caller over a control period, or
// updated between steps). The agent and the input must outlive the result.
OdeRhs WithHeldInput(const ContinuousAgent& agent, const Eigen::VectorXd* input);

}  // namespace concord::models
