#pragma once
// The planar double integrator of Chapter 6, thesis (6.1):
//
//   ẋ_i = A x_i + B u_i,   y_i = C x_i,
//   x_i = [p_iᵀ, v_iᵀ]ᵀ ∈ R⁴ (position m, velocity m/s), u_i ∈ R² (acceleration m/s²),
//   A = [0 I₂; 0 0],  B = [0; I₂],
//
// with the limits ‖v_i‖∞ ≤ β_i and ‖u_i‖∞ ≤ α_i. The thesis does not print
// C; we take the positions, C = [I₂ 0] (what the motion-capture system of
// Section 6.4 measures). The leader (6.2) is ẋ_r = A x_r.

#include <Eigen/Core>

#include "concord/models/continuous_agent.h"
#include "concord/models/status.h"

namespace concord::models {

struct PlanarDoubleIntegratorParameters {
  double max_speed = 0.5;         // β_i, m/s, per axis (‖v‖∞), > 0 (Section 6.4 value)
  double max_acceleration = 1.0;  // α_i, m/s², per axis (‖u‖∞), > 0 (Section 6.4 value)

  [[nodiscard]] Status Validate() const;
};

class PlanarDoubleIntegrator final : public ContinuousAgent {
 public:
  // State size 4, input size 2. Throws std::invalid_argument when the
  // parameters fail Validate().
  explicit PlanarDoubleIntegrator(const PlanarDoubleIntegratorParameters& parameters = {});
  const PlanarDoubleIntegratorParameters& parameters() const { return p_; }

  static Eigen::Matrix4d A();              // [0 I; 0 0]
  static Eigen::Matrix<double, 4, 2> B();  // [0; I]
  static Eigen::Matrix<double, 2, 4> C();  // [I 0] (our choice, see above)

  // ‖v‖∞ ≤ β (+ tol) and ‖u‖∞ ≤ α (+ tol).
  bool WithinSpeedLimit(const Eigen::Ref<const Eigen::VectorXd>& x, double tol = 0.0) const;
  bool WithinAccelerationLimit(const Eigen::Ref<const Eigen::VectorXd>& u, double tol = 0.0) const;

 private:
  void DoDerivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                    Eigen::Ref<Eigen::VectorXd> xdot) const override;
  PlanarDoubleIntegratorParameters p_;
};

}  // namespace concord::models
