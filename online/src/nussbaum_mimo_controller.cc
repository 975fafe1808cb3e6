#include "concord/online/nussbaum_mimo_controller.h"

#include <Eigen/SVD>
#include <cmath>
#include <sstream>

#include "concord/online/leader_follower_error.h"

namespace concord::online {
namespace {

bool AllPositiveFinite(const Eigen::VectorXd& v) {
  for (Eigen::Index k = 0; k < v.size(); ++k) {
    if (!(std::isfinite(v[k]) && v[k] > 0.0)) return false;
  }
  return true;
}

void CheckSizedPositive(const Eigen::VectorXd& v, const char* name, int size, std::ostringstream& why) {
  if (why.tellp() != 0) return;
  if (v.size() != size) {
    why << "NussbaumMimoControllerOptions." << name << ": expects size " << size << " (the order p), got " << v.size();
  } else if (!AllPositiveFinite(v)) {
    why << "NussbaumMimoControllerOptions." << name << ": every entry must be finite and > 0";
  }
}

}  // namespace

Status NussbaumMimoControllerOptions::Validate(std::string* message) const {
  std::ostringstream why;
  std::string inner;
  if (order < 2) {
    why << "NussbaumMimoControllerOptions.order = " << order << " must be ≥ 2";
  } else if (outputs < 1) {
    why << "NussbaumMimoControllerOptions.outputs = " << outputs << " must be ≥ 1";
  } else if (inputs < outputs) {
    why << "NussbaumMimoControllerOptions.inputs = " << inputs << " must be ≥ outputs = " << outputs;
  } else if (static_cast<int>(ka.size()) != outputs || static_cast<int>(kb.size()) != outputs) {
    why << "NussbaumMimoControllerOptions.ka/kb: expects " << outputs << " bound functions each, got " << ka.size()
        << " and " << kb.size();
  } else if (ka_bar.size() != outputs || kb_bar.size() != outputs || !ka_bar.allFinite() || !kb_bar.allFinite()) {
    why << "NussbaumMimoControllerOptions.ka_bar/kb_bar: expects " << outputs << " finite numbers each, got "
        << ka_bar.size() << " and " << kb_bar.size();
  } else if (!(std::isfinite(min_gap) && min_gap > 0.0)) {
    why << "NussbaumMimoControllerOptions.min_gap = " << min_gap << " must be finite and > 0";
  } else if (nussbaum.Validate(&inner) != Status::kSolved) {
    why << "NussbaumMimoControllerOptions.nussbaum: " << inner;
  } else if (!(std::isfinite(theta_hat0) && theta_hat0 >= 0.0)) {
    why << "NussbaumMimoControllerOptions.theta_hat0 = " << theta_hat0 << " must be finite and ≥ 0";
  }
  for (int k = 0; k < outputs && why.tellp() == 0 && static_cast<int>(ka.size()) == outputs &&
                  static_cast<int>(kb.size()) == outputs;
       ++k) {
    if (ka[k].Validate() != Status::kSolved || kb[k].Validate() != Status::kSolved) {
      why << "NussbaumMimoControllerOptions.ka/kb[" << k << "]: a coefficient is not finite";
    }
  }
  CheckSizedPositive(kappa, "kappa", order, why);
  CheckSizedPositive(lambda, "lambda", order, why);
  CheckSizedPositive(mu, "mu", order, why);
  CheckSizedPositive(filter_rho, "filter_rho", order, why);
  CheckSizedPositive(filter_k, "filter_k", order, why);
  CheckSizedPositive(filter_beta, "filter_beta", order, why);
  if (why.tellp() == 0) {
    if (g_p1.size() == 0) {
      if (inputs != outputs) {
        why << "NussbaumMimoControllerOptions.g_p1: the non-square law (5.28) (inputs = " << inputs
            << " > outputs = " << outputs << ") needs the known factor g_p1";
      }
    } else if (g_p1.rows() != outputs || g_p1.cols() != inputs) {
      why << "NussbaumMimoControllerOptions.g_p1: expects " << outputs << "×" << inputs << ", got " << g_p1.rows()
          << "×" << g_p1.cols();
    } else if (!g_p1.allFinite()) {
      why << "NussbaumMimoControllerOptions.g_p1: not finite";
    } else {
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(g_p1);
      const Eigen::VectorXd s = svd.singularValues();
      if (!(s[s.size() - 1] > 1e-12 * s[0])) {
        why << "NussbaumMimoControllerOptions.g_p1: must have full row rank " << outputs << " (smallest singular value "
            << s[s.size() - 1] << ")";
      }
    }
  }
  if (why.tellp() == 0) {
    RbfNetworkOptions probe = rbf;
    probe.input_size = 3 * outputs;
    if (probe.Validate(&inner) != Status::kSolved) why << "NussbaumMimoControllerOptions.rbf: " << inner;
  }
  if (why.tellp() == 0) return Status::kSolved;
  if (message != nullptr) *message = why.str();
  return Status::kInvalidInput;
}

int NussbaumMimoController::RbfInputSize(int m) const {
  const int n = options_.outputs, p = options_.order;
  if (m == 0) return 3 * n;
  if (m == 1 && p > 2) return 4 * n;
  return (m + 1) * n;
}

Status NussbaumMimoController::Setup(const NussbaumMimoControllerOptions& options, std::string* message) {
  MarkSetUp(false);
  Status s = options.Validate(message);
  if (s != Status::kSolved) return s;
  options_ = options;
  const int n = options.outputs, p = options.order;
  transforms_.assign(n, TimeVaryingConstraintTransform());
  for (int k = 0; k < n; ++k) {
    s = transforms_[k].Setup({.ka_bar = options.ka_bar[k], .kb_bar = options.kb_bar[k], .min_gap = options.min_gap},
                             message);
    if (s != Status::kSolved) return s;
  }
  s = nussbaum_.Setup(options.nussbaum, message);
  if (s != Status::kSolved) return s;
  networks_.assign(p, RbfNetwork());
  int max_in = 0;
  for (int m = 0; m < p; ++m) {
    RbfNetworkOptions o = options.rbf;
    o.input_size = RbfInputSize(m);
    if (o.layout == RbfCentreLayout::kList && o.centres.rows() != o.input_size) {
      if (message != nullptr) {
        *message = "NussbaumMimoControllerOptions.rbf.centres: a listed layout cannot serve inputs of sizes " +
                   std::to_string(RbfInputSize(0)) + " and " + std::to_string(o.input_size);
      }
      return Status::kInvalidInput;
    }
    s = networks_[m].Setup(o, message);
    if (s != Status::kSolved) return s;
    max_in = std::max(max_in, o.input_size);
  }
  filters_.assign(p - 1, SlidingModeFilter());
  for (int m = 0; m + 1 < p; ++m) {
    SlidingModeFilterOptions f;
    f.size = n;
    f.stage1 = {options.filter_rho[m], options.filter_k[m], options.filter_beta[m]};
    f.stage2 = {options.filter_rho[m + 1], options.filter_k[m + 1], options.filter_beta[m + 1]};
    s = filters_[m].Setup(f, message);
    if (s != Status::kSolved) return s;
  }
  g_p1_norm_ = 1.0;
  if (options.g_p1.size() != 0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(options.g_p1);
    g_p1_norm_ = svd.singularValues()[0];
  }
  adaptive_.setZero(2 * p + 2 * n * (p - 1));
  InitialAdaptiveState(adaptive_);
  adaptive_dot_.setZero(adaptive_.size());
  z_.setZero(n, p);
  alpha_.setZero(n, p - 1);
  v_.setZero(p);
  n_.setZero(p);
  phi2_.setZero(p);
  chi_.setZero(n);
  psi_.setZero(n);
  omega_.setZero(n);
  eta_r_.setZero(n);
  reference_.setZero(n);
  zin_.setZero(max_in);
  last_state_.setZero(p * n);
  last_ = {};
  SetSizes(p * n, options.inputs, 2 * n, n);
  MarkSetUp(true);
  return Status::kSolved;
}

ConstraintBounds NussbaumMimoController::Bounds(int k, double t) const {
  const models::TimeFunction& a = options_.ka[k];
  const models::TimeFunction& b = options_.kb[k];
  return {.ka = a(t), .kb = b(t), .ka_dot = a.Derivative(t), .kb_dot = b.Derivative(t)};
}

void NussbaumMimoController::InitialAdaptiveState(Eigen::Ref<Eigen::VectorXd> state) const {
  const int p = options_.order;
  state.setZero();
  for (int m = 0; m < p; ++m) {
    state[zeta_index(m)] = options_.nussbaum.zeta0;
    state[theta_index(m)] = options_.theta_hat0;
  }
}

void NussbaumMimoController::ComputeMessage(double t, const double* state, Eigen::Ref<Eigen::VectorXd> message) const {
  const int n = options_.outputs;
  for (int k = 0; k < n; ++k) {
    message[k] = state[k];
    message[n + k] = transforms_[k].Evaluate(state[k], Bounds(k, t)).chi;
  }
}

void NussbaumMimoController::DoWriteMessage(Eigen::Ref<Eigen::VectorXd> message) const {
  ComputeMessage(last_time_, last_state_.data(), message);
}

Status NussbaumMimoController::Fail(const char* reason, Status status) {
  adaptive_dot_.setZero();
  last_.status = status;
  last_.reason = reason;
  return status;
}

Status NussbaumMimoController::DoStep(const AgentInputs& in, Eigen::Ref<Eigen::VectorXd> u) {
  const int n = options_.outputs, p = options_.order;
  const double t = in.time_s;
  const Eigen::Map<const Eigen::VectorXd> x(in.state, p * n);
  last_state_ = x;
  last_time_ = t;
  u.setZero();
  last_ = {};
  last_.min_margin = std::numeric_limits<double>::infinity();
  if (!adaptive_.allFinite()) return Fail("an adaptive state is not finite", Status::kInvalidInput);

  // (5.3)–(5.5) for the own output and (5.7) for the leader's.
  const bool pinned = in.leader_weight > 0.0;
  if (pinned && in.leader == nullptr) return Fail("b_i > 0 but no leader signal", Status::kInvalidInput);
  for (int k = 0; k < n; ++k) {
    const ConstraintBounds b = Bounds(k, t);
    const TransformedOutput o = transforms_[k].Evaluate(x[k], b);
    last_.min_margin = std::fmin(last_.min_margin, o.margin);
    if (!o.inside) return Fail("own output outside its constraint set", Status::kNumericalFailure);
    chi_[k] = o.chi;
    psi_[k] = o.psi;
    omega_[k] = o.omega;
    if (pinned) {
      eta_r_[k] = transforms_[k].Evaluate(in.leader[k], b).chi;
      if (!std::isfinite(eta_r_[k])) return Fail("leader output outside the constraint set", Status::kInvalidInput);
    }
  }
  double d = 0.0;
  reference_.setZero();
  for (const NeighbourMessage& m : in.neighbours) {
    d += m.weight;
    reference_ += m.weight * Eigen::Map<const Eigen::VectorXd>(m.data + n, n);
  }
  last_.h = d + (pinned ? in.leader_weight : 0.0);
  if (!(last_.h > 0.0)) return Fail("the agent hears nobody (d_i + b_i = 0)", Status::kInvalidInput);
  if (pinned) {
    reference_ = eta_r_;
  } else {
    reference_ /= d;
    eta_r_.setConstant(std::numeric_limits<double>::quiet_NaN());
  }

  // Step 1: (5.6), (5.13).
  auto z1 = z_.col(0);
  LeaderFollowerError(chi_, in.neighbours, n, pinned ? in.leader_weight : 0.0, pinned ? eta_r_ : reference_, z1);
  if (!z1.allFinite()) return Fail("a neighbour's χ_j is not finite", Status::kInvalidInput);
  zin_.head(n) = x.head(n);
  zin_.segment(n, n) = omega_;
  zin_.segment(2 * n, n) = reference_;
  phi2_[0] = networks_[0].SquaredNorm(zin_.data());
  const double psi_norm = psi_.cwiseAbs().maxCoeff();

  for (int m = 0; m < p; ++m) {
    const double theta = adaptive_[theta_index(m)];
    if (m == 0) {
      v_[0] = options_.kappa[0] + 0.5 * psi_norm * psi_norm + 0.5 + 0.5 * theta * phi2_[0];
    } else {
      // z_m = x_m − α_{m−1}; ξ̂_m = ξ₂ of the filter of α_{m−1}.
      z_.col(m) = x.segment(m * n, n) - alpha_.col(m - 1);
      const auto xi2 = adaptive_.segment(filter_index(m - 1) + n, n);
      if (m == 1 && p > 2) {
        zin_.head(n) = psi_;
        zin_.segment(n, n) = reference_;
        zin_.segment(2 * n, 2 * n) = x.head(2 * n);
      } else {
        zin_.head((m + 1) * n) = x.head((m + 1) * n);
      }
      phi2_[m] = networks_[m].SquaredNorm(zin_.data());
      v_[m] = options_.kappa[m] + 1.5 + 0.5 * theta * phi2_[m] + 0.5 * xi2.squaredNorm();
    }
    const double zeta = adaptive_[zeta_index(m)];
    n_[m] = nussbaum_.Value(zeta);
    const double z2 = z_.col(m).squaredNorm();
    adaptive_dot_[zeta_index(m)] = v_[m] * z2;
    adaptive_dot_[theta_index(m)] = 0.5 * options_.lambda[m] * z2 * phi2_[m] - options_.mu[m] * theta;
    if (m + 1 < p) {
      alpha_.col(m) = n_[m] * v_[m] * z_.col(m);
      const int f = filter_index(m);
      filters_[m].Derivative(alpha_.col(m), adaptive_.segment(f, n), adaptive_.segment(f + n, n),
                             adaptive_dot_.segment(f, n), adaptive_dot_.segment(f + n, n));
    }
  }
  // The final law: (5.24) square, (5.28) with the known factor g_{p1}.
  const double scale = n_[p - 1] * v_[p - 1];
  if (square()) {
    u = scale * z_.col(p - 1);
  } else {
    u.noalias() = (scale / g_p1_norm_) * (options_.g_p1.transpose() * z_.col(p - 1));
  }
  if (!u.allFinite() || !adaptive_dot_.allFinite()) {
    u.setZero();
    return Fail("the input or an adaptive rate is not finite (N(ζ) overflow?)", Status::kNumericalFailure);
  }
  last_.status = Status::kSolved;
  last_.reason = "";
  return Status::kSolved;
}

}  // namespace concord::online
