#include "concord/online/adaptive_backstepping_network.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace concord::online {

static_assert(kBacksteppingMaxParameters <= models::StrictFeedbackPlant::kMaxParameters,
              "a Chapter 3 regressor must fit the plant model's parameter buffer");

models::StrictFeedbackPlant::Regressor PlantRegressor(std::shared_ptr<const BacksteppingRegressor> regressor) {
  if (regressor == nullptr) throw std::invalid_argument("PlantRegressor: expects a regressor");
  return [r = std::move(regressor)](int q, const double* x, double* phi) { r->Evaluate(q, x, phi); };
}

std::shared_ptr<const models::StrictFeedbackPlant> MakeStrictFeedbackPlant(
    std::shared_ptr<const BacksteppingRegressor> regressor, Eigen::VectorXd theta, double b,
    models::StrictFeedbackPlant::Disturbance disturbance) {
  if (regressor == nullptr) throw std::invalid_argument("MakeStrictFeedbackPlant: expects a regressor");
  if (theta.size() != regressor->parameter_count()) {
    throw std::invalid_argument("MakeStrictFeedbackPlant: expects theta of size " +
                                std::to_string(regressor->parameter_count()) + ", got " + std::to_string(theta.size()));
  }
  const int order = regressor->order();
  return std::make_shared<const models::StrictFeedbackPlant>(order, PlantRegressor(std::move(regressor)),
                                                             std::move(theta), b, std::move(disturbance));
}

Status AdaptiveBacksteppingNetworkOptions::Validate(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why != nullptr) *why = std::string("AdaptiveBacksteppingNetworkOptions.") + m;
    return Status::kInvalidInput;
  };
  auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!pos(horizon_s)) return fail("horizon_s must be finite and > 0");
  if (!pos(record_period_s)) return fail("record_period_s must be finite and > 0");
  if (!pos(periodic_sample_period_s)) return fail("periodic_sample_period_s must be finite and > 0");
  if (!pos(relative_tolerance) || !pos(absolute_tolerance)) return fail("tolerances must be finite and > 0");
  if (!pos(max_step_s)) return fail("max_step_s must be finite and > 0");
  if (!pos(event_time_tolerance_s)) return fail("event_time_tolerance_s must be finite and > 0");
  if (max_events <= 0 || max_steps <= 0) return fail("max_events and max_steps must be > 0");
  return Status::kSolved;
}

std::string AdaptiveBacksteppingNetworkResult::Summary() const {
  std::ostringstream s;
  s.precision(6);
  s << StatusName(status) << ": t = " << t_reached << " s, final output disagreement " << final_output_disagreement
    << ", events";
  for (long e : events_per_agent) s << ' ' << e;
  s << " (total " << total_events << " vs " << periodic_updates << " periodic updates), min inter-event "
    << min_inter_event_s << " s, " << steps << " steps, " << rhs_evaluations << " f-evaluations, "
    << (all_finite ? "all signals finite" : "NON-FINITE signals") << ", " << wall_time_s << " s wall";
  if (!message.empty()) s << " — " << message;
  return s.str();
}

namespace {

class Network {
 public:
  Network(const models::Graph& graph, const std::vector<BacksteppingAgentSetup>& agents)
      : agents_(agents), N_(static_cast<int>(agents.size())) {
    if (graph.num_agents() != N_) {
      throw std::invalid_argument("SimulateAdaptiveBacksteppingNetwork: expects a graph on " + std::to_string(N_) +
                                  " agents, got " + std::to_string(graph.num_agents()));
    }
    if (N_ == 0) throw std::invalid_argument("SimulateAdaptiveBacksteppingNetwork: expects at least one agent");
    controllers_.resize(N_);
    messages_.resize(N_);
    event_times_.resize(N_);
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
                                    std::to_string(a.plant->state_size()) + ", " +
                                    std::to_string(a.plant->input_size()) + ", " + std::to_string(a.x0.size()));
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

  int size() const { return size_; }
  int N() const { return N_; }
  AdaptiveBacksteppingController& controller(int i) { return controllers_[i]; }
  int off_x(int i) const { return off_x_[i]; }
  int off_c(int i) const { return off_c_[i]; }
  double u(int i) const { return u_[i]; }
  double w(int i) const { return w_[i]; }
  EventTrigger& trigger(int i) { return triggers_[i]; }
  long failures() const { return failures_; }

  Eigen::VectorXd InitialState() const {
    Eigen::VectorXd X(size_);
    for (int i = 0; i < N_; ++i) {
      X.segment(off_x_[i], agents_[i].x0.size()) = agents_[i].x0;
      controllers_[i].InitialControllerState(agents_[i].x0.data(),
                                             X.segment(off_c_[i], controllers_[i].controller_state_size()));
    }
    return X;
  }

  AgentInputs Inputs(int i, double t, const double* X) {
    for (auto& m : messages_[i]) m.data = X + off_x_[m.index];
    AgentInputs in;
    in.time_s = t;
    in.state = X + off_x_[i];
    in.neighbours = messages_[i];
    return in;
  }

  // v_i and ċ_i (into scratch or `c_dot`).
  Status EvaluateAgent(int i, double t, const Eigen::Ref<const Eigen::VectorXd>& X, Eigen::Ref<Eigen::VectorXd> c_dot,
                       AdaptiveBacksteppingEvaluation* ev) {
    const int m = controllers_[i].controller_state_size();
    const Status s = controllers_[i].Evaluate(Inputs(i, t, X.data()), X.segment(off_c_[i], m), c_dot, ev);
    if (s != Status::kSolved) ++failures_;
    return s;
  }

  void Rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& X, Eigen::Ref<Eigen::VectorXd> Xdot) {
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

  double CandidateInput(int i, double t, const Eigen::Ref<const Eigen::VectorXd>& X) {
    AdaptiveBacksteppingEvaluation ev;
    if (EvaluateAgent(i, t, X, scratch_[i], &ev) != Status::kSolved) return std::numeric_limits<double>::quiet_NaN();
    return ev.v;
  }

  // f_i (3.29); −∞ while agent i is inside its dwell time.
  double TriggerValue(int i, double t, const Eigen::Ref<const Eigen::VectorXd>& X) {
    const EventTrigger& tr = triggers_[i];
    if (tr.has_fired() && t - tr.last_event_time_s() < tr.options().min_dwell_s) {
      return -std::numeric_limits<double>::infinity();
    }
    const double v = CandidateInput(i, t, X);
    if (!std::isfinite(v)) return std::numeric_limits<double>::infinity();  // forces a stop at the failure
    return EventTriggerFunction(tr.options(), t, v, w_[i]);
  }

  double EventFunction(double t, const Eigen::Ref<const Eigen::VectorXd>& X) {
    double g = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < N_; ++i) g = std::max(g, TriggerValue(i, t, X));
    return std::isinf(g) && g < 0 ? -1.0 : g;
  }

  // Event of agent i at t: w_i = v_i(t), actuator jump (3.3) w_old → w_new.
  void Fire(int i, double t, const Eigen::Ref<const Eigen::VectorXd>& X) {
    const double v = CandidateInput(i, t, X);
    w_[i] = v;
    u_[i] = hysteresis_[i].Advance(v);
    triggers_[i].Fire(t, v);
    event_times_[i].push_back(t);
  }
  const std::vector<double>& event_times(int i) const { return event_times_[i]; }

 private:
  const std::vector<BacksteppingAgentSetup>& agents_;
  int N_;
  int size_ = 0;
  std::vector<AdaptiveBacksteppingController> controllers_;
  std::vector<std::vector<NeighbourMessage>> messages_;
  std::vector<models::BacklashHysteresis> hysteresis_;
  std::vector<EventTrigger> triggers_;
  std::vector<int> off_x_, off_c_;
  std::vector<double> u_, w_;
  std::vector<Eigen::VectorXd> scratch_;
  std::vector<std::vector<double>> event_times_;
  long failures_ = 0;
};

void Record(Network& net, const std::vector<BacksteppingAgentSetup>& agents, double t,
            const Eigen::Ref<const Eigen::VectorXd>& X, AdaptiveBacksteppingNetworkResult& r) {
  r.t.push_back(t);
  for (int i = 0; i < net.N(); ++i) {
    auto& tr = r.agents[i];
    const int n = agents[i].controller.order;
    for (int m = 0; m < n; ++m) tr.x.push_back(X[net.off_x(i) + m]);
    tr.u.push_back(net.u(i));
    tr.w.push_back(net.w(i));
    tr.v.push_back(net.CandidateInput(i, t, X));
    const int oc = net.off_c(i);
    const int p = agents[i].regressor->parameter_count();
    const int slots = net.controller(i).controller_state_size() - 4;
    tr.z.push_back(X[oc]);
    for (int k = 0; k < p; ++k) tr.theta_hat.push_back(X[oc + 1 + k]);
    tr.psi_hat.push_back(X[oc + 1 + slots]);
    tr.d_hat.push_back(X[oc + 2 + slots]);
    tr.p_hat.push_back(X[oc + 3 + slots]);
  }
}

double OutputSpread(const Network& net, const Eigen::Ref<const Eigen::VectorXd>& X) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i < net.N(); ++i) {
    lo = std::min(lo, X[net.off_x(i)]);
    hi = std::max(hi, X[net.off_x(i)]);
  }
  return hi - lo;
}

template <class V>
bool AllFinite(const V& v) {
  for (double d : v) {
    if (!std::isfinite(d)) return false;
  }
  return true;
}

}  // namespace

AdaptiveBacksteppingNetworkResult SimulateAdaptiveBacksteppingNetwork(
    const models::Graph& graph, const std::vector<BacksteppingAgentSetup>& agents,
    const AdaptiveBacksteppingNetworkOptions& options) {
  std::string why;
  if (options.Validate(&why) != Status::kSolved) throw std::invalid_argument(why);
  const auto wall_start = std::chrono::steady_clock::now();
  Network net(graph, agents);
  const int N = net.N();
  AdaptiveBacksteppingNetworkResult r;
  r.agents.resize(N);

  models::AdaptiveIntegratorOptions io;
  io.method = models::AdaptiveMethod::kDormandPrince5;
  io.relative_tolerance = options.relative_tolerance;
  io.absolute_tolerance = options.absolute_tolerance;
  io.max_step_s = options.max_step_s;
  io.initial_step_s = std::min(1e-4, options.max_step_s);
  models::AdaptiveIntegrator integ([&net](double t, const Eigen::Ref<const Eigen::VectorXd>& X,
                                          Eigen::Ref<Eigen::VectorXd> Xdot) { net.Rhs(t, X, Xdot); },
                                   io);
  models::EventLocationOptions lo;
  lo.time_tolerance_s = options.event_time_tolerance_s;
  const models::EventFunction g = [&net](double t, const Eigen::Ref<const Eigen::VectorXd>& X) {
    return net.EventFunction(t, X);
  };

  Eigen::VectorXd X = net.InitialState();
  for (int i = 0; i < N; ++i) net.Fire(i, 0.0, X);  // t_0 = 0: every agent transmits v_i(0)
  Record(net, agents, 0.0, X, r);
  long next_record = 1;
  integ.Initialize(0.0, X);
  Eigen::VectorXd Xs(net.size());
  const double T = options.horizon_s;
  long total_events = N;
  r.status = Status::kSolved;
  bool done = false;
  while (!done) {
    if (integ.steps() >= options.max_steps || r.steps >= options.max_steps) {
      r.status = Status::kIterationLimit;
      r.message = "step budget exhausted";
      break;
    }
    if (integ.Step() != Status::kSolved) {
      r.status = Status::kNumericalFailure;
      r.message = "integration failed: " + std::string(models::IntegrationStopName(integ.last_stop())) +
                  " at t = " + std::to_string(integ.t_now());
      break;
    }
    ++r.steps;
    const models::EventLocation loc = LocateFirstRoot(integ, g, lo);
    const bool event = loc.found && loc.t <= T;
    const double t_cut = event ? loc.t : std::min(integ.t_now(), T);
    // Samples of the time series inside (t_prev, t_cut].
    while (next_record * options.record_period_s <= t_cut + 1e-12) {
      const double ts = std::min(next_record * options.record_period_s, t_cut);
      integ.Interpolate(std::max(ts, integ.t_prev()), Xs);
      Record(net, agents, ts, Xs, r);
      ++next_record;
    }
    if (event) {
      X = loc.x;
      r.max_event_bracket_s = std::max(r.max_event_bracket_s, loc.bracket_high - loc.bracket_low);
      if (!loc.converged) ++r.unconverged_event_locations;
      for (int i = 0; i < N; ++i) {
        if (net.TriggerValue(i, loc.t, X) >= 0.0) {
          net.Fire(i, loc.t, X);
          ++total_events;
        }
      }
      if (total_events > options.max_events) {
        r.status = Status::kIterationLimit;
        r.message = "more than max_events events (Zeno-like behaviour?)";
        r.t_reached = loc.t;
        break;
      }
      const double dt0 = std::max(std::min(integ.next_step_s(), options.max_step_s), 1e-10);
      integ.Initialize(loc.t, X, dt0);
      r.t_reached = loc.t;
    } else if (integ.t_now() >= T) {
      integ.Interpolate(T, Xs);
      X = Xs;
      r.t_reached = T;
      done = true;
    } else {
      r.t_reached = integ.t_now();
    }
  }
  if (!done) X = integ.state();
  r.rhs_evaluations = integ.rhs_evaluations();
  r.total_events = total_events;
  r.final_output_disagreement = OutputSpread(net, X);
  r.periodic_updates = static_cast<long>(N) * (static_cast<long>(std::floor(T / options.periodic_sample_period_s)) + 1);
  r.min_inter_event_s = std::numeric_limits<double>::infinity();
  r.all_finite = X.allFinite();
  for (int i = 0; i < N; ++i) {
    auto& tr = r.agents[i];
    tr.event_times = net.event_times(i);
    tr.min_inter_event_s = net.trigger(i).min_inter_event_s();
    r.events_per_agent.push_back(net.trigger(i).events());
    r.min_inter_event_s = std::min(r.min_inter_event_s, tr.min_inter_event_s);
    r.all_finite = r.all_finite && AllFinite(tr.x) && AllFinite(tr.u) && AllFinite(tr.w) && AllFinite(tr.v) &&
                   AllFinite(tr.z) && AllFinite(tr.theta_hat) && AllFinite(tr.psi_hat) && AllFinite(tr.d_hat) &&
                   AllFinite(tr.p_hat);
  }
  // Largest spread over the last second of recorded samples.
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    if (r.t[k] < r.t_reached - 1.0) continue;
    double lo_y = std::numeric_limits<double>::infinity(), hi_y = -lo_y;
    for (int i = 0; i < N; ++i) {
      const int n = agents[i].controller.order;
      const double y = r.agents[i].x[k * n];
      lo_y = std::min(lo_y, y);
      hi_y = std::max(hi_y, y);
    }
    r.max_output_disagreement_last_second = std::max(r.max_output_disagreement_last_second, hi_y - lo_y);
  }
  r.controller_failures = net.failures();
  if (r.status == Status::kSolved && !r.all_finite) {
    r.status = Status::kNumericalFailure;
    r.message = "a signal became non-finite";
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace concord::online
