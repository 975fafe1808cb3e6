#pragma once
// Adaptive leader-follower consensus of MIMO strict-feedback agents (5.1)
// with unknown control directions (Nussbaum gains) and time-varying
// asymmetric output constraints (thesis Chapter 5, Section 5.3), for agent i
// of order p ≥ 2 with n outputs and l ≥ n inputs:
//
//   ẋ_m = g_m(x̄_m) x_{m+1} + f_m(x̄_m) + d_m(t)  (m < p),  ẋ_p = g_p u + f_p + d_p,  y = x_1,
//   −k_{a,k}(t) < x_{1k} < k_{b,k}(t)  (5.2),   x_m ∈ ℝⁿ, u ∈ ℝˡ.
//
// Per step, with χ, ψ, ω from (5.3)–(5.5) (TimeVaryingConstraintTransform,
// one per output entry), η_r the leader's y_r mapped the same way (5.7),
// h = d + b (d = Σ_j a_ij):
//
//   z_1 = Σ_j a_ij (χ_1 − χ_{j,1}) + b (χ_1 − η_r)                               (5.6)
//   v_1 = κ_1 + ½‖ψ_1‖² + ½ + ½ θ̂_1 ‖φ_1(Z_1)‖²                                   (5.13)
//   α_1 = N(ζ_1) v_1 z_1,   ζ̇_1 = v_1 ‖z_1‖²,   θ̂̇_1 = ½λ_1 ‖z_1‖² ‖φ_1‖² − μ_1 θ̂_1
//   z_m = x_m − α_{m−1},  2 ≤ m ≤ p
//   v_m = κ_m + 3/2 + ½ θ̂_m ‖φ_m(Z_m)‖² + ½ ‖ξ̂_m‖²                                (step m, (5.24))
//   α_m = N(ζ_m) v_m z_m (m < p),  ζ̇_m = v_m ‖z_m‖²,  θ̂̇_m = ½λ_m ‖z_m‖² ‖φ_m‖² − μ_m θ̂_m
//   u   = N(ζ_p) v_p z_p                              square gain, l = n          (5.24)
//   u   = N(ζ_p) g_{p1}ᵀ v_p z_p / ‖g_{p1}‖           non-square, g_p = g_{p1} g_{p2}  (5.28)
//
// ξ̂_m is the estimate of α̇_{m−1} from the sliding-mode filter (5.19)
// (SlidingModeFilter) driven by α_{m−1}: its second state ξ₂. The filter
// of α_{m−1} uses the stage parameters (ρ, k, β) with indices m−1 (stage 1)
// and m (stage 2), which for p = 2 is exactly (5.19) with indices 1, 2.
// ‖ψ_1‖ is the spectral norm of diag(ψ_{11}, …, ψ_{1n}) = max_k |ψ_{1k}|;
// ‖g_{p1}‖ the spectral norm (largest singular value), computed at setup.
//
// RBF inputs (Section 5.3.2): Z_1 = [x_1, ω_1, η_r] ∈ ℝ³ⁿ;
// Z_2 = [ψ_{11..1n}, η_r, x_1, x_2] ∈ ℝ⁴ⁿ when 2 < p (the printed step 2);
// Z_m = [x_1, …, x_m] ∈ ℝᵐⁿ otherwise (steps m ≥ 3 and the last step p,
// so for p = 2 the last step's Z_2 = [x_1, x_2]). An agent that does not
// hear the leader (b = 0) puts the weighted mean of its in-neighbours' χ_j
// in place of η_r.
//
// Names: ζ_m is the Nussbaum argument (the thesis also writes ζ for the
// filter states of (5.19); those are ξ here).
//
// Adaptive states, integrated by the simulator with the plant
// (SetAdaptiveState() before Step(), AdaptiveStateDerivative() after it),
// in this order (adaptive_state_size() = 2p + 2n(p − 1) numbers):
//   [ζ_1 … ζ_p, θ̂_1 … θ̂_p, ξ₁(α_1), ξ₂(α_1), …, ξ₁(α_{p−1}), ξ₂(α_{p−1})].
// InitialAdaptiveState(): ζ_m(0) = nussbaum.zeta0, θ̂_m(0) = theta_hat0, the
// filters at zero (the thesis gives no filter start).
//
// Messages: each agent transmits [x_1, χ_1] (message_size 2n); the leader
// signal is y_r (leader_size n). Setup() checks and allocates; Step() never
// allocates or throws. When the own output or the leader's is outside the
// constraint set, the agent hears nobody (h = 0), or a number (N(ζ) for
// e^{ζ²} at large ζ, a neighbour's χ) is not finite, Step() returns
// kNumericalFailure or kInvalidInput with u = 0, the derivatives of the
// adaptive states are zero, and last_step().reason says why.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "concord/models/status.h"
#include "concord/models/time_function.h"
#include "concord/online/agent_controller.h"
#include "concord/online/nussbaum_gain.h"
#include "concord/online/rbf_network.h"
#include "concord/online/sliding_mode_filter.h"
#include "concord/online/time_varying_constraint_transform.h"

namespace concord::online {

struct NussbaumMimoControllerOptions {
  int order = 2;    // p ≥ 2 (Section 5.4: 2)
  int outputs = 2;  // n ≥ 1 (Section 5.4: 2)
  int inputs = 2;   // l ≥ n (case 1: 2, case 2: 3); l > n needs g_p1
  // The bounds −k_a(t) < x_{1k} < k_b(t) per output entry (size n each) and
  // the constants k̄_a, k̄_b of (5.3) (size n). Case 1 (5.32):
  // k_a = [0.2 sin 0.2t + 0.7, −0.2 sin 0.3t + 0.4], k_b = [0.2 cos 0.2t + 1,
  // 0.2 cos 0.2t + 0.8], k̄_a = k̄_b = [−0.2, −0.2].
  std::vector<models::TimeFunction> ka;
  std::vector<models::TimeFunction> kb;
  Eigen::VectorXd ka_bar;
  Eigen::VectorXd kb_bar;
  // Assumption 5.5's ε_1 = ε_2 = ε_3, checked at every evaluation (> 0).
  double min_gap = 1e-9;
  // N(ζ) and ζ(0) (the same for every step m). Thesis: ζ² sin ζ, ζ(0) = 3.1π.
  NussbaumGainOptions nussbaum;
  // κ_m, λ_m, μ_m (size p, each > 0). Case 1: κ = 6, 6; λ = 1, 1; μ = 0.1, 0.1.
  Eigen::VectorXd kappa;
  Eigen::VectorXd lambda;
  Eigen::VectorXd mu;
  // Filter parameters ρ_m, k_m, β_m (size p, each > 0), see the header
  // comment. Case 1: ρ = 1, 1; k = 20, 30; β = 1, 10.
  Eigen::VectorXd filter_rho;
  Eigen::VectorXd filter_k;
  Eigen::VectorXd filter_beta;
  // Every step's network: layout, nodes, range, width (input_size is set per
  // step). Case 1: 61 nodes on the diagonal of [−3, 3]^l, width 0.1.
  RbfNetworkOptions rbf;
  // The known full-row-rank factor g_{p1} (n × l) of g_p = g_{p1} g_{p2}
  // (Assumption 5.7). Empty for the square law (5.24) (then l = n);
  // required when l > n.
  Eigen::MatrixXd g_p1;
  // θ̂_m(0) ≥ 0 (the thesis gives none).
  double theta_hat0 = 0.0;
  [[nodiscard]] Status Validate(std::string* message = nullptr) const;
};

// What the last Step() computed (for logging, figures and tests).
struct NussbaumMimoStepDiagnostics {
  Status status = Status::kInvalidInput;
  const char* reason = "not stepped";  // why the step failed ("" on success)
  double min_margin = 0.0;             // min_k min(x_{1k} + k_a, k_b − x_{1k})
  double h = 0.0;                      // d + b
};

class NussbaumMimoController final : public AgentController {
 public:
  // Checks the options and allocates (kInvalidInput with `message`).
  [[nodiscard]] Status Setup(const NussbaumMimoControllerOptions& options, std::string* message = nullptr);
  const NussbaumMimoControllerOptions& options() const { return options_; }
  const NussbaumGain& nussbaum() const { return nussbaum_; }
  const RbfNetwork& network(int step) const { return networks_[step]; }  // step 0 … p−1
  const SlidingModeFilter& filter(int m) const { return filters_[m]; }   // filter of α_{m+1}, m = 0 … p−2
  bool square() const { return options_.g_p1.size() == 0; }
  double g_p1_norm() const { return g_p1_norm_; }

  // The bounds at time t for output entry k.
  ConstraintBounds Bounds(int k, double t) const;
  // [x_1, χ(x_1)] for state x (p·n numbers) at time t; χ is NaN for an
  // entry outside its bounds. No allocation.
  void ComputeMessage(double t, const double* state, Eigen::Ref<Eigen::VectorXd> message) const;

  int adaptive_state_size() const { return static_cast<int>(adaptive_.size()); }
  void InitialAdaptiveState(Eigen::Ref<Eigen::VectorXd> state) const;
  void SetAdaptiveState(const Eigen::Ref<const Eigen::VectorXd>& state) { adaptive_ = state; }
  const Eigen::VectorXd& adaptive_state() const { return adaptive_; }
  // d/dt of the adaptive state at the last Step() (zero when it failed).
  const Eigen::VectorXd& AdaptiveStateDerivative() const { return adaptive_dot_; }

  // Offsets into the adaptive state.
  int zeta_index(int m) const { return m; }
  int theta_index(int m) const { return options_.order + m; }
  int filter_index(int m) const { return 2 * options_.order + 2 * options_.outputs * m; }  // ξ₁ of α_{m+1}

  const NussbaumMimoStepDiagnostics& last_step() const { return last_; }
  // At the last Step(): z_m (n × p, column m−1), α_m (n × (p−1)), v_m, N(ζ_m),
  // ‖φ_m(Z_m)‖² (size p), χ_1, ψ_1, ω_1, η_r (size n).
  const Eigen::MatrixXd& z() const { return z_; }
  const Eigen::MatrixXd& alpha() const { return alpha_; }
  const Eigen::VectorXd& v() const { return v_; }
  const Eigen::VectorXd& gains() const { return n_; }
  const Eigen::VectorXd& phi_squared_norms() const { return phi2_; }
  const Eigen::VectorXd& chi() const { return chi_; }
  const Eigen::VectorXd& psi() const { return psi_; }
  const Eigen::VectorXd& omega() const { return omega_; }
  const Eigen::VectorXd& eta_r() const { return eta_r_; }

 private:
  Status DoStep(const AgentInputs& in, Eigen::Ref<Eigen::VectorXd> u) override;
  void DoWriteMessage(Eigen::Ref<Eigen::VectorXd> message) const override;
  Status Fail(const char* reason, Status status);
  int RbfInputSize(int m) const;

  NussbaumMimoControllerOptions options_;
  std::vector<TimeVaryingConstraintTransform> transforms_;
  NussbaumGain nussbaum_;
  std::vector<RbfNetwork> networks_;
  std::vector<SlidingModeFilter> filters_;
  double g_p1_norm_ = 1.0;
  Eigen::VectorXd adaptive_, adaptive_dot_;
  Eigen::MatrixXd z_, alpha_;
  Eigen::VectorXd v_, n_, phi2_, chi_, psi_, omega_, eta_r_, reference_, zin_, last_state_;
  double last_time_ = 0.0;
  NussbaumMimoStepDiagnostics last_;
};

}  // namespace concord::online
