#pragma once
// Fault-tolerant leader-follower consensus under an asymmetric output
// constraint with RBF neural networks and a single parameter estimator
// (thesis Chapter 4, Section 4.3), for agent i of a strict-feedback network
// (4.1) of order n ≥ 2:
//
//   ẋ_k = x_{k+1} + f_k(x̄_k) (k < n),  ẋ_n = g u^F + f_n(x̄_n),  y = x_1,
//   u^F = ρ(t) ω + h(t)  (actuator fault (4.3)),  −k_a < x_1 < k_b  (4.2).
//
// Per step, with χ, ψ from (4.4), (4.7) (OutputConstraintTransform), γ_r the
// leader's y_r mapped by the same transformation, d = Σ_j a_ij, h = d + b:
//
//   z_1 = Σ_j a_ij (χ − χ_j) + b (χ − γ_r)                                   (4.6)
//   α_1 = [−θ̂ z_1 ‖φ_1‖²/(2μ²) − c_1 z_1 − z_1/2 + Σ_j a_ij ψ_j x_{j,2}] / (h ψ)  (4.14)
//   z_k = x_k − α_{k−1}                                                       (4.6)
//   α_k = −c_k z_k − C_k − z_k/2 − θ̂ z_k ‖φ_k‖²/(2μ²),  2 ≤ k ≤ n−1   (4.18), (4.22)
//   v   =  c_n z_n + C_n + z_n/2 + θ̂ z_n ‖φ_n‖²/(2μ²)                        (4.26)
//   ω   = −sgn(g) z_n ϑ̂² v² / √(z_n² ϑ̂² v² + ϵ²)                             (4.31)
//   θ̂̇  = Σ_k z_k² ‖φ_k‖²/(2μ) − κ θ̂                                         (4.13)
//   ϑ̂̇  = τ z_n v − δ ϑ̂                                                       (4.33)
//
// with the coupling terms C_2 = h ψ z_1 (4.18) and C_k = z_{k−1} for k ≥ 3
// (4.22). For n = 2, (4.26) prints C_n = z_{n−1} = z_1, but the cross term
// that V̇_1 (4.15) leaves is h ψ z_1 z_2, which only C_2 = h ψ z_1 cancels (as
// (4.18) does for n ≥ 3). `last_step_coupling` selects which: the default is
// the one the proof needs; kAsPrinted reproduces (4.26) literally.
//
// RBF inputs (Section 4.3.2): Z_1 = [x_1, x̄_{j,1}, y_r] ∈ ℝ³ and
// Z_k = [x_1, …, x_k, α_{k−1}] ∈ ℝ^{k+1}. The thesis writes "x_{j,1}" as if
// agent i had one in-neighbour; here x̄_{j,1} = Σ_j a_ij x_{j,1} / d is the
// weighted mean over the in-neighbours (y_r itself when d = 0), and an agent
// that does not hear the leader (b = 0) puts x̄_{j,1} in place of y_r (it has
// no y_r; the term it approximates, b γ̇_r, is then zero anyway).
//
// Messages: each agent transmits [x_1, χ(x_1), ψ(x_1), x_2] (message_size 4),
// which is everything (4.6) and (4.14) need from in-neighbours. The leader
// signal is y_r (leader_size 1).
//
// The estimates θ̂, ϑ̂ are continuous-time states: the simulator integrates
// them with the plant (SetEstimates() before Step(), EstimateDerivatives()
// after it). Setup() checks and allocates; Step() never allocates or throws.
// When the own output has left the constraint set, the leader's output is
// outside it, or the agent hears nobody (h = 0), Step() returns a status and
// the safe input ω = 0, and last_step() says why.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "concord/models/status.h"
#include "concord/online/agent_controller.h"
#include "concord/online/output_constraint_transform.h"
#include "concord/online/rbf_network.h"

namespace concord::online {

enum class LastStepCoupling {
  kLyapunovConsistent,  // C_n = h ψ z_1 for n = 2 (cancels the cross term of (4.15)); z_{n−1} for n ≥ 3
  kAsPrinted,           // C_n = z_{n−1} always, as (4.26) is printed
};

struct RbfnnFaultTolerantControllerOptions {
  // System order n ≥ 2 (the example of Section 4.4 has n = 2).
  int order = 2;
  // The agent's own output constraint −ka < x_1 < kb and k̄_a, k̄_b of (4.4).
  // Thesis Section 4.4: ka = 2.2, kb = 2, k̄_a = k̄_b = −0.2.
  OutputConstraintTransformOptions constraint{.ka = 2.2, .kb = 2.0, .ka_bar = -0.2, .kb_bar = -0.2};
  // Gains c_{i,1}, …, c_{i,n} (size n, each > 0). Thesis: c_1 = 16, c_2 = 11.
  Eigen::VectorXd c = Eigen::Vector2d(16.0, 11.0);
  double mu = 1.0;        // μ_i > 0 of (4.13)–(4.26). Thesis: 1.
  double tau = 1.0;       // τ_i > 0 of (4.33). Thesis: 1.
  double kappa = 0.01;    // κ_i ≥ 0, leakage of (4.13), 1/s. Thesis: 0.01.
  double delta = 0.01;    // δ_i ≥ 0, leakage of (4.33), 1/s. Thesis: 0.01.
  double epsilon = 0.01;  // ϵ_i > 0 of (4.31) (units of ω). Thesis: 0.01.
  // sgn(g_i) ∈ {−1, +1}: the known sign of the control gain (Assumption 4.3).
  double gain_sign = 1.0;
  // Layout and width of every step's network; input_size is set per step
  // (3 for step 1, k + 1 for step k ≥ 2). Thesis: 41 nodes on the diagonal
  // of [−2, 2]^l, width 0.1 (RbfNetworkOptions' defaults).
  RbfNetworkOptions rbf;
  LastStepCoupling last_step_coupling = LastStepCoupling::kLyapunovConsistent;
  // Initial estimates θ̂_i(0) ≥ 0 and ϑ̂_i(0) (not given by the thesis; ϑ̂
  // estimates 1/λ_i > 0, so a positive start is natural).
  double theta_hat0 = 0.0;
  double vartheta_hat0 = 1.0;

  [[nodiscard]] Status Validate(std::string* message = nullptr) const;
};

// What the last Step() computed (for logging and figures).
struct RbfnnStepDiagnostics {
  Status status = Status::kInvalidInput;
  bool output_inside = false;  // −ka < x_1 < kb
  double margin = 0.0;         // min(x_1 + ka, kb − x_1)
  double chi = 0.0, psi = 0.0, gamma_r = 0.0;
  double v = 0.0;                 // (4.26)
  double omega = 0.0;             // (4.31), the designed input
  double theta_hat_dot = 0.0;     // (4.13)
  double vartheta_hat_dot = 0.0;  // (4.33)
  const char* reason = "";        // why the step failed ("" on success)
};

class RbfnnFaultTolerantController final : public AgentController {
 public:
  static constexpr int kMessageX1 = 0;
  static constexpr int kMessageChi = 1;
  static constexpr int kMessagePsi = 2;
  static constexpr int kMessageX2 = 3;
  static constexpr int kMessageSize = 4;

  // Checks the options and allocates (kInvalidInput with `message`).
  [[nodiscard]] Status Setup(const RbfnnFaultTolerantControllerOptions& options, std::string* message = nullptr);
  const RbfnnFaultTolerantControllerOptions& options() const { return options_; }
  const OutputConstraintTransform& transform() const { return transform_; }
  const RbfNetwork& network(int step) const { return networks_[step]; }  // step 0 … n−1

  // The message this agent sends for state x (n numbers): [x_1, χ, ψ, x_2];
  // χ, ψ are NaN when x_1 is outside the constraint set. No allocation.
  void ComputeMessage(const double* state, Eigen::Ref<Eigen::VectorXd> message) const;

  // The adaptive states θ̂_i (4.13), ϑ̂_i (4.33).
  void SetEstimates(double theta_hat, double vartheta_hat) {
    theta_hat_ = theta_hat;
    vartheta_hat_ = vartheta_hat;
  }
  double theta_hat() const { return theta_hat_; }
  double vartheta_hat() const { return vartheta_hat_; }
  // θ̂̇, ϑ̂̇ at the last Step() (zero when it failed).
  void EstimateDerivatives(double* theta_hat_dot, double* vartheta_hat_dot) const {
    *theta_hat_dot = last_.theta_hat_dot;
    *vartheta_hat_dot = last_.vartheta_hat_dot;
  }

  const RbfnnStepDiagnostics& last_step() const { return last_; }
  // z_{i,1}, …, z_{i,n} (4.6), α_{i,1}, …, α_{i,n−1}, and ‖φ_k(Z_k)‖² at the last Step().
  const Eigen::VectorXd& z() const { return z_; }
  const Eigen::VectorXd& alpha() const { return alpha_; }
  const Eigen::VectorXd& phi_squared_norms() const { return phi2_; }

 private:
  Status DoStep(const AgentInputs& in, Eigen::Ref<Eigen::VectorXd> u) override;
  void DoWriteMessage(Eigen::Ref<Eigen::VectorXd> message) const override;
  Status Fail(const char* reason, Status status);

  RbfnnFaultTolerantControllerOptions options_;
  OutputConstraintTransform transform_;
  std::vector<RbfNetwork> networks_;
  Eigen::VectorXd z_, alpha_, phi2_, zin_, last_state_;
  double theta_hat_ = 0.0;
  double vartheta_hat_ = 1.0;
  RbfnnStepDiagnostics last_;
};

}  // namespace concord::online
