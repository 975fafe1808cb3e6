#pragma once
// The discrete-time integral sliding surface of Chapter 2, (2.4) and its
// event-triggered form (2.29), for one agent of (2.1):
//
//   s_i(k) = M x_i(k) − M x_i(0) + b_i(k),   b_i(0) = 0,
//   b_i(k) = b_i(k−1) − σ_i(k−1),
//   σ_i(k) = (MA − M) x_i(k) + M A_d x_i(k − d(k)) + M B K c_i(k),
//   c_i(k) = Σ_j a_ij (α_ij x̂_j(k) − x̂_i(k))   (the consensus term of (2.28)),
//
// M ∈ ℝ^{m×n} with M B = I, K ∈ ℝ^{m×n}. docs/thesis_notes.md: (2.29) mixes time
// indices, so the update rule is an explicit option:
//
// * kEveryStep (default) — (2.4) evaluated every step, with the consensus term
//   built from the *transmitted* states x̂ (the same c_i(k) the control (2.28)
//   uses) and the agent's own measured x_i(k), x_i(k − d(k)). This is the
//   reading under which the proof of Theorem 2.2 holds exactly: with (2.28),
//   s_i(k+1) − s_i(k) = M D w_i(k) − Ω s_i(k) − ρ_i sat(s_i(k)).
// * kAtEvents — (2.29) as printed: s_i and b_i change only at agent i's event
//   instants k_l; at k_l, b ← b − σ_i(k_{l−1}) and s = M x_i(k_l) − M x_i(0) + b,
//   where σ_i(k_{l−1}) was evaluated at the previous event with x_i(k_{l−1}),
//   x_i(k_{l−1} − d(k_{l−1})) and the consensus term at k_{l−1}. The printed
//   x_i(k_{l−1} − d(k)) (delay of the current step applied at the previous
//   event) is replaced by d(k_{l−1}): the state k_{l−1} − d(k) may be older than
//   any bounded history holds. Between events s_i is held.
//
// Setup() validates and allocates; Reset() and Update() never throw or allocate.

#include <Eigen/Core>
#include <string>

#include "concord/models/status.h"

namespace concord::online {

enum class SlidingSurfaceUpdate {
  kEveryStep,  // (2.4) every step with transmitted neighbour states (proof of Theorem 2.2)
  kAtEvents,   // (2.29) as printed: only at agent i's events
};

struct IntegralSlidingSurfaceOptions {
  Eigen::MatrixXd A;    // n×n of (2.1)
  Eigen::MatrixXd A_d;  // n×n of (2.1)
  Eigen::MatrixXd B;    // n×m of (2.1)
  Eigen::MatrixXd M;    // m×n, ‖M B − I‖_max ≤ mb_identity_tolerance
  Eigen::MatrixXd K;    // m×n consensus gain (Theorem 2.1)
  SlidingSurfaceUpdate update = SlidingSurfaceUpdate::kEveryStep;
  // Setup() rejects M when max |(M B − I)_ij| exceeds this (dimensionless).
  double mb_identity_tolerance = 1e-9;

  // kSolved, or kInvalidInput with *why naming the field, its value (size)
  // and the rule: sizes consistent with n = A.rows() ≥ 1, m = B.cols() ≥ 1,
  // finite entries, mb_identity_tolerance ≥ 0, max |M B − I| ≤ it.
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

class IntegralSlidingSurface {
 public:
  // Checks sizes, finiteness and M B = I (kInvalidInput with message()),
  // precomputes MA − M, M A_d, M B K and allocates.
  [[nodiscard]] Status Setup(const IntegralSlidingSurfaceOptions& options);

  // Starts at k = 0 with x_i(0) = x0 (size n): b = 0, s = 0, no σ pending.
  void Reset(const Eigen::Ref<const Eigen::VectorXd>& x0);

  // One step k ≥ 0 (the first call after Reset() is k = 0, x must equal x0).
  // x = x_i(k), x_delayed = x_i(k − d(k)), consensus = c_i(k) (each size n),
  // event = whether agent i transmitted at k (ignored by kEveryStep).
  // kEveryStep: b ← b − σ(k−1) (k ≥ 1), s = M x − M x0 + b, then σ(k) is stored.
  // kAtEvents: only when event: b ← b − σ(k_{l−1}) (l ≥ 1), s = M x − M x0 + b,
  // σ(k_l) stored. Returns false (nothing changed) on a size mismatch.
  bool Update(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& x_delayed,
              const Eigen::Ref<const Eigen::VectorXd>& consensus, bool event);

  const Eigen::VectorXd& s() const { return s_; }          // s_i(k), size m
  const Eigen::VectorXd& b() const { return b_; }          // b_i(k), size m
  const Eigen::VectorXd& sigma() const { return sigma_; }  // last stored σ_i, size m
  bool is_set_up() const { return set_up_; }
  int state_size() const { return static_cast<int>(MA_minus_M_.cols()); }
  int input_size() const { return static_cast<int>(MA_minus_M_.rows()); }
  const std::string& message() const { return message_; }

 private:
  bool set_up_ = false;
  SlidingSurfaceUpdate update_ = SlidingSurfaceUpdate::kEveryStep;
  Eigen::MatrixXd M_, MA_minus_M_, MA_d_, MBK_;
  Eigen::VectorXd Mx0_, s_, b_, sigma_, work_;
  bool sigma_pending_ = false;
  std::string message_;
};

}  // namespace concord::online
