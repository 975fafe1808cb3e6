#pragma once
// Fixed-step classic Runge–Kutta (RK4) for ẋ = f(t, x): the integrator of
// the discrete / periodically sampled cases (a zero-order-hold input is held
// over each control period and the plant is advanced by whole RK4 steps).
// Global error O(h⁴). Backend: Boost.Odeint `runge_kutta4` (see ode.h for
// the choice of library), hidden behind this header.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>

#include "concord/models/ode.h"
#include "concord/models/status.h"

namespace concord::models {

struct Rk4Options {
  // Step h in seconds, > 0 and finite. Integrate() takes ⌈(t_end − t0)/h⌉
  // steps of equal length (h shortened so the last step lands on t_end).
  double step_s = 1e-3;
  // Integrate() stops with kIterationLimit / kMaxSteps beyond this many steps (> 0).
  long max_steps = 100'000'000;

  // kInvalidInput when step_s is not finite and > 0 or max_steps ≤ 0, with
  // *why naming the field, its value and the rule.
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

class Rk4Integrator {
 public:
  // Called after every step with (t, x(t)); return false to stop.
  using Observer = std::function<bool(double t, const Eigen::Ref<const Eigen::VectorXd>& x)>;

  // Allocates the workspace for states of size `state_size` (≥ 1). Throws
  // std::invalid_argument for a bad size or options that fail Validate().
  Rk4Integrator(int state_size, const Rk4Options& options = {});
  ~Rk4Integrator();
  Rk4Integrator(Rk4Integrator&&) noexcept;
  Rk4Integrator& operator=(Rk4Integrator&&) noexcept;

  int state_size() const;
  const Rk4Options& options() const;

  // One RK4 step of length h from (t, x), x overwritten by x(t + h).
  // Allocation-free. Returns kSolved, or kInvalidInput when x has the wrong
  // size or h is not finite, or kNumericalFailure when the new state is not
  // finite (x then holds the non-finite values).
  [[nodiscard]] Status Step(const OdeRhs& f, double t, Eigen::Ref<Eigen::VectorXd> x, double h);

  // Integrates from (t0, x) to t_end ≥ t0 with steps of options().step_s; x
  // is overwritten by x(t_end) (or by the last finite state on failure).
  // Throws std::invalid_argument for a wrong size, non-finite x or times, or
  // t_end < t0.
  IntegrationResult Integrate(const OdeRhs& f, double t0, double t_end, Eigen::Ref<Eigen::VectorXd> x,
                              const Observer& observer = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace concord::models
