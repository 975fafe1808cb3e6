#include "concord/online/event_trigger.h"

#include <cmath>

#include "concord/models/options_check.h"

namespace concord::online {

Status EventTriggerOptions::Validate(std::string* why) const {
  return models::OptionsCheck("EventTriggerOptions", why)
      .InRange("relative_threshold", relative_threshold, 0.0, true, 1.0, false)
      .Positive("absolute_threshold", absolute_threshold)
      .NonNegative("decay_rate_per_s", decay_rate_per_s)
      .NonNegative("min_dwell_s", min_dwell_s)
      .status();
}

double EventTriggerFunction(const EventTriggerOptions& options, double t, double v, double w) {
  return std::abs(v - w) - options.relative_threshold * std::abs(w) -
         options.absolute_threshold * std::exp(-options.decay_rate_per_s * t);  // (3.29)
}

void EventTrigger::Reset() {
  held_ = 0.0;
  events_ = 0;
  last_event_s_ = std::numeric_limits<double>::quiet_NaN();
  min_inter_event_s_ = std::numeric_limits<double>::infinity();
}

double EventTrigger::Function(double t, double v) const {
  if (events_ == 0) return -std::numeric_limits<double>::infinity();
  return EventTriggerFunction(options_, t, v, held_);
}

bool EventTrigger::Due(double t, double v) const {
  if (events_ == 0) return true;
  if (t - last_event_s_ < options_.min_dwell_s) return false;
  return EventTriggerFunction(options_, t, v, held_) >= 0.0;
}

void EventTrigger::Fire(double t, double v) {
  if (events_ > 0) {
    const double gap = t - last_event_s_;
    if (gap < min_inter_event_s_) min_inter_event_s_ = gap;
  }
  held_ = v;
  last_event_s_ = t;
  ++events_;
}

bool EventTrigger::Update(double t, double v) {
  if (!Due(t, v)) return false;
  Fire(t, v);
  return true;
}

}  // namespace concord::online
