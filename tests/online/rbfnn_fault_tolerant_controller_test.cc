#include "concord/online/rbfnn_fault_tolerant_controller.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "concord/models/adaptive_integrator.h"
#include "support/allocation_counter.h"

namespace concord::online {
namespace {

// The thesis' design (Section 4.4), with a wider RBF (width 1) so that the
// network terms are not negligible in the algebra tests.
RbfnnFaultTolerantControllerOptions Options(double width = 0.1) {
  RbfnnFaultTolerantControllerOptions o;
  o.rbf.width = width;
  return o;
}

// ‖φ(Z)‖² from the definition: 41 diagonal centres in [−2, 2]^3.
double DirectPhi2(double z0, double z1, double z2, double w) {
  double s = 0.0;
  for (int k = 0; k < 41; ++k) {
    const double c = -2.0 + 0.1 * k;
    const double d2 = (z0 - c) * (z0 - c) + (z1 - c) * (z1 - c) + (z2 - c) * (z2 - c);
    s += std::exp(-2.0 * d2 / (w * w));
  }
  return s;
}

double Chi(double x) { return (2.2 * x - 0.2) / (2 * (2.2 + x)) + (2 * x + 0.2) / (2 * (2 - x)); }
double Psi(double x) { return (4.84 + 0.2) / (2 * (2.2 + x) * (2.2 + x)) + (4 + 0.2) / (2 * (2 - x) * (2 - x)); }

TEST(RbfnnFaultTolerantController, OneStepMatchesTheEquationsEvaluatedByHand) {
  for (LastStepCoupling coupling : {LastStepCoupling::kLyapunovConsistent, LastStepCoupling::kAsPrinted}) {
    RbfnnFaultTolerantControllerOptions o = Options(1.0);
    o.last_step_coupling = coupling;
    RbfnnFaultTolerantController ctl;
    std::string why;
    ASSERT_EQ(ctl.Setup(o, &why), Status::kSolved) << why;
    ctl.SetEstimates(0.3, 1.2);
    // Agent with two in-neighbours (weights 1 and 0.5) and the leader (b = 1).
    const double x[2] = {0.4, -0.3};
    const double xj[2][2] = {{0.1, 0.2}, {-0.5, 0.7}};
    Eigen::VectorXd m0(4), m1(4);
    ctl.ComputeMessage(xj[0], m0);
    ctl.ComputeMessage(xj[1], m1);
    EXPECT_NEAR(m0[RbfnnFaultTolerantController::kMessageChi], Chi(0.1), 1e-15);
    EXPECT_NEAR(m1[RbfnnFaultTolerantController::kMessagePsi], Psi(-0.5), 1e-15);
    std::vector<NeighbourMessage> nb = {{1, 1.0, m0.data()}, {2, 0.5, m1.data()}};
    const double yr = 0.25;
    AgentInputs in;
    in.state = x;
    in.neighbours = nb;
    in.leader_weight = 1.0;
    in.leader = &yr;
    Eigen::VectorXd u(1);
    ASSERT_EQ(ctl.Step(in, u), Status::kSolved);

    // The same by hand from (4.6), (4.14), (4.26), (4.31), (4.13), (4.33).
    const double h = 1.5 + 1.0;
    const double z1 = 1.0 * (Chi(0.4) - Chi(0.1)) + 0.5 * (Chi(0.4) - Chi(-0.5)) + 1.0 * (Chi(0.4) - Chi(0.25));
    const double xbar = (1.0 * 0.1 + 0.5 * (-0.5)) / 1.5;
    const double p1 = DirectPhi2(0.4, xbar, 0.25, 1.0);
    const double sum = 1.0 * Psi(0.1) * 0.2 + 0.5 * Psi(-0.5) * 0.7;
    const double a1 = (-0.3 * z1 * p1 / 2 - 16 * z1 - 0.5 * z1 + sum) / (h * Psi(0.4));
    const double z2 = -0.3 - a1;
    const double p2 = DirectPhi2(0.4, -0.3, a1, 1.0);
    const double cross = coupling == LastStepCoupling::kAsPrinted ? z1 : h * Psi(0.4) * z1;
    const double v = 11 * z2 + cross + 0.5 * z2 + 0.3 * z2 * p2 / 2;
    const double omega = -z2 * 1.44 * v * v / std::sqrt(z2 * z2 * 1.44 * v * v + 1e-4);
    EXPECT_NEAR(ctl.z()[0], z1, 1e-13);
    EXPECT_NEAR(ctl.alpha()[0], a1, 1e-12);
    EXPECT_NEAR(ctl.z()[1], z2, 1e-12);
    EXPECT_NEAR(ctl.phi_squared_norms()[0], p1, 1e-14);
    EXPECT_NEAR(ctl.phi_squared_norms()[1], p2, 1e-14);
    EXPECT_GT(p1, 1e-3);  // the wide network is not silent here
    EXPECT_NEAR(ctl.last_step().v, v, 1e-11 * (1 + std::fabs(v)));
    EXPECT_NEAR(u[0], omega, 1e-11 * (1 + std::fabs(omega)));
    double th_dot, vth_dot;
    ctl.EstimateDerivatives(&th_dot, &vth_dot);
    EXPECT_NEAR(th_dot, (z1 * z1 * p1 + z2 * z2 * p2) / 2 - 0.01 * 0.3, 1e-11);
    EXPECT_NEAR(vth_dot, z2 * v - 0.01 * 1.2, 1e-10 * (1 + std::fabs(z2 * v)));
    // The message this agent sends after the step.
    Eigen::VectorXd me(4);
    ctl.WriteMessage(me);
    EXPECT_EQ(me[0], 0.4);
    EXPECT_NEAR(me[1], Chi(0.4), 1e-15);
    EXPECT_EQ(me[3], -0.3);
  }
}

TEST(RbfnnFaultTolerantController, FaultTolerantLawSatisfiesInequality432) {
  // (4.32): for any ρ(t) g ≥ λ > 0 and ϑ = 1/λ,
  //   g ρ ω z_n ≤ λ ϵ − z_n v + λ (ϑ − ϑ̂) z_n v.
  RbfnnFaultTolerantController ctl;
  ASSERT_EQ(ctl.Setup(Options(0.5)), Status::kSolved);
  std::mt19937_64 rng(4321);
  std::uniform_real_distribution<double> ux(-2.1, 1.9), ux2(-3, 3), uth(-2, 5), ug(0.05, 2.0);
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double x[2] = {ux(rng), ux2(rng)};
    const double yr = 0.3;
    ctl.SetEstimates(std::fabs(uth(rng)), uth(rng));
    AgentInputs in;
    in.state = x;
    in.leader_weight = 1.0;
    in.leader = &yr;
    Eigen::VectorXd u(1);
    ASSERT_EQ(ctl.Step(in, u), Status::kSolved);
    const double zn = ctl.z()[1], v = ctl.last_step().v, vh = ctl.vartheta_hat();
    const double lambda = ug(rng);
    const double grho = lambda * (1.0 + ug(rng));  // g ρ ≥ λ
    const double lhs = grho * u[0] * zn;
    const double rhs = lambda * 0.01 - zn * v + lambda * (1.0 / lambda - vh) * zn * v;
    EXPECT_LE(lhs, rhs + 1e-9 * (1 + std::fabs(rhs))) << trial;
    ++checked;
  }
  EXPECT_EQ(checked, 2000);
}

// Two agents of the reactor (4.44) with the Section 4.4 parameters:
//   ẋ1 = −0.5 x1 + x2 + 0.6 sin x1,  ẋ2 = −0.3 x2 + u + x1
// (1/T = 0.2, C1 = 0.3, C2 = 0.2, (1 − R2)/v1 = 1, g/v2 = 1, f2 = x1 + 0.1 x2).
// f_{i,1} of (4.1) for this plant: everything in ẋ1 except x2.
double F1(double x1) { return -0.5 * x1 + 0.6 * std::sin(x1); }
void Reactor(const double* x, double u, double* xdot) {
  xdot[0] = x[1] + F1(x[0]);
  xdot[1] = -0.4 * x[1] + u + x[0] + 0.1 * x[1];
}

TEST(RbfnnFaultTolerantController, ErrorDynamicsOf48HoldAlongATrajectory) {
  // Agent 0 hears the leader, agent 1 hears agent 0. Along the closed loop,
  // the finite-difference ż_{i,1} must equal the rearranged (4.8) with (4.14)
  // substituted:  ż_1 = hψ z_2 + F_1 − (c_1 + ½) z_1 − θ̂ z_1 ‖φ_1‖²/(2μ²),
  // F_1 = hψ f_{i,1} − Σ_j a_ij ψ_j f_{j,1} − b γ̇_r (the lumped term of (4.9)).
  RbfnnFaultTolerantController ctl[2];
  for (auto& c : ctl) ASSERT_EQ(c.Setup(Options(1.0)), Status::kSolved);
  auto yr = [](double t) { return 0.5 * std::sin(t); };
  auto yr_dot = [](double t) { return 0.5 * std::cos(t); };
  // z_{i,1} at a state (4 numbers) and time.
  auto errors = [&](const double* s, double t, double* z, double* zeta_terms) {
    Eigen::VectorXd m0(4), u(1);
    ctl[0].ComputeMessage(s, m0);
    const double y = yr(t);
    AgentInputs in0;
    in0.state = s;
    in0.leader_weight = 1.0;
    in0.leader = &y;
    EXPECT_EQ(ctl[0].Step(in0, u), Status::kSolved);
    std::vector<NeighbourMessage> nb = {{0, 1.0, m0.data()}};
    AgentInputs in1;
    in1.state = s + 2;
    in1.neighbours = nb;
    EXPECT_EQ(ctl[1].Step(in1, u), Status::kSolved);
    for (int i = 0; i < 2; ++i) {
      z[i] = ctl[i].z()[0];
      if (zeta_terms) {
        const auto& c = ctl[i];
        const double psi = c.last_step().psi, h = 1.0;
        double lumped = h * psi * F1(s[2 * i]);
        if (i == 0) lumped -= Psi(y) * yr_dot(t);  // b γ̇_r, γ̇_r = ψ(y_r) ẏ_r
        if (i == 1) lumped -= Psi(s[0]) * F1(s[0]);
        zeta_terms[i] =
            h * psi * c.z()[1] + lumped - 16.5 * c.z()[0] - c.theta_hat() * c.z()[0] * c.phi_squared_norms()[0] / 2.0;
      }
    }
  };
  double s[4] = {0.3, -0.2, -0.4, 0.5};
  ctl[0].SetEstimates(0.7, 1.0);
  ctl[1].SetEstimates(0.2, 1.0);
  // Advance a little with explicit Euler so that the point is generic.
  double t = 0.0;
  for (int k = 0; k < 200; ++k, t += 1e-4) {
    double z[2];
    errors(s, t, z, nullptr);
    double d0[2], d1[2];
    Reactor(s, ctl[0].last_step().omega, d0);
    Reactor(s + 2, ctl[1].last_step().omega, d1);
    for (int j = 0; j < 2; ++j) {
      s[j] += 1e-4 * d0[j];
      s[2 + j] += 1e-4 * d1[j];
    }
  }
  // ż by central differences along the plant's flow with the input frozen at
  // its value at t (the input does not enter ż_1).
  double z[2], expected[2];
  errors(s, t, z, expected);
  const double u0 = ctl[0].last_step().omega, u1 = ctl[1].last_step().omega;
  double d0[2], d1[2];
  Reactor(s, u0, d0);
  Reactor(s + 2, u1, d1);
  const double hstep = 1e-6;
  double sp[4], sm[4];
  for (int j = 0; j < 2; ++j) {
    sp[j] = s[j] + hstep * d0[j];
    sm[j] = s[j] - hstep * d0[j];
    sp[2 + j] = s[2 + j] + hstep * d1[j];
    sm[2 + j] = s[2 + j] - hstep * d1[j];
  }
  double zp[2], zm[2];
  errors(sp, t + hstep, zp, nullptr);
  errors(sm, t - hstep, zm, nullptr);
  for (int i = 0; i < 2; ++i) {
    const double fd = (zp[i] - zm[i]) / (2 * hstep);
    EXPECT_NEAR(fd, expected[i], 1e-6 * (1 + std::fabs(expected[i]))) << "agent " << i;
  }
}

// A single reactor (4.44) tracking y_r(t) = 0.8 sin(0.5 t) under the thesis
// design, integrated with Dormand–Prince (tolerance 1e-9) for 30 s; an
// actuator fault ρ = 0.4 sin t + 0.5, h = 0.2 sin(2t) (Assumption-compliant:
// 0.1 ≤ ρ ≤ 0.9, |h| ≤ 0.2) from t = 5 s when `faulty`.
struct SingleAgentRun {
  double min_margin = 1e9;
  double rms_last_20pct = 0.0;
  double max_abs_u = 0.0;
  double final_theta = 0.0, final_vartheta = 0.0;
  bool finite = false;
};
SingleAgentRun RunSingleAgent(bool faulty) {
  RbfnnFaultTolerantController ctl;
  EXPECT_EQ(ctl.Setup(Options()), Status::kSolved);
  auto yr = [](double t) { return 0.8 * std::sin(0.5 * t); };
  SingleAgentRun r;
  auto rhs = [&](double t, const Eigen::Ref<const Eigen::VectorXd>& s, Eigen::Ref<Eigen::VectorXd> ds) {
    ctl.SetEstimates(s[2], s[3]);
    const double y = yr(t);
    AgentInputs in;
    in.time_s = t;
    in.state = s.data();
    in.leader_weight = 1.0;
    in.leader = &y;
    Eigen::Matrix<double, 1, 1> u;
    const Status st = ctl.Step(in, u);
    if (st != Status::kSolved) {
      ds.setConstant(std::numeric_limits<double>::quiet_NaN());
      return;
    }
    double uf = u[0];
    if (faulty && t >= 5.0) uf = (0.4 * std::sin(t) + 0.5) * u[0] + 0.2 * std::sin(2 * t);
    Reactor(s.data(), uf, ds.data());
    ctl.EstimateDerivatives(&ds[2], &ds[3]);
  };
  models::AdaptiveIntegratorOptions io;
  io.absolute_tolerance = io.relative_tolerance = 1e-9;
  io.max_step_s = 0.01;
  models::AdaptiveIntegrator integ(rhs, io);
  Eigen::Vector4d s0(0.5, 0.0, 0.0, 1.0);
  integ.Initialize(0.0, s0);
  const double t_end = 30.0;
  double sq = 0.0;
  int count = 0;
  Eigen::Vector4d s;
  for (double t = 0.01; t <= t_end + 1e-9; t += 0.01) {
    if (integ.t_now() < t) {
      const models::IntegrationResult res = integ.Integrate(t);
      if (res.status != Status::kSolved) return r;
    }
    integ.Interpolate(t, s);
    r.min_margin = std::fmin(r.min_margin, std::fmin(s[0] + 2.2, 2.0 - s[0]));
    // The input at this sample.
    Eigen::Vector4d ds;
    rhs(t, s, ds);
    r.max_abs_u = std::fmax(r.max_abs_u, std::fabs(ctl.last_step().omega));
    if (t >= 0.8 * t_end) {
      sq += (s[0] - yr(t)) * (s[0] - yr(t));
      ++count;
    }
  }
  r.rms_last_20pct = std::sqrt(sq / count);
  r.final_theta = s[2];
  r.final_vartheta = s[3];
  r.finite = s.allFinite();
  return r;
}

TEST(RbfnnFaultTolerantController, SingleReactorTracksAKnownSignalWithAndWithoutFaults) {
  for (bool faulty : {false, true}) {
    const SingleAgentRun r = RunSingleAgent(faulty);
    SCOPED_TRACE(faulty ? "with faults" : "without faults");
    ASSERT_TRUE(r.finite);
    // Acceptance bounds; observed when this test was written (Release):
    // margin 1.197 / 1.197, RMS 1.72e-2 / 1.88e-2 (no fault / fault), max |u|
    // 297.8 (the initial transient, before any fault).
    EXPECT_GT(r.min_margin, 0.5);
    EXPECT_LT(r.rms_last_20pct, 0.05);
    EXPECT_LT(r.max_abs_u, 500.0);
    EXPECT_GE(r.final_theta, 0.0);
    std::printf("faulty=%d min_margin=%.4f rms=%.3e max|u|=%.3f theta=%.3e vartheta=%.4f\n", faulty, r.min_margin,
                r.rms_last_20pct, r.max_abs_u, r.final_theta, r.final_vartheta);
  }
}

TEST(RbfnnFaultTolerantController, StepDoesNotAllocate) {
  RbfnnFaultTolerantController ctl;
  ASSERT_EQ(ctl.Setup(Options()), Status::kSolved);
  const double x[2] = {0.4, -0.3};
  Eigen::VectorXd m0(4), u(1);
  const double xj[2] = {0.1, 0.2};
  ctl.ComputeMessage(xj, m0);
  std::vector<NeighbourMessage> nb = {{1, 1.0, m0.data()}};
  const double yr = 0.25;
  AgentInputs in;
  in.state = x;
  in.neighbours = nb;
  in.leader_weight = 1.0;
  in.leader = &yr;
  const long before = concord::testing::AllocationCount();
  Status st = Status::kSolved;
  for (int k = 0; k < 100; ++k) {
    st = ctl.Step(in, u);
    ctl.ComputeMessage(x, m0);
  }
  EXPECT_EQ(concord::testing::AllocationCount() - before, 0);
  EXPECT_EQ(st, Status::kSolved);
}

TEST(RbfnnFaultTolerantController, ReportsConstraintViolationAndIsolationWithASafeInput) {
  RbfnnFaultTolerantController ctl;
  ASSERT_EQ(ctl.Setup(Options()), Status::kSolved);
  const double out[2] = {2.05, 0.0};
  const double yr = 0.1;
  AgentInputs in;
  in.state = out;
  in.leader_weight = 1.0;
  in.leader = &yr;
  Eigen::VectorXd u(1);
  u[0] = 7.0;
  EXPECT_EQ(ctl.Step(in, u), Status::kNumericalFailure);
  EXPECT_EQ(u[0], 0.0);
  EXPECT_FALSE(ctl.last_step().output_inside);
  EXPECT_NEAR(ctl.last_step().margin, -0.05, 1e-12);
  // Nobody to listen to.
  const double ok[2] = {0.0, 0.0};
  in.state = ok;
  in.leader_weight = 0.0;
  EXPECT_EQ(ctl.Step(in, u), Status::kInvalidInput);
  EXPECT_NE(std::string(ctl.last_step().reason).find("d_i + b_i = 0"), std::string::npos);
  // Leader outside the constraint set.
  const double far = 2.5;
  in.leader_weight = 1.0;
  in.leader = &far;
  EXPECT_EQ(ctl.Step(in, u), Status::kInvalidInput);
}

TEST(RbfnnFaultTolerantController, RejectsBadOptionsNamingTheField) {
  RbfnnFaultTolerantController ctl;
  std::string why;
  RbfnnFaultTolerantControllerOptions o = Options();
  o.c = Eigen::Vector3d(1, 2, 3);
  EXPECT_EQ(ctl.Setup(o, &why), Status::kInvalidInput);
  EXPECT_NE(why.find(".c: expects size 2, got 3"), std::string::npos) << why;
  o = Options();
  o.gain_sign = 0.5;
  EXPECT_EQ(ctl.Setup(o, &why), Status::kInvalidInput);
  EXPECT_NE(why.find("gain_sign"), std::string::npos) << why;
  o = Options();
  o.constraint.ka_bar = 10.0;
  EXPECT_EQ(ctl.Setup(o, &why), Status::kInvalidInput);
  EXPECT_NE(why.find("constraint"), std::string::npos) << why;
  o = Options();
  o.order = 1;
  EXPECT_EQ(ctl.Setup(o, &why), Status::kInvalidInput);
  EXPECT_FALSE(ctl.is_set_up());
}

TEST(RbfnnFaultTolerantController, ThirdOrderChainTracksToo) {
  // n = 3 exercises (4.22): ẋ1 = x2 + 0.2 sin x1, ẋ2 = x3, ẋ3 = u + 0.1 x2,
  // one agent pinned to y_r = 0.5 sin(0.5 t), gains c = (4, 4, 4), 40 s.
  RbfnnFaultTolerantControllerOptions o = Options();
  o.order = 3;
  o.c = Eigen::Vector3d(4, 4, 4);
  RbfnnFaultTolerantController ctl;
  std::string why;
  ASSERT_EQ(ctl.Setup(o, &why), Status::kSolved) << why;
  EXPECT_EQ(ctl.network(2).input_size(), 4);
  auto yr = [](double t) { return 0.5 * std::sin(0.5 * t); };
  auto rhs = [&](double t, const Eigen::Ref<const Eigen::VectorXd>& s, Eigen::Ref<Eigen::VectorXd> ds) {
    ctl.SetEstimates(s[3], s[4]);
    const double y = yr(t);
    AgentInputs in;
    in.state = s.data();
    in.leader_weight = 1.0;
    in.leader = &y;
    Eigen::Matrix<double, 1, 1> u;
    if (ctl.Step(in, u) != Status::kSolved) {
      ds.setConstant(std::numeric_limits<double>::quiet_NaN());
      return;
    }
    ds[0] = s[1] + 0.2 * std::sin(s[0]);
    ds[1] = s[2];
    ds[2] = u[0] + 0.1 * s[1];
    ctl.EstimateDerivatives(&ds[3], &ds[4]);
  };
  models::AdaptiveIntegratorOptions io;
  io.absolute_tolerance = io.relative_tolerance = 1e-9;
  io.max_step_s = 0.01;
  models::AdaptiveIntegrator integ(rhs, io);
  Eigen::VectorXd s0(5);
  s0 << 0.3, 0.0, 0.0, 0.0, 1.0;
  integ.Initialize(0.0, s0);
  double worst = 0.0, min_margin = 1e9;
  Eigen::VectorXd s(5);
  for (double t = 0.05; t <= 40.0 + 1e-9; t += 0.05) {
    const models::IntegrationResult res = integ.Integrate(t);
    ASSERT_EQ(res.status, Status::kSolved) << res.Summary();
    integ.Interpolate(t, s);
    min_margin = std::fmin(min_margin, std::fmin(s[0] + 2.2, 2.0 - s[0]));
    if (t >= 32.0) worst = std::fmax(worst, std::fabs(s[0] - yr(t)));
  }
  std::printf("order 3: max |y - y_r| over [32, 40] s = %.3e, min margin %.3f\n", worst, min_margin);
  // Observed when written: worst 5.97e-2, margin 1.477.
  EXPECT_GT(min_margin, 0.5);
  EXPECT_LT(worst, 0.1);
}

}  // namespace
}  // namespace concord::online
