#pragma once
// The nonlinear state transformation for a time-varying asymmetric output
// constraint −k_a(t) < x < k_b(t) (thesis (5.3)–(5.5); the constant case is
// (4.4), (4.7), see output_constraint_transform.h):
//
//   χ = (k_a x + k̄_a) / (2(k_a + x)) + (k_b x − k̄_b) / (2(k_b − x))          (5.3)
//   χ̇ = ψ ẋ + ω                                                              (5.4)
//   ψ = ∂χ/∂x = (k_a² − k̄_a) / (2(k_a + x)²) + (k_b² − k̄_b) / (2(k_b − x)²)
//   ω = ∂χ/∂k_a k̇_a + ∂χ/∂k_b k̇_b
//     = (x² − k̄_a) k̇_a / (2(k_a + x)²) − (x² − k̄_b) k̇_b / (2(k_b − x)²)
//
// With k_a + k_b > 0, k_a² > k̄_a and k_b² > k̄_b (Assumption 5.5, (4.5)), ψ > 0
// on the open interval and χ maps (−k_a, k_b) one-to-one onto ℝ: χ → −∞ as
// x ↓ −k_a, χ → +∞ as x ↑ k_b, and χ → x as k_a = k_b → ∞ (L'Hôpital, the
// "constrained and unconstrained cases uniformly" remark). The inverse solves
// the quadratic (2χ + k_b − k_a) x² + (2 k_a k_b − k̄_a − k̄_b − 2χ(k_b − k_a)) x
// + (k̄_a k_b − k̄_b k_a − 2χ k_a k_b) = 0 for its root inside the interval.
//
// Embedded-code contract: nothing here allocates or throws; a state outside
// the open constraint set is reported (`inside = false`, NaN values), never
// mapped.

#include <limits>
#include <string>

#include "concord/models/status.h"

namespace concord::online {

// The bounds of −k_a(t) < x < k_b(t) at one instant, with their rates.
struct ConstraintBounds {
  double ka = 0.0;      // k_a(t): the lower bound is −k_a
  double kb = 0.0;      // k_b(t): the upper bound
  double ka_dot = 0.0;  // k̇_a(t), 1/s
  double kb_dot = 0.0;  // k̇_b(t), 1/s
};

// χ, its partial derivatives and the distance to the bounds at one point.
struct TransformedOutput {
  bool inside = false;  // −k_a < x < k_b (strictly); everything below is NaN when false
  double chi = std::numeric_limits<double>::quiet_NaN();    // χ (5.3)
  double psi = std::numeric_limits<double>::quiet_NaN();    // ψ = ∂χ/∂x (5.4)
  double omega = std::numeric_limits<double>::quiet_NaN();  // ω = ∂χ/∂t (5.4)
  // min(x + k_a, k_b − x): the distance to the nearer bound (negative
  // outside; not NaN outside unless x is NaN).
  double margin = std::numeric_limits<double>::quiet_NaN();
};

struct TimeVaryingConstraintTransformOptions {
  // The design constants k̄_a, k̄_b of (5.3). Finite. Every bound given to
  // Evaluate() must satisfy k_a² − k̄_a ≥ `min_gap` and k_b² − k̄_b ≥ min_gap
  // (Assumption 5.5's ε_2, ε_3), and k_a + k_b ≥ min_gap (ε_1).
  double ka_bar = 0.0;
  double kb_bar = 0.0;
  // The ε_1 = ε_2 = ε_3 of Assumption 5.5 checked at every evaluation (> 0).
  double min_gap = 1e-9;

  // kInvalidInput (with `message` naming the field, value and rule) or kSolved.
  [[nodiscard]] Status Validate(std::string* message = nullptr) const;
};

class TimeVaryingConstraintTransform {
 public:
  // Checks the options (kInvalidInput with `message`); the transform is
  // usable only after kSolved.
  [[nodiscard]] Status Setup(const TimeVaryingConstraintTransformOptions& options, std::string* message = nullptr);
  bool is_set_up() const { return set_up_; }
  const TimeVaryingConstraintTransformOptions& options() const { return options_; }

  // The bounds satisfy Assumption 5.5 (k_a + k_b, k_a² − k̄_a, k_b² − k̄_b
  // all ≥ min_gap, all finite).
  bool BoundsAdmissible(const ConstraintBounds& bounds) const;

  // χ, ψ, ω and the margin at x for these bounds. `inside` is false when x
  // is not strictly inside, the bounds are not admissible, the transform is
  // not set up or anything is not finite.
  TransformedOutput Evaluate(double x, const ConstraintBounds& bounds) const;

  // χ alone (NaN when Evaluate() would report inside = false).
  double Chi(double x, const ConstraintBounds& bounds) const { return Evaluate(x, bounds).chi; }

  // The x ∈ (−k_a, k_b) with χ(x) = chi: the root of the quadratic in the
  // header comment, polished by safeguarded Newton steps. ±∞ maps to the
  // bound; NaN when chi is NaN or the bounds are not admissible. For |χ| so
  // large that x rounds onto a bound, the nearest double inside is returned.
  double Inverse(double chi, const ConstraintBounds& bounds) const;

 private:
  TimeVaryingConstraintTransformOptions options_;
  bool set_up_ = false;
};

}  // namespace concord::online
