#pragma once
// The single-link robotic manipulator of Section 3.5, thesis (3.49):
//
//   ẋ₁ = x₂
//   ẋ₂ = u(ω)/M − (m/(2M)) l g sin(x₁) + d(t),   d(t) = cos(t) x₂,
//   y  = x₁,
//
// x₁ the angular position (rad), x₂ the angular velocity (rad/s), u(ω) the
// torque delivered by the actuator after its backlash-like hysteresis (3.50)
// (see backlash_hysteresis.h): the input of this model is u, not ω.

#include <Eigen/Core>

#include "concord/models/continuous_agent.h"
#include "concord/models/status.h"

namespace concord::models {

struct RoboticManipulatorParameters {
  double inertia = 1.1;  // M, moment of inertia (the thesis writes "Nm"; kg·m² is meant), > 0
  double mass = 0.5;     // m, link mass, kg, ≥ 0
  double length = 0.85;  // l, link length, m, ≥ 0
  double gravity = 9.8;  // g, m/s² (the thesis' value)
  // d(t) = disturbance_gain·cos(t)·x₂; the thesis' d_i(t) = cos(t) x_{i,2}
  // has gain 1. 0 switches the disturbance off.
  double disturbance_gain = 1.0;

  // kInvalidInput when a value is not finite, M ≤ 0, m < 0 or l < 0.
  [[nodiscard]] Status Validate() const;
};

// The Section 3.5 parameters of manipulator `agent` ∈ {0, 1, 2, 3}
// (M, m, l) = (1.1, 0.5, 0.85), (0.9, 0.6, 0.80), (0.8, 0.4, 0.90),
// (1.0, 0.6, 0.75). Throws std::out_of_range for another index.
RoboticManipulatorParameters ThesisManipulatorParameters(int agent);

class RoboticManipulator final : public ContinuousAgent {
 public:
  // State [x₁, x₂], input [u]. Throws std::invalid_argument when the
  // parameters fail Validate().
  explicit RoboticManipulator(const RoboticManipulatorParameters& parameters = {});
  const RoboticManipulatorParameters& parameters() const { return p_; }

 private:
  void DoDerivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                    Eigen::Ref<Eigen::VectorXd> xdot) const override;
  RoboticManipulatorParameters p_;
};

}  // namespace concord::models
