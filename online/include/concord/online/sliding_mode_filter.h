#pragma once
// The two-stage sliding-mode integral filter (thesis (5.19), after Chen et
// al. 2017) that replaces the derivative α̇ of a virtual control in the
// backstepping steps of Chapter 5. With ξ₁, ξ₂ ∈ ℝⁿ its states (the thesis
// calls them ζ_{i,1}, ζ_{i,2} — the same letter as the Nussbaum argument —
// and later ξ; here they are ξ only):
//
//   ξ̇₁ = −(ξ₁ − α)/ρ₁ − k₁ (ξ₁ − α)/(‖ξ₁ − α‖ + β₁)                         (5.19)
//   ξ̇₂ = −(ξ₂ − ξ̇₁)/ρ₂ − k₂ (ξ₂ − ξ̇₁)/(‖ξ₂ − ξ̇₁‖ + β₂)
//
// ξ₁ follows α, so ξ̇₁ ≈ α̇; ξ₂ is ξ̇₁ filtered once more and is the estimate
// of α̇ that the next step uses (α̇ = ξ₂ − ε, ‖ε‖ ≤ ε̄). Near convergence
// each stage is a first-order low-pass with rate a = 1/ρ + k/β (s⁻¹); far
// from it the k-term saturates at speed k (a sliding-mode-like pull).
// ‖·‖ is the Euclidean norm.
//
// The states are continuous-time and integrated by the caller. Derivative()
// never allocates or throws.
#include <Eigen/Core>
#include <string>

#include "concord/models/status.h"

namespace concord::online {

// One stage's parameters.
struct SlidingModeFilterStage {
  double rho = 1.0;   // ρ > 0, s: time constant of the linear part. Thesis: ρ₁ = ρ₂ = 1.
  double k = 20.0;    // k > 0, (units of the filtered signal)/s: the nonlinear pull. Thesis: k₁ = 20, k₂ = 30.
  double beta = 1.0;  // β > 0, units of the filtered signal: the boundary layer. Thesis: β₁ = 1, β₂ = 10.
};

struct SlidingModeFilterOptions {
  int size = 1;  // n ≥ 1, the dimension of α
  SlidingModeFilterStage stage1{1.0, 20.0, 1.0};
  SlidingModeFilterStage stage2{1.0, 30.0, 10.0};
  // kInvalidInput with `message` naming the field, value and rule.
  [[nodiscard]] Status Validate(std::string* message = nullptr) const;
};

class SlidingModeFilter {
 public:
  [[nodiscard]] Status Setup(const SlidingModeFilterOptions& options, std::string* message = nullptr);
  bool is_set_up() const { return set_up_; }
  const SlidingModeFilterOptions& options() const { return options_; }
  int size() const { return options_.size; }

  // ξ̇₁ and ξ̇₂ of (5.19) for the filtered signal α and the states ξ₁, ξ₂
  // (all of size n; the outputs too). No allocation, no checks beyond
  // assertions on sizes.
  void Derivative(const Eigen::Ref<const Eigen::VectorXd>& alpha, const Eigen::Ref<const Eigen::VectorXd>& xi1,
                  const Eigen::Ref<const Eigen::VectorXd>& xi2, Eigen::Ref<Eigen::VectorXd> xi1_dot,
                  Eigen::Ref<Eigen::VectorXd> xi2_dot) const;

  // The linear rate 1/ρ + k/β of a stage near convergence, s⁻¹.
  static double LinearRate(const SlidingModeFilterStage& s) { return 1.0 / s.rho + s.k / s.beta; }

 private:
  SlidingModeFilterOptions options_;
  bool set_up_ = false;
};

}  // namespace concord::online
