#pragma once
// The nonlinear state transformation for a constant asymmetric output
// constraint −k_a < x < k_b (thesis Section 4.3.1):
//
//   χ = (k_a x + k̄_a) / (2(k_a + x)) + (k_b x − k̄_b) / (2(k_b − x))          (4.4)
//   χ̇ = ψ ẋ,  ψ = (k_a² − k̄_a) / (2(k_a + x)²) + (k_b² − k̄_b) / (2(k_b − x)²)  (4.7)
//
// under (4.5): k_a² > k̄_a, k_b² > k̄_b (and k_a + k_b > 0 so that the set is
// not empty). χ maps the open set (−k_a, k_b) one-to-one onto ℝ (ψ > 0),
// χ → ∓∞ at the bounds, χ → x as k_a = k_b → ∞. The same map, evaluated at
// the leader's output y_r, is the γ_r of (4.6).
//
// The time-invariant special case of TimeVaryingConstraintTransform ((5.3),
// k̇_a = k̇_b = 0, so ω = 0). Nothing allocates or throws after Setup().

#include <string>

#include "concord/models/status.h"
#include "concord/online/time_varying_constraint_transform.h"

namespace concord::online {

struct OutputConstraintTransformOptions {
  // The constraint −ka < x < kb (finite, ka + kb > 0). Thesis Section 4.4:
  // ka = 2.2, kb = 2.
  double ka = 1.0;
  double kb = 1.0;
  // k̄_a, k̄_b of (4.4); (4.5) requires ka² − ka_bar > 0 and kb² − kb_bar > 0.
  // Thesis Section 4.4: both −0.2.
  double ka_bar = 0.0;
  double kb_bar = 0.0;

  // kInvalidInput (with `message` naming the field, value and broken rule) or kSolved.
  [[nodiscard]] Status Validate(std::string* message = nullptr) const;
};

class OutputConstraintTransform {
 public:
  [[nodiscard]] Status Setup(const OutputConstraintTransformOptions& options, std::string* message = nullptr);
  bool is_set_up() const { return core_.is_set_up(); }
  const OutputConstraintTransformOptions& options() const { return options_; }

  // −ka < x < kb, strictly (false for NaN).
  bool Contains(double x) const { return x > -options_.ka && x < options_.kb; }
  // min(x + ka, kb − x): distance to the nearer bound, negative outside.
  double Margin(double x) const { return Evaluate(x).margin; }

  // χ (4.4), ψ (4.7) (ω = 0) and the margin; `inside` false (NaN values)
  // when x is not strictly inside or not finite.
  TransformedOutput Evaluate(double x) const { return core_.Evaluate(x, bounds_); }
  double Chi(double x) const { return Evaluate(x).chi; }
  double Psi(double x) const { return Evaluate(x).psi; }
  // x with χ(x) = chi (see TimeVaryingConstraintTransform::Inverse).
  double Inverse(double chi) const { return core_.Inverse(chi, bounds_); }

 private:
  OutputConstraintTransformOptions options_;
  ConstraintBounds bounds_;
  TimeVaryingConstraintTransform core_;
};

}  // namespace concord::online
