// The event-triggered ISMC scaled-consensus controller (2.28) with the
// surface (2.4)/(2.29) and the trigger (2.10):
//   * one agent with two neighbours over three steps: u against (2.28)
//     written out by hand (both sat branches), the message is the last
//     transmitted state;
//   * six printed reactors (2.31) on the ring of Fig. 2.1 with a gain K whose
//     Schur property is checked here: scaled consensus without disturbance,
//     the proof identity of Theorem 2.2 with the Section 2.4 disturbance,
//     fewer transmissions than steps, periodic mode transmitting every step;
//   * zero heap allocations in SetDelay/Observe/WriteMessage/Step;
//   * Setup() and Step() failure modes.

#include "concord/online/ismc_scaled_consensus_controller.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "concord/models/chemical_reactor.h"
#include "concord/models/graph.h"
#include "concord/models/linear_delay_agent.h"
#include "support/allocation_counter.h"

namespace concord::online {
namespace {

// K = [1.7 −3.55]: found by a grid search (step 0.05) minimising the largest
// spectral radius of A − λBK (λ ∈ {1, 3, 4}) and of the delay-augmented
// matrices below; its Schur property is verified in the test, not assumed.
Eigen::MatrixXd TestGain() {
  Eigen::MatrixXd K(1, 2);
  K << 1.7, -3.55;
  return K;
}

Eigen::MatrixXd ReactorM() {
  Eigen::MatrixXd M(1, 2);
  M << 0.0, 1.0 / 0.12;  // (BᵀB)⁻¹Bᵀ for B = [0; 0.12]
  return M;
}

double SpectralRadius(const Eigen::MatrixXd& X) { return X.eigenvalues().cwiseAbs().maxCoeff(); }

IsmcScaledConsensusOptions BaseOptions(const Eigen::VectorXd& scales, int agent) {
  IsmcScaledConsensusOptions o;
  o.model = models::PrintedReactorModel231();
  o.M = ReactorM();
  o.K = TestGain();
  o.Omega = Eigen::MatrixXd::Constant(1, 1, 0.2);
  o.Psi = Eigen::MatrixXd::Identity(2, 2);
  o.epsilon = 0.5;
  o.boundary_layer = 0.5;
  o.disturbance_bound = 2.0;
  o.scales = scales;
  o.agent_index = agent;
  o.max_delay_steps = 1;
  o.delay_rounding = models::DelayRounding::kNearest;
  return o;
}

// σ = (MA − M)x + M A_d x_d + K c for the printed reactor, written out.
double HandSigma(const Eigen::Vector2d& x, const Eigen::Vector2d& xd, const Eigen::Vector2d& c) {
  return (-1.73 / 0.12) * x(1) + (0.1 / 0.12) * xd(0) + 0.5 * xd(1) + 1.7 * c(0) - 3.55 * c(1);
}

TEST(IsmcScaledConsensusController, MatchesHandComputedLaw228OverThreeSteps) {
  const Eigen::Vector3d scales(0.5, 0.8, 0.4);
  IsmcScaledConsensusController ctrl;
  ASSERT_EQ(ctrl.Setup(BaseOptions(scales, 0)), Status::kSolved) << ctrl.message();
  EXPECT_NEAR(ctrl.rho(), 2.0 * 0.09 / 0.12, 1e-14);  // ρ = ω̄‖MD‖ = 2 · 0.75
  const double rho = 1.5, phi = 0.5, omega = 0.2;
  const auto sat = [phi](double s) { return std::abs(s) <= phi ? s / phi : (s > 0 ? 1.0 : -1.0); };
  const auto K_times = [](const Eigen::Vector2d& c) { return 1.7 * c(0) - 3.55 * c(1); };

  Eigen::Vector2d xhat1(0.2, 0.1), xhat2(-0.1, 0.3);  // neighbours' transmitted states
  std::vector<NeighbourMessage> nb = {{1, 1.0, xhat1.data()}, {2, 0.5, xhat2.data()}};
  AgentInputs in;
  in.neighbours = nb;
  Eigen::VectorXd u(1), msg(2);

  // k = 0: event k_0, s(0) = 0, u = K c(0).
  const Eigen::Vector2d x0(0.4, -0.2);
  ASSERT_EQ(ctrl.SetDelay(0.84), Status::kSolved);  // rounds to 1
  EXPECT_EQ(ctrl.delay_steps(), 1);
  in.state = x0.data();
  ASSERT_EQ(ctrl.Step(in, u), Status::kSolved);
  EXPECT_TRUE(ctrl.transmitted_this_step());
  const Eigen::Vector2d c0 = 1.0 * (0.5 / 0.8 * xhat1 - x0) + 0.5 * (0.5 / 0.4 * xhat2 - x0);
  EXPECT_NEAR(u(0), K_times(c0), 1e-12);
  const double sigma0 = HandSigma(x0, x0, c0);  // x(−1) = x(0) (history φ ≡ x(0))

  // k = 1: e = x0 − x1 = (0.3, −0.7), eᵀe = 0.58 > 0.5 · xᵀx = 0.13 → event.
  const Eigen::Vector2d x1(0.1, 0.5);
  xhat1 << 0.25, 0.0;                              // neighbour 1 transmitted
  ASSERT_EQ(ctrl.SetDelay(0.3), Status::kSolved);  // rounds to 0
  in.state = x1.data();
  ASSERT_EQ(ctrl.Step(in, u), Status::kSolved);
  EXPECT_TRUE(ctrl.transmitted_this_step());
  const Eigen::Vector2d c1 = 1.0 * (0.625 * xhat1 - x1) + 0.5 * (1.25 * xhat2 - x1);
  const double s1 = (0.5 - (-0.2)) / 0.12 - sigma0;
  EXPECT_NEAR(ctrl.surface().s()(0), s1, 1e-12);
  ASSERT_GT(std::abs(s1), phi);  // sign branch
  EXPECT_NEAR(u(0), K_times(c1) - omega * s1 - rho * sat(s1), 1e-12);
  const double sigma1 = HandSigma(x1, x1, c1);  // delay 0

  // k = 2: x2 chosen so that s(2) = 0.2 (inside the boundary layer).
  ASSERT_EQ(ctrl.SetDelay(0.9), Status::kSolved);  // rounds to 1: x(1)
  const double target_s2 = 0.2;
  const Eigen::Vector2d x2(0.1, 0.12 * (target_s2 + sigma0 + sigma1) - 0.2);
  const Eigen::Vector2d e2 = x1 - x2;
  const bool event2 = e2.squaredNorm() - 0.5 * x2.squaredNorm() > 0.0;
  in.state = x2.data();
  ASSERT_EQ(ctrl.Step(in, u), Status::kSolved);
  EXPECT_EQ(ctrl.transmitted_this_step(), event2);
  const Eigen::Vector2d xhat0 = event2 ? x2 : x1;
  const Eigen::Vector2d c2 = 1.0 * (0.625 * xhat1 - xhat0) + 0.5 * (1.25 * xhat2 - xhat0);
  const double s2 = (x2(1) - (-0.2)) / 0.12 - sigma0 - sigma1;
  EXPECT_NEAR(s2, target_s2, 1e-12);
  EXPECT_NEAR(ctrl.surface().s()(0), s2, 1e-12);
  EXPECT_NEAR(u(0), K_times(c2) - omega * s2 - rho * sat(s2), 1e-12);
  // The message is the last transmitted state, never the current one unless sent.
  ctrl.WriteMessage(msg);
  EXPECT_EQ(msg, xhat0);
  EXPECT_EQ(ctrl.trigger().events(), event2 ? 3 : 2);
}

struct RunResult {
  std::vector<long> events;  // per agent
  double initial_disagreement = 0.0;
  double final_disagreement = 0.0;
  double final_state_norm = 0.0;            // max_i ‖x_i‖_∞ at the last step
  double max_surface_identity_error = 0.0;  // |Δs − (MDw − Ωs − ρ sat s)|, kEveryStep only
  long allocations = 0;
  int steps = 0;
};

// max_ij ‖x_i/α_i − x_j/α_j‖_∞
double ScaledDisagreement(const std::vector<models::LinearDelayAgent>& agents, const Eigen::VectorXd& alpha) {
  double worst = 0.0;
  for (size_t i = 0; i < agents.size(); ++i) {
    for (size_t j = 0; j < agents.size(); ++j) {
      const Eigen::Vector2d d = agents[i].state() / alpha(i) - agents[j].state() / alpha(j);
      worst = std::max(worst, d.cwiseAbs().maxCoeff());
    }
  }
  return worst;
}

// Six printed reactors (2.31) on the ring of Fig. 2.1, d(k) = round(|sin k|),
// w_i(k) = w_scale · |sin k| (one channel, thesis_ch2.yaml's choice).
RunResult RunRing(double epsilon, bool periodic, double w_scale, int steps,
                  SlidingSurfaceUpdate update = SlidingSurfaceUpdate::kEveryStep) {
  const int N = 6;
  Eigen::VectorXd alpha(N);
  alpha << 0.5, 0.8, 0.4, 0.3, 0.6, 0.9;  // Section 2.4
  const models::Graph ring =
      models::Graph::FromEdges(N, {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 0}}, /*directed=*/false);
  const double x0[N][2] = {{-0.642, 0.280}, {-0.065, -0.259}, {-0.290, 0.581},
                           {0.810, -0.645}, {0.306, -0.403},  {0.934, 0.840}};  // thesis_ch2.yaml
  std::vector<models::LinearDelayAgent> agents;
  std::vector<IsmcScaledConsensusController> ctrl(N);
  for (int i = 0; i < N; ++i) {
    agents.emplace_back(models::PrintedReactorModel231(), 1);
    agents.back().Reset(Eigen::Vector2d(x0[i][0], x0[i][1]));
    IsmcScaledConsensusOptions o = BaseOptions(alpha, i);
    o.epsilon = epsilon;
    o.periodic = periodic;
    o.surface_update = update;
    o.boundary_layer = 1.0;  // |1 − Ω − ρ/φ| = 0.05 < 1 with ρ = 0.75 (see the report)
    o.disturbance_bound = 1.0;
    EXPECT_EQ(ctrl[i].Setup(o), Status::kSolved) << ctrl[i].message();
  }
  Eigen::MatrixXd messages = Eigen::MatrixXd::Zero(2, N);
  std::vector<std::vector<NeighbourMessage>> nb(N);
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) {
      const double a = ring.adjacency()(i, j);
      if (a > 0.0) nb[i].push_back({j, a, messages.col(j).data()});
    }
  }
  Eigen::VectorXd u(1), w(1), msg(2);
  Eigen::MatrixXd s_prev(1, N), u_all(1, N);
  std::vector<AgentInputs> inputs(N);
  RunResult r;
  r.steps = steps;
  r.initial_disagreement = ScaledDisagreement(agents, alpha);
  const double md = 0.09 / 0.12, omega = 0.2, rho = 0.75, phi = 1.0;
  for (int k = 0; k < steps; ++k) {
    const double d_real = std::abs(std::sin(static_cast<double>(k)));
    const int d = models::RoundDelay(d_real, models::DelayRounding::kNearest, 1);
    w(0) = w_scale * std::abs(std::sin(static_cast<double>(k)));
    const long before = concord::testing::AllocationCount();
    bool ok = true;
    for (int i = 0; i < N; ++i) {
      ok = ok && ctrl[i].SetDelay(d_real) == Status::kSolved;
      ok = ok && ctrl[i].Observe(agents[i].state().data()) == Status::kSolved;
    }
    for (int i = 0; i < N; ++i) {
      ctrl[i].WriteMessage(msg);
      messages.col(i) = msg;
    }
    for (int i = 0; i < N; ++i) {
      inputs[i].state = agents[i].state().data();
      inputs[i].neighbours = nb[i];
      ok = ok && ctrl[i].Step(inputs[i], u) == Status::kSolved;
      u_all(0, i) = u(0);
    }
    r.allocations += concord::testing::AllocationCount() - before;
    EXPECT_TRUE(ok) << "k = " << k;
    for (int i = 0; i < N; ++i) {
      const double s = ctrl[i].surface().s()(0);
      if (k > 0) {
        // Proof of Theorem 2.2: s(k) − s(k−1) = M D w(k−1) − Ω s(k−1) − ρ sat(s(k−1)).
        const double sp = s_prev(0, i);
        const double satp = std::abs(sp) <= phi ? sp / phi : (sp > 0 ? 1.0 : -1.0);
        const double predicted = md * w_scale * std::abs(std::sin(k - 1.0)) - omega * sp - rho * satp;
        r.max_surface_identity_error = std::max(r.max_surface_identity_error, std::abs((s - sp) - predicted));
      }
      s_prev(0, i) = s;
      EXPECT_EQ(agents[i].Step(u_all.col(i), w, d), Status::kSolved);
    }
  }
  for (int i = 0; i < N; ++i) r.events.push_back(ctrl[i].trigger().events());
  r.final_disagreement = ScaledDisagreement(agents, alpha);
  for (int i = 0; i < N; ++i)
    r.final_state_norm = std::max(r.final_state_norm, agents[i].state().cwiseAbs().maxCoeff());
  return r;
}

TEST(IsmcScaledConsensusController, TestGainIsSchurForTheRingEigenvalues) {
  const models::LinearDelayModel m = models::PrintedReactorModel231();
  const models::Graph ring =
      models::Graph::FromEdges(6, {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 0}}, /*directed=*/false);
  const Eigen::VectorXd lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(ring.Laplacian()).eigenvalues();
  EXPECT_NEAR(lambda(0), 0.0, 1e-12);
  EXPECT_NEAR(lambda(1), 1.0, 1e-12);  // 2 − 2cos(2π/6)
  EXPECT_NEAR(lambda(5), 4.0, 1e-12);
  for (int q = 1; q < 6; ++q) {
    const Eigen::MatrixXd Acl = m.A - lambda(q) * m.B * TestGain();
    EXPECT_LT(SpectralRadius(Acl), 0.65) << "λ = " << lambda(q);
    EXPECT_LT(SpectralRadius(Acl + m.A_d), 0.8) << "constant delay 0, λ = " << lambda(q);
    Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(4, 4);  // constant delay 1: [x(k+1); x(k)]
    aug.topLeftCorner(2, 2) = Acl;
    aug.topRightCorner(2, 2) = m.A_d;
    aug.bottomLeftCorner(2, 2).setIdentity();
    EXPECT_LT(SpectralRadius(aug), 0.8) << "constant delay 1, λ = " << lambda(q);
  }
  // The λ = 0 mode (the average of x/α) is not controlled by K: with a constant delay 0 it is
  // unstable, ρ(A + A_d) = 1.0718; with a constant delay 1 it is stable, ρ = 0.9240. Under
  // d(k) = round(|sin k|) (delay 1 on 66% of the first 200 steps) the runs below converge; that is
  // measured, not guaranteed by these numbers.
  EXPECT_GT(SpectralRadius(m.A + m.A_d), 1.07);
  Eigen::MatrixXd aug0 = Eigen::MatrixXd::Zero(4, 4);
  aug0.topLeftCorner(2, 2) = m.A;
  aug0.topRightCorner(2, 2) = m.A_d;
  aug0.bottomLeftCorner(2, 2).setIdentity();
  EXPECT_LT(SpectralRadius(aug0), 0.93);
}

TEST(IsmcScaledConsensusController, SixReactorsReachScaledConsensusWithFewerTransmissions) {
  const RunResult r = RunRing(/*epsilon=*/0.3, /*periodic=*/false, /*w_scale=*/0.0, /*steps=*/200);
  long total = 0;
  for (long e : r.events) total += e;
  std::printf("event-triggered, w = 0: events per agent");
  for (long e : r.events) std::printf(" %ld", e);
  std::printf(", ratio %.3f, disagreement %.3e -> %.3e, final max |x| %.3e\n", total / (6.0 * r.steps),
              r.initial_disagreement, r.final_disagreement, r.final_state_norm);
  // A has eigenvalues −0.91, −0.73: states alternate in sign, so e_i ≈ −(1 + 1/|λ|) x_i after one step and
  // (2.10) with ε < 1 fires at almost every step (ratio 0.992 measured at ε = 0.3; 0.989 at ε = 0.8). The
  // saving is real but small on this plant: assert fewer transmissions than N · steps in total and for
  // some agent, no more.
  EXPECT_LT(total, 6L * r.steps);
  EXPECT_LT(*std::min_element(r.events.begin(), r.events.end()), r.steps);
  EXPECT_GT(r.initial_disagreement, 1.0);
  EXPECT_LT(r.final_disagreement, 1e-6 * r.initial_disagreement);
  EXPECT_LT(r.max_surface_identity_error, 1e-12);
  EXPECT_EQ(r.allocations, 0);
}

TEST(IsmcScaledConsensusController, PeriodicModeTransmitsEveryStep) {
  const RunResult r = RunRing(/*epsilon=*/0.3, /*periodic=*/true, /*w_scale=*/0.0, /*steps=*/200);
  for (long e : r.events) EXPECT_EQ(e, r.steps);
  std::printf("periodic, w = 0: disagreement %.3e -> %.3e\n", r.initial_disagreement, r.final_disagreement);
  EXPECT_LT(r.final_disagreement, 1e-6 * r.initial_disagreement);
  EXPECT_EQ(r.allocations, 0);
}

TEST(IsmcScaledConsensusController, SectionTwoFourDisturbanceKeepsTheProofIdentityAndABoundedDisagreement) {
  const RunResult r = RunRing(/*epsilon=*/0.3, /*periodic=*/false, /*w_scale=*/1.0, /*steps=*/200);
  long total = 0;
  for (long e : r.events) total += e;
  std::printf("event-triggered, w = |sin k|: ratio %.3f, disagreement %.3e -> %.3e, identity error %.2e\n",
              total / (6.0 * r.steps), r.initial_disagreement, r.final_disagreement, r.max_surface_identity_error);
  EXPECT_LT(r.max_surface_identity_error, 1e-12);
  EXPECT_LT(total, 6L * r.steps);
  EXPECT_EQ(r.allocations, 0);
  // A heuristic bound, not a proof: the scaled disturbance per step is at most ‖D‖_∞ ω̄ / min α =
  // 0.09 / 0.3 = 0.3; with every disagreement mode contracting by ≤ 0.8 per step (delay-free, checked
  // above) the geometric sum 0.3 / (1 − 0.8) = 1.5 bounds the steady response per mode. Measured: 0.174.
  EXPECT_LT(r.final_disagreement, 1.5);
  EXPECT_GT(r.final_disagreement, 1e-3);  // the disturbance differs per agent after scaling: no exact consensus
}

TEST(IsmcScaledConsensusController, AtEventsSurfaceRunsAndAllocatesNothing) {
  const RunResult r =
      RunRing(/*epsilon=*/0.3, /*periodic=*/false, /*w_scale=*/0.0, /*steps=*/200, SlidingSurfaceUpdate::kAtEvents);
  long total = 0;
  for (long e : r.events) total += e;
  std::printf("event-triggered, (2.29) at events, w = 0: ratio %.3f, disagreement %.3e -> %.3e\n",
              total / (6.0 * r.steps), r.initial_disagreement, r.final_disagreement);
  EXPECT_EQ(r.allocations, 0);
  EXPECT_TRUE(std::isfinite(r.final_disagreement));
}

// The counter can fail: an Eigen heap temporary and a std::vector are counted.
TEST(IsmcScaledConsensusController, AllocationCounterSeesEigenAndOperatorNew) {
  long before = concord::testing::AllocationCount();
  std::vector<int>* v = new std::vector<int>(100, 1);
  EXPECT_GT(concord::testing::AllocationCount() - before, 0);
  delete v;
#if defined(CONCORD_TEST_COUNTS_MALLOC)
  before = concord::testing::AllocationCount();
  const Eigen::MatrixXd a = Eigen::MatrixXd::Constant(8, 8, 0.5);
  const Eigen::VectorXd y = a * Eigen::VectorXd::Ones(8);
  EXPECT_GT(concord::testing::AllocationCount() - before, 0);
  EXPECT_NEAR(y(0), 4.0, 1e-15);
#endif
}

TEST(IsmcScaledConsensusController, RejectsBadSetupAndBadStepInput) {
  const Eigen::Vector3d scales(0.5, 0.8, 0.4);
  IsmcScaledConsensusController ctrl;
  IsmcScaledConsensusOptions o = BaseOptions(scales, 0);
  o.boundary_layer = 0.0;
  EXPECT_EQ(ctrl.Setup(o), Status::kInvalidInput);
  EXPECT_NE(ctrl.message().find("boundary_layer"), std::string::npos) << ctrl.message();
  o = BaseOptions(scales, 3);
  EXPECT_EQ(ctrl.Setup(o), Status::kInvalidInput);
  EXPECT_NE(ctrl.message().find("agent_index"), std::string::npos) << ctrl.message();
  o = BaseOptions(scales, 0);
  o.scales(1) = 0.0;
  EXPECT_EQ(ctrl.Setup(o), Status::kInvalidInput);
  o = BaseOptions(scales, 0);
  o.Omega = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_EQ(ctrl.Setup(o), Status::kInvalidInput);
  EXPECT_NE(ctrl.message().find("Omega: expects size 1×1"), std::string::npos) << ctrl.message();
  o = BaseOptions(scales, 0);
  o.M(0, 1) = 1.0;
  EXPECT_EQ(ctrl.Setup(o), Status::kInvalidInput);
  EXPECT_NE(ctrl.message().find("M B = I"), std::string::npos) << ctrl.message();
  o = BaseOptions(scales, 0);
  o.epsilon = 1.0;
  EXPECT_EQ(ctrl.Setup(o), Status::kInvalidInput);
  EXPECT_NE(ctrl.message().find("epsilon"), std::string::npos) << ctrl.message();

  ASSERT_EQ(ctrl.Setup(BaseOptions(scales, 0)), Status::kSolved);
  EXPECT_EQ(ctrl.SetDelay(-1.0), Status::kInvalidInput);
  EXPECT_EQ(ctrl.SetDelay(std::nan("")), Status::kInvalidInput);
  Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 7.0);
  const Eigen::Vector2d bad(std::nan(""), 0.0), x(0.1, 0.2), other(0.3, 0.4);
  AgentInputs in;
  in.state = bad.data();
  EXPECT_EQ(ctrl.Step(in, u), Status::kInvalidInput);
  EXPECT_EQ(u(0), 0.0);  // safe input
  EXPECT_EQ(ctrl.Observe(bad.data()), Status::kInvalidInput);
  std::vector<NeighbourMessage> self = {{0, 1.0, x.data()}};  // agent 0 cannot be its own neighbour
  in.state = x.data();
  in.neighbours = self;
  u(0) = 7.0;
  EXPECT_EQ(ctrl.Step(in, u), Status::kInvalidInput);
  EXPECT_EQ(u(0), 0.0);
  // Observe() then Step() with another state: rejected.
  ASSERT_EQ(ctrl.Observe(x.data()), Status::kSolved);
  EXPECT_EQ(ctrl.Observe(x.data()), Status::kInvalidInput);  // twice in one step
  in.neighbours = {};
  in.state = other.data();
  EXPECT_EQ(ctrl.Step(in, u), Status::kInvalidInput);
}

}  // namespace
}  // namespace concord::online
