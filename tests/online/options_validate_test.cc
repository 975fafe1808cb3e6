// Every options struct of online/ validates itself (docs/style.md item 6):
// one broken field gives kInvalidInput with a message naming the struct, the
// field and the value; valid options pass. Setup() returns the same status
// and message.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "concord/online/adaptive_backstepping_controller.h"
#include "concord/online/adaptive_backstepping_network.h"
#include "concord/online/dense_qp2d.h"
#include "concord/online/event_trigger.h"
#include "concord/online/ismc_event_trigger.h"
#include "concord/online/ismc_scaled_consensus_controller.h"
#include "concord/online/nussbaum_gain.h"
#include "concord/online/nussbaum_mimo_controller.h"
#include "concord/online/output_constraint_transform.h"
#include "concord/online/pairwise_projection.h"
#include "concord/online/rbf_network.h"
#include "concord/online/rbfnn_fault_tolerant_controller.h"
#include "concord/online/sliding_mode_filter.h"
#include "concord/online/sliding_surface.h"
#include "concord/online/sparse_qp.h"
#include "concord/online/time_varying_constraint_transform.h"
#include "concord/online/zbf_qp_controller.h"
#include "support/options_expect.h"

namespace concord::online {
namespace {

using concord::testing::Accepts;
using concord::testing::RejectsNaming;

ZbfQpOptions TwoAgents() {
  ZbfQpOptions o;
  o.alpha = {1.0, 1.0};
  o.beta = {0.5, 0.5};
  return o;
}

TEST(OptionsValidate, ZbfQpOptions) {
  EXPECT_TRUE(Accepts(TwoAgents()));
  ZbfQpOptions o = TwoAgents();
  o.gamma = -1.0;
  EXPECT_TRUE(RejectsNaming(o, "ZbfQpOptions", "gamma"));
  std::string why;
  (void)o.Validate(&why);
  EXPECT_EQ(why, "ZbfQpOptions.gamma must be finite and > 0, got -1");
  o = TwoAgents();
  o.beta = {0.5};
  EXPECT_TRUE(RejectsNaming(o, "ZbfQpOptions", "beta"));
  o = TwoAgents();
  o.alpha[1] = 0.0;
  EXPECT_TRUE(RejectsNaming(o, "ZbfQpOptions", "alpha[1]"));
  o = TwoAgents();
  o.velocity_barrier_gain_per_s = 0.0;
  EXPECT_TRUE(RejectsNaming(o, "ZbfQpOptions", "velocity_barrier_gain_per_s"));
  o.enforce_velocity_limits = false;  // the gain is then unused
  EXPECT_TRUE(Accepts(o));
  o = TwoAgents();
  o.obstacles = {{Eigen::Vector2d(0.0, 0.0), -1.0}};
  EXPECT_TRUE(RejectsNaming(o, "ZbfQpOptions", "obstacles[0].radius_m"));
  o = TwoAgents();
  o.sensing_radius_m = 1.0;  // below the corrected (6.23) radius, about 4.98 m
  EXPECT_TRUE(RejectsNaming(o, "ZbfQpOptions", "sensing_radius_m"));
  o.allow_short_radius = true;
  EXPECT_TRUE(Accepts(o));
  o = TwoAgents();
  o.repair_max_hops = 0;
  EXPECT_TRUE(RejectsNaming(o, "ZbfQpOptions", "repair_max_hops"));
  o.repair = ZbfRepair::kNone;  // the repair fields are then unused
  EXPECT_TRUE(Accepts(o));
  o = TwoAgents();
  o.qp.fallback_tolerance = -1.0;
  EXPECT_TRUE(RejectsNaming(o, "ZbfQpOptions", "qp: DenseQp2dOptions.fallback_tolerance"));
  o = TwoAgents();
  o.repair_solver.step_fraction = 1.0;
  EXPECT_TRUE(RejectsNaming(o, "ZbfQpOptions", "repair_solver: PairwiseProjectionOptions.step_fraction"));
  // Setup() returns the status and the message.
  ZbfQpController ctrl;
  EXPECT_EQ(ctrl.Setup(2, o), Status::kInvalidInput);
  EXPECT_EQ(ctrl.message(),
            "ZbfQpOptions.repair_solver: PairwiseProjectionOptions.step_fraction must be in (0, 1), got 1");
  EXPECT_EQ(ctrl.Setup(3, TwoAgents()), Status::kInvalidInput);  // alpha has 2 entries, not 3
  EXPECT_NE(ctrl.message().find("ZbfQpOptions.alpha"), std::string::npos) << ctrl.message();
}

TEST(OptionsValidate, SparseQpOptions) {
  using concord::testing::DefaultsPassAndBreaking;
  EXPECT_TRUE(
      DefaultsPassAndBreaking<SparseQpOptions>([](auto& o) { o.tolerance = 0.0; }, "SparseQpOptions", "tolerance"));
  SparseQpOptions o;
  o.step_fraction = 1.5;
  EXPECT_TRUE(RejectsNaming(o, "SparseQpOptions", "step_fraction"));
  // Checked once, in the constructor: every Solve() then says why.
  SparseQpSolver solver(o);
  SparseQpProblem p;
  p.P.resize(1, 1);
  p.P.setIdentity();
  p.q = Eigen::VectorXd::Zero(1);
  p.A.resize(0, 1);
  p.l.resize(0);
  p.u.resize(0);
  const SparseQpResult r = solver.Solve(p);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("SparseQpOptions.step_fraction"), std::string::npos) << r.message;
}

TEST(OptionsValidate, PairwiseProjectionOptions) {
  EXPECT_TRUE(Accepts(PairwiseProjectionOptions{}));
  PairwiseProjectionOptions o;
  o.max_iterations = 0;
  EXPECT_TRUE(RejectsNaming(o, "PairwiseProjectionOptions", "max_iterations"));
  o = {};
  o.margin = -1e-9;
  EXPECT_TRUE(RejectsNaming(o, "PairwiseProjectionOptions", "margin"));
  PairwiseProjector proj;
  std::string why;
  EXPECT_EQ(proj.Setup(2, 2, o, &why), Status::kInvalidInput);
  EXPECT_NE(why.find("PairwiseProjectionOptions.margin"), std::string::npos) << why;
  const std::vector<Eigen::Vector2d> nominal(1, Eigen::Vector2d::Zero());
  std::vector<Eigen::Vector2d> u(1);
  EXPECT_EQ(proj.Solve(nominal, {}, u).status, Status::kInvalidInput);  // not set up
}

TEST(OptionsValidate, IsmcEventTriggerOptions) {
  IsmcEventTriggerOptions o;
  EXPECT_TRUE(RejectsNaming(o, "IsmcEventTriggerOptions", "Psi"));  // empty
  o.Psi = Eigen::Matrix2d::Identity();
  EXPECT_TRUE(Accepts(o));
  o.epsilon = 1.0;
  EXPECT_TRUE(RejectsNaming(o, "IsmcEventTriggerOptions", "epsilon"));
  o.epsilon = 0.0;
  o.Psi(0, 0) = -1.0;
  EXPECT_TRUE(RejectsNaming(o, "IsmcEventTriggerOptions", "Psi"));  // not positive definite
  IsmcEventTrigger trigger;
  EXPECT_EQ(trigger.Setup(o), Status::kInvalidInput);
  EXPECT_NE(trigger.message().find("IsmcEventTriggerOptions.Psi"), std::string::npos) << trigger.message();
}

IntegralSlidingSurfaceOptions Surface() {
  IntegralSlidingSurfaceOptions o;
  o.A = Eigen::Matrix2d::Identity();
  o.A_d = Eigen::Matrix2d::Zero();
  o.B = Eigen::Vector2d(0.0, 1.0);
  o.M = Eigen::RowVector2d(0.0, 1.0);
  o.K = Eigen::RowVector2d(1.0, 1.0);
  return o;
}

TEST(OptionsValidate, IntegralSlidingSurfaceOptions) {
  EXPECT_TRUE(Accepts(Surface()));
  IntegralSlidingSurfaceOptions o = Surface();
  o.mb_identity_tolerance = -1.0;
  EXPECT_TRUE(RejectsNaming(o, "IntegralSlidingSurfaceOptions", "mb_identity_tolerance"));
  o = Surface();
  o.M = Eigen::RowVector2d(0.0, 2.0);  // M B = 2
  EXPECT_TRUE(RejectsNaming(o, "IntegralSlidingSurfaceOptions", "M"));
  o = Surface();
  o.K = Eigen::Matrix2d::Identity();
  EXPECT_TRUE(RejectsNaming(o, "IntegralSlidingSurfaceOptions", "K"));
}

TEST(OptionsValidate, IsmcScaledConsensusOptions) {
  IsmcScaledConsensusOptions o;
  EXPECT_TRUE(RejectsNaming(o, "IsmcScaledConsensusOptions", "model.A"));  // empty
  o.model.A = Eigen::Matrix2d::Identity();
  o.model.A_d = Eigen::Matrix2d::Zero();
  o.model.B = Eigen::Vector2d(0.0, 1.0);
  o.model.D = Eigen::Vector2d(0.0, 1.0);
  o.M = Eigen::RowVector2d(0.0, 1.0);
  o.K = Eigen::RowVector2d(1.0, 1.0);
  o.Omega = Eigen::MatrixXd::Identity(1, 1);
  o.Psi = Eigen::Matrix2d::Identity();
  o.scales = Eigen::Vector2d(1.0, 2.0);
  EXPECT_TRUE(Accepts(o));
  o.boundary_layer = 0.0;
  EXPECT_TRUE(RejectsNaming(o, "IsmcScaledConsensusOptions", "boundary_layer"));
  o.boundary_layer = 1.0;
  o.epsilon = 2.0;  // checked through the trigger's options
  EXPECT_TRUE(RejectsNaming(o, "IsmcScaledConsensusOptions", "Psi/epsilon: IsmcEventTriggerOptions.epsilon"));
}

TEST(OptionsValidate, AdaptiveBacksteppingOptions) {
  EXPECT_TRUE(Accepts(AdaptiveBacksteppingOptions{}));
  AdaptiveBacksteppingOptions o;
  o.k[1] = -0.5;
  EXPECT_TRUE(RejectsNaming(o, "AdaptiveBacksteppingOptions", "k[1]"));
  o = {};
  o.trigger.absolute_threshold = 0.0;
  EXPECT_TRUE(RejectsNaming(o, "AdaptiveBacksteppingOptions", "trigger: EventTriggerOptions.absolute_threshold"));
}

// One broken field per struct whose defaults are valid.
TEST(OptionsValidate, OneBrokenFieldIsNamed) {
  using concord::testing::DefaultsPassAndBreaking;
  EXPECT_TRUE(DefaultsPassAndBreaking<AdaptiveBacksteppingNetworkOptions>(
      [](auto& o) { o.max_step_s = 0.0; }, "AdaptiveBacksteppingNetworkOptions", "max_step_s"));
  EXPECT_TRUE(DefaultsPassAndBreaking<NussbaumGainOptions>([](auto& o) { o.max_initial_envelope = -1.0; },
                                                           "NussbaumGainOptions", "max_initial_envelope"));
  // ka² = 1 must exceed ka_bar, (4.5).
  EXPECT_TRUE(DefaultsPassAndBreaking<OutputConstraintTransformOptions>([](auto& o) { o.ka_bar = 2.0; },
                                                                        "OutputConstraintTransformOptions", "ka_bar"));
  EXPECT_TRUE(DefaultsPassAndBreaking<TimeVaryingConstraintTransformOptions>(
      [](auto& o) { o.min_gap = 0.0; }, "TimeVaryingConstraintTransformOptions", "min_gap"));
  EXPECT_TRUE(
      DefaultsPassAndBreaking<RbfNetworkOptions>([](auto& o) { o.input_size = 0; }, "RbfNetworkOptions", "input_size"));
  EXPECT_TRUE(DefaultsPassAndBreaking<RbfnnFaultTolerantControllerOptions>(
      [](auto& o) { o.tau = 0.0; }, "RbfnnFaultTolerantControllerOptions", "tau"));
  EXPECT_TRUE(DefaultsPassAndBreaking<SlidingModeFilterOptions>([](auto& o) { o.stage2.k = -1.0; },
                                                                "SlidingModeFilterOptions", "stage2.k"));
  EXPECT_TRUE(DefaultsPassAndBreaking<EventTriggerOptions>([](auto& o) { o.decay_rate_per_s = -1.0; },
                                                           "EventTriggerOptions", "decay_rate_per_s"));
  EXPECT_TRUE(DefaultsPassAndBreaking<DenseQp2dOptions>([](auto& o) { o.parallel_tolerance = std::nan(""); },
                                                        "DenseQp2dOptions", "parallel_tolerance"));
  EXPECT_TRUE(DefaultsPassAndBreaking<DenseQp2dOptions>([](auto& o) { o.fallback_max_bisections = -1; },
                                                        "DenseQp2dOptions", "fallback_max_bisections"));
  // The defaults of NussbaumMimoControllerOptions are incomplete (no bound functions): order is checked first.
  NussbaumMimoControllerOptions mimo;
  mimo.order = 1;
  EXPECT_TRUE(RejectsNaming(mimo, "NussbaumMimoControllerOptions", "order"));
}

}  // namespace
}  // namespace concord::online
