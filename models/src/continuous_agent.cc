#include "concord/models/continuous_agent.h"

#include <stdexcept>
#include <string>

namespace concord::models {
namespace {

void CheckSize(const char* what, Eigen::Index got, int expected) {
  if (got != expected) {
    throw std::invalid_argument(std::string("ContinuousAgent::Derivative expects ") + what + " of size " +
                                std::to_string(expected) + ", got " + std::to_string(got));
  }
}

}  // namespace

ContinuousAgent::ContinuousAgent(int state_size, int input_size) : state_size_(state_size), input_size_(input_size) {
  if (state_size < 1 || input_size < 1) {
    throw std::invalid_argument("ContinuousAgent expects state and input sizes ≥ 1, got " + std::to_string(state_size) +
                                " and " + std::to_string(input_size));
  }
}

void ContinuousAgent::Derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> xdot) const {
  CheckSize("x", x.size(), state_size_);
  CheckSize("u", u.size(), input_size_);
  CheckSize("xdot", xdot.size(), state_size_);
  DoDerivative(t, x, u, xdot);
}

Eigen::VectorXd ContinuousAgent::Derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                            const Eigen::Ref<const Eigen::VectorXd>& u) const {
  Eigen::VectorXd xdot(state_size_);
  Derivative(t, x, u, xdot);
  return xdot;
}

OdeRhs WithHeldInput(const ContinuousAgent& agent, const Eigen::VectorXd* input) {
  if (input == nullptr) throw std::invalid_argument("WithHeldInput: null input");
  return [&agent, input](double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) {
    agent.Derivative(t, x, *input, xdot);
  };
}

}  // namespace concord::models
