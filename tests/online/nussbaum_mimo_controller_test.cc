#include "concord/online/nussbaum_mimo_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "concord/models/adaptive_integrator.h"
#include "concord/models/mimo_nonsquare_agent.h"
#include "concord/models/mimo_square_agent.h"

namespace concord::online {
namespace {

constexpr double kPi = std::numbers::pi;
using models::TimeFunction;

// Section 5.4, case 1: constraints (5.32), k̄, gains, filter and RBF parameters.
NussbaumMimoControllerOptions Case1() {
  NussbaumMimoControllerOptions o;
  o.order = 2;
  o.outputs = 2;
  o.inputs = 2;
  o.ka = {TimeFunction::Sine(0.2, 0.2, 0.7), TimeFunction::Sine(-0.2, 0.3, 0.4)};
  o.kb = {TimeFunction::Sine(0.2, 0.2, 1.0, kPi / 2), TimeFunction::Sine(0.2, 0.2, 0.8, kPi / 2)};  // cos = sin(·+π/2)
  o.ka_bar = Eigen::Vector2d(-0.2, -0.2);
  o.kb_bar = Eigen::Vector2d(-0.2, -0.2);
  o.nussbaum = {.type = NussbaumType::kZeta2Sin, .zeta0 = 3.1 * kPi};
  o.kappa = Eigen::Vector2d(6, 6);
  o.lambda = Eigen::Vector2d(1, 1);
  o.mu = Eigen::Vector2d(0.1, 0.1);
  o.filter_rho = Eigen::Vector2d(1, 1);
  o.filter_k = Eigen::Vector2d(20, 30);
  o.filter_beta = Eigen::Vector2d(1, 10);
  o.rbf.layout = RbfCentreLayout::kDiagonal;
  o.rbf.nodes = 61;
  o.rbf.lo = -3;
  o.rbf.hi = 3;
  o.rbf.width = 0.1;
  return o;
}

Eigen::Vector2d LeaderCase1(double t) { return {0.3 + 0.2 * std::sin(0.2 * t), 0.2 + 0.2 * std::sin(0.4 * t)}; }

// The test's own (5.3) and ψ, ω, written out again.
double Chi(double x, double ka, double kb, double kab, double kbb) {
  return (ka * x + kab) / (2 * (ka + x)) + (kb * x - kbb) / (2 * (kb - x));
}
double Psi(double x, double ka, double kb, double kab, double kbb) {
  return (ka * ka - kab) / (2 * (ka + x) * (ka + x)) + (kb * kb - kbb) / (2 * (kb - x) * (kb - x));
}
double Omega(double x, double ka, double kb, double kad, double kbd, double kab, double kbb) {
  return (x * x - kab) * kad / (2 * (ka + x) * (ka + x)) - (x * x - kbb) * kbd / (2 * (kb - x) * (kb - x));
}
// ‖φ(Z)‖² for 61 diagonal centres in [−3, 3], width 0.1.
double Phi2(const Eigen::VectorXd& z) {
  double s = 0;
  for (int k = 0; k < 61; ++k) {
    const double c = -3.0 + 0.1 * k;
    s += std::exp(-2.0 * (z.array() - c).square().sum() / 0.01);
  }
  return s;
}

TEST(NussbaumMimoController, OneStepMatchesTheHandWrittenLaws) {
  NussbaumMimoController c;
  ASSERT_EQ(c.Setup(Case1()), Status::kSolved);
  ASSERT_EQ(c.adaptive_state_size(), 2 * 2 + 2 * 2 * 1);
  const double t = 1.7;
  // Own state, one in-neighbour (a = 0.5) and the leader (b = 1).
  const Eigen::Vector4d x(0.35, 0.1, -0.2, 0.4);
  const Eigen::Vector2d chi_j(0.4, 0.15);
  Eigen::VectorXd msg(4);
  msg << 0.4, 0.15, chi_j;
  NeighbourMessage nb{.index = 1, .weight = 0.5, .data = msg.data()};
  const Eigen::Vector2d yr = LeaderCase1(t);
  Eigen::VectorXd a(8);
  a << 3.1 * kPi + 0.3, 3.1 * kPi - 0.2, 0.05, 0.02, 0.1, -0.3, 0.2, 0.5;  // ζ_1, ζ_2, θ̂_1, θ̂_2, ξ₁, ξ₂
  c.SetAdaptiveState(a);
  AgentInputs in{.time_s = t, .state = x.data(), .neighbours = {&nb, 1}, .leader_weight = 1.0, .leader = yr.data()};
  Eigen::VectorXd u(2);
  ASSERT_EQ(c.Step(in, u), Status::kSolved) << c.last_step().reason;

  // Reference.
  const double ka[2] = {0.2 * std::sin(0.2 * t) + 0.7, -0.2 * std::sin(0.3 * t) + 0.4};
  const double kb[2] = {0.2 * std::cos(0.2 * t) + 1.0, 0.2 * std::cos(0.2 * t) + 0.8};
  const double kad[2] = {0.04 * std::cos(0.2 * t), -0.06 * std::cos(0.3 * t)};
  const double kbd[2] = {-0.04 * std::sin(0.2 * t), -0.04 * std::sin(0.2 * t)};
  Eigen::Vector2d chi, psi, omega, eta;
  for (int k = 0; k < 2; ++k) {
    chi[k] = Chi(x[k], ka[k], kb[k], -0.2, -0.2);
    psi[k] = Psi(x[k], ka[k], kb[k], -0.2, -0.2);
    omega[k] = Omega(x[k], ka[k], kb[k], kad[k], kbd[k], -0.2, -0.2);
    eta[k] = Chi(yr[k], ka[k], kb[k], -0.2, -0.2);
  }
  const Eigen::Vector2d z1 = 0.5 * (chi - chi_j) + 1.0 * (chi - eta);
  Eigen::VectorXd zin1(6);
  zin1 << x.head(2), omega, eta;
  const double p1 = Phi2(zin1);
  const double pn = psi.cwiseAbs().maxCoeff();
  const double v1 = 6 + 0.5 * pn * pn + 0.5 + 0.5 * a[2] * p1;
  const double n1 = std::pow(a[0], 2) * std::sin(a[0]);
  const Eigen::Vector2d alpha1 = n1 * v1 * z1;
  const Eigen::Vector2d z2 = x.tail(2) - alpha1;
  const double p2 = Phi2(x);
  const Eigen::Vector2d xi1(a[4], a[5]), xi2(a[6], a[7]);
  const double v2 = 6 + 1.5 + 0.5 * a[3] * p2 + 0.5 * xi2.squaredNorm();
  const double n2 = std::pow(a[1], 2) * std::sin(a[1]);
  const Eigen::Vector2d u_ref = n2 * v2 * z2;
  EXPECT_LT((u - u_ref).norm(), 1e-10 * u_ref.norm()) << u.transpose() << " vs " << u_ref.transpose();
  EXPECT_LT((c.z().col(0) - z1).norm(), 1e-13);
  EXPECT_LT((c.alpha().col(0) - alpha1).norm(), 1e-12 * alpha1.norm());
  const Eigen::VectorXd& d = c.AdaptiveStateDerivative();
  EXPECT_NEAR(d[0], v1 * z1.squaredNorm(), 1e-12 * v1 * z1.squaredNorm());
  EXPECT_NEAR(d[1], v2 * z2.squaredNorm(), 1e-10 * v2 * z2.squaredNorm());
  EXPECT_NEAR(d[2], 0.5 * z1.squaredNorm() * p1 - 0.1 * a[2], 1e-14);
  EXPECT_NEAR(d[3], 0.5 * z2.squaredNorm() * p2 - 0.1 * a[3], 1e-14);
  // (5.19) for α_1 with (ρ₁, k₁, β₁) = (1, 20, 1), (ρ₂, k₂, β₂) = (1, 30, 10).
  const Eigen::Vector2d e1 = xi1 - alpha1;
  const Eigen::Vector2d xi1_dot = -e1 - 20 * e1 / (e1.norm() + 1);
  const Eigen::Vector2d e2 = xi2 - xi1_dot;
  const Eigen::Vector2d xi2_dot = -e2 - 30 * e2 / (e2.norm() + 10);
  EXPECT_LT((d.segment(4, 2) - xi1_dot).norm(), 1e-10 * xi1_dot.norm());
  EXPECT_LT((d.segment(6, 2) - xi2_dot).norm(), 1e-10 * xi2_dot.norm());
  // The message [x_1, χ_1].
  Eigen::VectorXd m(4);
  c.WriteMessage(m);
  EXPECT_NEAR(m[0], x[0], 0);
  EXPECT_NEAR(m[3], chi[1], 1e-14);
}

// (5.28): u = N(ζ_p) v_p g_p1ᵀ z_p / ‖g_p1‖ for the case-2 factor, and the
// identity behind (5.29): z_pᵀ g_p1 u = N(ζ_p) ζ̇_p · z_pᵀ g_p1 g_p1ᵀ z_p / (‖g_p1‖ ‖z_p‖²).
TEST(NussbaumMimoController, NonSquareLawUsesTheKnownFactor) {
  NussbaumMimoControllerOptions o = Case1();
  o.inputs = 3;
  std::string why;
  NussbaumMimoController c;
  EXPECT_EQ(c.Setup(o, &why), Status::kInvalidInput);
  EXPECT_NE(why.find("g_p1"), std::string::npos) << why;
  o.g_p1.resize(2, 3);
  o.g_p1 << 2, 1, 0, 0, 2, 1;
  ASSERT_EQ(c.Setup(o, &why), Status::kSolved) << why;
  // ‖g_p1‖ = √(largest eigenvalue of g_p1 g_p1ᵀ = [5 2; 2 5]) = √7.
  EXPECT_NEAR(c.g_p1_norm(), std::sqrt(7.0), 1e-14);
  const Eigen::Vector4d x(0.3, 0.2, 0.1, -0.1);
  const Eigen::Vector2d yr = LeaderCase1(0.0);
  AgentInputs in{.time_s = 0.0, .state = x.data(), .neighbours = {}, .leader_weight = 1.0, .leader = yr.data()};
  Eigen::VectorXd u(3);
  ASSERT_EQ(c.Step(in, u), Status::kSolved) << c.last_step().reason;
  const Eigen::Vector2d z2 = c.z().col(1);
  const double scale = c.gains()[1] * c.v()[1] / std::sqrt(7.0);
  EXPECT_LT((u - scale * o.g_p1.transpose() * z2).norm(), 1e-12 * u.norm());
  const double lhs = z2.dot(o.g_p1 * u);
  const double rhs = c.gains()[1] * c.AdaptiveStateDerivative()[1] * z2.dot(o.g_p1 * o.g_p1.transpose() * z2) /
                     (std::sqrt(7.0) * z2.squaredNorm());
  EXPECT_NEAR(lhs, rhs, 1e-10 * std::fabs(rhs));
}

TEST(NussbaumMimoController, RejectsBadOptionsAndStates) {
  NussbaumMimoController c;
  std::string why;
  NussbaumMimoControllerOptions o = Case1();
  o.nussbaum.type = NussbaumType::kExpZeta2Cos;
  EXPECT_EQ(c.Setup(o, &why), Status::kInvalidInput);
  EXPECT_NE(why.find("exp_zeta2_cos"), std::string::npos) << why;
  o = Case1();
  o.kappa = Eigen::Vector3d(1, 1, 1);
  EXPECT_EQ(c.Setup(o, &why), Status::kInvalidInput);
  EXPECT_NE(why.find("kappa"), std::string::npos) << why;
  o = Case1();
  o.ka.pop_back();
  EXPECT_EQ(c.Setup(o, &why), Status::kInvalidInput);
  ASSERT_EQ(c.Setup(Case1()), Status::kSolved);
  // Output outside its bounds (x_11 = 1.5 > k_b(0) = 1.2): safe input 0.
  const Eigen::Vector4d x(1.5, 0.1, 0, 0);
  const Eigen::Vector2d yr = LeaderCase1(0.0);
  Eigen::VectorXd u = Eigen::VectorXd::Ones(2);
  AgentInputs in{.time_s = 0.0, .state = x.data(), .neighbours = {}, .leader_weight = 1.0, .leader = yr.data()};
  EXPECT_EQ(c.Step(in, u), Status::kNumericalFailure);
  EXPECT_EQ(u.norm(), 0.0);
  EXPECT_EQ(c.AdaptiveStateDerivative().norm(), 0.0);
  // Nobody to listen to.
  const Eigen::Vector4d x_ok(0.3, 0.1, 0, 0);
  AgentInputs alone{.time_s = 0.0, .state = x_ok.data(), .neighbours = {}, .leader_weight = 0.0, .leader = nullptr};
  EXPECT_EQ(c.Step(alone, u), Status::kInvalidInput);
}

struct ClosedLoopOutcome {
  bool finished = false;
  double min_margin = 1e300;
  double max_abs_u = 0.0;
  double rms_last = 0.0;  // over the last 20 % of the horizon (sampled every 0.01 s)
  double theta_max = 0.0;
  long steps = 0;
};

// One agent pinned to the leader (b = 1), closed loop integrated with
// error control (the start is violent: docs/thesis_notes.md).
template <class Agent>
ClosedLoopOutcome RunSingleAgent(const NussbaumMimoControllerOptions& o, const Agent& agent, const Eigen::Vector4d& x0,
                                 double horizon, models::AdaptiveMethod method) {
  NussbaumMimoController c;
  EXPECT_EQ(c.Setup(o), Status::kSolved);
  const int na = c.adaptive_state_size();
  Eigen::VectorXd s0(4 + na);
  s0.head(4) = x0;
  c.InitialAdaptiveState(s0.tail(na));
  Eigen::VectorXd u(o.inputs);
  bool ok = true;
  auto rhs = [&](double t, const Eigen::Ref<const Eigen::VectorXd>& s, Eigen::Ref<Eigen::VectorXd> sd) {
    c.SetAdaptiveState(s.tail(na));
    const Eigen::Vector2d yr = LeaderCase1(t);
    const Eigen::Vector4d x = s.head(4);
    AgentInputs in{.time_s = t, .state = x.data(), .neighbours = {}, .leader_weight = 1.0, .leader = yr.data()};
    if (c.Step(in, u) != Status::kSolved) ok = false;
    agent.Derivative(t, x, u, sd.head(4));
    sd.tail(na) = c.AdaptiveStateDerivative();
  };
  models::AdaptiveIntegratorOptions io;
  io.method = method;
  io.absolute_tolerance = 1e-7;
  io.relative_tolerance = 1e-7;
  io.initial_step_s = 1e-7;
  io.max_step_s = 0.01;
  models::AdaptiveIntegrator integ(rhs, io);
  integ.Initialize(0.0, s0);
  ClosedLoopOutcome out;
  double sum = 0.0;
  long count = 0;
  Eigen::VectorXd s(4 + na);
  for (double t = 0.0; t <= horizon + 1e-9; t += 0.01) {
    const models::IntegrationResult r = integ.Integrate(t, &s);
    if (r.status != Status::kSolved || !ok) return out;
    c.SetAdaptiveState(s.tail(na));
    const Eigen::Vector2d yr = LeaderCase1(t);
    const Eigen::Vector4d x = s.head(4);
    AgentInputs in{.time_s = t, .state = x.data(), .neighbours = {}, .leader_weight = 1.0, .leader = yr.data()};
    if (c.Step(in, u) != Status::kSolved) return out;
    out.min_margin = std::min(out.min_margin, c.last_step().min_margin);
    out.max_abs_u = std::max(out.max_abs_u, u.cwiseAbs().maxCoeff());
    out.theta_max = std::max(out.theta_max, std::max(s[4 + 2], s[4 + 3]));
    if (t >= 0.8 * horizon) {
      sum += (x.head(2) - yr).squaredNorm();
      count += 2;
    }
  }
  out.steps = integ.steps();
  out.rms_last = std::sqrt(sum / static_cast<double>(count));
  out.finished = true;
  return out;
}

// Section 5.4 case 1 with one agent: the constraints hold, the output
// tracks y_r, with the printed gain and with its sign flipped (the
// controller is not told). Bound: RMS tracking error over the last 20 % of
// a 20 s run below 5e-3 (docs/thesis_notes.md reports ≈ 2e-4 settled for the network).
TEST(NussbaumMimoController, SingleAgentCase1TracksWithinConstraintsForBothSigns) {
  for (double sign : {1.0, -1.0}) {
    const models::MimoSquareAgent agent({.gain_sign = sign});
    const ClosedLoopOutcome r = RunSingleAgent(Case1(), agent, Eigen::Vector4d(0.5, -0.1, 0.2, 0.4), 20.0,
                                               models::AdaptiveMethod::kDormandPrince5);
    ASSERT_TRUE(r.finished) << "sign " << sign;
    EXPECT_GT(r.min_margin, 0.0) << "sign " << sign;
    EXPECT_LT(r.rms_last, 5e-3) << "sign " << sign;
    std::printf("case 1, sign %+.0f: min margin %.4g, RMS(last 20%%) %.3g, max|u| %.3g, max θ̂ %.3g, %ld steps\n", sign,
                r.min_margin, r.rms_last, r.max_abs_u, r.theta_max, r.steps);
  }
}

}  // namespace
}  // namespace concord::online
