#pragma once
// Ordinary differential equations ẋ = f(t, x) as Concord's integrators see
// them, and the result every integrator returns.
//
// Integrator library: Boost.Odeint (Boost 1.74, Debian's libboost-dev),
// used privately behind Concord's own API (rk4_integrator.h,
// adaptive_integrator.h) so that no Boost type appears in a public header.
// Chosen because it is header-only and already a build dependency (no new
// package), is well kept as part of Boost, and provides exactly the three
// methods the thesis needs: classic fixed-step RK4 (discrete/periodic
// control), the Dormand–Prince 5(4) pair with error control and dense
// output (continuous-time event triggers need the state between steps), and
// the stiff, error-controlled Rosenbrock4 with dense output (Chapter 5
// case 2 is stiff, docs/thesis_notes.md). SUNDIALS CVODE was the alternative; it would
// have added a package and a C API for no extra capability here.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <string_view>

#include "concord/models/status.h"

namespace concord::models {

// Right-hand side ẋ = f(t, x). `x` has the state size n; `xdot` arrives
// sized n and must be filled, not resized.
using OdeRhs =
    std::function<void(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot)>;

// Jacobian of the right-hand side: dfdx = ∂f/∂x (n×n) and dfdt = ∂f/∂t (n),
// both arriving sized and to be filled. Used by the stiff method; when none is
// given it is formed by forward differences.
using OdeJacobian = std::function<void(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                       Eigen::Ref<Eigen::MatrixXd> dfdx, Eigen::Ref<Eigen::VectorXd> dfdt)>;

// Why an integration stopped (kept beside the library status, docs/style.md
// item 8).
enum class IntegrationStop {
  kReachedEnd,         // reached the end time                        (status kSolved)
  kStoppedByObserver,  // the caller's observer asked to stop         (status kSolved)
  kStepSizeUnderflow,  // the accepted step fell below the minimum, or
                       // no step size met the tolerance              (status kNumericalFailure)
  kNonFiniteState,     // the state (or f) became NaN or ±Inf         (status kNumericalFailure)
  kMaxSteps,           // the step budget ran out                     (status kIterationLimit)
};

std::string_view IntegrationStopName(IntegrationStop stop);

// Outcome of Integrate(). Starts in a failure state (docs/style.md item 7).
struct IntegrationResult {
  Status status = Status::kNumericalFailure;  // kSolved when t_end was reached or the observer stopped
  IntegrationStop stop = IntegrationStop::kNonFiniteState;
  double t_reached = 0.0;    // time of the last valid state, s (where a failure happened)
  long steps = 0;            // accepted steps
  long rhs_evaluations = 0;  // calls of f (finite-difference Jacobians included)
  long jacobian_evaluations = 0;
  std::string message;

  // One line: status, time reached, steps, evaluations, message.
  std::string Summary() const;
};

}  // namespace concord::models
