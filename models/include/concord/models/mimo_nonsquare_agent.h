#pragma once
// Section 5.4, case 2: the non-square MIMO strict-feedback agent (two
// outputs, three inputs), an instance of (5.1) with g_{i,p} ∈ R^{2×3}:
//
//   ẋ_{i,1} = x_{i,2}
//   ẋ_{i,2} = g_{i,1}(t) u_i + f_{i,1}(x) + d_{i,1}(t),      y_i = x_{i,1},
//   g_{i,1} = [2 + 0.2 sin t, 1, 0; 0, 2 + 0.2 sin t, 1],
//   f_{i,1} = [0.2 x_{i,11}² + 0.2 x_{i,12} + sin x_{i,21},
//              (e^{x_{i,22}} − 1)/(e^{x_{i,22}} + 1) + cos x_{i,11}]ᵀ,
//   d_{i,1} = [1.2 cos t, sin t]ᵀ.
//
// State ordered [x_{i,11}, x_{i,12}, x_{i,21}, x_{i,22}], input u_i ∈ R³.
// (e^s − 1)/(e^s + 1) is evaluated as tanh(s/2), which is the same function
// and does not overflow. The factorisation g = g_{p1} g_{p2} of Assumption
// 5.7 belongs to the controller (Chapter 5), not to this model.
// Case 2 is stiff in closed loop (docs/thesis_notes.md): integrate it with
// AdaptiveMethod::kRosenbrock4.

#include <Eigen/Core>

#include "concord/models/continuous_agent.h"
#include "concord/models/status.h"

namespace concord::models {

struct MimoNonsquareAgentParameters {
  // Multiplies g_{i,1}: ±1 (see MimoSquareAgentParameters::gain_sign).
  double gain_sign = 1.0;
  // Multiplies d_{i,1}(t) (1 as printed). Finite.
  double disturbance_gain = 1.0;

  [[nodiscard]] Status Validate() const;
};

class MimoNonsquareAgent final : public ContinuousAgent {
 public:
  // State size 4, input size 3. Throws std::invalid_argument when the
  // parameters fail Validate().
  explicit MimoNonsquareAgent(const MimoNonsquareAgentParameters& parameters = {});
  const MimoNonsquareAgentParameters& parameters() const { return p_; }

  // g_{i,1}(t) (2×3, including gain_sign), f_{i,1}(x) and d_{i,1}(t).
  Eigen::Matrix<double, 2, 3> ControlGain(double t) const;
  Eigen::Vector2d Drift(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  Eigen::Vector2d Disturbance(double t) const;

 private:
  void DoDerivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                    Eigen::Ref<Eigen::VectorXd> xdot) const override;
  MimoNonsquareAgentParameters p_;
};

}  // namespace concord::models
