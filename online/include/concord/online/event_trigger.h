#pragma once
// A per-agent event-trigger rule with a relative and a decaying absolute
// threshold (Chapter 3, (3.29)): the input transmitted to the actuator is held,
//
//   w_i(t) = v_i(t_k)            for t ∈ [t_k, t_{k+1}),
//   t_{k+1} = inf { t > t_k : f_i(ε_i(t), w_i(t), t) ≥ 0 },
//   f_i = |ε_i(t)| − δ_i |w_i(t)| − μ_i e^{−α t},   ε_i(t) = v_i(t) − w_i(t),
//
// with 0 ≤ δ_i < 1, μ_i > 0, α ≥ 0. The thesis names δ_i three ways: δ_i in
// (3.29), σ_i in (3.38) and ε_i = 0.5 in Section 3.5 (docs/thesis_notes.md); here it is
// `relative_threshold`. The rule is scalar and general: any controller whose
// held input is compared with its continuously computed candidate can use it.
//
// An optional dwell time (`min_dwell_s`, default 0 = off, as in the thesis)
// suppresses events closer than that to the previous one; it is never on
// silently (the Zeno discussion of Section 3.4, docs/thesis_notes.md).
//
// Allocation-free and non-throwing after construction.

#include <limits>

#include "concord/models/status.h"

namespace concord::online {

struct EventTriggerOptions {
  // δ_i (= σ_i = ε_i of the thesis), dimensionless, 0 ≤ δ < 1.
  double relative_threshold = 0.5;
  // μ_i, units of the input, > 0 (keeps inter-event times positive, Section 3.4).
  double absolute_threshold = 1.0;
  // α of μ_i e^{−α t}, 1/s, ≥ 0.
  double decay_rate_per_s = 1.0;
  // An event is suppressed while t − t_k < min_dwell_s (s, ≥ 0; 0 = no dwell).
  double min_dwell_s = 0.0;

  // kInvalidInput when a field breaks its rule, with *why (when given)
  // naming the field, its value and the rule.
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

// f_i(ε, w, t) = |v − w| − δ|w| − μ e^{−α t}  (3.29); an event is due when ≥ 0.
double EventTriggerFunction(const EventTriggerOptions& options, double t, double v, double w);

class EventTrigger {
 public:
  EventTrigger() = default;
  explicit EventTrigger(const EventTriggerOptions& options) : options_(options) {}

  const EventTriggerOptions& options() const { return options_; }
  void set_options(const EventTriggerOptions& options) { options_ = options; }

  // Forget all events; the next Update() fires unconditionally (t_0).
  void Reset();

  // f at (t, v) against the held input (−∞ before the first event).
  double Function(double t, double v) const;

  // True when an event is due at time t for candidate input v: no event yet,
  // or f(t) ≥ 0 and the dwell time has passed.
  bool Due(double t, double v) const;

  // Records an event at t: w ← v. Updates the count and inter-event statistics.
  void Fire(double t, double v);

  // Due() then Fire() when due; returns whether it fired. The held input is
  // held() in either case.
  bool Update(double t, double v);

  double held() const { return held_; }  // w_i
  bool has_fired() const { return events_ > 0; }
  long events() const { return events_; }  // events including the first (t_0)
  double last_event_time_s() const { return last_event_s_; }
  // Smallest t_{k+1} − t_k seen (s); +∞ with fewer than two events.
  double min_inter_event_s() const { return min_inter_event_s_; }

 private:
  EventTriggerOptions options_;
  double held_ = 0.0;
  long events_ = 0;
  double last_event_s_ = std::numeric_limits<double>::quiet_NaN();
  double min_inter_event_s_ = std::numeric_limits<double>::infinity();
};

}  // namespace concord::online
