#pragma once
// Error-controlled integration of ẋ = f(t, x) with dense output, step by
// step, so that callers can see each accepted step [t_prev, t_now],
// interpolate the state anywhere inside it and locate event-trigger
// instants between steps (LocateFirstRoot below).
//
// Two methods (backend: Boost.Odeint, see ode.h):
//  * kDormandPrince5 — explicit Dormand–Prince 5(4), FSAL, with its
//    continuous extension (4th-order interpolant). The default for
//    non-stiff problems.
//  * kRosenbrock4 — the linearly implicit, L-stable Rosenbrock method of
//    order 4 (Shampine's parameters, Odeint `rosenbrock4`) with its 3rd-order
//    dense output, for stiff problems (Chapter 5 case 2, docs/thesis_notes.md). Needs
//    ∂f/∂x and ∂f/∂t: the caller's OdeJacobian, or forward differences.
//
// Error control: a step is accepted when the scaled local error estimate
// is ≤ 1, with the scale sc_i = absolute_tolerance + relative_tolerance·s_i:
//  * Dormand–Prince: max_i |err_i| / sc_i,  s_i = |x_i| + h|ẋ_i| (old state);
//  * Rosenbrock4:    √(mean_i (err_i / (w_i sc_i))²), s_i = max(|x_old,i|, |x_new,i|),
//    w_i = error_weight_i (1 when error_weight is empty).
// These are Odeint's error checkers (the weight w_i is ours: Odeint's
// rosenbrock4_controller with a per-component factor), stated here so that
// callers know the exact criterion.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "concord/models/ode.h"
#include "concord/models/status.h"

namespace concord::models {

enum class AdaptiveMethod {
  kDormandPrince5,
  kRosenbrock4,
};

struct AdaptiveIntegratorOptions {
  AdaptiveMethod method = AdaptiveMethod::kDormandPrince5;
  // Local error tolerances (see the header comment for the exact norm).
  // Both finite and ≥ 0, not both 0.
  double absolute_tolerance = 1e-8;
  double relative_tolerance = 1e-8;
  // First trial step, s (> 0). The controller adapts it from there.
  double initial_step_s = 1e-4;
  // Largest step, s; 0 = unlimited. Steps never exceed it (> 0 or 0).
  double max_step_s = 0.0;
  // An accepted step shorter than this (s) ends the run with
  // kStepSizeUnderflow, as does a step that fails 500 times in a row
  // (Odeint's limit). ≥ 0.
  double min_step_s = 1e-13;
  // Integrate() ends with kMaxSteps (status kIterationLimit) after this many
  // accepted steps (> 0).
  long max_steps = 10'000'000;
  // Forward-difference Jacobian (Rosenbrock4 without a user Jacobian): the
  // perturbation of x_j is finite_difference_step·max(1, |x_j|), of t
  // finite_difference_step·max(1, |t|). > 0; the default is √ε.
  double finite_difference_step = 1.4901161193847656e-08;
  // kRosenbrock4 only (must be empty for kDormandPrince5): w_i > 0 multiplies
  // component i's error scale, so its tolerances become w_i·absolute and
  // w_i·relative (e.g. a state slaved to others by a very fast loop, whose
  // local error decays before it propagates). Empty = 1 for every component;
  // otherwise its size must be the state size given to Initialize().
  Eigen::VectorXd error_weight;

  // kSolved, or kInvalidInput with *why naming the field, its value and the rule.
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

class AdaptiveIntegrator {
 public:
  // Called after every accepted step; return false to stop.
  using Observer = std::function<bool(const class AdaptiveIntegrator& integrator)>;

  // Throws std::invalid_argument when options fail Validate() or f is empty.
  // `jacobian` is used by kRosenbrock4 only (empty = forward differences).
  AdaptiveIntegrator(OdeRhs f, const AdaptiveIntegratorOptions& options = {}, OdeJacobian jacobian = {});
  ~AdaptiveIntegrator();
  AdaptiveIntegrator(AdaptiveIntegrator&&) noexcept;
  AdaptiveIntegrator& operator=(AdaptiveIntegrator&&) noexcept;

  // Starts (or restarts, e.g. after a discontinuity of f) from (t0, x0);
  // t_prev = t_now = t0. The next trial step is initial_step_s, or `dt0` when
  // given (> 0). Throws std::invalid_argument for an empty or non-finite x0,
  // a non-finite t0 or an error_weight whose size is not x0's.
  void Initialize(double t0, const Eigen::Ref<const Eigen::VectorXd>& x0, double dt0 = 0.0);

  // One accepted step [t_prev, t_now]. Returns kSolved; kNumericalFailure
  // when no step size meets the tolerance, the step underflows or the state
  // is not finite (then last_stop() says which, and t_now()/state() stay at
  // the last finite state); kInvalidInput when not initialised.
  [[nodiscard]] Status Step();

  // Steps until t_now ≥ t_end (steps may overshoot t_end: the dense output
  // covers it; `x_end`, when given (size n), receives x(t_end) by
  // interpolation). A t_end already inside the last step [t_prev, t_now]
  // takes no step, so that output times closer than a step can be
  // requested in increasing order. The observer, when given, runs after each
  // step. Throws std::invalid_argument when not initialised, t_end < t_prev
  // or x_end has the wrong size.
  IntegrationResult Integrate(double t_end, Eigen::VectorXd* x_end = nullptr, const Observer& observer = {});

  bool initialized() const;
  int state_size() const;
  double t_prev() const;                 // start of the last accepted step
  double t_now() const;                  // end of the last accepted step
  double next_step_s() const;            // the controller's proposal for the next step
  const Eigen::VectorXd& state() const;  // x(t_now)
  IntegrationStop last_stop() const;     // why the last Step()/Integrate() ended
  long steps() const;                    // accepted steps since Initialize()
  long rhs_evaluations() const;          // calls of f since construction
  long jacobian_evaluations() const;     // Jacobian evaluations (user or finite differences)
  const AdaptiveIntegratorOptions& options() const;

  // Dense output: x(t) for t ∈ [t_prev, t_now] (order 4 for Dormand–Prince,
  // 3 for Rosenbrock4). `x` must have size n. Throws std::invalid_argument
  // for t outside the last step (by more than 1e-12·max(1,|t_now|)) or a
  // wrong size. Allocation-free.
  void Interpolate(double t, Eigen::Ref<Eigen::VectorXd> x) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ---- event location on the dense output ------------------------------------

// Scalar event function g(t, x); an event is a zero crossing of g.
using EventFunction = std::function<double(double t, const Eigen::Ref<const Eigen::VectorXd>& x)>;

struct EventLocationOptions {
  // Stop when the bracket [a, b] around the root has b − a ≤ this, s (> 0).
  double time_tolerance_s = 1e-12;
  // Bisection/Illinois iterations at most (> 0); the bracket is returned
  // when they run out (converged = false).
  int max_iterations = 200;
  // g is sampled at this many equal sub-intervals of the step (≥ 1) to find
  // the first sign change, so that two roots inside one step are not missed
  // when they are further apart than (t_now − t_prev)/subintervals.
  int subintervals = 4;

  // kSolved, or kInvalidInput with *why naming the field, its value and the rule.
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

struct EventLocation {
  bool found = false;      // g changes sign in (t_prev, t_now] (or g(t_now) = 0)
  bool converged = false;  // the bracket shrank to time_tolerance_s
  // The event time: bracket_high, the end of the final bracket at which g
  // has already crossed (or reached) zero.
  double t = std::numeric_limits<double>::quiet_NaN();
  double bracket_low = std::numeric_limits<double>::quiet_NaN();   // g(bracket_low) has the sign of g(t_prev)
  double bracket_high = std::numeric_limits<double>::quiet_NaN();  // g(bracket_high) has the other sign, or is 0
  Eigen::VectorXd x;                                               // the interpolated state at t
  int iterations = 0;
  int g_evaluations = 0;
};

// The first zero crossing of g in the last accepted step of `integrator`
// (t_prev, t_now]: g is sampled at options.subintervals equal sub-intervals
// to find the first sign change (g(t_prev)·g(b) < 0, or g(b) = 0), then the
// Illinois variant of regula falsi narrows the bracket to
// time_tolerance_s. A root at t_prev itself belongs to the previous step and
// is not reported. The root is the root of g on the interpolant, so its
// accuracy is also bounded by the interpolation error. Throws
// std::invalid_argument for invalid options or an integrator that has not
// taken a step.
EventLocation LocateFirstRoot(const AdaptiveIntegrator& integrator, const EventFunction& g,
                              const EventLocationOptions& options = {});

}  // namespace concord::models
