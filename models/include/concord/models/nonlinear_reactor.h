#pragma once
// The networked two-stage chemical reactor of Section 4.4 (Li et al. 2021),
// thesis (4.44), a strict-feedback agent of the form (4.1):
//
//   ẋ₁ = −x₁/T₁ − C₁ x₁ + ((1 − R₂)/v₁) x₂ + f₁(x₁),       f₁ = 0.6 sin x₁
//   ẋ₂ = −x₂/T₂ − C₂ x₂ + (g/v₂) u^F + f₂(x₁, x₂),         f₂ = x₁ + 0.1 x₂
//   y  = x₁,
//
// x₁, x₂ chemical compositions, u^F the output of the (possibly faulty)
// actuator (4.3) — see actuator_fault.h: the input of this model is u^F.

#include <Eigen/Core>

#include "concord/models/continuous_agent.h"
#include "concord/models/status.h"

namespace concord::models {

// Defaults are the Section 4.4 values (no units are stated).
struct NonlinearReactorParameters {
  double residence_time1 = 5.0;  // T₁ > 0
  double residence_time2 = 5.0;  // T₂ > 0
  double reaction1 = 0.3;        // C₁
  double reaction2 = 0.2;        // C₂
  double volume1 = 0.5;          // v₁ > 0
  double volume2 = 0.5;          // v₂ > 0
  double recycle2 = 0.5;         // R₂
  double feed = 0.5;             // g (the feed rate, control coefficient)
  // f₁ = f1_sine·sin x₁, f₂ = f2_x1·x₁ + f2_x2·x₂ (the thesis' unknown
  // functions, 0.6, 1 and 0.1).
  double f1_sine = 0.6;
  double f2_x1 = 1.0;
  double f2_x2 = 0.1;

  // kInvalidInput when a value is not finite or T₁, T₂, v₁, v₂ ≤ 0.
  [[nodiscard]] Status Validate() const;
};

class NonlinearReactor final : public ContinuousAgent {
 public:
  // State [x₁, x₂], input [u^F]. Throws std::invalid_argument when the
  // parameters fail Validate().
  explicit NonlinearReactor(const NonlinearReactorParameters& parameters = {});
  const NonlinearReactorParameters& parameters() const { return p_; }

 private:
  void DoDerivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                    Eigen::Ref<Eigen::VectorXd> xdot) const override;
  NonlinearReactorParameters p_;
};

}  // namespace concord::models
