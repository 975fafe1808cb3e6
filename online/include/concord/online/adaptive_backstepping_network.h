#pragma once
// Continuous-time closed loop of Chapter 3: N agents (3.1) — any
// models::ContinuousAgent with state size n and one input — each with a
// backlash-like hysteresis block (3.2) between the held command w_i and the
// actuator output u_i, and one AdaptiveBacksteppingController per agent, the
// controllers exchanging their states x_i over a directed graph.
//
// Time integration: adaptive Dormand–Prince 5(4) with dense output
// (models/adaptive_integrator.h) on the stacked state [x_i, c_i]_i (plant and
// controller states, (3.1), (3.6), (3.39)). Between events every w_i, hence
// every u_i, is constant: (3.2) gives du_i/dt = 0. Events: after every
// accepted step the event function G(t) = max_i f_i(t), f_i = |v_i(t) − w_i| −
// δ_i|w_i| − μ_i e^{−αt} (3.29), is searched for its first zero crossing on
// the dense output (LocateFirstRoot, bracket ≤ event_time_tolerance_s); the
// step is cut there, every agent with f_i ≥ 0 updates w_i = v_i(t_k) and its
// actuator jumps by the exact monotone-step closed form (3.3) from
// (w_old, u_old) to w_new (docs/thesis_notes.md), and the integration restarts at t_k.
// So event instants are located between steps to the stated tolerance, not
// rounded to a step or a sampling grid.
//
// The minimum inter-event time over all agents (the Zeno check of Section
// 3.4) is reported; nothing enforces a positive one unless the trigger's
// dwell time is set (off by default).

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "concord/models/adaptive_integrator.h"
#include "concord/models/backlash_hysteresis.h"
#include "concord/models/closed_loop_integration.h"
#include "concord/models/continuous_agent.h"
#include "concord/models/graph.h"
#include "concord/models/status.h"
#include "concord/models/strict_feedback_plant.h"
#include "concord/online/adaptive_backstepping_controller.h"

namespace concord::online {

// The regressor's double evaluation as the plant model takes it
// (models::StrictFeedbackPlant::Regressor); the callable keeps `regressor`
// alive. Throws std::invalid_argument when `regressor` is null.
models::StrictFeedbackPlant::Regressor PlantRegressor(std::shared_ptr<const BacksteppingRegressor> regressor);

// The plant (3.1) ẋ_q = x_{q+1} + φ_qᵀθ, ẋ_n = b u + φ_nᵀθ + d(t, x) with the
// same φ the controller is given (models/strict_feedback_plant.h), for
// examples and tests of orders other than the manipulator's. Throws
// std::invalid_argument when `regressor` is null, θ does not have
// regressor->parameter_count() entries, or the plant refuses its data.
std::shared_ptr<const models::StrictFeedbackPlant> MakeStrictFeedbackPlant(
    std::shared_ptr<const BacksteppingRegressor> regressor, Eigen::VectorXd theta, double b,
    models::StrictFeedbackPlant::Disturbance disturbance = {});

struct BacksteppingAgentSetup {
  std::shared_ptr<const models::ContinuousAgent> plant;    // ẋ = f(t, x, u), u the actuator output
  std::shared_ptr<const BacksteppingRegressor> regressor;  // φ_i as the controller knows it
  models::BacklashHysteresisParameters hysteresis;         // (3.2)
  double u0 = 0.0;                                         // actuator output at t = 0 (with ω = 0)
  Eigen::VectorXd x0;                                      // initial state, n numbers
  AdaptiveBacksteppingOptions controller;
};

struct AdaptiveBacksteppingNetworkOptions {
  double horizon_s = 40.0;                 // simulated time, s (> 0)
  double record_period_s = 0.01;           // the time series are sampled every this many s (> 0)
  double periodic_sample_period_s = 1e-3;  // reference: updates periodic sampling would make (> 0)
  // Integrator (error control per models/adaptive_integrator.h).
  double relative_tolerance = 1e-8;
  double absolute_tolerance = 1e-9;
  double max_step_s = 0.01;  // > 0
  // Event instants are located to a bracket of at most this width, s (> 0).
  double event_time_tolerance_s = 1e-10;
  long max_events = 2'000'000;  // stop (kIterationLimit) beyond this many events in total
  long max_steps = 20'000'000;
  // Called with the fraction of the horizon done (optional).
  std::function<void(double fraction)> progress;

  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

struct BacksteppingAgentTrace {
  std::vector<double> x;          // per sample, n numbers (row-major: sample × n)
  std::vector<double> u;          // actuator output u_i
  std::vector<double> w;          // held command w_i (the hysteresis input)
  std::vector<double> v;          // candidate v_i (3.38)
  std::vector<double> z;          // auxiliary state z_i (3.6)
  std::vector<double> theta_hat;  // per sample, p_i numbers
  std::vector<double> psi_hat, d_hat, p_hat;
  std::vector<double> event_times;  // t_k^i, including t_0
  double min_inter_event_s = 0.0;   // +∞ with fewer than two events
};

struct AdaptiveBacksteppingNetworkResult {
  Status status = Status::kNumericalFailure;  // kSolved: reached the horizon
  std::string message;
  std::vector<double> t;  // sample times
  std::vector<BacksteppingAgentTrace> agents;
  std::vector<long> events_per_agent;
  long total_events = 0;
  long periodic_updates = 0;               // N·⌊horizon / periodic_sample_period⌋ + N
  double min_inter_event_s = 0.0;          // over all agents (+∞ if none)
  double max_event_bracket_s = 0.0;        // widest final bracket of a located event (≤ tolerance when converged)
  long unconverged_event_locations = 0;    // events whose bracket did not shrink to the tolerance
  double final_output_disagreement = 0.0;  // max_ij |y_i − y_j| at the horizon
  double max_output_disagreement_last_second = 0.0;
  bool all_finite = false;  // every recorded signal finite
  double t_reached = 0.0;
  long steps = 0;
  long rhs_evaluations = 0;
  long controller_failures = 0;  // Evaluate() calls that did not return kSolved
  double wall_time_s = 0.0;

  std::string Summary() const;
};

class AdaptiveBacksteppingClosedLoop;

// The closed-loop integrator's options for these network options (Dormand–
// Prince with dense output, events located to event_time_tolerance_s,
// samples every record_period_s). Throws std::invalid_argument for invalid
// options.
models::ClosedLoopIntegrationOptions NetworkIntegrationOptions(const AdaptiveBacksteppingNetworkOptions& options,
                                                               int num_agents);
// The result of an integration of `net` (adaptive_backstepping_closed_loop.h):
// traces, events, disagreement, finiteness.
AdaptiveBacksteppingNetworkResult CollectNetworkResult(const AdaptiveBacksteppingClosedLoop& net,
                                                       const models::ClosedLoopIntegrationResult& run,
                                                       const std::vector<BacksteppingAgentSetup>& agents,
                                                       const AdaptiveBacksteppingNetworkOptions& options);

// Runs the closed loop on `graph` (a_ij > 0: i receives x_j). Throws
// std::invalid_argument when sizes disagree, options fail Validate(), or a
// controller's Setup() fails (its message).
AdaptiveBacksteppingNetworkResult SimulateAdaptiveBacksteppingNetwork(
    const models::Graph& graph, const std::vector<BacksteppingAgentSetup>& agents,
    const AdaptiveBacksteppingNetworkOptions& options = {});

}  // namespace concord::online
