#pragma once
// Section 5.4, case 1: the square MIMO strict-feedback agent (p = 2 blocks
// of n = 2), an instance of (5.1):
//
//   ẋ_{i,1} = x_{i,2}
//   ẋ_{i,2} = g_{i,1}(x) u_i + f_{i,1}(x) + d_{i,1}(t),      y_i = x_{i,1},
//   g_{i,1} = diag(1 + x_{i,11}², 1 + x_{i,12}²),
//   f_{i,1} = [x_{i,11} x_{i,21} + x_{i,21}², x_{i,21} x_{i,22}]ᵀ,
//   d_{i,1} = [0.2 cos 0.4t, 0.1 sin 0.3t]ᵀ,
//
// with x_{i,1} = [x_{i,11}, x_{i,12}]ᵀ, x_{i,2} = [x_{i,21}, x_{i,22}]ᵀ. The
// state vector is ordered [x_{i,11}, x_{i,12}, x_{i,21}, x_{i,22}], the
// input u_i ∈ R².

#include <Eigen/Core>

#include "concord/models/continuous_agent.h"
#include "concord/models/status.h"

namespace concord::models {

struct MimoSquareAgentParameters {
  // Multiplies g_{i,1}: +1 as printed; −1 flips this agent's control
  // direction (the unknown-control-direction case the Nussbaum gain of
  // Chapter 5 is for). Must be +1 or −1.
  double gain_sign = 1.0;
  // Multiplies d_{i,1}(t) (1 as printed, 0 = no disturbance). Finite.
  double disturbance_gain = 1.0;

  [[nodiscard]] Status Validate() const;
};

class MimoSquareAgent final : public ContinuousAgent {
 public:
  // State size 4, input size 2. Throws std::invalid_argument when the
  // parameters fail Validate().
  explicit MimoSquareAgent(const MimoSquareAgentParameters& parameters = {});
  const MimoSquareAgentParameters& parameters() const { return p_; }

  // g_{i,1}(x) (2×2, including gain_sign), f_{i,1}(x) and d_{i,1}(t) (size 2).
  Eigen::Matrix2d ControlGain(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  Eigen::Vector2d Drift(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  Eigen::Vector2d Disturbance(double t) const;

 private:
  void DoDerivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                    Eigen::Ref<Eigen::VectorXd> xdot) const override;
  MimoSquareAgentParameters p_;
};

}  // namespace concord::models
