#include "concord/models/adaptive_integrator.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>
#include <utility>
#include <vector>

namespace concord::models {
namespace {

Eigen::MatrixXd TestMatrix() {
  Eigen::MatrixXd A(3, 3);
  A << -0.5, 2.0, 0.1,  //
      -2.0, -0.5, 0.0,  //
      0.3, 0.0, -1.0;
  return A;
}

OdeRhs LinearRhs(const Eigen::MatrixXd& A) {
  return [A](double, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) {
    xdot.noalias() = A * x;
  };
}

double FitSlope(const std::vector<double>& h, const std::vector<double>& err) {
  const int n = static_cast<int>(h.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < n; ++i) {
    const double x = std::log(h[i]), y = std::log(err[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// A stiff linear system: eigenvalues −1 and −1e4, coupled by a rotation.
Eigen::MatrixXd StiffMatrix() {
  const double c = std::cos(0.3), s = std::sin(0.3);
  Eigen::Matrix2d Q;
  Q << c, -s, s, c;
  return Q * Eigen::Vector2d(-1.0, -1e4).asDiagonal() * Q.transpose();
}

class AdaptiveMethodTest : public ::testing::TestWithParam<AdaptiveMethod> {};

// The global error on ẋ = Ax over [0, 5] stays within C·tol with C = 5
// (abs = rel = tol). The controllers bound the local error per step, not
// the global error, hence a constant; measured error/tol: Dormand–Prince
// 1.01, 0.99, 0.89 and Rosenbrock4 0.50, 0.61, 0.61 for tol 1e-5, 1e-7, 1e-9.
TEST_P(AdaptiveMethodTest, MeetsToleranceOnLinearSystem) {
  const Eigen::MatrixXd A = TestMatrix();
  const Eigen::Vector3d x0(1.0, -0.5, 2.0);
  const double T = 5.0;
  const Eigen::VectorXd exact = (A * T).exp() * x0;
  constexpr double kC = 5.0;
  for (double tol : {1e-5, 1e-7, 1e-9}) {
    AdaptiveIntegratorOptions options;
    options.method = GetParam();
    options.absolute_tolerance = tol;
    options.relative_tolerance = tol;
    AdaptiveIntegrator integrator(LinearRhs(A), options);
    integrator.Initialize(0.0, x0);
    Eigen::VectorXd x_end(3);
    const IntegrationResult r = integrator.Integrate(T, &x_end);
    ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
    EXPECT_EQ(r.stop, IntegrationStop::kReachedEnd);
    const double err = (x_end - exact).lpNorm<Eigen::Infinity>();
    std::printf("tol %.0e: error %.3e = %.2f·tol, %ld steps\n", tol, err, err / tol, r.steps);
    EXPECT_LE(err, kC * tol) << "tol " << tol << ": error " << err << " = " << err / tol << "·tol, " << r.Summary();
  }
}

// Dense output: with the step fixed at h (loose tolerance, max_step_s = h)
// the interpolation error at the middle of a step, against the exact flow
// from the step's start e^{A(t−t_prev)} x(t_prev), is O(h^{q+1}) for an
// interpolant of order q: q = 4 (Dormand–Prince), q = 3 (Rosenbrock4).
TEST_P(AdaptiveMethodTest, DenseOutputHasTheMethodsOrder) {
  const Eigen::MatrixXd A = TestMatrix();
  const Eigen::Vector3d x0(1.0, -0.5, 2.0);
  const double q = GetParam() == AdaptiveMethod::kDormandPrince5 ? 4.0 : 3.0;
  std::vector<double> hs, errs;
  for (double h : {0.4, 0.2, 0.1, 0.05}) {
    AdaptiveIntegratorOptions options;
    options.method = GetParam();
    options.absolute_tolerance = 1.0;
    options.relative_tolerance = 1.0;
    options.max_step_s = h;
    options.initial_step_s = h;
    AdaptiveIntegrator integrator(LinearRhs(A), options);
    integrator.Initialize(0.0, x0);
    double worst = 0.0;
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(integrator.Step(), Status::kSolved);
      ASSERT_NEAR(integrator.t_now() - integrator.t_prev(), h, 1e-12);
      Eigen::VectorXd start(3), mid(3);
      integrator.Interpolate(integrator.t_prev(), start);
      const double tm = integrator.t_prev() + 0.5 * h;
      integrator.Interpolate(tm, mid);
      const Eigen::VectorXd exact_mid = (A * (0.5 * h)).exp() * start;
      worst = std::max(worst, (mid - exact_mid).lpNorm<Eigen::Infinity>());
      // The end points are the stepper's states.
      Eigen::VectorXd end(3);
      integrator.Interpolate(integrator.t_now(), end);
      EXPECT_LE((end - integrator.state()).lpNorm<Eigen::Infinity>(), 1e-15);
    }
    hs.push_back(h);
    errs.push_back(worst);
  }
  const double slope = FitSlope(hs, errs);
  std::printf("dense output: local interpolation error slope %.3f (expected %.0f), errors %.3e … %.3e\n", slope,
              q + 1.0, errs.front(), errs.back());
  EXPECT_GE(slope, q + 1.0 - 0.4) << "errors " << errs.front() << " … " << errs.back();
  EXPECT_LE(slope, q + 1.0 + 0.6) << "errors " << errs.front() << " … " << errs.back();
}

TEST_P(AdaptiveMethodTest, LocatesCosineZeroAtHalfPi) {
  // ẋ1 = x2, ẋ2 = −x1, x(0) = (1, 0): x1 = cos t, first zero at π/2.
  const OdeRhs f = [](double, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) {
    xdot(0) = x(1);
    xdot(1) = -x(0);
  };
  AdaptiveIntegratorOptions options;
  options.method = GetParam();
  options.absolute_tolerance = 1e-12;
  options.relative_tolerance = 1e-12;
  AdaptiveIntegrator integrator(f, options);
  integrator.Initialize(0.0, Eigen::Vector2d(1.0, 0.0));
  const EventFunction g = [](double, const Eigen::Ref<const Eigen::VectorXd>& x) { return x(0); };
  EventLocationOptions event_options;
  event_options.time_tolerance_s = 1e-12;
  EventLocation event;
  int steps_without_event = 0;
  while (integrator.t_now() < 3.0) {
    ASSERT_EQ(integrator.Step(), Status::kSolved);
    event = LocateFirstRoot(integrator, g, event_options);
    if (event.found) break;
    ++steps_without_event;
  }
  ASSERT_TRUE(event.found);
  std::printf("event at t = %.15f, |t − π/2| = %.3e, %d iterations\n", event.t,
              std::abs(event.t - std::numbers::pi / 2), event.iterations);
  EXPECT_TRUE(event.converged);
  EXPECT_GT(steps_without_event, 0);
  EXPECT_GE(event.t, integrator.t_prev());
  EXPECT_LE(event.t, integrator.t_now());
  EXPECT_LE(event.bracket_high - event.bracket_low, 1e-12);
  // The root of the interpolant: accurate to the tolerance plus the
  // interpolation/global error (≈1e-11 at tol 1e-12 for Dormand–Prince; the
  // 3rd-order Rosenbrock interpolant is coarser).
  const double allowed = GetParam() == AdaptiveMethod::kDormandPrince5 ? 1e-9 : 1e-7;
  EXPECT_NEAR(event.t, std::numbers::pi / 2.0, allowed);
  EXPECT_NEAR(event.x(0), 0.0, allowed);
  EXPECT_NEAR(event.x(1), -1.0, allowed);
  EXPECT_LT(event.iterations, 60);
}

INSTANTIATE_TEST_SUITE_P(Methods, AdaptiveMethodTest,
                         ::testing::Values(AdaptiveMethod::kDormandPrince5, AdaptiveMethod::kRosenbrock4),
                         [](const auto& info) {
                           return info.param == AdaptiveMethod::kDormandPrince5 ? std::string("DormandPrince5")
                                                                                : std::string("Rosenbrock4");
                         });

TEST(AdaptiveIntegrator, EventLocationFindsFirstOfTwoRootsInOneStep) {
  // x = t exactly (ẋ = 1): g = (t − 0.3)(t − 0.6) has two roots inside one
  // step [0, 1] (max_step_s = 1, loose tolerance: the method is exact).
  const OdeRhs f = [](double, const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> xdot) {
    xdot(0) = 1.0;
  };
  AdaptiveIntegratorOptions options;
  options.max_step_s = 1.0;
  options.initial_step_s = 1.0;
  options.absolute_tolerance = 1e-3;
  options.relative_tolerance = 1e-3;
  AdaptiveIntegrator integrator(f, options);
  integrator.Initialize(0.0, Eigen::VectorXd::Zero(1));
  ASSERT_EQ(integrator.Step(), Status::kSolved);
  ASSERT_NEAR(integrator.t_now(), 1.0, 1e-15);
  const EventFunction g = [](double, const Eigen::Ref<const Eigen::VectorXd>& x) {
    return (x(0) - 0.3) * (x(0) - 0.6);
  };
  EventLocationOptions single;
  single.subintervals = 1;  // g(0) > 0 and g(1) > 0: the pair is missed
  EXPECT_FALSE(LocateFirstRoot(integrator, g, single).found);
  EventLocationOptions four;  // samples at 0.25, 0.5: sign change in [0.25, 0.5]
  four.subintervals = 4;
  const EventLocation e = LocateFirstRoot(integrator, g, four);
  ASSERT_TRUE(e.found);
  EXPECT_NEAR(e.t, 0.3, 1e-11);
  // No event in a step whose g keeps its sign; a root exactly at t_prev is
  // the previous step's.
  const EventFunction starts_at_zero = [](double t, const Eigen::Ref<const Eigen::VectorXd>&) { return t; };
  EXPECT_FALSE(LocateFirstRoot(integrator, starts_at_zero, four).found);
}

TEST(AdaptiveIntegrator, RosenbrockHandlesStiffSystemWithFewSteps) {
  const Eigen::MatrixXd A = StiffMatrix();
  const Eigen::Vector2d x0(1.0, 1.0);
  const double T = 2.0;
  const Eigen::VectorXd exact = (A * T).exp() * x0;
  auto run = [&](AdaptiveMethod method, OdeJacobian jac) {
    AdaptiveIntegratorOptions options;
    options.method = method;
    options.absolute_tolerance = 1e-8;
    options.relative_tolerance = 1e-8;
    AdaptiveIntegrator integrator(LinearRhs(A), options, std::move(jac));
    integrator.Initialize(0.0, x0);
    Eigen::VectorXd x_end(2);
    IntegrationResult r = integrator.Integrate(T, &x_end);
    EXPECT_EQ(r.status, Status::kSolved) << r.Summary();
    EXPECT_LE((x_end - exact).lpNorm<Eigen::Infinity>(), 20 * 1e-8) << r.Summary();
    return r;
  };
  const IntegrationResult ros_fd = run(AdaptiveMethod::kRosenbrock4, {});
  const OdeJacobian exact_jacobian = [A](double, const Eigen::Ref<const Eigen::VectorXd>&,
                                         Eigen::Ref<Eigen::MatrixXd> dfdx, Eigen::Ref<Eigen::VectorXd> dfdt) {
    dfdx = A;
    dfdt.setZero();
  };
  const IntegrationResult ros_user = run(AdaptiveMethod::kRosenbrock4, exact_jacobian);
  const IntegrationResult dopri = run(AdaptiveMethod::kDormandPrince5, {});
  std::printf("stiff: Rosenbrock4 %ld steps (FD Jacobian), %ld (user), Dormand–Prince %ld steps\n", ros_fd.steps,
              ros_user.steps, dopri.steps);
  // Explicit stability needs h·1e4 ≲ 3.3 over the whole interval: ≥ ~6000 steps.
  EXPECT_GT(dopri.steps, 3000) << dopri.Summary();
  EXPECT_LT(10 * ros_fd.steps, dopri.steps) << ros_fd.Summary() << " vs " << dopri.Summary();
  EXPECT_GT(ros_fd.jacobian_evaluations, 0);
  // Forward differences give the same Jacobian to ~1e-8 relative here, so the
  // step sequences agree closely.
  EXPECT_NEAR(static_cast<double>(ros_user.steps), static_cast<double>(ros_fd.steps), 0.1 * ros_fd.steps + 2);
  EXPECT_EQ(ros_user.rhs_evaluations < ros_fd.rhs_evaluations, true);
}

// error_weight (Rosenbrock4): w_i multiplies component i's error scale. Two
// identical decoupled components ẋ = −x (so both carry the same error):
//  * weights [1, 1e12] leave only the first term of the RMS norm,
//    √((e/sc)²/2), i.e. a single ẋ = −x with both tolerances × √2;
//  * weights [3, 3] are a single ẋ = −x with both tolerances × 3.
// Equal step counts and endpoints (to rounding) against those references.
TEST(AdaptiveIntegrator, ErrorWeightScalesOneComponentsTolerance) {
  const OdeRhs f = [](double, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) {
    xdot = -x;
  };
  auto run = [&](int n, double tol, const Eigen::VectorXd& weight) {
    AdaptiveIntegratorOptions o;
    o.method = AdaptiveMethod::kRosenbrock4;
    o.absolute_tolerance = o.relative_tolerance = tol;
    o.error_weight = weight;
    AdaptiveIntegrator integrator(f, o);
    integrator.Initialize(0.0, Eigen::VectorXd::Ones(n));
    Eigen::VectorXd x(n);
    const IntegrationResult r = integrator.Integrate(3.0, &x);
    EXPECT_EQ(r.status, Status::kSolved) << r.Summary();
    return std::make_pair(r.steps, x[0]);
  };
  const auto loose_one = run(1, std::sqrt(2.0) * 1e-8, {});
  const auto weighted = run(2, 1e-8, Eigen::Vector2d(1.0, 1e12));
  EXPECT_EQ(weighted.first, loose_one.first);
  EXPECT_NEAR(weighted.second, loose_one.second, 1e-12);
  const auto three = run(1, 3e-8, {});
  const auto both = run(2, 1e-8, Eigen::Vector2d(3.0, 3.0));
  EXPECT_EQ(both.first, three.first);
  EXPECT_NEAR(both.second, three.second, 1e-12);
  // Unit weights are the unweighted controller, step for step.
  EXPECT_EQ(run(2, 1e-8, Eigen::Vector2d(1.0, 1.0)).first, run(2, 1e-8, {}).first);
  EXPECT_GT(run(1, 1e-8, {}).first, loose_one.first);  // the weight did loosen the control

  AdaptiveIntegratorOptions bad;
  bad.method = AdaptiveMethod::kRosenbrock4;
  bad.error_weight = Eigen::Vector2d(1.0, 0.0);
  EXPECT_EQ(bad.Validate(), Status::kInvalidInput);
  bad.error_weight = Eigen::Vector2d(1.0, 2.0);
  EXPECT_EQ(bad.Validate(), Status::kSolved);
  AdaptiveIntegrator sized(f, bad);
  EXPECT_THROW(sized.Initialize(0.0, Eigen::VectorXd::Ones(3)), std::invalid_argument);
  bad.method = AdaptiveMethod::kDormandPrince5;
  EXPECT_EQ(bad.Validate(), Status::kInvalidInput);
}

// Output times closer than the step: each lies in the last step or beyond,
// and is served from the dense output.
TEST(AdaptiveIntegrator, DenseSamplesCloserThanTheStep) {
  const Eigen::MatrixXd A = TestMatrix();
  const Eigen::Vector3d x0(1.0, -0.5, 2.0);
  AdaptiveIntegratorOptions options;
  options.absolute_tolerance = 1e-10;
  options.relative_tolerance = 1e-10;
  AdaptiveIntegrator integrator(LinearRhs(A), options);
  integrator.Initialize(0.0, x0);
  Eigen::VectorXd x(3);
  double worst = 0.0;
  long steps = 0;
  const int kSamples = 5000;
  for (int j = 1; j <= kSamples; ++j) {
    const double t = 5.0 * j / kSamples;
    const IntegrationResult r = integrator.Integrate(t, &x);
    ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
    steps += r.steps;
    worst = std::max(worst, (x - (A * t).exp() * x0).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(steps, kSamples / 10);  // most samples needed no step
  EXPECT_LE(worst, 20 * 1e-10);
}

TEST(AdaptiveIntegrator, NonFiniteStateEndsWithStatusAndTime) {
  const OdeRhs f = [](double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) {
    xdot = -x;
    if (t > 0.5) xdot(0) = std::numeric_limits<double>::quiet_NaN();
  };
  for (AdaptiveMethod method : {AdaptiveMethod::kDormandPrince5, AdaptiveMethod::kRosenbrock4}) {
    AdaptiveIntegratorOptions options;
    options.method = method;
    options.max_step_s = 0.05;
    AdaptiveIntegrator integrator(f, options);
    integrator.Initialize(0.0, Eigen::Vector2d(1.0, 1.0));
    Eigen::VectorXd x_end(2);
    const IntegrationResult r = integrator.Integrate(2.0, &x_end);
    EXPECT_EQ(r.status, Status::kNumericalFailure) << r.Summary();
    EXPECT_TRUE(r.stop == IntegrationStop::kNonFiniteState || r.stop == IntegrationStop::kStepSizeUnderflow)
        << r.Summary();
    EXPECT_GT(r.t_reached, 0.4) << r.Summary();
    EXPECT_LE(r.t_reached, 0.5 + 1e-12) << r.Summary();
    EXPECT_TRUE(x_end.allFinite());
    EXPECT_NEAR(x_end(1), std::exp(-r.t_reached), 1e-6);
    EXPECT_FALSE(r.message.empty());
  }
}

TEST(AdaptiveIntegrator, BlowUpEndsWithStatusNearTheSingularity) {
  // ẋ = x², x(0) = 1: x = 1/(1 − t) blows up at t = 1.
  const OdeRhs f = [](double, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) {
    xdot(0) = x(0) * x(0);
  };
  AdaptiveIntegrator integrator(f);
  integrator.Initialize(0.0, Eigen::VectorXd::Ones(1));
  const IntegrationResult r = integrator.Integrate(2.0);
  EXPECT_EQ(r.status, Status::kNumericalFailure) << r.Summary();
  EXPECT_NE(r.stop, IntegrationStop::kReachedEnd);
  // The numerical solution lags the exact one slightly, so the step size
  // collapses just past t = 1 (measured 1 + 1.1e-9 at the default
  // tolerances 1e-8).
  EXPECT_GT(r.t_reached, 0.99) << r.Summary();
  std::printf("blow-up detected at t = %.17g\n", r.t_reached);
  EXPECT_LT(r.t_reached, 1.0 + 1e-6) << r.Summary();
}

TEST(AdaptiveIntegrator, StepBudgetObserverAndBadInput) {
  const OdeRhs f = [](double, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) {
    xdot = -x;
  };
  AdaptiveIntegratorOptions options;
  options.max_steps = 3;
  options.max_step_s = 0.01;
  AdaptiveIntegrator integrator(f, options);
  EXPECT_EQ(integrator.Step(), Status::kInvalidInput);  // not initialised
  EXPECT_THROW(integrator.Integrate(1.0), std::invalid_argument);
  integrator.Initialize(0.0, Eigen::VectorXd::Ones(1));
  IntegrationResult r = integrator.Integrate(1.0);
  EXPECT_EQ(r.status, Status::kIterationLimit);
  EXPECT_EQ(r.stop, IntegrationStop::kMaxSteps);
  EXPECT_EQ(r.steps, 3);

  integrator.Initialize(0.0, Eigen::VectorXd::Ones(1));
  int calls = 0;
  r = integrator.Integrate(1.0, nullptr, [&calls](const AdaptiveIntegrator&) { return ++calls < 2; });
  EXPECT_EQ(r.status, Status::kSolved);
  EXPECT_EQ(r.stop, IntegrationStop::kStoppedByObserver);
  EXPECT_EQ(calls, 2);
  EXPECT_THROW(integrator.Integrate(integrator.t_prev() - 1.0), std::invalid_argument);
  Eigen::VectorXd x(2);
  EXPECT_THROW(integrator.Interpolate(integrator.t_now(), x), std::invalid_argument);
  Eigen::VectorXd y(1);
  EXPECT_THROW(integrator.Interpolate(integrator.t_now() + 1.0, y), std::invalid_argument);
  EXPECT_THROW(integrator.Initialize(0.0, Eigen::VectorXd::Constant(1, std::nan(""))), std::invalid_argument);

  AdaptiveIntegratorOptions bad;
  bad.relative_tolerance = -1.0;
  EXPECT_EQ(bad.Validate(), Status::kInvalidInput);
  try {
    AdaptiveIntegrator broken(f, bad);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("relative_tolerance"), std::string::npos) << e.what();
  }
  EXPECT_THROW(AdaptiveIntegrator(OdeRhs{}), std::invalid_argument);
}

}  // namespace
}  // namespace concord::models
