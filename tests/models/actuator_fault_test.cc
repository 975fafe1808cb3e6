#include "concord/models/actuator_fault.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <stdexcept>

#include "support/allocation_counter.h"

namespace concord::models {
namespace {

TEST(ActuatorFault, AppliesEquation43AfterOnset) {
  ActuatorFault f;
  f.onset_s = 5.0;
  f.rho = TimeFunction::Sine(0.4, 1.0, 0.3);
  f.bias = TimeFunction::Linear(0.5, 0.0);
  EXPECT_DOUBLE_EQ(f.Apply(4.999, 2.0), 2.0);  // healthy before the onset
  EXPECT_DOUBLE_EQ(f.Apply(6.0, 2.0), (0.4 * std::sin(6.0) + 0.3) * 2.0 + 3.0);
  f.relative_to_onset = true;  // ρ(t − 5), h(t − 5)
  EXPECT_DOUBLE_EQ(f.Apply(6.0, 2.0), (0.4 * std::sin(1.0) + 0.3) * 2.0 + 0.5);
  EXPECT_DOUBLE_EQ(f.Apply(5.0, 2.0), 0.3 * 2.0);
}

TEST(ActuatorFault, KindsOfTable41) {
  ActuatorFault healthy;
  EXPECT_EQ(healthy.Kind(), ActuatorFaultKind::kHealthy);
  ActuatorFault loss;
  loss.rho = TimeFunction::Constant(0.6);
  EXPECT_EQ(loss.Kind(), ActuatorFaultKind::kLossOfEffectiveness);
  ActuatorFault bias;
  bias.bias = TimeFunction::Sine(0.2, 3.0, 0.0);
  EXPECT_EQ(bias.Kind(), ActuatorFaultKind::kBias);
  ActuatorFault both = loss;
  both.bias = TimeFunction::Constant(-0.1);
  EXPECT_EQ(both.Kind(), ActuatorFaultKind::kLossOfEffectivenessWithBias);
  EXPECT_EQ(ActuatorFaultKindName(both.Kind()), "loss_of_effectiveness_with_bias");
}

TEST(ActuatorFault, Section44FaultsBreakTable41AsNotesSay) {
  const ActuatorFaultSchedule schedule = ActuatorFaultSchedule::ThesisSection44();
  ASSERT_EQ(schedule.num_agents(), 4);
  EXPECT_EQ(schedule.Active(1, 10.0), nullptr);
  EXPECT_EQ(schedule.Active(3, 10.0), nullptr);
  ASSERT_NE(schedule.Active(0, 10.0), nullptr);
  ASSERT_NE(schedule.Active(2, 10.0), nullptr);
  EXPECT_EQ(schedule.Active(0, 4.0), nullptr);
  EXPECT_EQ(schedule.Active(0, 10.0)->Kind(), ActuatorFaultKind::kLossOfEffectivenessWithBias);
  EXPECT_EQ(schedule.Active(2, 10.0)->Kind(), ActuatorFaultKind::kLossOfEffectiveness);

  // ρ₁ = 0.4 sin t + 0.3 reaches −0.1 (< 0) within one period after 5 s.
  const Table41Check c1 = schedule.faults(0)[0].CheckTable41(0.0, 30.0);
  EXPECT_FALSE(c1.satisfied);
  EXPECT_NEAR(c1.rho_min, -0.1, 1e-15);
  EXPECT_NEAR(c1.rho_max, 0.7, 1e-15);
  EXPECT_NEAR(c1.bias_min, 2.5, 1e-15);  // h = 0.5 t on [5, 30]
  EXPECT_NEAR(c1.bias_max, 15.0, 1e-15);
  EXPECT_FALSE(c1.message.empty());
  // ρ₃ = 0.3 sin t + 0.3 touches 0 (total loss) at t = 3π/2 + 2kπ: also outside 0 < ρ.
  const Table41Check c3 = schedule.faults(2)[0].CheckTable41(0.0, 30.0);
  EXPECT_FALSE(c3.satisfied);
  EXPECT_NEAR(c3.rho_min, 0.0, 1e-15);
  // A fault inside the table's ranges passes.
  ActuatorFault ok;
  ok.rho = TimeFunction::Sine(0.2, 1.0, 0.5);
  EXPECT_TRUE(ok.CheckTable41(0.0, 30.0).satisfied);
  // Before its onset a fault is not checked.
  EXPECT_TRUE(schedule.faults(0)[0].CheckTable41(0.0, 4.0).satisfied);

  // Apply: agent 0 at t = 6, ω = 1.
  EXPECT_DOUBLE_EQ(schedule.Apply(0, 6.0, 1.0), 0.4 * std::sin(6.0) + 0.3 + 3.0);
  EXPECT_DOUBLE_EQ(schedule.Apply(1, 6.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(schedule.Apply(7, 6.0, 1.0), 1.0);
}

TEST(ActuatorFaultSchedule, ApplyAllocatesNothing) {
  const ActuatorFaultSchedule schedule = ActuatorFaultSchedule::ThesisSection44();
  const long before = concord::testing::AllocationCount();
  double sum = 0.0;
  for (int k = 0; k < 10000; ++k) sum += schedule.Apply(k % 4, 0.001 * k, 1.0);
  EXPECT_EQ(concord::testing::AllocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(ActuatorFaultSchedule, LatestOnsetWinsAndValidation) {
  ActuatorFaultSchedule schedule(1);
  ActuatorFault early, late;
  early.onset_s = 1.0;
  early.rho = TimeFunction::Constant(0.5);
  late.onset_s = 3.0;
  late.bias = TimeFunction::Constant(2.0);
  schedule.Add(0, late);
  schedule.Add(0, early);
  EXPECT_DOUBLE_EQ(schedule.Apply(0, 0.5, 4.0), 4.0);
  EXPECT_DOUBLE_EQ(schedule.Apply(0, 2.0, 4.0), 2.0);
  EXPECT_DOUBLE_EQ(schedule.Apply(0, 3.5, 4.0), 6.0);
  EXPECT_THROW(schedule.Add(1, early), std::invalid_argument);
  ActuatorFault bad;
  bad.onset_s = std::nan("");
  EXPECT_THROW(schedule.Add(0, bad), std::invalid_argument);
  EXPECT_THROW(ActuatorFaultSchedule(-1), std::invalid_argument);
}

}  // namespace
}  // namespace concord::models
