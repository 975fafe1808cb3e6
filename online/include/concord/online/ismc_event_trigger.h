#pragma once
// The per-agent state event trigger of Chapter 2, (2.10):
//
//   k_{l+1} = inf { k > k_l : f_i(k) > 0 },
//   f_i(k) = e_i(k)ᵀ Ψ e_i(k) − ε x_i(k)ᵀ Ψ x_i(k),   e_i(k) = x_i(k_l) − x_i(k),
//
// with Ψ ≻ 0 (n×n, from the design of Theorem 2.1) and ε ∈ [0, 1). At an
// event agent i transmits x_i(k) and holds it as x̂_i = x_i(k_l) until the
// next event. The first Update() after Reset() is the event k_0 (nothing has
// been transmitted yet). Strict inequality as printed: f_i(k) = 0 does not
// trigger, so between events (2.11) eᵀΨe ≤ ε xᵀΨx holds.
//
// A periodic mode (every call is an event) gives the time-triggered
// comparison of Figs. 2.5–2.6.
//
// The rule differs from Chapter 3's `EventTrigger` (scalar input, relative
// plus decaying absolute threshold, ≥), hence its own class. Setup()
// validates and allocates; Update() never throws or allocates.

#include <Eigen/Core>
#include <string>

#include "concord/models/status.h"

namespace concord::online {

struct IsmcEventTriggerOptions {
  // Ψ of (2.10): n×n, symmetric (to 1e-12 relative) and positive definite
  // (Cholesky succeeds). Empty = not set (Setup() fails).
  Eigen::MatrixXd Psi;
  // ε of (2.10), dimensionless, 0 ≤ ε < 1.
  double epsilon = 0.0;
  // true: transmit at every step (time-triggered comparison, Figs. 2.5–2.6).
  bool periodic = false;

  // kSolved, or kInvalidInput with *why naming the field, its value and the rule.
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

class IsmcEventTrigger {
 public:
  // Checks the options (kInvalidInput with message() naming the field and
  // the broken rule), allocates the workspace and resets.
  [[nodiscard]] Status Setup(const IsmcEventTriggerOptions& options);

  // Forget all events: the next Update() is the event k_0.
  void Reset();

  // f_i(k) of (2.10) for the state x (size n) against the held x̂;
  // −∞ before the first event. Allocation-free; x must have size n.
  double Function(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  // Event decision at one step: fires (x̂ ← x, count + 1) when nothing has
  // been transmitted yet, in periodic mode, or when f_i(k) > 0. Returns
  // whether it fired. Returns false and changes nothing when not set up or
  // x has the wrong size (a caller bug; the controller checks before).
  bool Update(const Eigen::Ref<const Eigen::VectorXd>& x);

  bool is_set_up() const { return set_up_; }
  int state_size() const { return static_cast<int>(held_.size()); }
  const IsmcEventTriggerOptions& options() const { return options_; }
  const Eigen::VectorXd& held() const { return held_; }  // x̂_i = x_i(k_l)
  bool has_fired() const { return events_ > 0; }
  long events() const { return events_; }                 // events including k_0
  long updates() const { return updates_; }               // Update() calls since Reset()
  double last_function_value() const { return last_f_; }  // f_i at the last Update()
  const std::string& message() const { return message_; }

 private:
  IsmcEventTriggerOptions options_;
  bool set_up_ = false;
  Eigen::VectorXd held_;
  mutable Eigen::VectorXd e_, psi_e_, psi_x_;  // workspace: e_i(k), Ψ e_i(k), Ψ x_i(k)
  long events_ = 0;
  long updates_ = 0;
  double last_f_ = 0.0;
  std::string message_;
};

}  // namespace concord::online
