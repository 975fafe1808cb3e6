#include "concord/online/adaptive_backstepping_network.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "concord/models/options_check.h"
#include "concord/online/adaptive_backstepping_closed_loop.h"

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
  return models::OptionsCheck("AdaptiveBacksteppingNetworkOptions", why)
      .Positive("horizon_s", horizon_s)
      .Positive("record_period_s", record_period_s)
      .Positive("periodic_sample_period_s", periodic_sample_period_s)
      .Positive("relative_tolerance", relative_tolerance)
      .Positive("absolute_tolerance", absolute_tolerance)
      .Positive("max_step_s", max_step_s)
      .Positive("event_time_tolerance_s", event_time_tolerance_s)
      .IntAtLeast("max_events", max_events, 1)
      .IntAtLeast("max_steps", max_steps, 1)
      .status();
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

template <class V>
bool AllFinite(const V& v) {
  for (double d : v) {
    if (!std::isfinite(d)) return false;
  }
  return true;
}

// Samples k·period for every k with k·period ≤ horizon (to 1e-12 s).
long SampleCount(double horizon, double period) {
  long n = static_cast<long>(std::floor(horizon / period));
  while ((n + 1) * period <= horizon + 1e-12) ++n;
  while (n > 0 && n * period > horizon + 1e-12) --n;
  return n;
}

}  // namespace

models::ClosedLoopIntegrationOptions NetworkIntegrationOptions(const AdaptiveBacksteppingNetworkOptions& options,
                                                               int num_agents) {
  std::string why;
  if (options.Validate(&why) != Status::kSolved) throw std::invalid_argument(why);
  models::ClosedLoopIntegrationOptions o;
  o.integrator.method = models::AdaptiveMethod::kDormandPrince5;
  o.integrator.relative_tolerance = options.relative_tolerance;
  o.integrator.absolute_tolerance = options.absolute_tolerance;
  o.integrator.max_step_s = options.max_step_s;
  o.integrator.initial_step_s = std::min(1e-4, options.max_step_s);
  o.horizon_s = options.horizon_s;
  o.sample_period_s = options.record_period_s;
  o.samples = std::max(1L, SampleCount(options.horizon_s, options.record_period_s));
  o.last_sample_at_horizon = false;
  o.sample_slack_s = 1e-12;
  o.events.time_tolerance_s = options.event_time_tolerance_s;
  o.max_steps = options.max_steps;
  o.max_events = options.max_events - num_agents;  // the N transmissions at t_0 count too
  o.progress = options.progress;
  return o;
}

AdaptiveBacksteppingNetworkResult CollectNetworkResult(const AdaptiveBacksteppingClosedLoop& net,
                                                       const models::ClosedLoopIntegrationResult& run,
                                                       const std::vector<BacksteppingAgentSetup>& agents,
                                                       const AdaptiveBacksteppingNetworkOptions& options) {
  const int N = net.N();
  const double T = options.horizon_s;
  AdaptiveBacksteppingNetworkResult r;
  r.status = run.completed                                               ? Status::kSolved
             : run.failure->status == models::RunStatus::kIterationLimit ? Status::kIterationLimit
                                                                         : Status::kNumericalFailure;
  if (!run.completed) {
    r.message = run.failure->status == models::RunStatus::kIntegrationFailed
                    ? "integration failed: " + run.failure->reason + " at t = " + std::to_string(run.failure->time_s)
                    : run.failure->reason;
  }
  r.t = net.sample_times();
  r.t_reached = run.t_reached;
  r.steps = run.steps;
  r.rhs_evaluations = run.rhs_evaluations;
  r.total_events = N + run.events;
  r.max_event_bracket_s = run.max_event_bracket_s;
  r.unconverged_event_locations = run.unconverged_event_locations;
  const Eigen::VectorXd& X = run.final_state;
  r.final_output_disagreement = net.OutputSpread(X);
  r.periodic_updates = static_cast<long>(N) * (static_cast<long>(std::floor(T / options.periodic_sample_period_s)) + 1);
  r.min_inter_event_s = std::numeric_limits<double>::infinity();
  r.all_finite = X.allFinite();
  r.agents.resize(N);
  for (int i = 0; i < N; ++i) {
    auto& tr = r.agents[i];
    tr = net.trace(i);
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
  r.controller_failures = net.controller_failures();
  if (r.status == Status::kSolved && !r.all_finite) {
    r.status = Status::kNumericalFailure;
    r.message = "a signal became non-finite";
  }
  return r;
}

AdaptiveBacksteppingNetworkResult SimulateAdaptiveBacksteppingNetwork(
    const models::Graph& graph, const std::vector<BacksteppingAgentSetup>& agents,
    const AdaptiveBacksteppingNetworkOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const models::ClosedLoopIntegrationOptions o = NetworkIntegrationOptions(options, static_cast<int>(agents.size()));
  AdaptiveBacksteppingClosedLoop net(graph, agents);
  const Eigen::VectorXd X0 = net.Start();
  AdaptiveBacksteppingNetworkResult r =
      CollectNetworkResult(net, models::IntegrateClosedLoop(net, X0, o), agents, options);
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace concord::online
