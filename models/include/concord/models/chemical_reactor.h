#pragma once
// The two-stage chemical reactor with delayed recycle streams of Section 2.4
// (Li et al. 2020), thesis (2.30):
//
//   ẋ = [ −1/θ₁ − k₁   (1 − R₂)/V₁ ] x + [ 0       0      ] x(t − d(t))
//       [ 0            −1/θ₂ − k₂  ]     [ R₁/V₂   R₂/V₂  ]
//     + [ 0 ; F₂/V₂ ] u + [ δ₁ ; δ₂ ] w,
//
// and its first-order (forward Euler / first-order Taylor) discretisation
// with sampling period T, thesis (2.31):
//
//   x(k+1) = (I + T A) x(k) + T A_d x(k − d(k)) + T B u(k) + T D w(k).
//
// With the Section 2.4 parameters and T = 0.1 s the discretisation gives
// A = [−0.91 0.7; 0 −0.725]; the thesis prints 0.65 in the (1,2) entry
// (and −0.73 for −0.725): docs/thesis_notes.md. Both are available: the computed model
// from DiscretiseFirstOrder() and the printed one, PrintedReactorModel231().

#include <Eigen/Core>

#include "concord/models/linear_delay_agent.h"

namespace concord::models {

// Physical parameters of (2.30); defaults are the Section 2.4 values. The
// thesis states no units (residence times θ and reaction constants k must
// share a time unit; volumes V and feed rate F a volume unit).
struct ChemicalReactorParameters {
  double theta1 = 10.0;  // residence time of reactor 1 (θ₁ > 0)
  double theta2 = 4.0;   // residence time of reactor 2 (θ₂ > 0)
  double k1 = 19.0;      // reaction constant of reactor 1
  double k2 = 17.0;      // reaction constant of reactor 2
  double R1 = 0.5;       // recycle flow rate 1
  double R2 = 0.3;       // recycle flow rate 2
  double V1 = 0.1;       // volume of reactor 1 (> 0)
  double V2 = 0.5;       // volume of reactor 2 (> 0)
  double F2 = 0.6;       // feed rate ("F_i = 0.6" in the thesis; only F₂ enters (2.30))
  double delta1 = 0.5;   // disturbance amplitude δ₁
  double delta2 = 0.9;   // disturbance amplitude δ₂

  // kInvalidInput when a value is not finite or θ₁, θ₂, V₁, V₂ ≤ 0.
  [[nodiscard]] Status Validate() const;
};

// The continuous-time matrices (A, A_d, B, D) of (2.30): 2×2, 2×2, 2×1,
// 2×1. Throws std::invalid_argument when the parameters fail Validate(),
// naming the field.
LinearDelayModel ChemicalReactorContinuous(const ChemicalReactorParameters& parameters = {});

// First-order discretisation (2.31) of a continuous delayed model with
// sampling period T (s, finite and > 0): (I + T A, T A_d, T B, T D). The
// delay is carried over unchanged (a delay of d(t) = d(k)·T). Throws
// std::invalid_argument for a bad T or a model that fails Check().
LinearDelayModel DiscretiseFirstOrder(const LinearDelayModel& continuous, double sample_period_s);

// (2.31) exactly as printed in the thesis: A = [−0.91 0.65; 0 −0.73],
// A_d = [0 0; 0.1 0.06], B = [0; 0.12], D = [0.05; 0.09].
LinearDelayModel PrintedReactorModel231();

// The sampling period of Section 2.4, s.
inline constexpr double kReactorSamplePeriod231 = 0.1;

}  // namespace concord::models
