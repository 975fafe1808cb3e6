#include "concord/online/rbfnn_fault_tolerant_controller.h"

#include <cmath>
#include <sstream>

namespace concord::online {

Status RbfnnFaultTolerantControllerOptions::Validate(std::string* message) const {
  std::ostringstream why;
  std::string inner;
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto nonnegative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (order < 2) {
    why << "RbfnnFaultTolerantControllerOptions.order = " << order << " must be ≥ 2";
  } else if (constraint.Validate(&inner) != Status::kSolved) {
    why << "RbfnnFaultTolerantControllerOptions.constraint: " << inner;
  } else if (c.size() != order) {
    why << "RbfnnFaultTolerantControllerOptions.c: expects size " << order << ", got " << c.size();
  } else if (!(c.allFinite() && c.minCoeff() > 0.0)) {
    why << "RbfnnFaultTolerantControllerOptions.c: every c_k must be finite and > 0";
  } else if (!positive(mu)) {
    why << "RbfnnFaultTolerantControllerOptions.mu = " << mu << " must be finite and > 0";
  } else if (!positive(tau)) {
    why << "RbfnnFaultTolerantControllerOptions.tau = " << tau << " must be finite and > 0";
  } else if (!nonnegative(kappa)) {
    why << "RbfnnFaultTolerantControllerOptions.kappa = " << kappa << " must be finite and ≥ 0";
  } else if (!nonnegative(delta)) {
    why << "RbfnnFaultTolerantControllerOptions.delta = " << delta << " must be finite and ≥ 0";
  } else if (!positive(epsilon)) {
    why << "RbfnnFaultTolerantControllerOptions.epsilon = " << epsilon << " must be finite and > 0";
  } else if (gain_sign != 1.0 && gain_sign != -1.0) {
    why << "RbfnnFaultTolerantControllerOptions.gain_sign = " << gain_sign << " must be +1 or −1";
  } else if (!nonnegative(theta_hat0)) {
    why << "RbfnnFaultTolerantControllerOptions.theta_hat0 = " << theta_hat0 << " must be finite and ≥ 0";
  } else if (!std::isfinite(vartheta_hat0)) {
    why << "RbfnnFaultTolerantControllerOptions.vartheta_hat0 = " << vartheta_hat0 << " must be finite";
  } else {
    RbfNetworkOptions probe = rbf;
    probe.input_size = 3;
    if (probe.layout == RbfCentreLayout::kList) probe.input_size = static_cast<int>(rbf.centres.rows());
    if (probe.Validate(&inner) != Status::kSolved) why << "RbfnnFaultTolerantControllerOptions.rbf: " << inner;
  }
  if (why.tellp() == 0) return Status::kSolved;
  if (message != nullptr) *message = why.str();
  return Status::kInvalidInput;
}

Status RbfnnFaultTolerantController::Setup(const RbfnnFaultTolerantControllerOptions& options, std::string* message) {
  MarkSetUp(false);
  Status s = options.Validate(message);
  if (s != Status::kSolved) return s;
  const int n = options.order;
  if (options.rbf.layout == RbfCentreLayout::kList && n > 2) {
    // One explicit centre list cannot fit inputs of sizes 3, 3, 4, …, n + 1.
    if (message != nullptr) {
      *message =
          "RbfnnFaultTolerantControllerOptions.rbf: an explicit centre list serves order 2 only (inputs of "
          "size 3); use the diagonal or grid layout for order " +
          std::to_string(n);
    }
    return Status::kInvalidInput;
  }
  if (options.rbf.layout == RbfCentreLayout::kList && options.rbf.centres.rows() != 3) {
    if (message != nullptr) {
      *message = "RbfnnFaultTolerantControllerOptions.rbf.centres: expects 3 rows (Z_1, Z_2 ∈ ℝ³), got " +
                 std::to_string(options.rbf.centres.rows());
    }
    return Status::kInvalidInput;
  }
  s = transform_.Setup(options.constraint, message);
  if (s != Status::kSolved) return s;
  networks_.assign(n, RbfNetwork());
  for (int k = 0; k < n; ++k) {
    RbfNetworkOptions o = options.rbf;
    o.input_size = (k == 0) ? 3 : k + 2;  // Z_1 ∈ ℝ³, Z_k ∈ ℝ^{k+1} (k counted from 1)
    s = networks_[k].Setup(o, message);
    if (s != Status::kSolved) return s;
  }
  options_ = options;
  z_ = Eigen::VectorXd::Zero(n);
  alpha_ = Eigen::VectorXd::Zero(n - 1);
  phi2_ = Eigen::VectorXd::Zero(n);
  zin_ = Eigen::VectorXd::Zero(n + 1);
  last_state_ = Eigen::VectorXd::Zero(n);
  theta_hat_ = options.theta_hat0;
  vartheta_hat_ = options.vartheta_hat0;
  last_ = RbfnnStepDiagnostics();
  SetSizes(n, 1, kMessageSize, 1);
  MarkSetUp(true);
  return Status::kSolved;
}

void RbfnnFaultTolerantController::ComputeMessage(const double* state, Eigen::Ref<Eigen::VectorXd> message) const {
  const TransformedOutput t = transform_.Evaluate(state[0]);
  message[kMessageX1] = state[0];
  message[kMessageChi] = t.chi;
  message[kMessagePsi] = t.psi;
  message[kMessageX2] = state[1];
}

void RbfnnFaultTolerantController::DoWriteMessage(Eigen::Ref<Eigen::VectorXd> message) const {
  ComputeMessage(last_state_.data(), message);
}

Status RbfnnFaultTolerantController::Fail(const char* reason, Status status) {
  last_.status = status;
  last_.reason = reason;
  last_.v = last_.omega = 0.0;
  last_.theta_hat_dot = last_.vartheta_hat_dot = 0.0;
  return status;
}

Status RbfnnFaultTolerantController::DoStep(const AgentInputs& in, Eigen::Ref<Eigen::VectorXd> u) {
  const int n = options_.order;
  const double* x = in.state;
  for (int k = 0; k < n; ++k) last_state_[k] = x[k];
  u[0] = 0.0;
  last_ = RbfnnStepDiagnostics();

  const TransformedOutput own = transform_.Evaluate(x[0]);
  last_.output_inside = own.inside;
  last_.margin = own.margin;
  if (!own.inside) return Fail("the output x_1 is outside the constraint set (4.2)", Status::kNumericalFailure);
  last_.chi = own.chi;
  last_.psi = own.psi;

  const double b = in.leader_weight;
  double gamma_r = 0.0;
  double y_r = 0.0;
  if (b > 0.0) {
    y_r = in.leader[0];
    gamma_r = transform_.Chi(y_r);  // γ_r of (4.6)
    if (!std::isfinite(gamma_r))
      return Fail("the leader output y_r is outside the constraint set", Status::kInvalidInput);
  }
  last_.gamma_r = gamma_r;

  // (4.6) and the neighbour sums of (4.14).
  double d = 0.0, z1 = 0.0, coupling_sum = 0.0, x1_sum = 0.0;
  for (const NeighbourMessage& m : in.neighbours) {
    if (m.weight == 0.0) continue;
    d += m.weight;
    z1 += m.weight * (own.chi - m.data[kMessageChi]);
    coupling_sum += m.weight * m.data[kMessagePsi] * m.data[kMessageX2];
    x1_sum += m.weight * m.data[kMessageX1];
  }
  if (b > 0.0) z1 += b * (own.chi - gamma_r);
  const double h = d + b;
  if (!(h > 0.0)) return Fail("the agent hears no neighbour and not the leader (d_i + b_i = 0)", Status::kInvalidInput);
  const double x1_neighbours = d > 0.0 ? x1_sum / d : y_r;

  const double mu2 = options_.mu * options_.mu;
  const double th = theta_hat_;

  // Step 1: Z_1 = [x_1, x̄_{j,1}, y_r] (see the header for the choices).
  zin_[0] = x[0];
  zin_[1] = x1_neighbours;
  zin_[2] = b > 0.0 ? y_r : x1_neighbours;
  phi2_[0] = networks_[0].SquaredNorm(zin_.data());
  z_[0] = z1;
  const double c1 = options_.c[0];
  alpha_[0] = (-th * z1 * phi2_[0] / (2.0 * mu2) - c1 * z1 - 0.5 * z1 + coupling_sum) / (h * own.psi);  // (4.14)

  // Steps 2 … n−1.
  for (int k = 1; k < n - 1; ++k) {
    z_[k] = x[k] - alpha_[k - 1];
    for (int m = 0; m <= k; ++m) zin_[m] = x[m];
    zin_[k + 1] = alpha_[k - 1];
    phi2_[k] = networks_[k].SquaredNorm(zin_.data());
    const double cross = (k == 1) ? h * own.psi * z_[0] : z_[k - 1];
    alpha_[k] = -options_.c[k] * z_[k] - cross - 0.5 * z_[k] - th * z_[k] * phi2_[k] / (2.0 * mu2);  // (4.18), (4.22)
  }

  // Step n.
  const int last = n - 1;
  z_[last] = x[last] - alpha_[last - 1];
  for (int m = 0; m <= last; ++m) zin_[m] = x[m];
  zin_[last + 1] = alpha_[last - 1];
  phi2_[last] = networks_[last].SquaredNorm(zin_.data());
  const double zn = z_[last];
  double cross = z_[last - 1];
  if (n == 2 && options_.last_step_coupling == LastStepCoupling::kLyapunovConsistent) cross = h * own.psi * z_[0];
  const double v = options_.c[last] * zn + cross + 0.5 * zn + th * zn * phi2_[last] / (2.0 * mu2);  // (4.26)
  const double vh = vartheta_hat_;
  const double q = zn * zn * vh * vh * v * v;
  const double eps = options_.epsilon;
  const double omega = -options_.gain_sign * zn * vh * vh * v * v / std::sqrt(q + eps * eps);  // (4.31)

  double theta_dot = 0.0;
  for (int k = 0; k < n; ++k) theta_dot += z_[k] * z_[k] * phi2_[k];
  theta_dot = theta_dot / (2.0 * options_.mu) - options_.kappa * th;        // (4.13)
  const double vartheta_dot = options_.tau * zn * v - options_.delta * vh;  // (4.33)

  last_.v = v;
  last_.omega = omega;
  last_.theta_hat_dot = theta_dot;
  last_.vartheta_hat_dot = vartheta_dot;
  if (!(std::isfinite(omega) && std::isfinite(theta_dot) && std::isfinite(vartheta_dot))) {
    return Fail("a control or adaptation term is not finite", Status::kNumericalFailure);
  }
  last_.status = Status::kSolved;
  u[0] = omega;
  return Status::kSolved;
}

}  // namespace concord::online
