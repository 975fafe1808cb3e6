#include "concord/models/chemical_reactor.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>

#include "support/checkers.h"

namespace concord::models {
namespace {

using concord::testing::MatricesNear;

// Section 2.4 parameters (the defaults), T = 0.1 s: the first-order
// discretisation against (2.31) as printed, to 0.005 — except A(0,1).
TEST(ChemicalReactor, DiscretisationReproducesPrinted231ExceptTheCouplingEntry) {
  const LinearDelayModel c = ChemicalReactorContinuous();
  // (2.30) by hand: −1/10 − 19, (1 − 0.3)/0.1; −1/4 − 17; R1/V2, R2/V2; F2/V2.
  Eigen::Matrix2d A_expected;
  A_expected << -19.1, 7.0, 0.0, -17.25;
  EXPECT_TRUE(MatricesNear(c.A, A_expected, 1e-12));
  EXPECT_TRUE(MatricesNear(c.A_d, (Eigen::Matrix2d() << 0.0, 0.0, 1.0, 0.6).finished(), 1e-12));
  EXPECT_TRUE(MatricesNear(c.B, Eigen::Vector2d(0.0, 1.2), 1e-12));
  EXPECT_TRUE(MatricesNear(c.D, Eigen::Vector2d(0.5, 0.9), 1e-12));

  const LinearDelayModel d = DiscretiseFirstOrder(c, kReactorSamplePeriod231);
  const LinearDelayModel printed = PrintedReactorModel231();

  // Computed: A = [−0.91 0.7; 0 −0.725].
  Eigen::Matrix2d A_computed;
  A_computed << -0.91, 0.7, 0.0, -0.725;
  EXPECT_TRUE(MatricesNear(d.A, A_computed, 1e-12));

  // Against the printed (2.31), to 0.005, entry by entry, (1,2) excluded.
  EXPECT_NEAR(d.A(0, 0), printed.A(0, 0), 0.005);
  EXPECT_NEAR(d.A(1, 0), printed.A(1, 0), 0.005);
  EXPECT_NEAR(d.A(1, 1), printed.A(1, 1), 0.005);  // −0.725 vs the printed −0.73
  EXPECT_TRUE(MatricesNear(d.A_d, printed.A_d, 0.005));
  EXPECT_TRUE(MatricesNear(d.B, printed.B, 0.005));
  EXPECT_TRUE(MatricesNear(d.D, printed.D, 0.005));

  // Both facts about the (1,2) entry (docs/thesis_notes.md): the discretisation gives
  // T(1 − R2)/V1 = 0.7, the thesis prints 0.65.
  EXPECT_NEAR(d.A(0, 1), 0.7, 1e-12);
  EXPECT_DOUBLE_EQ(printed.A(0, 1), 0.65);
  EXPECT_GT(std::abs(d.A(0, 1) - printed.A(0, 1)), 0.005);
}

TEST(ChemicalReactor, DiscretisationIsLinearInTheSamplePeriod) {
  const LinearDelayModel c = ChemicalReactorContinuous();
  const LinearDelayModel d1 = DiscretiseFirstOrder(c, 0.01);
  const LinearDelayModel d2 = DiscretiseFirstOrder(c, 0.02);
  const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  EXPECT_TRUE(MatricesNear(d2.A - I, 2.0 * (d1.A - I), 1e-14));
  EXPECT_TRUE(MatricesNear(d2.B, 2.0 * d1.B, 1e-14));
}

TEST(ChemicalReactor, RejectsBadParameters) {
  ChemicalReactorParameters p;
  p.V1 = 0.0;
  EXPECT_EQ(p.Validate(), Status::kInvalidInput);
  try {
    (void)ChemicalReactorContinuous(p);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("V1"), std::string::npos) << e.what();
  }
  p = ChemicalReactorParameters{};
  p.k2 = std::nan("");
  EXPECT_THROW((void)ChemicalReactorContinuous(p), std::invalid_argument);
  EXPECT_EQ(ChemicalReactorParameters{}.Validate(), Status::kSolved);
  EXPECT_THROW((void)DiscretiseFirstOrder(ChemicalReactorContinuous(), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace concord::models
