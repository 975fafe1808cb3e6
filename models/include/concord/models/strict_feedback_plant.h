#pragma once
// A single-input agent in the parametric strict-feedback form (3.1) of
// Chapter 3 (Sun 2022, Ch. 3, (3.1)):
//
//   ẋ_q = x_{q+1} + φ_q(x̄_q)ᵀ θ,            q = 1 … n−1,
//   ẋ_n = b u + φ_n(x)ᵀ θ + d(t, x),          y = x_1,
//
// with θ ∈ ℝᵖ the true parameters, b ≠ 0 the input gain and d a bounded
// disturbance. For agents of orders other than the manipulator's (whose own
// model is models::RoboticManipulator), e.g. problems/data/ch3_third_order.yaml.
//
// The regressor is a plain callable on doubles. The Chapter 3 controller
// needs the same φ on automatic-differentiation scalars as well
// (online/adaptive_backstepping_regressor.h); online::MakeStrictFeedbackPlant
// (online/adaptive_backstepping_network.h) builds this plant from one of its
// regressors, so plant and controller share one φ.

#include <Eigen/Core>
#include <functional>

#include "concord/models/continuous_agent.h"

namespace concord::models {

class StrictFeedbackPlant final : public ContinuousAgent {
 public:
  // Largest p = dim θ (the regressor writes into a fixed stack buffer).
  static constexpr int kMaxParameters = 16;
  // phi ← φ_q(x̄_q) (p numbers) for q = 1 … n; x holds x_1 … x_n. φ_q may read
  // x[0 … q−1] only (strict feedback). Must not throw.
  using Regressor = std::function<void(int q, const double* x, double* phi)>;
  // d(t, x) of the last row; empty = 0.
  using Disturbance = std::function<double(double t, const Eigen::Ref<const Eigen::VectorXd>& x)>;

  // State size n = order, input size 1. Throws std::invalid_argument when
  // order < 1, the regressor is empty, θ has more than kMaxParameters entries
  // or a non-finite one, or b is zero or not finite.
  StrictFeedbackPlant(int order, Regressor regressor, Eigen::VectorXd theta, double b, Disturbance disturbance = {});

  int order() const { return state_size(); }
  int parameter_count() const { return static_cast<int>(theta_.size()); }
  const Eigen::VectorXd& theta() const { return theta_; }
  double b() const { return b_; }

 private:
  void DoDerivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                    Eigen::Ref<Eigen::VectorXd> xdot) const override;

  Regressor regressor_;
  Eigen::VectorXd theta_;
  double b_;
  Disturbance disturbance_;
};

}  // namespace concord::models
