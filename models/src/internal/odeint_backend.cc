#include "internal/odeint_backend.h"

// Boost 1.74's uBLAS (used by Odeint's rosenbrock4) still calls
// std::allocator<T>::construct/destroy in unbounded_array::resize_internal;
// C++20 removed those members. For the two trivially copyable element types
// rosenbrock4 uses (double states and matrices, std::size_t permutations),
// supply the member with the same semantics before anything instantiates it.
// Explicit specialisation of a private member is allowed ([temp.spec]).
#include <algorithm>
#include <boost/numeric/ublas/storage.hpp>
#include <boost/version.hpp>
#include <cstddef>
#if BOOST_VERSION <= 107400
#define CONCORD_UBLAS_TRIVIAL_RESIZE(T)                                                                        \
  template <>                                                                                                  \
  void boost::numeric::ublas::unbounded_array<T>::resize_internal(const size_type size, const value_type init, \
                                                                  const bool preserve) {                       \
    if (size == size_) return;                                                                                 \
    pointer p_data = data_;                                                                                    \
    if (size) {                                                                                                \
      data_ = alloc_.allocate(size);                                                                           \
      if (preserve) {                                                                                          \
        const size_type kept = std::min(size, size_);                                                          \
        std::copy(p_data, p_data + kept, data_);                                                               \
        std::fill(data_ + kept, data_ + size, init);                                                           \
      }                                                                                                        \
    }                                                                                                          \
    if (size_) alloc_.deallocate(p_data, size_);                                                               \
    if (!size) data_ = nullptr;                                                                                \
    size_ = size;                                                                                              \
  }                                                                                                            \
  template <>                                                                                                  \
  boost::numeric::ublas::unbounded_array<T>::unbounded_array(size_type size, const allocator_type& a)          \
      : alloc_(a), size_(size) {                                                                               \
    data_ = size_ ? alloc_.allocate(size_) : nullptr;                                                          \
  }
CONCORD_UBLAS_TRIVIAL_RESIZE(double)
CONCORD_UBLAS_TRIVIAL_RESIZE(std::size_t)
#undef CONCORD_UBLAS_TRIVIAL_RESIZE
#endif

#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/dense_output_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4_dense_output.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <cmath>
#include <utility>
#include <vector>

namespace concord::models::internal {
namespace odeint = boost::numeric::odeint;
namespace {

using StdState = std::vector<double>;

// Odeint system functor on std::vector states, forwarding to the Eigen rhs.
struct StdSystem {
  const CountedRhs* rhs;
  void operator()(const StdState& x, StdState& dxdt, double t) const {
    const Eigen::Map<const Eigen::VectorXd> xm(x.data(), static_cast<Eigen::Index>(x.size()));
    Eigen::Map<Eigen::VectorXd> dm(dxdt.data(), static_cast<Eigen::Index>(dxdt.size()));
    if (rhs->evaluations != nullptr) ++*rhs->evaluations;
    (*rhs->f)(t, xm, dm);
  }
};

// ---- Dormand–Prince 5(4) -----------------------------------------------------
using Dopri5 = odeint::runge_kutta_dopri5<StdState>;
using Dopri5Dense = odeint::result_of::make_dense_output<Dopri5>::type;

class DormandPrince5 final : public DenseStepper {
 public:
  DormandPrince5(const DenseStepperSettings& s, CountedRhs rhs)
      : n_(s.state_size),
        rhs_(std::move(rhs)),
        stepper_(odeint::make_dense_output(s.absolute_tolerance, s.relative_tolerance, s.max_step, Dopri5())),
        scratch_(static_cast<std::size_t>(n_), 0.0) {}

  void Initialize(double t0, const Eigen::Ref<const Eigen::VectorXd>& x0, double dt0) override {
    Eigen::Map<Eigen::VectorXd>(scratch_.data(), n_) = x0;
    stepper_.initialize(scratch_, t0, dt0);
  }
  std::pair<double, double> DoStep() override { return stepper_.do_step(StdSystem{&rhs_}); }
  double t_prev() const override { return stepper_.previous_time(); }
  double t_now() const override { return stepper_.current_time(); }
  double next_step() const override { return stepper_.current_time_step(); }
  void CurrentState(Eigen::Ref<Eigen::VectorXd> x) const override {
    x = Eigen::Map<const Eigen::VectorXd>(stepper_.current_state().data(), n_);
  }
  void PreviousState(Eigen::Ref<Eigen::VectorXd> x) const override {
    x = Eigen::Map<const Eigen::VectorXd>(stepper_.previous_state().data(), n_);
  }
  void CalcState(double t, Eigen::Ref<Eigen::VectorXd> x) override {
    stepper_.calc_state(t, scratch_);
    x = Eigen::Map<const Eigen::VectorXd>(scratch_.data(), n_);
  }

 private:
  int n_;
  CountedRhs rhs_;
  Dopri5Dense stepper_;
  StdState scratch_;
};

// ---- Rosenbrock4 ------------------------------------------------------------
using Ros4 = odeint::rosenbrock4<double>;
using Ros4State = Ros4::state_type;    // ublas::vector<double>
using Ros4Matrix = Ros4::matrix_type;  // ublas::matrix<double> (row-major)
// Odeint's rosenbrock4_controller (Boost 1.74) with one change: the error
// scale of component i is multiplied by weight_i (all 1: Odeint's own
// controller, step for step). Same step policy: accept when
// √(mean_i (err_i / sc_i)²) ≤ 1 with sc_i = weight_i·(atol + rtol·max(|x_old,i|,
// |x_new,i|)); next step dt/fac with fac = clamp(err^¼/0.9, 1/6, 5), after an
// accepted step also the predictive (Gustafsson) factor, no growth right after
// a rejection, max_dt honoured. Odeint's controller has no per-component
// scale, hence the copy.
class WeightedRos4Controller {
 public:
  using stepper_type = Ros4;
  using state_type = Ros4::state_type;
  using value_type = double;
  using time_type = double;
  using stepper_category = odeint::controlled_stepper_tag;

  WeightedRos4Controller(double atol, double rtol, double max_dt, Eigen::VectorXd weight)
      : atol_(atol), rtol_(rtol), max_dt_(max_dt), weight_(std::move(weight)) {}

  double Error(const state_type& x, const state_type& xold, const state_type& xerr) const {
    const size_t n = x.size();
    double err = 0.0;
    for (size_t i = 0; i < n; ++i) {
      double sk = atol_ + rtol_ * std::max(std::abs(xold[i]), std::abs(x[i]));
      if (weight_.size() != 0) sk *= weight_[static_cast<Eigen::Index>(i)];
      err += xerr[i] * xerr[i] / sk / sk;  // as Odeint (bitwise the same steps with weight 1)
    }
    return std::sqrt(err / static_cast<double>(n));
  }

  template <class System>
  odeint::controlled_step_result try_step(System sys, const state_type& x, double& t, state_type& xout, double& dt) {
    if (max_dt_ != 0.0 && dt > max_dt_) {
      dt = max_dt_;
      return odeint::fail;
    }
    constexpr double kSafe = 0.9, kFac1 = 5.0, kFac2 = 1.0 / 6.0;
    if (xerr_.size() != x.size()) xerr_.resize(x.size());
    stepper_.do_step(sys, x, t, xout, dt, xerr_);
    const double err = Error(xout, x, xerr_);
    double fac = std::max(kFac2, std::min(kFac1, std::pow(err, 0.25) / kSafe));
    double dt_new = dt / fac;
    if (err <= 1.0) {
      if (first_step_) {
        first_step_ = false;
      } else {
        double fac_pred = (dt_old_ / dt) * std::pow(err * err / err_old_, 0.25) / kSafe;
        fac_pred = std::max(kFac2, std::min(kFac1, fac_pred));
        fac = std::max(fac, fac_pred);
        dt_new = dt / fac;
      }
      dt_old_ = dt;
      err_old_ = std::max(0.01, err);
      if (last_rejected_) dt_new = std::min(dt_new, dt);
      t += dt;
      dt = max_dt_ != 0.0 ? std::min(max_dt_, dt_new) : dt_new;
      last_rejected_ = false;
      return odeint::success;
    }
    dt = dt_new;
    last_rejected_ = true;
    return odeint::fail;
  }

  template <class StateType>
  void adjust_size(const StateType& x) {
    xerr_.resize(x.size());
  }
  stepper_type& stepper() { return stepper_; }
  const stepper_type& stepper() const { return stepper_; }

 private:
  Ros4 stepper_;
  double atol_, rtol_, max_dt_;
  Eigen::VectorXd weight_;
  bool first_step_ = true, last_rejected_ = false;
  double err_old_ = 0.0, dt_old_ = 0.0;
  state_type xerr_;
};
using Ros4Dense = odeint::rosenbrock4_dense_output<WeightedRos4Controller>;

struct Ros4Work {
  int n = 0;
  const CountedRhs* rhs = nullptr;
  const OdeJacobian* jacobian = nullptr;
  long* jacobian_evaluations = nullptr;
  Eigen::MatrixXd dfdx;  // column-major scratch for the caller's Jacobian
  Eigen::VectorXd dfdt;
};

struct Ros4Deriv {
  Ros4Work* w;
  void operator()(const Ros4State& x, Ros4State& dxdt, double t) const {
    const Eigen::Map<const Eigen::VectorXd> xm(&x.data()[0], w->n);
    Eigen::Map<Eigen::VectorXd> dm(&dxdt.data()[0], w->n);
    if (w->rhs->evaluations != nullptr) ++*w->rhs->evaluations;
    (*w->rhs->f)(t, xm, dm);
  }
};

struct Ros4Jacobi {
  Ros4Work* w;
  void operator()(const Ros4State& x, Ros4Matrix& J, const double& t, Ros4State& dfdt) const {
    const Eigen::Map<const Eigen::VectorXd> xm(&x.data()[0], w->n);
    if (w->jacobian_evaluations != nullptr) ++*w->jacobian_evaluations;
    (*w->jacobian)(t, xm, w->dfdx, w->dfdt);
    for (int i = 0; i < w->n; ++i) {
      for (int j = 0; j < w->n; ++j) J(i, j) = w->dfdx(i, j);
      dfdt[i] = w->dfdt(i);
    }
  }
};

class Rosenbrock4 final : public DenseStepper {
 public:
  Rosenbrock4(const DenseStepperSettings& s, CountedRhs rhs, OdeJacobian jacobian, long* jacobian_evaluations)
      : rhs_(std::move(rhs)),
        jacobian_(std::move(jacobian)),
        stepper_(WeightedRos4Controller(s.absolute_tolerance, s.relative_tolerance, s.max_step, s.error_weight)),
        scratch_(s.state_size) {
    work_.n = s.state_size;
    work_.rhs = &rhs_;
    work_.jacobian = &jacobian_;
    work_.jacobian_evaluations = jacobian_evaluations;
    work_.dfdx = Eigen::MatrixXd::Zero(s.state_size, s.state_size);
    work_.dfdt = Eigen::VectorXd::Zero(s.state_size);
  }

  void Initialize(double t0, const Eigen::Ref<const Eigen::VectorXd>& x0, double dt0) override {
    for (int i = 0; i < work_.n; ++i) scratch_[i] = x0(i);
    stepper_.initialize(scratch_, t0, dt0);
  }
  std::pair<double, double> DoStep() override {
    return stepper_.do_step(std::make_pair(Ros4Deriv{&work_}, Ros4Jacobi{&work_}));
  }
  double t_prev() const override { return stepper_.previous_time(); }
  double t_now() const override { return stepper_.current_time(); }
  double next_step() const override { return stepper_.current_time_step(); }
  void CurrentState(Eigen::Ref<Eigen::VectorXd> x) const override {
    const Ros4State& s = stepper_.current_state();
    for (int i = 0; i < work_.n; ++i) x(i) = s[i];
  }
  void PreviousState(Eigen::Ref<Eigen::VectorXd> x) const override {
    const Ros4State& s = stepper_.previous_state();
    for (int i = 0; i < work_.n; ++i) x(i) = s[i];
  }
  void CalcState(double t, Eigen::Ref<Eigen::VectorXd> x) override {
    stepper_.calc_state(t, scratch_);
    for (int i = 0; i < work_.n; ++i) x(i) = scratch_[i];
  }

 private:
  CountedRhs rhs_;
  OdeJacobian jacobian_;
  Ros4Work work_;
  Ros4Dense stepper_;
  Ros4State scratch_;
};

}  // namespace

// ---- RK4 ----------------------------------------------------------------------
struct OdeintRk4::Impl {
  odeint::runge_kutta4<StdState> stepper;
  StdState x;
};

OdeintRk4::OdeintRk4(int state_size) : impl_(std::make_unique<Impl>()) {
  impl_->x.assign(static_cast<std::size_t>(state_size), 0.0);
}
OdeintRk4::~OdeintRk4() = default;

void OdeintRk4::DoStep(const CountedRhs& rhs, double t, Eigen::Ref<Eigen::VectorXd> x, double h) {
  const Eigen::Index n = x.size();
  Eigen::Map<Eigen::VectorXd>(impl_->x.data(), n) = x;
  impl_->stepper.do_step(StdSystem{&rhs}, impl_->x, t, h);
  x = Eigen::Map<const Eigen::VectorXd>(impl_->x.data(), n);
}

std::unique_ptr<DenseStepper> MakeDormandPrince5(const DenseStepperSettings& settings, CountedRhs rhs) {
  return std::make_unique<DormandPrince5>(settings, std::move(rhs));
}

std::unique_ptr<DenseStepper> MakeRosenbrock4(const DenseStepperSettings& settings, CountedRhs rhs,
                                              OdeJacobian jacobian, long* jacobian_evaluations) {
  return std::make_unique<Rosenbrock4>(settings, std::move(rhs), std::move(jacobian), jacobian_evaluations);
}

}  // namespace concord::models::internal
