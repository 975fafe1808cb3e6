#include "concord/models/rk4_integrator.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "concord/models/options_check.h"
#include "internal/odeint_backend.h"

namespace concord::models {

Status Rk4Options::Validate(std::string* why) const {
  return OptionsCheck("Rk4Options", why).Positive("step_s", step_s).IntAtLeast("max_steps", max_steps, 1).status();
}

struct Rk4Integrator::Impl {
  Impl(int n, const Rk4Options& o) : n(n), options(o), backend(n) {}
  int n;
  Rk4Options options;
  internal::OdeintRk4 backend;
  long evaluations = 0;
};

Rk4Integrator::Rk4Integrator(int state_size, const Rk4Options& options) {
  if (state_size < 1) {
    throw std::invalid_argument("Rk4Integrator expects a state size ≥ 1, got " + std::to_string(state_size));
  }
  std::string why;
  if (options.Validate(&why) != Status::kSolved) throw std::invalid_argument(why);
  impl_ = std::make_unique<Impl>(state_size, options);
}

Rk4Integrator::~Rk4Integrator() = default;
Rk4Integrator::Rk4Integrator(Rk4Integrator&&) noexcept = default;
Rk4Integrator& Rk4Integrator::operator=(Rk4Integrator&&) noexcept = default;

int Rk4Integrator::state_size() const { return impl_->n; }
const Rk4Options& Rk4Integrator::options() const { return impl_->options; }

Status Rk4Integrator::Step(const OdeRhs& f, double t, Eigen::Ref<Eigen::VectorXd> x, double h) {
  if (x.size() != impl_->n || !std::isfinite(h) || !std::isfinite(t) || !f) return Status::kInvalidInput;
  impl_->backend.DoStep(internal::CountedRhs{&f, &impl_->evaluations}, t, x, h);
  return x.allFinite() ? Status::kSolved : Status::kNumericalFailure;
}

IntegrationResult Rk4Integrator::Integrate(const OdeRhs& f, double t0, double t_end, Eigen::Ref<Eigen::VectorXd> x,
                                           const Observer& observer) {
  if (x.size() != impl_->n) {
    throw std::invalid_argument("Rk4Integrator::Integrate expects x of size " + std::to_string(impl_->n) + ", got " +
                                std::to_string(x.size()));
  }
  if (!f) throw std::invalid_argument("Rk4Integrator::Integrate: empty right-hand side");
  if (!std::isfinite(t0) || !std::isfinite(t_end) || t_end < t0) {
    std::ostringstream msg;
    msg << "Rk4Integrator::Integrate expects finite t0 ≤ t_end, got t0 = " << t0 << ", t_end = " << t_end;
    throw std::invalid_argument(msg.str());
  }
  if (!x.allFinite()) throw std::invalid_argument("Rk4Integrator::Integrate: x0 is not finite");

  IntegrationResult result;
  const long evaluations_before = impl_->evaluations;
  const double span = t_end - t0;
  const double steps_real = std::ceil(span / impl_->options.step_s - 1e-9);
  const long num_steps = span > 0.0 ? std::max(1L, static_cast<long>(steps_real)) : 0L;
  result.t_reached = t0;
  if (num_steps > impl_->options.max_steps) {
    result.status = Status::kIterationLimit;
    result.stop = IntegrationStop::kMaxSteps;
    result.message =
        "needs " + std::to_string(num_steps) + " steps, max_steps = " + std::to_string(impl_->options.max_steps);
    return result;
  }
  const double h = num_steps > 0 ? span / static_cast<double>(num_steps) : 0.0;
  Eigen::VectorXd last_good = x;
  for (long k = 0; k < num_steps; ++k) {
    const double t = t0 + static_cast<double>(k) * h;
    const double t_next = (k + 1 == num_steps) ? t_end : t0 + static_cast<double>(k + 1) * h;
    last_good = x;
    impl_->backend.DoStep(internal::CountedRhs{&f, &impl_->evaluations}, t, x, t_next - t);
    if (!x.allFinite()) {
      x = last_good;
      result.status = Status::kNumericalFailure;
      result.stop = IntegrationStop::kNonFiniteState;
      result.t_reached = t;
      result.steps = k;
      result.rhs_evaluations = impl_->evaluations - evaluations_before;
      result.message = "the state became non-finite in the step starting at t = " + std::to_string(t);
      return result;
    }
    result.steps = k + 1;
    result.t_reached = t_next;
    if (observer && !observer(t_next, x)) {
      result.status = Status::kSolved;
      result.stop = IntegrationStop::kStoppedByObserver;
      result.rhs_evaluations = impl_->evaluations - evaluations_before;
      return result;
    }
  }
  result.status = Status::kSolved;
  result.stop = IntegrationStop::kReachedEnd;
  result.t_reached = t_end;
  result.rhs_evaluations = impl_->evaluations - evaluations_before;
  return result;
}

}  // namespace concord::models
