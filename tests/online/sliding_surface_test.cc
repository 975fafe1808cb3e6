// The integral sliding surface (2.4)/(2.29) on the printed reactor (2.31)
// with M = (BᵀB)⁻¹Bᵀ = [0 1/0.12]: b, s and σ against the formulas written
// out by hand for both index conventions, and Setup()'s checks.

#include "concord/online/sliding_surface.h"

#include <gtest/gtest.h>

namespace concord::online {
namespace {

IntegralSlidingSurfaceOptions ReactorOptions(SlidingSurfaceUpdate update) {
  IntegralSlidingSurfaceOptions o;
  o.A.resize(2, 2);
  o.A << -0.91, 0.65, 0.0, -0.73;
  o.A_d.resize(2, 2);
  o.A_d << 0.0, 0.0, 0.1, 0.06;
  o.B.resize(2, 1);
  o.B << 0.0, 0.12;
  o.M.resize(1, 2);
  o.M << 0.0, 1.0 / 0.12;
  o.K.resize(1, 2);
  o.K << 1.7, -3.55;
  o.update = update;
  return o;
}

// σ = (MA − M)x + M A_d x_d + M B K c for the reactor, by hand:
// MA − M = [0, (−0.73 − 1)/0.12], M A_d = [0.1/0.12, 0.06/0.12], MBK = K.
double HandSigma(const Eigen::Vector2d& x, const Eigen::Vector2d& xd, const Eigen::Vector2d& c) {
  return (-1.73 / 0.12) * x(1) + (0.1 / 0.12) * xd(0) + 0.5 * xd(1) + 1.7 * c(0) - 3.55 * c(1);
}

const Eigen::Vector2d kX[3] = {{0.4, -0.2}, {0.1, 0.5}, {-0.3, 0.2}};
const Eigen::Vector2d kXd[3] = {{0.4, -0.2}, {0.4, -0.2}, {0.1, 0.5}};
const Eigen::Vector2d kC[3] = {{0.1, 0.3}, {-0.2, 0.05}, {0.0, -0.1}};

TEST(IntegralSlidingSurface, EveryStepMatchesTheHandComputedRecursion) {
  IntegralSlidingSurface surface;
  ASSERT_EQ(surface.Setup(ReactorOptions(SlidingSurfaceUpdate::kEveryStep)), Status::kSolved) << surface.message();
  surface.Reset(kX[0]);
  const double sigma0 = HandSigma(kX[0], kXd[0], kC[0]);
  const double sigma1 = HandSigma(kX[1], kXd[1], kC[1]);
  ASSERT_TRUE(surface.Update(kX[0], kXd[0], kC[0], true));
  EXPECT_NEAR(surface.s()(0), 0.0, 1e-15);  // s(0) = M x(0) − M x(0) + 0
  EXPECT_NEAR(surface.sigma()(0), sigma0, 1e-12);
  ASSERT_TRUE(surface.Update(kX[1], kXd[1], kC[1], false));  // the event flag is ignored
  EXPECT_NEAR(surface.b()(0), -sigma0, 1e-12);
  EXPECT_NEAR(surface.s()(0), (0.5 - (-0.2)) / 0.12 - sigma0, 1e-12);
  ASSERT_TRUE(surface.Update(kX[2], kXd[2], kC[2], true));
  EXPECT_NEAR(surface.b()(0), -sigma0 - sigma1, 1e-12);
  EXPECT_NEAR(surface.s()(0), (0.2 - (-0.2)) / 0.12 - sigma0 - sigma1, 1e-12);
}

TEST(IntegralSlidingSurface, AtEventsHoldsBetweenEventsAndUsesThePreviousEventsSigma) {
  IntegralSlidingSurface surface;
  ASSERT_EQ(surface.Setup(ReactorOptions(SlidingSurfaceUpdate::kAtEvents)), Status::kSolved);
  surface.Reset(kX[0]);
  const double sigma0 = HandSigma(kX[0], kXd[0], kC[0]);
  ASSERT_TRUE(surface.Update(kX[0], kXd[0], kC[0], true));  // k_0
  ASSERT_TRUE(surface.Update(kX[1], kXd[1], kC[1], false));
  EXPECT_NEAR(surface.s()(0), 0.0, 1e-15);  // held
  EXPECT_NEAR(surface.b()(0), 0.0, 1e-15);
  ASSERT_TRUE(surface.Update(kX[2], kXd[2], kC[2], true));  // k_1 = 2: b(k_1) = b(k_0) − σ(k_0)
  EXPECT_NEAR(surface.b()(0), -sigma0, 1e-12);
  EXPECT_NEAR(surface.s()(0), (0.2 - (-0.2)) / 0.12 - sigma0, 1e-12);
  EXPECT_NEAR(surface.sigma()(0), HandSigma(kX[2], kXd[2], kC[2]), 1e-12);
}

TEST(IntegralSlidingSurface, SetupRejectsMWithMBNotIdentityAndWrongSizes) {
  IntegralSlidingSurface surface;
  IntegralSlidingSurfaceOptions o = ReactorOptions(SlidingSurfaceUpdate::kEveryStep);
  o.M << 0.0, 1.0;  // M B = 0.12
  EXPECT_EQ(surface.Setup(o), Status::kInvalidInput);
  EXPECT_NE(surface.message().find("M B = I"), std::string::npos) << surface.message();
  o = ReactorOptions(SlidingSurfaceUpdate::kEveryStep);
  o.K.resize(1, 3);
  o.K.setZero();
  EXPECT_EQ(surface.Setup(o), Status::kInvalidInput);
  EXPECT_NE(surface.message().find("K: expects size 1×2, got 1×3"), std::string::npos) << surface.message();
  ASSERT_EQ(surface.Setup(ReactorOptions(SlidingSurfaceUpdate::kEveryStep)), Status::kSolved);
  EXPECT_FALSE(surface.Update(Eigen::Vector3d::Zero(), kXd[0], kC[0], true));
}

}  // namespace
}  // namespace concord::online
