#include "concord/models/closed_loop_integration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "concord/models/options_check.h"

namespace concord::models {

Status ClosedLoopIntegrationOptions::Validate(std::string* why) const {
  std::string inner;
  return OptionsCheck("ClosedLoopIntegrationOptions", why)
      .Positive("horizon_s", horizon_s)
      .Positive("sample_period_s", sample_period_s)
      .IntAtLeast("samples", samples, 1)
      .NonNegative("sample_slack_s", sample_slack_s)
      .Positive("min_locate_step_s", min_locate_step_s)
      .IntAtLeast("max_locate_restarts", max_locate_restarts, 0)
      .IntAtLeast("max_steps", max_steps, 1)
      .IntAtLeast("max_events", max_events, 0)
      .Nested("integrator", integrator.Validate(&inner), inner)
      .Nested("events", events.Validate(&inner), inner)
      .status();
}

ClosedLoopIntegrationResult IntegrateClosedLoop(ClosedLoopSystem& system, const Eigen::VectorXd& x0,
                                                const ClosedLoopIntegrationOptions& o) {
  std::string why;
  if (o.Validate(&why) != Status::kSolved) throw std::invalid_argument(why);
  if (x0.size() == 0) throw std::invalid_argument("IntegrateClosedLoop: empty initial state");
  OdeJacobian jacobian;
  if (system.HasJacobian()) {
    jacobian = [&system](double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::MatrixXd> dfdx,
                         Eigen::Ref<Eigen::VectorXd> dfdt) { system.Jacobian(t, x, dfdx, dfdt); };
  }
  AdaptiveIntegrator integ([&system](double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                     Eigen::Ref<Eigen::VectorXd> dx) { system.Rhs(t, x, dx); },
                           o.integrator, jacobian);
  integ.Initialize(0.0, x0);

  ClosedLoopIntegrationResult r;
  const long N = o.samples;
  const double T = o.horizon_s, dt = o.sample_period_s;
  const auto sample_time = [&](long k) { return k == N && o.last_sample_at_horizon ? T : k * dt; };
  r.failure = system.Sample(0.0, x0);
  if (r.failure) {
    r.final_state = x0;
    return r;
  }
  double last_sample = 0.0;
  long k = 1;  // the next sample
  int restarts = 0;
  long steps_before_restart = 0;  // the integrator's count is per Initialize()
  const auto steps_so_far = [&] { return steps_before_restart + integ.steps(); };
  bool done = false;
  Eigen::VectorXd xs(x0.size());
  while (!done && !r.failure) {
    if (o.stop_requested && o.stop_requested()) {
      r.failure = RunFailure{RunStatus::kInterrupted, last_sample, -1, "interrupted before the horizon"};
      break;
    }
    if (steps_so_far() >= o.max_steps) {
      r.failure = RunFailure{RunStatus::kIterationLimit, integ.t_now(), -1, "step budget exhausted"};
      break;
    }
    system.BeforeStep();
    if (integ.Step() != Status::kSolved) {
      if (o.locate_failures) {
        // Retry from the last accepted state with a ten times smaller step
        // (the first retry from at most one sample period), until located.
        const double tried = std::fmax(integ.t_now() - integ.t_prev(), o.integrator.initial_step_s);
        const double next_try = (restarts == 0 ? std::fmin(tried, dt) : tried) * 0.1;
        if (next_try >= o.min_locate_step_s && restarts < o.max_locate_restarts) {
          ++restarts;
          steps_before_restart += integ.steps();
          integ.Initialize(integ.t_now(), integ.state(), next_try);
          continue;
        }
      }
      r.failure = system.ClassifyStop(integ.t_now(), integ.state(), integ);
      break;
    }
    if ((r.failure = system.AfterStep(integ.t_now(), integ.state()))) break;
    std::optional<EventLocation> event;
    if (system.HasEvents()) {
      EventLocation loc = LocateFirstRoot(
          integ, [&system](double t, const Eigen::Ref<const Eigen::VectorXd>& x) { return system.EventFunction(t, x); },
          o.events);
      if (loc.found && loc.t <= T) event = std::move(loc);
    }
    const double t_cut = event ? event->t : std::min(integ.t_now(), T);
    while (k <= N && sample_time(k) <= t_cut + o.sample_slack_s) {
      const double ts = std::min(sample_time(k), t_cut);
      integ.Interpolate(std::max(ts, integ.t_prev()), xs);
      if ((r.failure = system.Sample(ts, xs))) break;
      last_sample = ts;
      restarts = 0;
      if (o.progress && k % 100 == 0) o.progress(static_cast<double>(k) / N);
      ++k;
    }
    if (r.failure) break;
    if (event) {
      Eigen::VectorXd x = event->x;
      r.max_event_bracket_s = std::max(r.max_event_bracket_s, event->bracket_high - event->bracket_low);
      if (!event->converged) ++r.unconverged_event_locations;
      r.events += system.ApplyEvents(event->t, x);
      r.t_reached = event->t;
      if (r.events > o.max_events) {
        r.failure =
            RunFailure{RunStatus::kIterationLimit, event->t, -1, "more than max_events events (Zeno-like behaviour?)"};
        break;
      }
      const double max_step = o.integrator.max_step_s;
      const double dt0 =
          std::max(max_step > 0.0 ? std::min(integ.next_step_s(), max_step) : integ.next_step_s(), 1e-10);
      steps_before_restart += integ.steps();
      integ.Initialize(event->t, x, dt0);
      continue;
    }
    done = k > N && integ.t_now() >= T;
  }
  r.completed = !r.failure;
  r.steps = steps_so_far();
  r.rhs_evaluations = integ.rhs_evaluations();
  r.jacobian_evaluations = integ.jacobian_evaluations();
  if (r.completed) {
    r.t_reached = T;
    r.final_state.resize(x0.size());
    r.final_time = T;
    integ.Interpolate(std::max(T, integ.t_prev()), r.final_state);
  } else {
    r.t_reached = std::isfinite(r.failure->time_s) ? std::max(last_sample, r.failure->time_s) : last_sample;
    r.final_time = integ.t_now();
    r.final_state = integ.state();
  }
  return r;
}

}  // namespace concord::models
