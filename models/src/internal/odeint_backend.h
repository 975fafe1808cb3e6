#pragma once
// The one wrapper around Boost.Odeint (docs/style.md item 3). This header is
// Boost-free; only odeint_backend.cc includes Odeint. States cross the
// boundary as Eigen vectors; Odeint itself works on std::vector<double>
// (explicit methods) and boost::numeric::ublas vectors (Rosenbrock4).

#include <Eigen/Core>
#include <memory>
#include <utility>

#include "concord/models/ode.h"

namespace concord::models::internal {

// ẋ = f(t, x) with a call counter, shared by the steppers below.
struct CountedRhs {
  const OdeRhs* f = nullptr;    // not owned; must outlive the stepper
  long* evaluations = nullptr;  // incremented per call when not null
};

// Classic RK4, one step in place: x ← Φ_h(t, x). Allocation-free after the
// first call with a given size.
class OdeintRk4 {
 public:
  explicit OdeintRk4(int state_size);
  ~OdeintRk4();
  void DoStep(const CountedRhs& rhs, double t, Eigen::Ref<Eigen::VectorXd> x, double h);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// An error-controlled stepper with dense output.
class DenseStepper {
 public:
  virtual ~DenseStepper() = default;
  virtual void Initialize(double t0, const Eigen::Ref<const Eigen::VectorXd>& x0, double dt0) = 0;
  // One accepted step. Throws std::runtime_error (Odeint's
  // step_adjustment_error) when 500 trial steps in a row fail.
  virtual std::pair<double, double> DoStep() = 0;
  virtual double t_prev() const = 0;
  virtual double t_now() const = 0;
  virtual double next_step() const = 0;
  virtual void CurrentState(Eigen::Ref<Eigen::VectorXd> x) const = 0;
  virtual void PreviousState(Eigen::Ref<Eigen::VectorXd> x) const = 0;
  // Dense output inside [t_prev, t_now].
  virtual void CalcState(double t, Eigen::Ref<Eigen::VectorXd> x) = 0;
};

struct DenseStepperSettings {
  int state_size = 0;
  double absolute_tolerance = 1e-8;
  double relative_tolerance = 1e-8;
  double max_step = 0.0;  // 0 = unlimited
  // Rosenbrock4 only: per-component factor on the error scale (empty = all 1).
  Eigen::VectorXd error_weight;
};

// Dormand–Prince 5(4) with its continuous extension.
std::unique_ptr<DenseStepper> MakeDormandPrince5(const DenseStepperSettings& settings, CountedRhs rhs);

// Rosenbrock4 with dense output; `jacobian` must be callable.
std::unique_ptr<DenseStepper> MakeRosenbrock4(const DenseStepperSettings& settings, CountedRhs rhs,
                                              OdeJacobian jacobian, long* jacobian_evaluations);

}  // namespace concord::models::internal
