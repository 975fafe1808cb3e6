#include "concord/online/sliding_mode_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <string>

namespace concord::online {
namespace {

SlidingModeFilter Make(const SlidingModeFilterOptions& o) {
  SlidingModeFilter f;
  EXPECT_EQ(f.Setup(o), Status::kSolved);
  return f;
}

// Integrates (5.19) driven by α(t) with classic RK4 (step h) from ξ₁ = α(0),
// ξ₂ = α̇(0), and calls `check(t, ξ₂)` after every step.
void RunFilter(const SlidingModeFilter& f, const std::function<Eigen::VectorXd(double)>& alpha,
               const std::function<Eigen::VectorXd(double)>& alpha_dot, double t_end, double h,
               const std::function<void(double, const Eigen::VectorXd&)>& check) {
  const int n = f.size();
  Eigen::VectorXd x(2 * n);
  x << alpha(0.0), alpha_dot(0.0);
  auto rhs = [&](double t, const Eigen::VectorXd& s) {
    Eigen::VectorXd d(2 * n);
    f.Derivative(alpha(t), s.head(n), s.tail(n), d.head(n), d.tail(n));
    return d;
  };
  for (double t = 0.0; t < t_end - 1e-12; t += h) {
    const Eigen::VectorXd k1 = rhs(t, x);
    const Eigen::VectorXd k2 = rhs(t + h / 2, x + h / 2 * k1);
    const Eigen::VectorXd k3 = rhs(t + h / 2, x + h / 2 * k2);
    const Eigen::VectorXd k4 = rhs(t + h, x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    check(t + h, x.tail(n));
  }
}

TEST(SlidingModeFilter, DerivativeAtAHandPoint) {
  const SlidingModeFilter f = Make({.size = 2, .stage1 = {2.0, 3.0, 0.5}, .stage2 = {0.5, 4.0, 1.0}});
  const Eigen::Vector2d alpha(1.0, -1.0), xi1(4.0, 3.0), xi2(0.5, 0.0);
  Eigen::Vector2d d1, d2;
  f.Derivative(alpha, xi1, xi2, d1, d2);
  // e₁ = (3, 4), ‖e₁‖ = 5: ξ̇₁ = −e₁/2 − 3 e₁/5.5.
  const Eigen::Vector2d e1(3.0, 4.0);
  const Eigen::Vector2d ref1 = -e1 / 2.0 - 3.0 * e1 / 5.5;
  EXPECT_NEAR((d1 - ref1).norm(), 0.0, 1e-14);
  const Eigen::Vector2d e2 = xi2 - ref1;
  const Eigen::Vector2d ref2 = -e2 / 0.5 - 4.0 * e2 / (e2.norm() + 1.0);
  EXPECT_NEAR((d2 - ref2).norm(), 0.0, 1e-13);
}

// With k → 0 the filter is the linear cascade ξ₂ = s/((ρ₁s + 1)(ρ₂s + 1)) α:
// for α = sin ωt its steady state is ω|G| cos(ωt + arg G), G = 1/((1 + iωρ₁)(1 + iωρ₂)).
TEST(SlidingModeFilter, LinearLimitMatchesTheTransferFunction) {
  const double rho1 = 0.05, rho2 = 0.2, w = 1.3;
  const SlidingModeFilter f = Make({.size = 1, .stage1 = {rho1, 1e-14, 1.0}, .stage2 = {rho2, 1e-14, 1.0}});
  const std::complex<double> g =
      1.0 / ((1.0 + std::complex<double>(0, w * rho1)) * (1.0 + std::complex<double>(0, w * rho2)));
  double max_err = 0.0;
  RunFilter(
      f, [&](double t) { return Eigen::VectorXd::Constant(1, std::sin(w * t)); },
      [&](double t) { return Eigen::VectorXd::Constant(1, w * std::cos(w * t)); }, 12.0, 1e-3,
      [&](double t, const Eigen::VectorXd& xi2) {
        if (t < 6.0) return;  // transient e^{−t/ρ₂} < 1e-13 after 6 s
        const double ref = w * std::abs(g) * std::cos(w * t + std::arg(g));
        max_err = std::max(max_err, std::fabs(xi2[0] - ref));
      });
  EXPECT_LT(max_err, 1e-9);
}

// The thesis' parameters (Section 5.4: ρ = 1, k₁ = 20, β₁ = 1, k₂ = 30,
// β₂ = 10) on the leader's signal α = [0.2 sin 0.2t, 0.2 sin 0.4t]: ξ₂
// tracks α̇ to within the stated error. Reference for the bound: the
// linearised stages (rates a₁ = 21, a₂ = 4 s⁻¹) give the relative error
// |1 − 1/((1 + iω/a₁)(1 + iω/a₂))| ≈ 0.10 at ω = 0.4, i.e. 0.1·0.08 = 0.008
// on the second entry; the nonlinear rates are slightly lower, so the bound
// is 0.01, and at least 0.006 (the linear value's order) must be seen.
TEST(SlidingModeFilter, ThesisParametersTrackTheLeaderSignalsDerivative) {
  const SlidingModeFilter f = Make({.size = 2});
  double max_err = 0.0;
  RunFilter(
      f, [](double t) { return Eigen::Vector2d(0.2 * std::sin(0.2 * t), 0.2 * std::sin(0.4 * t)).eval(); },
      [](double t) { return Eigen::Vector2d(0.04 * std::cos(0.2 * t), 0.08 * std::cos(0.4 * t)).eval(); }, 40.0, 2e-3,
      [&](double t, const Eigen::VectorXd& xi2) {
        if (t < 5.0) return;
        const Eigen::Vector2d ref(0.04 * std::cos(0.2 * t), 0.08 * std::cos(0.4 * t));
        max_err = std::max(max_err, (xi2 - ref).norm());
      });
  EXPECT_LT(max_err, 0.01);
  EXPECT_GT(max_err, 0.006);
}

// A fast-moving α = 3 sin 2t: the stage pulls saturate (‖ξ₁ − α‖ ≈ 0.39 is
// not ≪ β₁), so the rates drop to c₁ = 1 + 20/(0.39 + 1) ≈ 15 and
// c₂ = 1 + 30/(3.1 + 10) ≈ 3.3 s⁻¹ at the operating point; the linearised
// error there is |1 − 1/((1 + 2i/15)(1 + 2i/3.3))|·6 ≈ 3.8. The measured
// error must lie within [3, 4] (it was 3.64).
TEST(SlidingModeFilter, LargeFastSignalStaysBounded) {
  const SlidingModeFilter f = Make({.size = 1});
  double max_err = 0.0;
  RunFilter(
      f, [](double t) { return Eigen::VectorXd::Constant(1, 3.0 * std::sin(2.0 * t)); },
      [](double t) { return Eigen::VectorXd::Constant(1, 6.0 * std::cos(2.0 * t)); }, 20.0, 1e-3,
      [&](double t, const Eigen::VectorXd& xi2) {
        if (t < 5.0) return;
        max_err = std::max(max_err, std::fabs(xi2[0] - 6.0 * std::cos(2.0 * t)));
      });
  EXPECT_LT(max_err, 4.0);
  EXPECT_GT(max_err, 3.0);
}

TEST(SlidingModeFilter, RejectsBadOptions) {
  SlidingModeFilter f;
  std::string why;
  EXPECT_EQ(f.Setup({.size = 0}, &why), Status::kInvalidInput);
  EXPECT_NE(why.find("size"), std::string::npos);
  EXPECT_EQ(f.Setup({.size = 2, .stage1 = {1.0, 20.0, 0.0}}, &why), Status::kInvalidInput);
  EXPECT_NE(why.find("stage1.beta"), std::string::npos) << why;
  EXPECT_EQ(f.Setup({.size = 2, .stage2 = {-1.0, 20.0, 1.0}}, &why), Status::kInvalidInput);
  EXPECT_NE(why.find("stage2.rho"), std::string::npos) << why;
  EXPECT_FALSE(f.is_set_up());
}

}  // namespace
}  // namespace concord::online
