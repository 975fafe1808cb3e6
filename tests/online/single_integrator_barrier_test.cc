// SingleIntegratorBarrierCertificate (single_integrator_barrier.h) and the
// single-integrator kind of ZbfRows (zbf_rows.h) against closed forms: the
// head-on pair (the QP solved by hand), one agent at a wall, the reach radius
// root, the rows the builder forms, and options refused with their field.
// (python/tests/test_robotarium.py compares random scenes with cvxopt.)
#include "concord/online/single_integrator_barrier.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace concord::online {
namespace {

// Two agents 2a apart on the x axis, asking for speed c towards each other:
// minimise (u₁ − c)² + (u₂ + c)² s.t. −2Δp(u₁ − u₂) ≤ γh³ with Δp = −2a,
// h = 4a² − r². By symmetry u₁ = −u₂ = min(c, γh³/(8a)).
TEST(SingleIntegratorBarrier, HeadOnPairIsTheQpSolvedByHand) {
  for (const BarrierMode mode : {BarrierMode::kCentralized, BarrierMode::kDistributed}) {
    SingleIntegratorBarrierOptions o;
    o.mode = mode;
    SingleIntegratorBarrierCertificate cert;
    ASSERT_EQ(cert.Setup(2, o), Status::kSolved);
    const double a = 0.15, c = 0.5;  // c is clipped to m = 0.2 first
    const std::vector<Eigen::Vector2d> x = {{-a, 0.0}, {a, 0.0}};
    const std::vector<Eigen::Vector2d> dxi = {{c, 0.0}, {-c, 0.0}};
    std::vector<Eigen::Vector2d> u(2);
    ASSERT_EQ(cert.Apply(dxi, x, u), Status::kSolved) << cert.diagnostics().message;
    const double h = 4 * a * a - o.safety_radius_m * o.safety_radius_m;
    const double expected = std::min(o.magnitude_limit, o.barrier_gain * h * h * h / (8 * a));
    ASSERT_LT(expected, o.magnitude_limit);  // the row binds
    EXPECT_NEAR(u[0].x(), expected, 1e-7);
    EXPECT_NEAR(u[1].x(), -expected, 1e-7);
    EXPECT_NEAR(u[0].y(), 0.0, 1e-9);
    EXPECT_EQ(cert.diagnostics().clipped, 2);
    EXPECT_EQ(cert.diagnostics().pair_rows, 1);
    EXPECT_EQ(cert.diagnostics().violations, 0);
    if (mode == BarrierMode::kCentralized) {
      EXPECT_EQ(cert.diagnostics().max_violation, 0.0);  // rows solved tightened
    }
    EXPECT_LE(cert.diagnostics().max_violation, 1e-15);
    EXPECT_NEAR(cert.diagnostics().min_barrier, h, 1e-12);
  }
}

// One agent driving up into the wall y ≤ y_max: u_y ≤ k_w (y_max − r/2 − y)³, k_w = 0.4γ.
TEST(SingleIntegratorBarrier, WallRowIsTheBoundaryRule) {
  SingleIntegratorBarrierOptions o;
  o.boundary = true;
  SingleIntegratorBarrierCertificate cert;
  ASSERT_EQ(cert.Setup(1, o), Status::kSolved);
  const double y = 0.85;
  const std::vector<Eigen::Vector2d> x = {{0.0, y}}, dxi = {{0.0, 0.2}};
  std::vector<Eigen::Vector2d> u(1);
  ASSERT_EQ(cert.Apply(dxi, x, u), Status::kSolved);
  const double hw = o.boundary_points[3] - 0.5 * o.safety_radius_m - y;
  EXPECT_NEAR(u[0].y(), 0.4 * o.barrier_gain * hw * hw * hw, 1e-8);
  EXPECT_EQ(cert.diagnostics().wall_rows, 4);
}

TEST(SingleIntegratorBarrier, ReachRadiusIsTheRoot) {
  for (const double U : {0.05, 0.2, 0.4, 3.0}) {
    const double R = SingleIntegratorBarrierCertificate::ReachRadius(100.0, 0.17, U);
    const double h = R * R - 0.17 * 0.17;
    EXPECT_GT(R, 0.17);
    EXPECT_NEAR(100.0 * h * h * h, 4.0 * R * U, 1e-12 * (1.0 + 4.0 * R * U));
  }
  EXPECT_EQ(SingleIntegratorBarrierCertificate::ReachRadius(100.0, 0.17, 0.0), 0.17);
}

// The single-integrator kind forms a row for each pair within the one radius, with b = γh³/2.
TEST(ZbfRowsSingleIntegrator, RowsForThePairsWithinTheRadius) {
  ZbfQpOptions o;
  o.model = ZbfAgentModel::kSingleIntegrator;
  o.safety_distance_m = 0.17;
  o.gamma = 100.0;
  o.alpha.assign(3, std::numeric_limits<double>::infinity());  // no box
  o.sensing_radius_m = 0.5;
  o.enforce_velocity_limits = false;
  ZbfRows rows;
  std::string why;
  ASSERT_EQ(rows.Setup(3, o, &why), Status::kSolved) << why;
  const std::vector<Eigen::Vector2d> p = {{0.0, 0.0}, {0.3, 0.0}, {2.0, 0.0}}, v(3, Eigen::Vector2d::Zero());
  ASSERT_TRUE(rows.Prepare(p, v));
  std::vector<Eigen::Triplet<double>> t;
  std::vector<double> lo, up;
  ASSERT_EQ(rows.CentralizedRows(p, v, t, lo, up), 1);  // only (0, 1); no bound rows without a box
  const double h = 0.09 - 0.17 * 0.17;
  EXPECT_NEAR(up[0], 0.5 * 100.0 * h * h * h, 1e-15);
  EXPECT_TRUE(std::isinf(lo[0]));
}

TEST(SingleIntegratorBarrier, BadOptionsNameTheirField) {
  SingleIntegratorBarrierOptions o;
  std::string why;
  o.safety_radius_m = -0.1;
  EXPECT_EQ(o.Validate(&why), Status::kInvalidInput);
  EXPECT_NE(why.find("safety_radius_m"), std::string::npos) << why;
  o = {};
  o.boundary = true;
  o.boundary_points = Eigen::Vector4d(1.0, 0.0, 0.0, 1.0);
  EXPECT_EQ(o.Validate(&why), Status::kInvalidInput);
  EXPECT_NE(why.find("boundary_points"), std::string::npos) << why;
  ZbfQpOptions z;
  z.model = ZbfAgentModel::kSingleIntegrator;
  z.alpha = {1.0};
  z.enforce_velocity_limits = false;
  z.sensing_radius_m = 1.0;
  z.obstacles = {CircularObstacle{}};
  EXPECT_EQ(z.Validate(&why), Status::kInvalidInput);
  EXPECT_NE(why.find("obstacles"), std::string::npos) << why;
  // Wrong sizes at Apply: a status, never a throw.
  SingleIntegratorBarrierCertificate cert;
  ASSERT_EQ(cert.Setup(2, {}), Status::kSolved);
  std::vector<Eigen::Vector2d> dxi(3), x(2), u(2);
  EXPECT_EQ(cert.Apply(dxi, x, u), Status::kInvalidInput);
}

}  // namespace
}  // namespace concord::online
