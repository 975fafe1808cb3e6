#include "concord/online/adaptive_backstepping_closed_loop.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace concord::online {

AdaptiveBacksteppingClosedLoop::AdaptiveBacksteppingClosedLoop(const models::Graph& graph,
                                                               const std::vector<BacksteppingAgentSetup>& agents)
    : agents_(agents), N_(static_cast<int>(agents.size())) {
  if (graph.num_agents() != N_) {
    throw std::invalid_argument("SimulateAdaptiveBacksteppingNetwork: expects a graph on " + std::to_string(N_) +
                                " agents, got " + std::to_string(graph.num_agents()));
  }
  if (N_ == 0) throw std::invalid_argument("SimulateAdaptiveBacksteppingNetwork: expects at least one agent");
  controllers_.resize(N_);
  messages_.resize(N_);
  event_times_.resize(N_);
  traces_.resize(N_);
  int off = 0;
  for (int i = 0; i < N_; ++i) {
    const auto& a = agents[i];
    if (a.plant == nullptr || a.regressor == nullptr) {
      throw std::invalid_argument("agent " + std::to_string(i) + ": plant and regressor are required");
    }
    const int n = a.controller.order;
    if (a.plant->state_size() != n || a.plant->input_size() != 1 || a.x0.size() != n) {
      throw std::invalid_argument("agent " + std::to_string(i) + ": expects a plant with " + std::to_string(n) +
                                  " states and 1 input and x0 of size " + std::to_string(n) + ", got " +
                                  std::to_string(a.plant->state_size()) + ", " + std::to_string(a.plant->input_size()) +
                                  ", " + std::to_string(a.x0.size()));
    }
    std::vector<AdaptiveBacksteppingController::Neighbour> nbs;
    for (int j = 0; j < N_; ++j) {
      if (graph.adjacency()(i, j) > 0.0) {
        nbs.push_back({j, agents[j].regressor});
        messages_[i].push_back({j, graph.adjacency()(i, j), nullptr});
      }
    }
    if (controllers_[i].Setup(a.controller, a.regressor, nbs) != Status::kSolved) {
      throw std::invalid_argument("agent " + std::to_string(i) + ": " + controllers_[i].setup_message());
    }
    hysteresis_.emplace_back(a.hysteresis);
    hysteresis_.back().Reset(0.0, a.u0);
    triggers_.emplace_back(a.controller.trigger);
    off_x_.push_back(off);
    off += n;
    off_c_.push_back(off);
    off += controllers_[i].controller_state_size();
    u_.push_back(a.u0);
    w_.push_back(0.0);
    scratch_.push_back(Eigen::VectorXd::Zero(controllers_[i].controller_state_size()));
  }
  size_ = off;
}

Eigen::VectorXd AdaptiveBacksteppingClosedLoop::Start() {
  Eigen::VectorXd X(size_);
  for (int i = 0; i < N_; ++i) {
    X.segment(off_x_[i], agents_[i].x0.size()) = agents_[i].x0;
    controllers_[i].InitialControllerState(agents_[i].x0.data(),
                                           X.segment(off_c_[i], controllers_[i].controller_state_size()));
  }
  for (int i = 0; i < N_; ++i) Fire(i, 0.0, X);  // t_0 = 0: every agent transmits v_i(0)
  return X;
}

AgentInputs AdaptiveBacksteppingClosedLoop::Inputs(int i, double t, const double* X) {
  for (auto& m : messages_[i]) m.data = X + off_x_[m.index];
  AgentInputs in;
  in.time_s = t;
  in.state = X + off_x_[i];
  in.neighbours = messages_[i];
  return in;
}

// v_i and ċ_i (into scratch or `c_dot`).
Status AdaptiveBacksteppingClosedLoop::EvaluateAgent(int i, double t, const Eigen::Ref<const Eigen::VectorXd>& X,
                                                     Eigen::Ref<Eigen::VectorXd> c_dot,
                                                     AdaptiveBacksteppingEvaluation* ev) {
  const int m = controllers_[i].controller_state_size();
  const Status s = controllers_[i].Evaluate(Inputs(i, t, X.data()), X.segment(off_c_[i], m), c_dot, ev);
  if (s != Status::kSolved) ++failures_;
  return s;
}

void AdaptiveBacksteppingClosedLoop::Rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& X,
                                         Eigen::Ref<Eigen::VectorXd> Xdot) {
  for (int i = 0; i < N_; ++i) {
    const int n = agents_[i].controller.order;
    const int m = controllers_[i].controller_state_size();
    AdaptiveBacksteppingEvaluation ev;
    if (EvaluateAgent(i, t, X, Xdot.segment(off_c_[i], m), &ev) != Status::kSolved) {
      Xdot.segment(off_c_[i], m).setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    const Eigen::Map<const Eigen::VectorXd> ui(&u_[i], 1);
    agents_[i].plant->Derivative(t, X.segment(off_x_[i], n), ui, Xdot.segment(off_x_[i], n));
  }
}

double AdaptiveBacksteppingClosedLoop::CandidateInput(int i, double t, const Eigen::Ref<const Eigen::VectorXd>& X) {
  AdaptiveBacksteppingEvaluation ev;
  if (EvaluateAgent(i, t, X, scratch_[i], &ev) != Status::kSolved) return std::numeric_limits<double>::quiet_NaN();
  return ev.v;
}

// f_i (3.29); −∞ while agent i is inside its dwell time.
double AdaptiveBacksteppingClosedLoop::TriggerValue(int i, double t, const Eigen::Ref<const Eigen::VectorXd>& X) {
  const EventTrigger& tr = triggers_[i];
  if (tr.has_fired() && t - tr.last_event_time_s() < tr.options().min_dwell_s) {
    return -std::numeric_limits<double>::infinity();
  }
  const double v = CandidateInput(i, t, X);
  if (!std::isfinite(v)) return std::numeric_limits<double>::infinity();  // forces a stop at the failure
  return EventTriggerFunction(tr.options(), t, v, w_[i]);
}

double AdaptiveBacksteppingClosedLoop::EventFunction(double t, const Eigen::Ref<const Eigen::VectorXd>& X) {
  double g = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < N_; ++i) g = std::max(g, TriggerValue(i, t, X));
  return std::isinf(g) && g < 0 ? -1.0 : g;
}

// Event of agent i at t: w_i = v_i(t), actuator jump (3.3) w_old → w_new.
void AdaptiveBacksteppingClosedLoop::Fire(int i, double t, const Eigen::Ref<const Eigen::VectorXd>& X) {
  const double v = CandidateInput(i, t, X);
  w_[i] = v;
  u_[i] = hysteresis_[i].Advance(v);
  triggers_[i].Fire(t, v);
  event_times_[i].push_back(t);
}

long AdaptiveBacksteppingClosedLoop::ApplyEvents(double t, Eigen::Ref<Eigen::VectorXd> X) {
  long fired = 0;
  for (int i = 0; i < N_; ++i) {
    if (TriggerValue(i, t, X) >= 0.0) {
      Fire(i, t, X);
      ++fired;
    }
  }
  return fired;
}

std::optional<models::RunFailure> AdaptiveBacksteppingClosedLoop::Sample(double t,
                                                                         const Eigen::Ref<const Eigen::VectorXd>& X) {
  t_.push_back(t);
  for (int i = 0; i < N_; ++i) {
    auto& tr = traces_[i];
    const int n = agents_[i].controller.order;
    for (int m = 0; m < n; ++m) tr.x.push_back(X[off_x_[i] + m]);
    tr.u.push_back(u_[i]);
    tr.w.push_back(w_[i]);
    tr.v.push_back(CandidateInput(i, t, X));
    const int oc = off_c_[i];
    const int p = agents_[i].regressor->parameter_count();
    const int slots = controllers_[i].controller_state_size() - 4;
    tr.z.push_back(X[oc]);
    for (int k = 0; k < p; ++k) tr.theta_hat.push_back(X[oc + 1 + k]);
    tr.psi_hat.push_back(X[oc + 1 + slots]);
    tr.d_hat.push_back(X[oc + 2 + slots]);
    tr.p_hat.push_back(X[oc + 3 + slots]);
  }
  return std::nullopt;
}

double AdaptiveBacksteppingClosedLoop::OutputSpread(const Eigen::Ref<const Eigen::VectorXd>& X) const {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i < N_; ++i) {
    lo = std::min(lo, X[off_x_[i]]);
    hi = std::max(hi, X[off_x_[i]]);
  }
  return hi - lo;
}

}  // namespace concord::online
