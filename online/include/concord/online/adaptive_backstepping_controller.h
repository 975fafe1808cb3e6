#pragma once
// Event-triggered adaptive backstepping leaderless consensus (thesis
// Chapter 3) for agents in the parametric strict-feedback form (3.1) of any
// order n ≤ kBacksteppingMaxOrder with an actuator behind unknown
// backlash-like hysteresis (3.2).
//
// Agent i runs, with y_j = x_{j,1} received from its in-neighbours j:
//
//  auxiliary system   ż_i = −Σ_j a_ij (y_i − y_j)                        (3.6)
//  errors             e_{i,1} = x_{i,1} − z_i,  e_{i,q} = x_{i,q} − α_{i,q−1}   (3.7)
//  step 1             α_{i,1} = −k_1 e_{i,1} − φ_{i,1}ᵀ θ̂_i + ż_i,  τ_{i,1} = φ_{i,1} e_{i,1}   (3.9),(3.13)
//  step q = 2 … n     (3.16), (3.24), (3.37) with the tuning functions (3.17), (3.25):
//     w_{i,q}  = φ_{i,q} − Σ_{m<q} ∂α_{i,q−1}/∂x_{i,m} φ_{i,m},
//     w_{ij,q} = −Σ_{m<q} ∂α_{i,q−1}/∂x_{j,m} φ_{j,m},
//     τ_{i,q}  = τ_{i,q−1} + w_{i,q} e_{i,q},  τ_{ij,q−1} = τ_{ij,q−2} + w_{ij,q} e_{i,q},
//     α_{i,q}  = −e_{i,q−1} − k_q e_{i,q} + Σ_{m<q} ∂α/∂x_{i,m} x_{i,m+1} − θ̂_iᵀ w_{i,q}
//              + ∂α/∂θ̂_i Γ_i τ_{i,q} + (Σ_{m=2}^{q−1} ∂α_{i,m−1}/∂θ̂_i e_{i,m}) Γ_i w_{i,q}
//              + Σ_j [ Σ_{m<q} ∂α/∂x_{j,m} x_{j,m+1} − θ̂_ijᵀ w_{ij,q} + ∂α/∂θ̂_ij Γ_ij τ_{ij,q−1}
//                      + (Σ_{m=3}^{q−1} ∂α_{i,m−1}/∂θ̂_ij e_{i,m}) Γ_ij w_{ij,q} ]
//              + ∂α_{i,q−1}/∂z_i ż_i            (see "choices" below)
//     (α = α_{i,q−1}; the partial derivatives come from nested automatic
//     differentiation, adaptive_backstepping_regressor.h)
//  control            v_i = −sign(b_i)(1 + δ_i)[ᾱ ψ̂_i tanh(e_{i,n} ᾱ ψ̂_i / η_i) + p̂_i tanh(e_{i,n} p̂_i / η_i)],
//                     ᾱ = D̂_i tanh(e_{i,n}/η_i) − α_{i,n}                   (3.38)
//  adaptation         θ̂̇_i = Γ_i τ_{i,n}, θ̂̇_ij = Γ_ij τ_{ij,n−1}, ψ̂̇_i = γ_i e_{i,n} ᾱ,
//                     D̂̇_i = ρ_i e_{i,n} tanh(e_{i,n}/η_i), p̂̇_i = ζ_i |e_{i,n}|      (3.13),(3.21),(3.28),(3.39)
//  design function    η_i(t) = η_i(0) e^{−λ t}
//  event trigger      w_i = v_i(t_k) held until f_i ≥ 0                  (3.29), event_trigger.h
//
// Choices where the thesis is silent or inconsistent (docs/thesis_notes.md, Chapter 3):
//  * The thesis' derivatives leave out (∂α_{i,1}/∂z_i) ż_i although α_{i,1}
//    depends on z_i; it is included (`include_auxiliary_derivative`, default
//    true). ż_i is known exactly, so the term is compensated, not estimated.
//  * The chain rule is applied to every variable α_{i,q} depends on, without the
//    extra a_ij factor the thesis writes in front of ∂α/∂x_{j,m} (the two agree
//    for the 0/1 weights of the thesis); the neighbour estimates θ̂_ij are kept
//    for every in-neighbour.
//  * Γ_i = gamma_theta·I, Γ_ij = gamma_neighbour·I.
//  * Initial values of z_i and of the estimates are options (defaults:
//    z_i(0) = y_i(0), all estimates 0).
//
// Interfaces. Messages: agent i transmits its state x_i (n numbers); its
// neighbours' regressors φ_{j,q} are known (given at Setup()). The controller
// state c = [z_i, θ̂_i (p_i), θ̂_ij (p_j per in-neighbour, in Setup() order),
// ψ̂_i, D̂_i, p̂_i] is either kept inside (Step(): the sampled-data use, c
// advanced by forward Euler between calls) or passed in (Evaluate(): the
// continuous-time use, where an integrator owns c). Neither throws or
// allocates; Evaluate() uses stack only (up to ~1 MB at order 4).

#include <Eigen/Core>
#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "concord/models/status.h"
#include "concord/online/adaptive_backstepping_regressor.h"
#include "concord/online/agent_controller.h"
#include "concord/online/event_trigger.h"

namespace concord::online {

struct AdaptiveBacksteppingOptions {
  int order = 2;                             // n, 1 … kBacksteppingMaxOrder (must match the regressors)
  std::vector<double> k = {0.5, 0.5};        // k_1 … k_n, each > 0 (1/s)
  double b_sign = 1.0;                       // sign(b_i), +1 or −1 (Assumption 3.3)
  double gamma_theta = 1.0;                  // Γ_i = gamma_theta·I, > 0
  double gamma_neighbour = 1.0;              // Γ_ij = gamma_neighbour·I, > 0
  double gamma_psi = 1.0;                    // γ_i > 0
  double rho = 0.1;                          // ρ_i > 0
  double zeta = 1.0;                         // ζ_i > 0
  double eta_initial = 0.2;                  // η_i(0) > 0 (units of α_{i,n}·e_{i,n})
  double eta_decay_per_s = 0.01;             // λ ≥ 0 in η_i(t) = η_i(0) e^{−λ t}
  EventTriggerOptions trigger;               // δ_i (= σ_i of (3.38)), μ_i, α of (3.29)
  bool include_auxiliary_derivative = true;  // add (∂α/∂z_i) ż_i (docs/thesis_notes.md); false = as printed
  std::vector<double> theta_hat0;            // θ̂_i(0), p_i numbers; empty = zeros
  double psi_hat0 = 0.0;                     // ψ̂_i(0)
  double d_hat0 = 0.0;                       // D̂_i(0)
  double p_hat0 = 0.0;                       // p̂_i(0)
  double z0 = std::numeric_limits<double>::quiet_NaN();  // z_i(0); NaN = y_i(0)

  // kInvalidInput with the broken rule in *message (when given).
  [[nodiscard]] Status Validate(std::string* message = nullptr) const;
};

// What one evaluation of the control law produced (fixed size).
struct AdaptiveBacksteppingEvaluation {
  double v = 0.0;                                 // v_i (3.38), the candidate input
  double alpha_n = 0.0;                           // α_{i,n}
  double alpha_bar = 0.0;                         // ᾱ_{i,n}
  double eta = 0.0;                               // η_i(t)
  std::array<double, kBacksteppingMaxOrder> e{};  // e_{i,1} … e_{i,n}
};

class AdaptiveBacksteppingController final : public AgentController {
 public:
  struct Neighbour {
    int index = -1;                                          // j
    std::shared_ptr<const BacksteppingRegressor> regressor;  // φ_{j,·}
  };

  // Checks everything once and allocates. Returns kInvalidInput (reason in
  // setup_message()) for bad options, an order above kBacksteppingMaxOrder,
  // regressors of another order, too many parameters or more variables than
  // BacksteppingVariableCapacity(n).
  [[nodiscard]] Status Setup(const AdaptiveBacksteppingOptions& options,
                             std::shared_ptr<const BacksteppingRegressor> regressor, std::vector<Neighbour> neighbours);
  const std::string& setup_message() const { return setup_message_; }
  const AdaptiveBacksteppingOptions& options() const { return options_; }

  int order() const { return options_.order; }
  int neighbour_count() const { return static_cast<int>(neighbours_.size()); }
  int controller_state_size() const { return state_size_; }
  // Number of variables ξ the virtual controls depend on, in this order:
  // x_{i,1..n}, z_i, θ̂_i, then per in-neighbour x_{j,1..n}, θ̂_ij.
  int variable_count() const { return variable_count_; }

  // c(0) for own initial state x0 (n numbers).
  void InitialControllerState(const double* x0, Eigen::Ref<Eigen::VectorXd> c) const;

  // The control law at (in.time_s, in.state, in.neighbours) with controller
  // state c: fills *out and c_dot = dc/dt. kInvalidInput when not set up, a
  // size or the neighbour list does not match Setup(), or a number is not
  // finite; kNumericalFailure when the result is not finite. Never throws or
  // allocates. Does not change the controller.
  [[nodiscard]] Status Evaluate(const AgentInputs& in, const Eigen::Ref<const Eigen::VectorXd>& c,
                                Eigen::Ref<Eigen::VectorXd> c_dot, AdaptiveBacksteppingEvaluation* out) const;

  // Diagnostics (tests): α_{i,p} for p = 1 … n, and its gradient ∂α_{i,p}/∂ξ
  // (variable_count() numbers) for p = 1 … n−1, from automatic differentiation.
  // NaN / kInvalidInput on bad arguments.
  double VirtualControl(int p, const AgentInputs& in, const Eigen::Ref<const Eigen::VectorXd>& c) const;
  [[nodiscard]] Status VirtualControlGradient(int p, const AgentInputs& in, const Eigen::Ref<const Eigen::VectorXd>& c,
                                              Eigen::Ref<Eigen::VectorXd> gradient) const;

  // Sampled-data state (Step()).
  const Eigen::VectorXd& controller_state() const { return c_; }
  // c for the next Step() (size controller_state_size(); another size is
  // ignored): that step evaluates at c as given, with no Euler move, and the
  // first Step() after Reset() uses it instead of InitialControllerState().
  void set_controller_state(const Eigen::Ref<const Eigen::VectorXd>& c);
  const EventTrigger& trigger() const { return trigger_; }
  EventTrigger& trigger() { return trigger_; }
  const AdaptiveBacksteppingEvaluation& last_evaluation() const { return last_; }
  // Forget the sampled-data state: the next Step() starts from
  // InitialControllerState(state) (or a state set after the reset) and fires
  // the first event.
  void Reset();

 protected:
  // Sampled-data step at in.time_s: advances c by forward Euler from the
  // previous call (c += Δt·ċ of the previous call), evaluates v_i, applies
  // the trigger (3.29) and returns u = w_i (held input).
  Status DoStep(const AgentInputs& in, Eigen::Ref<Eigen::VectorXd> u) override;
  void DoWriteMessage(Eigen::Ref<Eigen::VectorXd> message) const override;
  void SafeInput(Eigen::Ref<Eigen::VectorXd> u) const override;

 private:
  struct Layout;
  bool Gather(const AgentInputs& in, const Eigen::Ref<const Eigen::VectorXd>& c, double* xi, double* weights) const;

  AdaptiveBacksteppingOptions options_;
  std::shared_ptr<const BacksteppingRegressor> regressor_;
  std::vector<Neighbour> neighbours_;
  std::vector<int> neighbour_parameters_;
  std::string setup_message_;
  int parameter_slots_ = 0;  // p_i + Σ p_j
  int state_size_ = 0;
  int variable_count_ = 0;

  Eigen::VectorXd c_;
  Eigen::VectorXd c_dot_;
  Eigen::VectorXd x_last_;  // own state at the last Step() (the message)
  bool started_ = false;
  bool state_given_ = false;  // set_controller_state() since Reset()
  double t_last_ = 0.0;
  EventTrigger trigger_;
  AdaptiveBacksteppingEvaluation last_;
};

}  // namespace concord::online
