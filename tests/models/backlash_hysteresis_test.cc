#include "concord/models/backlash_hysteresis.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "concord/models/adaptive_integrator.h"

namespace concord::models {
namespace {

struct Figure31Case {
  int curve;
  double amplitude;  // ω = amplitude · sin(frequency · t)
  double frequency;
};

class Figure31Test : public ::testing::TestWithParam<Figure31Case> {};

// Integrating (3.2) for the Fig. 3.1 parameters with a tight adaptive
// integration matches the closed form (3.3) restarted at every reversal of
// ω (t_k = (π/2 + kπ)/b) to 1e-7 over three periods (measured: 1.6e-9 for
// curve 0, 2.2e-9 for curve 1, with tolerances 1e-12).
TEST_P(Figure31Test, IntegratedBlockMatchesRestartedClosedForm) {
  const Figure31Case fc = GetParam();
  const BacklashHysteresis block(ThesisFigure31Parameters(fc.curve));
  const double A = fc.amplitude, b = fc.frequency;
  auto omega = [&](double t) { return A * std::sin(b * t); };
  auto omega_dot = [&](double t) { return A * b * std::cos(b * t); };
  const double period = 2.0 * std::numbers::pi / b;
  const double T = 3.0 * period;

  AdaptiveIntegratorOptions options;
  options.absolute_tolerance = 1e-12;
  options.relative_tolerance = 1e-12;
  options.max_step_s = period / 50.0;
  AdaptiveIntegrator integrator(
      [&](double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) {
        xdot(0) = block.Derivative(omega(t), omega_dot(t), x(0));
      },
      options);
  integrator.Initialize(0.0, Eigen::VectorXd::Zero(1));  // u(0) = 0

  // Closed form restarted at reversals: (ω_k, u_k) at the last reversal.
  double ref_omega = 0.0, ref_u = 0.0;  // start: ω(0) = 0, u(0) = 0, ω increasing
  int next_reversal = 0;
  auto reversal_time = [&](int k) { return (std::numbers::pi / 2.0 + k * std::numbers::pi) / b; };
  double worst = 0.0;
  int samples = 0;
  const int kSamples = 600;
  Eigen::VectorXd u(1);
  for (int j = 1; j <= kSamples; ++j) {
    const double t = T * j / kSamples;
    while (reversal_time(next_reversal) <= t) {
      const double tr = reversal_time(next_reversal);
      ref_u = block.ClosedForm(ref_omega, ref_u, omega(tr));
      ref_omega = omega(tr);
      ++next_reversal;
    }
    const double u_closed = block.ClosedForm(ref_omega, ref_u, omega(t));
    const IntegrationResult r = integrator.Integrate(t, &u);
    ASSERT_EQ(r.status, Status::kSolved) << r.Summary();
    worst = std::max(worst, std::abs(u(0) - u_closed));
    ++samples;
  }
  std::printf("Fig. 3.1 curve %d: max |u_ode − u_closed| = %.3e over %d samples, %d reversals\n", fc.curve, worst,
              samples, next_reversal);
  EXPECT_EQ(next_reversal, 6);
  EXPECT_LE(worst, 1e-7);
}

INSTANTIATE_TEST_SUITE_P(Curves, Figure31Test, ::testing::Values(Figure31Case{0, 6.4, 2.4}, Figure31Case{1, 3.5, 1.5}));

TEST(BacklashHysteresis, AdvanceThroughReversalsEqualsRestartedClosedForm) {
  const BacklashHysteresis reference(ThesisFigure31Parameters(0));
  BacklashHysteresis block(ThesisFigure31Parameters(0));
  block.Reset(0.0, 0.0);
  // ω: 0 → 5 → −3 → 2, sampled finely; reversals at 5 and −3 are samples.
  std::vector<double> path;
  for (int i = 0; i <= 50; ++i) path.push_back(0.1 * i);
  for (int i = 1; i <= 80; ++i) path.push_back(5.0 - 0.1 * i);
  for (int i = 1; i <= 50; ++i) path.push_back(-3.0 + 0.1 * i);
  for (double w : path) block.Advance(w);
  const double u5 = reference.ClosedForm(0.0, 0.0, 5.0);
  const double um3 = reference.ClosedForm(5.0, u5, -3.0);
  const double u2 = reference.ClosedForm(-3.0, um3, 2.0);
  EXPECT_NEAR(block.output(), u2, 1e-12);
  EXPECT_DOUBLE_EQ(block.input(), path.back());
}

// Rate independence: a monotone ramp ω_old → ω_new integrated through (3.2)
// at any speed gives the closed-form jump used for piecewise-constant inputs.
TEST(BacklashHysteresis, MonotoneStepJumpEqualsIntegratedRamp) {
  const BacklashHysteresis block(ThesisChapter3HysteresisParameters(2));  // a = 2.4, c = 0.4, H = 0.9
  for (const auto& [w_old, u_old, w_new] :
       {std::array<double, 3>{0.2, 0.5, 1.7}, std::array<double, 3>{1.0, -0.3, -2.0}}) {
    for (double duration : {0.01, 3.0}) {
      const double rate = (w_new - w_old) / duration;
      AdaptiveIntegratorOptions options;
      options.absolute_tolerance = 1e-12;
      options.relative_tolerance = 1e-12;
      AdaptiveIntegrator integrator(
          [&](double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot) {
            xdot(0) = block.Derivative(w_old + rate * t, rate, x(0));
          },
          options);
      integrator.Initialize(0.0, Eigen::VectorXd::Constant(1, u_old), duration / 100.0);
      Eigen::VectorXd u(1);
      ASSERT_EQ(integrator.Integrate(duration, &u).status, Status::kSolved);
      EXPECT_NEAR(u(0), block.ClosedForm(w_old, u_old, w_new), 1e-9) << w_old << " → " << w_new << " in " << duration;
    }
  }
}

TEST(BacklashHysteresis, AsymptotesDerivativeAndLimits) {
  const BacklashHysteresisParameters p = ThesisFigure31Parameters(1);  // a = 1, c = 4.5, H = 0.6
  const BacklashHysteresis block(p);
  // Far along a monotone increase u → c ω + (H − c)/a; along a decrease → c ω − (H − c)/a.
  EXPECT_NEAR(block.ClosedForm(0.0, 0.0, 60.0) - p.c * 60.0, (p.H - p.c) / p.a, 1e-12);
  EXPECT_NEAR(block.ClosedForm(0.0, 0.0, -60.0) + p.c * 60.0, -(p.H - p.c) / p.a, 1e-12);
  // (3.2) by hand.
  EXPECT_DOUBLE_EQ(block.Derivative(1.0, -2.0, 0.5), 1.0 * 2.0 * (4.5 - 0.5) + 0.6 * -2.0);
  // At a turning point the slope du/dω is H − a·s·g₀ (from (3.2)); check by a small step.
  const double h = 1e-7;
  EXPECT_NEAR((block.ClosedForm(2.0, 3.0, 2.0 + h) - 3.0) / h, p.H + p.a * (p.c * 2.0 - 3.0), 1e-5);
  // a = 0: a straight line of slope H.
  const BacklashHysteresis linear({0.0, 2.0, 0.7});
  EXPECT_NEAR(linear.ClosedForm(1.0, 0.4, 3.0), 0.4 + 0.7 * 2.0, 1e-15);
  // Parameters of Section 3.5 break c > H, as the thesis gives them.
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(ThesisChapter3HysteresisParameters(i).SatisfiesThesisAssumption());
  EXPECT_TRUE(ThesisFigure31Parameters(0).SatisfiesThesisAssumption());
  EXPECT_THROW(BacklashHysteresis({-1.0, 1.0, 0.1}), std::invalid_argument);
  EXPECT_THROW((void)ThesisFigure31Parameters(2), std::out_of_range);
}

}  // namespace
}  // namespace concord::models
