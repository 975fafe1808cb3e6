#include "concord/models/adaptive_integrator.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <string>

#include "concord/models/options_check.h"
#include "internal/odeint_backend.h"

namespace concord::models {

Status AdaptiveIntegratorOptions::Validate(std::string* why) const {
  OptionsCheck check("AdaptiveIntegratorOptions", why);
  check.NonNegative("absolute_tolerance", absolute_tolerance)
      .NonNegative("relative_tolerance", relative_tolerance)
      .Rule(absolute_tolerance > 0.0 || relative_tolerance > 0.0, "relative_tolerance",
            "be > 0 when absolute_tolerance is 0", relative_tolerance)
      .Positive("initial_step_s", initial_step_s)
      .NonNegative("max_step_s", max_step_s)
      .NonNegative("min_step_s", min_step_s)
      .IntAtLeast("max_steps", max_steps, 1)
      .Positive("finite_difference_step", finite_difference_step)
      .Rule(error_weight.size() == 0 || method == AdaptiveMethod::kRosenbrock4, "error_weight",
            "be empty unless method is kRosenbrock4", "size " + std::to_string(error_weight.size()));
  for (Eigen::Index i = 0; i < error_weight.size() && check.ok(); ++i)
    check.Positive("error_weight[" + std::to_string(i) + "]", error_weight[i]);
  return check.status();
}

Status EventLocationOptions::Validate(std::string* why) const {
  return OptionsCheck("EventLocationOptions", why)
      .Positive("time_tolerance_s", time_tolerance_s)
      .IntAtLeast("max_iterations", max_iterations, 1)
      .IntAtLeast("subintervals", subintervals, 1)
      .status();
}

struct AdaptiveIntegrator::Impl {
  OdeRhs f;
  OdeJacobian jacobian;  // the user's, or forward differences
  AdaptiveIntegratorOptions options;
  std::unique_ptr<internal::DenseStepper> stepper;
  int n = 0;
  bool initialized = false;
  bool has_step = false;  // the dense output covers [t_prev, t_now] with t_prev < t_now
  double t_prev = 0.0;
  double t_now = 0.0;
  Eigen::VectorXd state;
  Eigen::VectorXd candidate;
  IntegrationStop last_stop = IntegrationStop::kReachedEnd;
  std::string last_message;
  long steps = 0;
  long rhs_evaluations = 0;
  long jacobian_evaluations = 0;
  // Forward-difference workspace.
  Eigen::VectorXd fd_x, fd_f0, fd_f1;

  void ForwardDifferenceJacobian(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::MatrixXd> dfdx,
                                 Eigen::Ref<Eigen::VectorXd> dfdt) {
    const double eps = options.finite_difference_step;
    fd_x = x;
    f(t, fd_x, fd_f0);
    ++rhs_evaluations;
    for (Eigen::Index j = 0; j < x.size(); ++j) {
      const double h = eps * std::max(1.0, std::abs(x(j)));
      fd_x(j) = x(j) + h;
      f(t, fd_x, fd_f1);
      ++rhs_evaluations;
      dfdx.col(j) = (fd_f1 - fd_f0) / h;
      fd_x(j) = x(j);
    }
    const double ht = eps * std::max(1.0, std::abs(t));
    f(t + ht, fd_x, fd_f1);
    ++rhs_evaluations;
    dfdt = (fd_f1 - fd_f0) / ht;
  }

  void MakeStepper() {
    internal::DenseStepperSettings s;
    s.state_size = n;
    s.absolute_tolerance = options.absolute_tolerance;
    s.relative_tolerance = options.relative_tolerance;
    s.max_step = options.max_step_s;
    s.error_weight = options.error_weight;
    if (options.method == AdaptiveMethod::kDormandPrince5) {
      stepper = internal::MakeDormandPrince5(s, internal::CountedRhs{&f, &rhs_evaluations});
    } else {
      OdeJacobian jac = jacobian;
      if (!jac) {
        jac = [this](double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::MatrixXd> dfdx,
                     Eigen::Ref<Eigen::VectorXd> dfdt) { ForwardDifferenceJacobian(t, x, dfdx, dfdt); };
        // The finite differences count their f calls themselves; count the
        // Jacobian evaluations through the wrapper.
      }
      stepper = internal::MakeRosenbrock4(s, internal::CountedRhs{&f, &rhs_evaluations}, std::move(jac),
                                          &jacobian_evaluations);
    }
  }
};

AdaptiveIntegrator::AdaptiveIntegrator(OdeRhs f, const AdaptiveIntegratorOptions& options, OdeJacobian jacobian)
    : impl_(std::make_unique<Impl>()) {
  if (!f) throw std::invalid_argument("AdaptiveIntegrator: empty right-hand side f");
  std::string why;
  if (options.Validate(&why) != Status::kSolved) throw std::invalid_argument(why);
  impl_->f = std::move(f);
  impl_->jacobian = std::move(jacobian);
  impl_->options = options;
}

AdaptiveIntegrator::~AdaptiveIntegrator() = default;
AdaptiveIntegrator::AdaptiveIntegrator(AdaptiveIntegrator&&) noexcept = default;
AdaptiveIntegrator& AdaptiveIntegrator::operator=(AdaptiveIntegrator&&) noexcept = default;

void AdaptiveIntegrator::Initialize(double t0, const Eigen::Ref<const Eigen::VectorXd>& x0, double dt0) {
  if (x0.size() == 0) throw std::invalid_argument("AdaptiveIntegrator::Initialize: empty x0");
  if (!x0.allFinite()) throw std::invalid_argument("AdaptiveIntegrator::Initialize: x0 is not finite");
  if (!std::isfinite(t0)) throw std::invalid_argument("AdaptiveIntegrator::Initialize: t0 is not finite");
  if (!(dt0 >= 0.0) || !std::isfinite(dt0)) {
    throw std::invalid_argument("AdaptiveIntegrator::Initialize: dt0 must be finite and ≥ 0 (0 = initial_step_s)");
  }
  Impl& m = *impl_;
  if (m.options.error_weight.size() != 0 && m.options.error_weight.size() != x0.size()) {
    throw std::invalid_argument("AdaptiveIntegrator::Initialize: error_weight has size " +
                                std::to_string(m.options.error_weight.size()) + ", x0 has size " +
                                std::to_string(x0.size()));
  }
  if (!m.stepper || m.n != x0.size()) {
    m.n = static_cast<int>(x0.size());
    m.state.resize(m.n);
    m.candidate.resize(m.n);
    m.fd_x.resize(m.n);
    m.fd_f0.resize(m.n);
    m.fd_f1.resize(m.n);
    m.MakeStepper();
  }
  m.state = x0;
  m.t_prev = m.t_now = t0;
  m.stepper->Initialize(t0, x0, dt0 > 0.0 ? dt0 : m.options.initial_step_s);
  m.initialized = true;
  m.has_step = false;
  m.steps = 0;
  m.last_stop = IntegrationStop::kReachedEnd;
  m.last_message.clear();
}

Status AdaptiveIntegrator::Step() {
  Impl& m = *impl_;
  if (!m.initialized) return Status::kInvalidInput;
  const double restart_dt = std::isfinite(m.stepper->next_step()) && m.stepper->next_step() > 0.0
                                ? m.stepper->next_step()
                                : m.options.initial_step_s;
  std::pair<double, double> interval;
  try {
    interval = m.stepper->DoStep();
  } catch (const std::exception& e) {
    m.last_stop = IntegrationStop::kStepSizeUnderflow;
    m.last_message =
        std::string("no step size met the tolerance at t = ") + std::to_string(m.t_now) + " (" + e.what() + ")";
    m.stepper->Initialize(m.t_now, m.state, restart_dt);
    m.has_step = false;
    return Status::kNumericalFailure;
  }
  m.stepper->CurrentState(m.candidate);
  if (!m.candidate.allFinite() || !std::isfinite(interval.second)) {
    m.last_stop = IntegrationStop::kNonFiniteState;
    m.last_message = "the state became non-finite in the step starting at t = " + std::to_string(m.t_now);
    m.stepper->Initialize(m.t_now, m.state, restart_dt);
    m.has_step = false;
    return Status::kNumericalFailure;
  }
  m.t_prev = interval.first;
  m.t_now = interval.second;
  m.state = m.candidate;
  m.has_step = m.t_now > m.t_prev;
  ++m.steps;
  const double next = m.stepper->next_step();
  if (m.t_now - m.t_prev < m.options.min_step_s || !(next >= m.options.min_step_s)) {
    m.last_stop = IntegrationStop::kStepSizeUnderflow;
    std::ostringstream msg;
    msg << "step size " << (m.t_now - m.t_prev) << " s (next " << next
        << " s) below min_step_s = " << m.options.min_step_s << " at t = " << m.t_now;
    m.last_message = msg.str();
    return Status::kNumericalFailure;
  }
  m.last_stop = IntegrationStop::kReachedEnd;
  return Status::kSolved;
}

IntegrationResult AdaptiveIntegrator::Integrate(double t_end, Eigen::VectorXd* x_end, const Observer& observer) {
  Impl& m = *impl_;
  if (!m.initialized) throw std::invalid_argument("AdaptiveIntegrator::Integrate: call Initialize() first");
  const double slack = 1e-12 * std::max(1.0, std::abs(m.t_now));
  if (!std::isfinite(t_end) || t_end < m.t_prev - slack) {
    std::ostringstream msg;
    msg << "AdaptiveIntegrator::Integrate expects a finite t_end ≥ t_prev = " << m.t_prev << ", got " << t_end;
    throw std::invalid_argument(msg.str());
  }
  if (x_end != nullptr && x_end->size() != m.n) {
    throw std::invalid_argument("AdaptiveIntegrator::Integrate expects x_end of size " + std::to_string(m.n) +
                                ", got " + std::to_string(x_end->size()));
  }
  IntegrationResult result;
  const long rhs_before = m.rhs_evaluations;
  const long jac_before = m.jacobian_evaluations;
  long steps_here = 0;
  auto finish = [&](Status status, IntegrationStop stop, double t_reached) {
    result.status = status;
    result.stop = stop;
    result.t_reached = t_reached;
    result.steps = steps_here;
    result.rhs_evaluations = m.rhs_evaluations - rhs_before;
    result.jacobian_evaluations = m.jacobian_evaluations - jac_before;
    return result;
  };
  while (m.t_now < t_end) {
    if (steps_here >= m.options.max_steps) {
      if (x_end != nullptr) *x_end = m.state;
      result.message =
          "max_steps = " + std::to_string(m.options.max_steps) + " reached at t = " + std::to_string(m.t_now);
      return finish(Status::kIterationLimit, IntegrationStop::kMaxSteps, m.t_now);
    }
    const long steps_before = m.steps;
    const Status s = Step();
    steps_here += m.steps - steps_before;
    if (s != Status::kSolved) {
      if (x_end != nullptr) *x_end = m.state;  // the last finite state (t_now)
      result.message = m.last_message;
      return finish(Status::kNumericalFailure, m.last_stop, m.t_now);
    }
    if (observer && !observer(*this)) {
      if (x_end != nullptr) *x_end = m.state;
      return finish(Status::kSolved, IntegrationStop::kStoppedByObserver, m.t_now);
    }
  }
  if (x_end != nullptr) Interpolate(t_end, *x_end);
  return finish(Status::kSolved, IntegrationStop::kReachedEnd, t_end);
}

bool AdaptiveIntegrator::initialized() const { return impl_->initialized; }
int AdaptiveIntegrator::state_size() const { return impl_->n; }
double AdaptiveIntegrator::t_prev() const { return impl_->t_prev; }
double AdaptiveIntegrator::t_now() const { return impl_->t_now; }
double AdaptiveIntegrator::next_step_s() const { return impl_->stepper ? impl_->stepper->next_step() : 0.0; }
const Eigen::VectorXd& AdaptiveIntegrator::state() const { return impl_->state; }
IntegrationStop AdaptiveIntegrator::last_stop() const { return impl_->last_stop; }
long AdaptiveIntegrator::steps() const { return impl_->steps; }
long AdaptiveIntegrator::rhs_evaluations() const { return impl_->rhs_evaluations; }
long AdaptiveIntegrator::jacobian_evaluations() const { return impl_->jacobian_evaluations; }
const AdaptiveIntegratorOptions& AdaptiveIntegrator::options() const { return impl_->options; }

void AdaptiveIntegrator::Interpolate(double t, Eigen::Ref<Eigen::VectorXd> x) const {
  const Impl& m = *impl_;
  if (!m.initialized) throw std::invalid_argument("AdaptiveIntegrator::Interpolate: call Initialize() first");
  if (x.size() != m.n) {
    throw std::invalid_argument("AdaptiveIntegrator::Interpolate expects x of size " + std::to_string(m.n) + ", got " +
                                std::to_string(x.size()));
  }
  const double slack = 1e-12 * std::max(1.0, std::abs(m.t_now));
  if (!(t >= m.t_prev - slack && t <= m.t_now + slack)) {
    std::ostringstream msg;
    msg << "AdaptiveIntegrator::Interpolate: t = " << t << " is outside the last step [" << m.t_prev << ", " << m.t_now
        << "]";
    throw std::invalid_argument(msg.str());
  }
  if (!m.has_step || t >= m.t_now) {
    x = m.state;
    return;
  }
  m.stepper->CalcState(std::max(t, m.t_prev), x);
}

EventLocation LocateFirstRoot(const AdaptiveIntegrator& integrator, const EventFunction& g,
                              const EventLocationOptions& options) {
  std::string why;
  if (options.Validate(&why) != Status::kSolved) throw std::invalid_argument(why);
  if (!g) throw std::invalid_argument("LocateFirstRoot: empty event function g");
  if (!integrator.initialized() || !(integrator.t_now() > integrator.t_prev())) {
    throw std::invalid_argument("LocateFirstRoot: the integrator has not taken a step");
  }
  EventLocation out;
  Eigen::VectorXd x(integrator.state_size());
  auto eval = [&](double t) {
    integrator.Interpolate(t, x);
    ++out.g_evaluations;
    return g(t, x);
  };
  const double t0 = integrator.t_prev();
  const double t1 = integrator.t_now();
  const double h = (t1 - t0) / options.subintervals;

  double lo = t0;
  double glo = eval(lo);
  double hi = t0;
  double ghi = glo;
  bool bracketed = false;
  for (int k = 1; k <= options.subintervals; ++k) {
    const double b = (k == options.subintervals) ? t1 : t0 + k * h;
    const double gb = eval(b);
    if (gb == 0.0 && b > t0) {
      out.found = true;
      out.converged = true;
      out.t = out.bracket_low = out.bracket_high = b;
      out.x = x;
      return out;
    }
    if (glo != 0.0 && (gb > 0.0) != (glo > 0.0)) {
      hi = b;
      ghi = gb;
      bracketed = true;
      break;
    }
    lo = b;  // g(t_prev) = 0 exactly: the reference sign is taken from the first non-zero sample
    glo = gb;
  }
  if (!bracketed) return out;

  out.found = true;
  int side = 0;
  double width_two_ago = hi - lo;
  double width_one_ago = hi - lo;
  bool bisect_next = false;
  while (hi - lo > options.time_tolerance_s && out.iterations < options.max_iterations) {
    ++out.iterations;
    double c = bisect_next ? 0.5 * (lo + hi) : hi - ghi * (hi - lo) / (ghi - glo);
    if (!(c > lo && c < hi)) c = 0.5 * (lo + hi);
    if (!(c > lo && c < hi)) break;  // the bracket is two adjacent doubles
    const double gc = eval(c);
    if (gc == 0.0) {
      lo = hi = c;
      break;
    }
    if ((gc > 0.0) == (glo > 0.0)) {
      lo = c;
      glo = gc;
      if (side == -1) ghi *= 0.5;  // Illinois: the same end moved twice, halve the other's value
      side = -1;
    } else {
      hi = c;
      ghi = gc;
      if (side == +1) glo *= 0.5;
      side = +1;
    }
    // Fall back to a bisection when two iterations did not halve the bracket.
    bisect_next = (hi - lo) > 0.5 * width_two_ago;
    width_two_ago = width_one_ago;
    width_one_ago = hi - lo;
  }
  out.bracket_low = lo;
  out.bracket_high = hi;
  out.t = hi;
  out.converged = (hi - lo) <= options.time_tolerance_s || !(0.5 * (lo + hi) > lo && 0.5 * (lo + hi) < hi);
  out.x.resize(integrator.state_size());
  integrator.Interpolate(out.t, out.x);
  return out;
}

}  // namespace concord::models
