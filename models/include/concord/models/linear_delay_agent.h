#pragma once
// The discrete-time linear agent with a time-varying state delay and a
// disturbance, thesis (2.1):
//
//   x(k+1) = A x(k) + A_d x(k − d(k)) + B u(k) + D w(k),
//   x ∈ Rⁿ, u ∈ Rᵐ, w ∈ Rᵖ, d(k) ∈ {0, …, τ_M},
//   x(k) = φ(k) on k ∈ [−τ_M, 0].
//
// The agent keeps the last τ_M + 1 states in a fixed-capacity ring buffer
// allocated at construction; Step() allocates nothing.

#include <Eigen/Core>

#include "concord/models/status.h"

namespace concord::models {

// The matrices of (2.1): A (n×n), A_d (n×n), B (n×m), D (n×p).
struct LinearDelayModel {
  Eigen::MatrixXd A;
  Eigen::MatrixXd A_d;
  Eigen::MatrixXd B;
  Eigen::MatrixXd D;

  int state_size() const { return static_cast<int>(A.rows()); }
  int input_size() const { return static_cast<int>(B.cols()); }
  int disturbance_size() const { return static_cast<int>(D.cols()); }

  // Throws std::invalid_argument naming the matrix and the sizes ("expects
  // A_d of size 2×2, got 2×3") or the first non-finite entry.
  void Check() const;
};

// How a real delay d (e.g. |sin k| in Section 2.4) becomes the integer
// delay of (2.1). The thesis does not say (docs/thesis_notes.md): an explicit option.
enum class DelayRounding {
  kFloor,    // ⌊d⌋
  kNearest,  // nearest integer, halves away from zero
  kCeil,     // ⌈d⌉
};

// The integer delay for a real d ≥ 0 under `rule`, clamped to
// [0, max_delay]. Throws std::invalid_argument for a negative or non-finite
// d and for max_delay < 0.
int RoundDelay(double delay, DelayRounding rule, int max_delay);

class LinearDelayAgent {
 public:
  // Checks the model (LinearDelayModel::Check) and max_delay = τ_M ≥ 0, and
  // allocates the history of τ_M + 1 states, all zero (φ ≡ 0). Throws
  // std::invalid_argument.
  LinearDelayAgent(LinearDelayModel model, int max_delay);

  // φ ≡ x0 on [−τ_M, 0]; k = 0. Throws std::invalid_argument for a wrong size
  // or non-finite values.
  void Reset(const Eigen::Ref<const Eigen::VectorXd>& x0);
  // φ given column by column: history is n × (τ_M + 1), column j = x(j − τ_M),
  // so the last column is x(0). Throws std::invalid_argument.
  void ResetHistory(const Eigen::Ref<const Eigen::MatrixXd>& history);

  // One step of (2.1) with delay d(k) = `delay`: x(k+1) from x(k),
  // x(k − delay), u(k), w(k); then k ← k + 1. Allocation-free. Returns
  // kSolved; kInvalidInput (state unchanged) for a wrong size of u or w,
  // non-finite u or w, or delay ∉ [0, τ_M]; kNumericalFailure when the new
  // state is not finite (it is stored anyway, so the caller can inspect it).
  [[nodiscard]] Status Step(const Eigen::Ref<const Eigen::VectorXd>& u, const Eigen::Ref<const Eigen::VectorXd>& w,
                            int delay);

  // x(k).
  Eigen::Ref<const Eigen::VectorXd> state() const { return Delayed(0); }
  // x(k − d) for 0 ≤ d ≤ τ_M (before k = τ_M this reaches into φ). Throws
  // std::out_of_range for d outside [0, τ_M].
  Eigen::Ref<const Eigen::VectorXd> Delayed(int d) const;

  long k() const { return k_; }
  int max_delay() const { return max_delay_; }
  const LinearDelayModel& model() const { return model_; }

 private:
  LinearDelayModel model_;
  int max_delay_ = 0;
  long k_ = 0;
  int head_ = 0;             // column of history_ holding x(k)
  Eigen::MatrixXd history_;  // n × (τ_M + 1) ring buffer
  Eigen::VectorXd next_;     // workspace for x(k+1)
};

}  // namespace concord::models
