#pragma once
// The one integration loop of a continuous-time closed loop (plants and
// controllers stacked in one state), shared by every continuous-time
// scenario and by online::SimulateAdaptiveBacksteppingNetwork:
//
//   x(0) = x0; sample at t = 0;
//   repeat: one accepted step [t_prev, t_now] of the adaptive integrator
//     (adaptive_integrator.h, Dormand–Prince 5(4) or Rosenbrock 4);
//     the system's AfterStep() at t_now (a failure stops the run);
//     with events: the first zero of EventFunction on the dense output in
//       (t_prev, t_now] cuts the step at t_e (located to the stated
//       tolerance, LocateFirstRoot);
//     every sample time t_k ≤ t_cut (+ sample_slack_s) is sampled on the
//       dense output (t_k = k·sample_period_s, the last one exactly the
//       horizon); a failed sample stops the run;
//     at an event: ApplyEvents(t_e, x) may jump the state, and the
//       integration restarts there;
//   until t_now ≥ horizon.
//
// A step the integrator cannot take is, with locate_failures, retried from
// the last accepted state with a step ten times smaller (the first retry from
// min(last step, sample period)), down to min_locate_step_s or
// max_locate_restarts retries per sample interval; then the system's
// ClassifyStop() says why (time, agent, reason). Without locate_failures the
// run stops at once with kIntegrationFailed.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>

#include "concord/models/adaptive_integrator.h"
#include "concord/models/run_status.h"

namespace concord::models {

class ClosedLoopSystem {
 public:
  virtual ~ClosedLoopSystem() = default;
  // ẋ = f(t, x). A failure inside may be signalled by a non-finite ẋ.
  virtual void Rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> dx) = 0;
  // ∂f/∂x, ∂f/∂t for Rosenbrock 4 (else forward differences).
  virtual bool HasJacobian() const { return false; }
  virtual void Jacobian(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& /*x*/,
                        Eigen::Ref<Eigen::MatrixXd> /*dfdx*/, Eigen::Ref<Eigen::VectorXd> /*dfdt*/) {}
  // Events: a zero crossing of g(t, x) cuts the step; ApplyEvents() then
  // fires them (it may change x) and returns how many fired.
  virtual bool HasEvents() const { return false; }
  virtual double EventFunction(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& /*x*/) { return -1.0; }
  virtual long ApplyEvents(double /*t*/, Eigen::Ref<Eigen::VectorXd> /*x*/) { return 0; }
  // Before each step attempt (e.g. to clear a failure noted inside Rhs).
  virtual void BeforeStep() {}
  // After each accepted step, at (t_now, x(t_now)).
  virtual std::optional<RunFailure> AfterStep(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& /*x*/) {
    return std::nullopt;
  }
  // At each sample time (the first at t = 0 with x0).
  virtual std::optional<RunFailure> Sample(double t, const Eigen::Ref<const Eigen::VectorXd>& x) = 0;
  // Why the integrator could not continue from (t, x), the last accepted state.
  virtual RunFailure ClassifyStop(double t, const Eigen::VectorXd& /*x*/, const AdaptiveIntegrator& integrator) {
    return {RunStatus::kIntegrationFailed, t, -1, std::string(IntegrationStopName(integrator.last_stop()))};
  }
};

struct ClosedLoopIntegrationOptions {
  AdaptiveIntegratorOptions integrator;
  double horizon_s = 1.0;        // > 0
  double sample_period_s = 0.1;  // > 0; samples at k·period, k = 1 … samples
  long samples = 10;             // ≥ 1
  // The last sample exactly at the horizon (instead of samples·period).
  bool last_sample_at_horizon = true;
  // A sample time is reached when t_k ≤ t_cut + sample_slack_s (≥ 0); it is
  // then taken at min(t_k, t_cut).
  double sample_slack_s = 0.0;
  bool locate_failures = false;
  double min_locate_step_s = 1e-10;  // > 0
  int max_locate_restarts = 40;      // ≥ 0
  EventLocationOptions events;
  long max_steps = 20'000'000;  // kIterationLimit beyond this many accepted steps
  long max_events = 2'000'000;  // kIterationLimit beyond this many events in total
  // Progress: the fraction of sample intervals done, every 100 samples.
  std::function<void(double fraction)> progress;
  // Asked before every step: true stops the run there with kInterrupted at
  // the last sample taken (e.g. after SIGINT; may be empty).
  std::function<bool()> stop_requested;

  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

struct ClosedLoopIntegrationResult {
  bool completed = false;
  double t_reached = 0.0;  // the last time reached (the failure time when it stopped early)
  std::optional<RunFailure> failure;
  long steps = 0;                    // accepted steps, over every restart
  long rhs_evaluations = 0;          // by the integrator
  long jacobian_evaluations = 0;     // by the integrator
  long events = 0;                   // fired by ApplyEvents
  double max_event_bracket_s = 0.0;  // widest final bracket of a located event
  long unconverged_event_locations = 0;
  // x(final_time): x(horizon) when completed, else the integrator's last accepted (finite) state.
  double final_time = 0.0;
  Eigen::VectorXd final_state;
};

// Integrates `system` from x0 at t = 0. Throws std::invalid_argument for
// invalid options or an empty x0; every run-time stop is a RunFailure.
ClosedLoopIntegrationResult IntegrateClosedLoop(ClosedLoopSystem& system, const Eigen::VectorXd& x0,
                                                const ClosedLoopIntegrationOptions& options);

}  // namespace concord::models
