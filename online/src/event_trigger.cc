#include "concord/online/event_trigger.h"

#include <cmath>

namespace concord::online {

Status EventTriggerOptions::Validate(const char** why) const {
  const char* reason = nullptr;
  if (!(std::isfinite(relative_threshold) && relative_threshold >= 0.0 && relative_threshold < 1.0)) {
    reason = "EventTriggerOptions.relative_threshold must satisfy 0 <= delta < 1";
  } else if (!(std::isfinite(absolute_threshold) && absolute_threshold > 0.0)) {
    reason = "EventTriggerOptions.absolute_threshold must be finite and > 0";
  } else if (!(std::isfinite(decay_rate_per_s) && decay_rate_per_s >= 0.0)) {
    reason = "EventTriggerOptions.decay_rate_per_s must be finite and >= 0";
  } else if (!(std::isfinite(min_dwell_s) && min_dwell_s >= 0.0)) {
    reason = "EventTriggerOptions.min_dwell_s must be finite and >= 0";
  }
  if (why != nullptr) *why = reason;
  return reason == nullptr ? Status::kSolved : Status::kInvalidInput;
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
