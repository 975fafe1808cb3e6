// The event-trigger rule (3.29) on scripted candidate signals: events come
// exactly at the samples where f = |v − w| − δ|w| − μ e^{−αt} first reaches 0.

#include "concord/online/event_trigger.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace concord::online {
namespace {

TEST(EventTrigger, RampFiresOnTheRecursionOfTheThreshold) {
  // v(t) = t, δ = 0.5, μ = 1, α = 0: after an event at w the next comes when
  // t − w ≥ 0.5 w + 1, i.e. w_{k+1} = 1.5 w_k + 1: 0, 1, 2.5, 4.75, 8.125, then
  // 13.1875, which the grid of 1/8 s (exact in binary) first reaches at 13.25.
  EventTriggerOptions o;
  o.relative_threshold = 0.5;
  o.absolute_threshold = 1.0;
  o.decay_rate_per_s = 0.0;
  EventTrigger trig(o);
  std::vector<double> events;
  for (int k = 0; k <= 120; ++k) {
    const double t = 0.125 * k;
    if (trig.Update(t, t)) events.push_back(t);
  }
  const std::vector<double> expected = {0.0, 1.0, 2.5, 4.75, 8.125, 13.25};
  EXPECT_EQ(events, expected);
  EXPECT_EQ(trig.events(), 6);
  EXPECT_EQ(trig.min_inter_event_s(), 1.0);
  EXPECT_EQ(trig.held(), 13.25);
}

TEST(EventTrigger, DecayingAbsoluteThresholdFiresAtItsCrossing) {
  // w = 0 held from t = 0, v = 0.3 afterwards, μ = 1, α = 1: f ≥ 0 ⇔
  // 0.3 ≥ e^{−t} ⇔ t ≥ ln(1/0.3) = 1.20397…; on a 1 ms grid: t = 1.204.
  EventTriggerOptions o;
  o.relative_threshold = 0.5;
  o.absolute_threshold = 1.0;
  o.decay_rate_per_s = 1.0;
  EventTrigger trig(o);
  ASSERT_TRUE(trig.Update(0.0, 0.0));
  double fired_at = -1;
  for (int k = 1; k <= 3000 && fired_at < 0; ++k) {
    const double t = 1e-3 * k;
    const double f_before = trig.Function(t, 0.3);
    if (trig.Update(t, 0.3)) {
      fired_at = t;
      EXPECT_GE(f_before, 0.0);
      EXPECT_LT(EventTriggerFunction(o, t - 1e-3, 0.3, 0.0), 0.0);  // not one sample earlier
    }
  }
  EXPECT_NEAR(fired_at, 1.204, 1e-12);
  EXPECT_NEAR(std::log(1.0 / 0.3), 1.2039728, 1e-7);
  EXPECT_EQ(trig.held(), 0.3);
}

TEST(EventTrigger, DwellTimeSuppressesEarlyEvents) {
  EventTriggerOptions o;
  o.relative_threshold = 0.0;
  o.absolute_threshold = 0.1;
  o.decay_rate_per_s = 0.0;
  o.min_dwell_s = 0.5;
  EventTrigger trig(o);
  ASSERT_TRUE(trig.Update(0.0, 0.0));
  EXPECT_FALSE(trig.Update(0.2, 5.0));  // f ≥ 0 but within the dwell time
  EXPECT_TRUE(trig.Update(0.5, 5.0));
  EXPECT_DOUBLE_EQ(trig.min_inter_event_s(), 0.5);
}

TEST(EventTrigger, ValidateNamesTheField) {
  EventTriggerOptions o;
  std::string why;
  EXPECT_EQ(o.Validate(&why), Status::kSolved);
  o.absolute_threshold = 0.0;
  EXPECT_EQ(o.Validate(&why), Status::kInvalidInput);
  EXPECT_NE(std::string(why).find("absolute_threshold"), std::string::npos);
  o.absolute_threshold = 1.0;
  o.relative_threshold = -0.1;
  EXPECT_EQ(o.Validate(&why), Status::kInvalidInput);
  EXPECT_NE(std::string(why).find("relative_threshold"), std::string::npos);
}

TEST(EventTrigger, FirstUpdateAlwaysFiresAndResetForgets) {
  EventTrigger trig;
  EXPECT_FALSE(trig.has_fired());
  EXPECT_TRUE(trig.Due(3.0, 0.0));
  trig.Fire(3.0, 2.0);
  EXPECT_FALSE(trig.Due(3.1, 2.0));  // f = −δ·2 − μ e^{−3.1} < 0
  trig.Reset();
  EXPECT_EQ(trig.events(), 0);
  EXPECT_TRUE(std::isinf(trig.min_inter_event_s()));
}

}  // namespace
}  // namespace concord::online
