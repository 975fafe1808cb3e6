#include "concord/online/adaptive_backstepping_controller.h"

#include <cmath>
#include <cstdio>
#include <type_traits>
#include <utility>

#include "concord/models/options_check.h"

namespace concord::online {
namespace {

constexpr int kMaxVariables = BacksteppingVariableCapacity(1);  // the largest capacity
constexpr int kMaxNeighbours = kMaxVariables / 2;

// Everything the chain of virtual controls needs besides ξ (no allocation).
struct ChainContext {
  int n = 0;
  int p_own = 0;
  int neighbours = 0;
  int variables = 0;  // K used
  int slots = 0;      // parameter slots p_i + Σ p_j
  const BacksteppingRegressor* own = nullptr;
  std::array<const BacksteppingRegressor*, kMaxNeighbours> nb_regressor{};
  std::array<int, kMaxNeighbours> nb_base{};  // index of x_{j,1} in ξ
  std::array<int, kMaxNeighbours> nb_p{};
  std::array<double, kMaxNeighbours> weight{};    // a_ij
  std::array<int, kMaxVariables> slot_index{};    // ξ index of each parameter slot
  std::array<double, kMaxVariables> slot_gain{};  // Γ of each slot
  std::array<double, kBacksteppingMaxOrder> k{};
  bool include_z = true;
};

template <class S, int K>
struct ChainValues {
  S alpha;                                 // α_{i,P}
  std::array<S, kBacksteppingMaxOrder> e;  // e_{i,1..P}
  std::array<S, K> tau;                    // τ per parameter slot (own: τ_{i,P}; neighbour: τ_{ij,P−1})
  std::array<S, K> cross;                  // Σ_{m=2}^{P} ∂α_{i,m−1}/∂θ̂ e_{i,m} per slot
};

using backstepping::C;

template <class S>
S AuxiliaryDerivative(const ChainContext& ctx, const S* xi) {  // ż_i (3.6)
  S zdot = C<S>(0.0);
  for (int s = 0; s < ctx.neighbours; ++s) zdot = zdot - C<S>(ctx.weight[s]) * (xi[0] - xi[ctx.nb_base[s]]);
  return zdot;
}

// Steps 1 … P of the backstepping chain at scalar S (nested derivatives of
// order `Order` − depth(S) available).
template <int Order, int P, class S>
void Chain(const ChainContext& ctx, const S* xi, ChainValues<S, BacksteppingVariableCapacity(Order)>& out) {
  constexpr int K = BacksteppingVariableCapacity(Order);
  const int n = ctx.n;
  if constexpr (P == 1) {
    S phi[kBacksteppingMaxParameters];
    ctx.own->Evaluate(1, xi, phi);
    const S zdot = AuxiliaryDerivative(ctx, xi);
    const S e1 = xi[0] - xi[n];             // (3.7)
    S alpha = -C<S>(ctx.k[0]) * e1 + zdot;  // (3.9)
    for (int r = 0; r < ctx.p_own; ++r) alpha = alpha - phi[r] * xi[n + 1 + r];
    out.alpha = alpha;
    out.e[0] = e1;
    for (int s = 0; s < ctx.slots; ++s) {
      out.tau[s] = s < ctx.p_own ? S(phi[s] * e1) : C<S>(0.0);  // (3.13)
      out.cross[s] = C<S>(0.0);
    }
  } else {
    using D = backstepping::Ad<S, K>;
    using DerType = typename D::DerType;
    const int kv = ctx.variables;
    std::array<D, K> lifted;
    for (int v = 0; v < kv; ++v) {
      lifted[v].value() = xi[v];
      lifted[v].derivatives() = DerType::Unit(kv, v);
    }
    ChainValues<D, K> prev;
    Chain<Order, P - 1, D>(ctx, lifted.data(), prev);

    const D& A = prev.alpha;  // α_{i,P−1}
    std::array<S, K> g;       // ∂α_{i,P−1}/∂ξ
    for (int v = 0; v < kv; ++v) g[v] = v < A.derivatives().size() ? S(A.derivatives()[v]) : C<S>(0.0);

    // Regressors at S: own φ_{i,1..P}, neighbours' φ_{j,1..P−1}.
    S phi_own[kBacksteppingMaxOrder][kBacksteppingMaxParameters];
    for (int q = 1; q <= P; ++q) ctx.own->Evaluate(q, xi, phi_own[q - 1]);

    const S eP = xi[P - 1] - S(A.value());  // (3.7)
    std::array<S, K> w;                     // w per slot
    for (int r = 0; r < ctx.p_own; ++r) {
      S acc = phi_own[P - 1][r];
      for (int m = 1; m < P; ++m) acc = acc - g[m - 1] * phi_own[m - 1][r];
      w[r] = acc;
    }
    int slot = ctx.p_own;
    for (int s = 0; s < ctx.neighbours; ++s) {
      S phi_nb[kBacksteppingMaxOrder][kBacksteppingMaxParameters];
      for (int q = 1; q < P; ++q) ctx.nb_regressor[s]->Evaluate(q, xi + ctx.nb_base[s], phi_nb[q - 1]);
      for (int r = 0; r < ctx.nb_p[s]; ++r, ++slot) {
        S acc = C<S>(0.0);
        for (int m = 1; m < P; ++m) acc = acc - g[ctx.nb_base[s] + m - 1] * phi_nb[m - 1][r];
        w[slot] = acc;
      }
    }

    S alpha = -S(prev.e[P - 2].value()) - C<S>(ctx.k[P - 1]) * eP;  // (3.16), (3.24), (3.37)
    for (int m = 1; m < P; ++m) alpha = alpha + g[m - 1] * xi[m];
    for (int s = 0; s < ctx.neighbours; ++s) {
      for (int m = 1; m < P; ++m) alpha = alpha + g[ctx.nb_base[s] + m - 1] * xi[ctx.nb_base[s] + m];
    }
    if (ctx.include_z) alpha = alpha + g[n] * AuxiliaryDerivative(ctx, xi);
    for (int s = 0; s < ctx.slots; ++s) {
      const int v = ctx.slot_index[s];
      const S tau = S(prev.tau[s].value()) + w[s] * eP;  // (3.17), (3.25)
      const S cross_prev = S(prev.cross[s].value());
      alpha = alpha - xi[v] * w[s] + C<S>(ctx.slot_gain[s]) * (g[v] * tau + cross_prev * w[s]);
      out.tau[s] = tau;
      out.cross[s] = cross_prev + g[v] * eP;
    }
    out.alpha = alpha;
    for (int m = 0; m < P - 1; ++m) out.e[m] = S(prev.e[m].value());
    out.e[P - 1] = eP;
  }
}

// Values at double of steps 1 … P.
struct ChainResult {
  double alpha = 0.0;
  std::array<double, kBacksteppingMaxOrder> e{};
  std::array<double, kMaxVariables> tau{};
};

template <int Order, int P>
void ChainDouble(const ChainContext& ctx, const double* xi, ChainResult& r) {
  ChainValues<double, BacksteppingVariableCapacity(Order)> out;
  Chain<Order, P, double>(ctx, xi, out);
  r.alpha = out.alpha;
  for (int m = 0; m < P; ++m) r.e[m] = out.e[m];
  for (int s = 0; s < ctx.slots; ++s) r.tau[s] = out.tau[s];
}

template <int Order, int P = 1>
void ChainDoubleAt(int p, const ChainContext& ctx, const double* xi, ChainResult& r) {
  if (p == P) {
    ChainDouble<Order, P>(ctx, xi, r);
  } else if constexpr (P < Order) {
    ChainDoubleAt<Order, P + 1>(p, ctx, xi, r);
  }
}

template <int Order, int P = 1>
void ChainGradientAt(int p, const ChainContext& ctx, const double* xi, double* grad) {
  if constexpr (P < Order) {
    if (p == P) {
      constexpr int K = BacksteppingVariableCapacity(Order);
      using D = backstepping::Ad<double, K>;
      std::array<D, K> lifted;
      for (int v = 0; v < ctx.variables; ++v) {
        lifted[v].value() = xi[v];
        lifted[v].derivatives() = D::DerType::Unit(ctx.variables, v);
      }
      ChainValues<D, K> out;
      Chain<Order, P, D>(ctx, lifted.data(), out);
      for (int v = 0; v < ctx.variables; ++v) {
        grad[v] = v < out.alpha.derivatives().size() ? out.alpha.derivatives()[v] : 0.0;
      }
    } else {
      ChainGradientAt<Order, P + 1>(p, ctx, xi, grad);
    }
  }
}

void RunChain(int p, const ChainContext& ctx, const double* xi, ChainResult& r) {
  switch (ctx.n) {
    case 1:
      ChainDoubleAt<1>(p, ctx, xi, r);
      break;
    case 2:
      ChainDoubleAt<2>(p, ctx, xi, r);
      break;
    case 3:
      ChainDoubleAt<3>(p, ctx, xi, r);
      break;
    case 4:
      ChainDoubleAt<4>(p, ctx, xi, r);
      break;
    default:
      break;
  }
}
static_assert(kBacksteppingMaxOrder == 4, "extend RunChain/RunGradient to the new largest order");

void RunGradient(int p, const ChainContext& ctx, const double* xi, double* grad) {
  switch (ctx.n) {
    case 1:
      ChainGradientAt<1>(p, ctx, xi, grad);
      break;
    case 2:
      ChainGradientAt<2>(p, ctx, xi, grad);
      break;
    case 3:
      ChainGradientAt<3>(p, ctx, xi, grad);
      break;
    case 4:
      ChainGradientAt<4>(p, ctx, xi, grad);
      break;
    default:
      break;
  }
}

bool Finite(const double* p, int n) {
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(p[k])) return false;
  }
  return true;
}

}  // namespace

// Holds a context built from the controller's setup (weights filled per call).
struct AdaptiveBacksteppingController::Layout {
  static void Fill(const AdaptiveBacksteppingController& c, const double* weights, ChainContext& ctx) {
    const int n = c.options_.order;
    ctx.n = n;
    ctx.p_own = c.regressor_->parameter_count();
    ctx.neighbours = static_cast<int>(c.neighbours_.size());
    ctx.variables = c.variable_count_;
    ctx.slots = c.parameter_slots_;
    ctx.own = c.regressor_.get();
    ctx.include_z = c.options_.include_auxiliary_derivative;
    for (int q = 0; q < n; ++q) ctx.k[q] = c.options_.k[q];
    int slot = 0;
    for (int r = 0; r < ctx.p_own; ++r, ++slot) {
      ctx.slot_index[slot] = n + 1 + r;
      ctx.slot_gain[slot] = c.options_.gamma_theta;
    }
    int base = n + 1 + ctx.p_own;
    for (int s = 0; s < ctx.neighbours; ++s) {
      ctx.nb_regressor[s] = c.neighbours_[s].regressor.get();
      ctx.nb_base[s] = base;
      ctx.nb_p[s] = c.neighbour_parameters_[s];
      ctx.weight[s] = weights[s];
      for (int r = 0; r < ctx.nb_p[s]; ++r, ++slot) {
        ctx.slot_index[slot] = base + n + r;
        ctx.slot_gain[slot] = c.options_.gamma_neighbour;
      }
      base += n + ctx.nb_p[s];
    }
  }
};

Status AdaptiveBacksteppingOptions::Validate(std::string* message) const {
  auto fail = [&](const std::string& why) {
    if (message != nullptr) *message = "AdaptiveBacksteppingOptions." + why;
    return Status::kInvalidInput;
  };
  if (order < 1 || order > kBacksteppingMaxOrder) {
    return fail("order must be in 1.." + std::to_string(kBacksteppingMaxOrder) + ", got " + std::to_string(order));
  }
  if (static_cast<int>(k.size()) != order) {
    return fail("k must hold order = " + std::to_string(order) + " gains, got " + std::to_string(k.size()));
  }
  for (std::size_t q = 0; q < k.size(); ++q) {
    if (!(std::isfinite(k[q]) && k[q] > 0.0))
      return fail("k[" + std::to_string(q) + "] must be finite and > 0, got " + models::OptionsCheck::Format(k[q]));
  }
  if (!(b_sign == 1.0 || b_sign == -1.0))
    return fail("b_sign must be +1 or -1, got " + models::OptionsCheck::Format(b_sign));
  const std::pair<const char*, double> positive[] = {{"gamma_theta", gamma_theta},
                                                     {"gamma_neighbour", gamma_neighbour},
                                                     {"gamma_psi", gamma_psi},
                                                     {"rho", rho},
                                                     {"zeta", zeta},
                                                     {"eta_initial", eta_initial}};
  for (const auto& [name, value] : positive) {
    if (!(std::isfinite(value) && value > 0.0))
      return fail(std::string(name) + " must be finite and > 0, got " + models::OptionsCheck::Format(value));
  }
  if (!(std::isfinite(eta_decay_per_s) && eta_decay_per_s >= 0.0))
    return fail("eta_decay_per_s must be finite and ≥ 0, got " + models::OptionsCheck::Format(eta_decay_per_s));
  std::string why;
  if (trigger.Validate(&why) != Status::kSolved) return fail("trigger: " + why);
  for (std::size_t q = 0; q < theta_hat0.size(); ++q) {
    if (!std::isfinite(theta_hat0[q]))
      return fail("theta_hat0[" + std::to_string(q) + "] must be finite, got " +
                  models::OptionsCheck::Format(theta_hat0[q]));
  }
  const std::pair<const char*, double> finite[] = {{"psi_hat0", psi_hat0}, {"d_hat0", d_hat0}, {"p_hat0", p_hat0}};
  for (const auto& [name, value] : finite) {
    if (!std::isfinite(value))
      return fail(std::string(name) + " must be finite, got " + models::OptionsCheck::Format(value));
  }
  if (std::isinf(z0)) return fail("z0 must be finite or NaN (= y_i(0)), got " + models::OptionsCheck::Format(z0));
  return Status::kSolved;
}

Status AdaptiveBacksteppingController::Setup(const AdaptiveBacksteppingOptions& options,
                                             std::shared_ptr<const BacksteppingRegressor> regressor,
                                             std::vector<Neighbour> neighbours) {
  MarkSetUp(false);
  setup_message_.clear();
  auto fail = [&](const std::string& why) {
    setup_message_ = why;
    return Status::kInvalidInput;
  };
  if (options.Validate(&setup_message_) != Status::kSolved) return Status::kInvalidInput;
  const int n = options.order;
  if (regressor == nullptr) return fail("AdaptiveBacksteppingController: the agent's regressor is missing");
  if (regressor->order() != n) {
    return fail("AdaptiveBacksteppingController: expects a regressor of order " + std::to_string(n) + ", got " +
                std::to_string(regressor->order()));
  }
  const int p_own = regressor->parameter_count();
  if (p_own < 0 || p_own > kBacksteppingMaxParameters) {
    return fail("AdaptiveBacksteppingController: parameter count must be in 0.." +
                std::to_string(kBacksteppingMaxParameters) + ", got " + std::to_string(p_own));
  }
  if (!options.theta_hat0.empty() && static_cast<int>(options.theta_hat0.size()) != p_own) {
    return fail("AdaptiveBacksteppingOptions.theta_hat0: expects " + std::to_string(p_own) + " numbers, got " +
                std::to_string(options.theta_hat0.size()));
  }
  int variables = n + 1 + p_own;
  int slots = p_own;
  std::vector<int> nb_p;
  for (std::size_t s = 0; s < neighbours.size(); ++s) {
    const auto& nb = neighbours[s];
    if (nb.regressor == nullptr || nb.regressor->order() != n) {
      return fail("AdaptiveBacksteppingController: neighbour " + std::to_string(nb.index) +
                  " needs a regressor of order " + std::to_string(n));
    }
    const int p = nb.regressor->parameter_count();
    if (p < 0 || p > kBacksteppingMaxParameters) {
      return fail("AdaptiveBacksteppingController: neighbour " + std::to_string(nb.index) + " has " +
                  std::to_string(p) + " parameters, more than " + std::to_string(kBacksteppingMaxParameters));
    }
    nb_p.push_back(p);
    variables += n + p;
    slots += p;
  }
  if (variables > BacksteppingVariableCapacity(n) || static_cast<int>(neighbours.size()) > kMaxNeighbours) {
    return fail("AdaptiveBacksteppingController: order " + std::to_string(n) + " with " +
                std::to_string(neighbours.size()) + " neighbours needs " + std::to_string(variables) +
                " variables, more than the capacity " + std::to_string(BacksteppingVariableCapacity(n)));
  }
  options_ = options;
  regressor_ = std::move(regressor);
  neighbours_ = std::move(neighbours);
  neighbour_parameters_ = std::move(nb_p);
  parameter_slots_ = slots;
  variable_count_ = variables;
  state_size_ = 1 + slots + 3;
  c_ = Eigen::VectorXd::Zero(state_size_);
  c_dot_ = Eigen::VectorXd::Zero(state_size_);
  x_last_ = Eigen::VectorXd::Zero(n);
  trigger_ = EventTrigger(options_.trigger);
  SetSizes(n, 1, n, 0);
  Reset();
  MarkSetUp(true);
  return Status::kSolved;
}

void AdaptiveBacksteppingController::InitialControllerState(const double* x0, Eigen::Ref<Eigen::VectorXd> c) const {
  c.setZero();
  c[0] = std::isnan(options_.z0) ? x0[0] : options_.z0;
  for (std::size_t r = 0; r < options_.theta_hat0.size(); ++r) c[1 + r] = options_.theta_hat0[r];
  c[1 + parameter_slots_] = options_.psi_hat0;
  c[2 + parameter_slots_] = options_.d_hat0;
  c[3 + parameter_slots_] = options_.p_hat0;
}

bool AdaptiveBacksteppingController::Gather(const AgentInputs& in, const Eigen::Ref<const Eigen::VectorXd>& c,
                                            double* xi, double* weights) const {
  if (!is_set_up() || in.state == nullptr || c.size() != state_size_) return false;
  if (static_cast<int>(in.neighbours.size()) != neighbour_count()) return false;
  const int n = options_.order;
  const int p_own = regressor_->parameter_count();
  for (int m = 0; m < n; ++m) xi[m] = in.state[m];
  xi[n] = c[0];
  for (int r = 0; r < p_own; ++r) xi[n + 1 + r] = c[1 + r];
  int base = n + 1 + p_own;
  int slot = p_own;
  for (int s = 0; s < neighbour_count(); ++s) {
    const NeighbourMessage& msg = in.neighbours[s];
    if (msg.index != neighbours_[s].index || msg.data == nullptr) return false;
    weights[s] = msg.weight;
    for (int m = 0; m < n; ++m) xi[base + m] = msg.data[m];
    for (int r = 0; r < neighbour_parameters_[s]; ++r, ++slot) xi[base + n + r] = c[1 + slot];
    base += n + neighbour_parameters_[s];
  }
  return Finite(xi, variable_count_) && Finite(weights, neighbour_count()) && Finite(c.data(), state_size_) &&
         std::isfinite(in.time_s);
}

Status AdaptiveBacksteppingController::Evaluate(const AgentInputs& in, const Eigen::Ref<const Eigen::VectorXd>& c,
                                                Eigen::Ref<Eigen::VectorXd> c_dot,
                                                AdaptiveBacksteppingEvaluation* out) const {
  double xi[kMaxVariables];
  double weights[kMaxNeighbours];
  if (out == nullptr || c_dot.size() != state_size_ || !Gather(in, c, xi, weights)) return Status::kInvalidInput;
  ChainContext ctx;
  Layout::Fill(*this, weights, ctx);
  ChainResult chain;
  const int n = options_.order;
  RunChain(n, ctx, xi, chain);

  const double t = in.time_s;
  const double eta = options_.eta_initial * std::exp(-options_.eta_decay_per_s * t);
  const double en = chain.e[n - 1];
  const double psi_hat = c[1 + parameter_slots_];
  const double d_hat = c[2 + parameter_slots_];
  const double p_hat = c[3 + parameter_slots_];
  const double tanh_en = std::tanh(en / eta);
  const double alpha_bar = d_hat * tanh_en - chain.alpha;  // (3.38)
  const double sigma = options_.trigger.relative_threshold;
  const double v = -options_.b_sign * (1.0 + sigma) *
                   (alpha_bar * psi_hat * std::tanh(en * alpha_bar * psi_hat / eta) +
                    p_hat * std::tanh(en * p_hat / eta));  // (3.38)

  c_dot[0] = AuxiliaryDerivative(ctx, xi);                                                    // (3.6)
  for (int s = 0; s < parameter_slots_; ++s) c_dot[1 + s] = ctx.slot_gain[s] * chain.tau[s];  // (3.39)
  c_dot[1 + parameter_slots_] = options_.gamma_psi * en * alpha_bar;                          // ψ̂ (3.39)
  c_dot[2 + parameter_slots_] = options_.rho * en * tanh_en;                                  // D̂ (3.39)
  c_dot[3 + parameter_slots_] = options_.zeta * std::abs(en);                                 // p̂ (3.39)

  out->v = v;
  out->alpha_n = chain.alpha;
  out->alpha_bar = alpha_bar;
  out->eta = eta;
  out->e = chain.e;
  if (!std::isfinite(v) || !c_dot.allFinite()) return Status::kNumericalFailure;
  return Status::kSolved;
}

double AdaptiveBacksteppingController::VirtualControl(int p, const AgentInputs& in,
                                                      const Eigen::Ref<const Eigen::VectorXd>& c) const {
  double xi[kMaxVariables];
  double weights[kMaxNeighbours];
  if (p < 1 || p > options_.order || !Gather(in, c, xi, weights)) return std::numeric_limits<double>::quiet_NaN();
  ChainContext ctx;
  Layout::Fill(*this, weights, ctx);
  ChainResult chain;
  RunChain(p, ctx, xi, chain);
  return chain.alpha;
}

Status AdaptiveBacksteppingController::VirtualControlGradient(int p, const AgentInputs& in,
                                                              const Eigen::Ref<const Eigen::VectorXd>& c,
                                                              Eigen::Ref<Eigen::VectorXd> gradient) const {
  double xi[kMaxVariables];
  double weights[kMaxNeighbours];
  if (p < 1 || p >= options_.order || gradient.size() != variable_count_ || !Gather(in, c, xi, weights)) {
    return Status::kInvalidInput;
  }
  ChainContext ctx;
  Layout::Fill(*this, weights, ctx);
  RunGradient(p, ctx, xi, gradient.data());
  return gradient.allFinite() ? Status::kSolved : Status::kNumericalFailure;
}

void AdaptiveBacksteppingController::set_controller_state(const Eigen::Ref<const Eigen::VectorXd>& c) {
  if (c.size() != state_size_) return;
  c_ = c;
  c_dot_.setZero();  // the next Step() starts from c as given (no Euler move)
  state_given_ = true;
}

void AdaptiveBacksteppingController::Reset() {
  started_ = false;
  state_given_ = false;
  t_last_ = 0.0;
  trigger_.Reset();
  c_dot_.setZero();
  last_ = AdaptiveBacksteppingEvaluation{};
}

Status AdaptiveBacksteppingController::DoStep(const AgentInputs& in, Eigen::Ref<Eigen::VectorXd> u) {
  const int n = options_.order;
  if (!started_) {
    if (!state_given_) InitialControllerState(in.state, c_);
    c_dot_.setZero();
    t_last_ = in.time_s;
  } else {
    const double dt = in.time_s - t_last_;
    if (dt < 0.0) {
      SafeInput(u);
      return Status::kInvalidInput;
    }
    c_ += dt * c_dot_;  // forward Euler of (3.6), (3.39) between calls
    t_last_ = in.time_s;
  }
  for (int m = 0; m < n; ++m) x_last_[m] = in.state[m];
  AdaptiveBacksteppingEvaluation eval;
  const Status s = Evaluate(in, c_, c_dot_, &eval);
  if (s != Status::kSolved) {
    c_dot_.setZero();
    SafeInput(u);
    return s;
  }
  started_ = true;
  last_ = eval;
  trigger_.Update(in.time_s, eval.v);  // (3.29)
  u[0] = trigger_.held();
  return Status::kSolved;
}

void AdaptiveBacksteppingController::DoWriteMessage(Eigen::Ref<Eigen::VectorXd> message) const {
  for (int m = 0; m < options_.order && m < message.size(); ++m) message[m] = x_last_[m];
}

void AdaptiveBacksteppingController::SafeInput(Eigen::Ref<Eigen::VectorXd> u) const {
  // Hold the last transmitted input (the actuator keeps it anyway); zero before the first event.
  u.setConstant(trigger_.has_fired() ? trigger_.held() : 0.0);
}

}  // namespace concord::online
