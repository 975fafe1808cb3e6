#pragma once
// The event-triggered integral sliding-mode scaled-consensus controller of
// Chapter 2, Theorem 2.2, for agent i of (2.1):
//
//   u_i(k) = K c_i(k) − Ω s_i(k) − ρ_i sat(s_i(k)),                       (2.28)
//   c_i(k) = Σ_j a_ij (α_ij x̂_j(k) − x̂_i(k)),  α_ij = α_i / α_j,
//   ρ_i = ω̄ ‖M D‖₂,
//   sat(s) = s / φ when ‖s‖₂ ≤ φ, sign(s) (componentwise) otherwise,
//
// where x̂_i = x_i(k_l^i) is agent i's last transmitted state (event rule
// (2.10), IsmcEventTrigger) and x̂_j = x_j(k_{l'}^j) the latest state
// neighbour j transmitted (AgentInputs::neighbours; a neighbour's state is
// seen only when it is transmitted). s_i is the integral sliding surface
// (2.4)/(2.29), IntegralSlidingSurface (its header states the index
// convention; kEveryStep by default). The unknown −M D w term of (2.8) is
// not in (2.28) and not used.
//
// Choosing Ω, φ, ω̄ (not given in the thesis): with kEveryStep the surface
// obeys s(k+1) = (I − Ω) s(k) − ρ sat(s(k)) + M D w(k); inside the boundary
// layer that is s(k+1) = (I − Ω − (ρ/φ) I) s(k) + M D w(k), which contracts
// only if the spectral radius of I − Ω − (ρ/φ) I is < 1 (scalar: 0 < Ω + ρ/φ < 2).
// For the reactor (2.31) with M = (BᵀB)⁻¹Bᵀ, ‖M D‖ = 0.75, so ω̄ = 1 and
// Ω = 0.2 need φ > 0.417; with φ = 0.05 the layer amplifies s by 14.2 and
// s chatters outside it.
//
// Message: x̂_i (state_size() numbers). The delay d(k) is a real number set
// per step with SetDelay() and turned into an integer by the explicit
// `delay_rounding` rule (docs/thesis_notes.md: d(k) = |sin k| is not an integer),
// clamped to [0, max_delay_steps]; x_i(k − d(k)) comes from a ring buffer
// of the agent's own last max_delay_steps + 1 states. Before k = 0 the
// history is φ ≡ x_i(0) (the thesis_ch2.yaml choice).
//
// One step k, in this order:
//   1. Observe(x_i(k)): history push, event decision (2.10); on an event
//      x̂_i ← x_i(k) (WriteMessage() then returns it).
//   2. Step(): c_i(k) from the neighbours' latest messages and x̂_i, surface
//      update, (2.28).
// So that transmissions at k reach neighbours at k (x_j(k_{l'}^j) with
// k ≥ k_{l'}^j in (2.12)), call Observe() on every agent, exchange
// messages, then Step() on every agent. Step() without a preceding
// Observe() for this step performs it itself (neighbours then see agent
// i's event of step k only from k + 1).
//
// Setup() validates and allocates; Observe(), SetDelay() and Step() never
// throw or allocate.

#include <Eigen/Core>
#include <string>

#include "concord/models/linear_delay_agent.h"
#include "concord/online/agent_controller.h"
#include "concord/online/ismc_event_trigger.h"
#include "concord/online/sliding_surface.h"

namespace concord::online {

struct IsmcScaledConsensusOptions {
  // A (n×n), A_d (n×n), B (n×m), D (n×p) of (2.1).
  models::LinearDelayModel model;
  Eigen::MatrixXd M;               // m×n with M B = I (to surface.mb_identity_tolerance)
  Eigen::MatrixXd K;               // m×n consensus gain (Theorem 2.1)
  Eigen::MatrixXd Omega;           // Ω of (2.28), m×m, finite (Theorem 2.2 asks Ω ≻ 0; not enforced)
  Eigen::MatrixXd Psi;             // Ψ of (2.10), n×n, symmetric positive definite
  double epsilon = 0.0;            // ε of (2.10), 0 ≤ ε < 1
  double boundary_layer = 1.0;     // φ of sat(·), units of s, > 0
  double disturbance_bound = 0.0;  // ω̄ of Assumption 2.2 (‖w_i(k)‖ ≤ ω̄), ≥ 0
  Eigen::VectorXd scales;          // α_1 … α_N, finite and non-zero
  int agent_index = 0;             // i, 0 ≤ i < N
  int max_delay_steps = 0;         // τ_M as an integer number of steps, ≥ 0
  // How SetDelay()'s real d becomes an integer (then clamped to [0, τ_M]).
  models::DelayRounding delay_rounding = models::DelayRounding::kNearest;
  SlidingSurfaceUpdate surface_update = SlidingSurfaceUpdate::kEveryStep;
  bool periodic = false;                // transmit every step (Figs. 2.5–2.6) instead of (2.10)
  double mb_identity_tolerance = 1e-9;  // max |(M B − I)_ij| accepted

  // kSolved, or kInvalidInput with *why naming the field, its value (size)
  // and the rule, including those of the sliding surface and the trigger.
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

class IsmcScaledConsensusController final : public AgentController {
 public:
  // Checks every field (kInvalidInput, message() names the field and rule),
  // allocates all workspace. The controller is then at "k = −1": the next
  // Observe()/Step() is k = 0 and takes x_i(0) from its state.
  [[nodiscard]] Status Setup(const IsmcScaledConsensusOptions& options);

  // Back to k = −1 (events, surface and history forgotten).
  void Reset();

  // The real delay d(k) ≥ 0 for the coming step (kept until changed; 0 at
  // Setup). kInvalidInput (delay unchanged) for a negative or non-finite d.
  [[nodiscard]] Status SetDelay(double delay);

  // Phase 1 of step k (see the header comment): x = x_i(k), state_size()
  // numbers. kInvalidInput when not set up, x is null or not finite, or
  // Observe() was already called for this step.
  [[nodiscard]] Status Observe(const double* x);

  double rho() const { return rho_; }                          // ρ_i = ω̄ ‖M D‖₂
  int delay_steps() const { return delay_steps_; }             // integer d(k) in use
  long step_count() const { return k_ + 1; }                   // completed Observe() calls since Reset()
  bool transmitted_this_step() const { return transmitted_; }  // event at the last Observe()
  const IsmcEventTrigger& trigger() const { return trigger_; }
  const IntegralSlidingSurface& surface() const { return surface_; }
  const Eigen::VectorXd& consensus_term() const { return c_; }  // c_i(k) of the last Step()
  // x_i(k − d) for 0 ≤ d ≤ τ_M from the history (d clamped into that range).
  Eigen::Ref<const Eigen::VectorXd> Delayed(int d) const;
  const std::string& message() const { return message_; }

 private:
  Status DoStep(const AgentInputs& in, Eigen::Ref<Eigen::VectorXd> u) override;
  void DoWriteMessage(Eigen::Ref<Eigen::VectorXd> message) const override { message = trigger_.held(); }
  void ObserveUnchecked(const Eigen::Ref<const Eigen::VectorXd>& x);

  IsmcScaledConsensusOptions options_;
  IsmcEventTrigger trigger_;
  IntegralSlidingSurface surface_;
  double rho_ = 0.0;
  int delay_steps_ = 0;
  long k_ = -1;
  bool observed_ = false;  // Observe() done for the step Step() will complete
  bool transmitted_ = false;
  int head_ = 0;
  Eigen::MatrixXd history_;  // n × (τ_M + 1) ring buffer; column head_ = x_i(k)
  Eigen::VectorXd c_, sat_, work_;
  std::string message_;
};

}  // namespace concord::online
