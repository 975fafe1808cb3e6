#pragma once
// Backlash-like hysteresis of an actuator (Su et al. 2000), thesis (3.2):
//
//   du/dt = a |dω/dt| (c ω − u) + H dω/dt,
//
// input ω (the commanded signal), output u (what the actuator delivers).
// While s = sgn(ω̇) is constant the solution is (3.3):
//
//   u = c ω + g(ω),
//   g(ω) = [u(ω₀) − c ω₀] e^{−a s (ω − ω₀)} + e^{−a s ω} ∫_{ω₀}^{ω} (H − c) e^{a s ξ} dξ,
//
// and the integral has the closed form (H − c)(e^{a s ω} − e^{a s ω₀})/(a s),
// so with Δ = ω − ω₀ (s Δ = |Δ|):
//
//   g(ω) = g₀ e^{−a|Δ|} + (H − c) s (1 − e^{−a|Δ|}) / a      (a > 0)
//   g(ω) = g₀ + (H − c) Δ                                     (a = 0).
//
// The closed form must be restarted from the current (ω, u) at every
// reversal of ω, where sgn(ω̇) changes (docs/thesis_notes.md). (3.2) is rate-
// independent: u depends on the path of ω, not on its speed, so a monotone
// step ω_old → ω_new (an input held piecewise constant between events,
// Chapter 3) makes u jump by exactly the closed form along that step.

#include "concord/models/status.h"

namespace concord::models {

struct BacklashHysteresisParameters {
  double a = 1.0;   // rate of approach to the asymptotes, ≥ 0
  double c = 3.2;   // slope of the asymptotes u = c ω + (H − c)s/a, > 0
  double H = 0.35;  // initial slope after a reversal (du/dω = H − a·s·g at the turn)

  // kInvalidInput when a value is not finite, a < 0 or c ≤ 0. The thesis'
  // assumption c > H is not required (the Chapter 3 example breaks it,
  // docs/thesis_notes.md); see SatisfiesThesisAssumption().
  [[nodiscard]] Status Validate() const;
  // c > H, assumed after (3.2).
  bool SatisfiesThesisAssumption() const { return c > H; }
};

// Fig. 3.1: curve 0 is (a, c, H) = (1, 3.2, 0.35) with ω = 6.4 sin 2.4t,
// curve 1 is (1, 4.5, 0.6) with ω = 3.5 sin 1.5t; u(0) = 0. Throws
// std::out_of_range for another index.
BacklashHysteresisParameters ThesisFigure31Parameters(int curve);
// Section 3.5, (3.50): agent i ∈ {0, 1, 2, 3} has a = [2, 2.2, 2.4, 2.5],
// c = [0.5, 0.6, 0.4, 0.7], H = [1, 1, 0.9, 0.8] (c < H for every agent:
// the assumption is violated, as the thesis gives it). Throws std::out_of_range.
BacklashHysteresisParameters ThesisChapter3HysteresisParameters(int agent);

class BacklashHysteresis {
 public:
  // Throws std::invalid_argument when the parameters fail Validate(). The
  // block starts at (ω, u) = (0, 0).
  explicit BacklashHysteresis(const BacklashHysteresisParameters& parameters = {});

  const BacklashHysteresisParameters& parameters() const { return p_; }

  // (3.2): du/dt for input ω, its rate ω̇ and the output u — the right-hand
  // side to integrate u together with a plant when ω(t) is smooth.
  double Derivative(double omega, double omega_dot, double u) const;

  // (3.3): u at ω reached monotonically from (ω₀, u₀), i.e. with
  // s = sgn(ω − ω₀) throughout. Exact; no integration.
  double ClosedForm(double omega0, double u0, double omega) const;

  // The block's state (ω, u), for inputs given as samples or held
  // piecewise constant: Reset() sets it; Advance(ω_new) moves the input
  // monotonically from the current ω to ω_new and returns the new u (the
  // exact jump). Feeding the samples of a smooth ω(t) through Advance() is
  // exact as long as every reversal of ω is among the samples.
  void Reset(double omega, double u);
  double Advance(double omega_new);
  double input() const { return omega_; }
  double output() const { return u_; }

 private:
  BacklashHysteresisParameters p_;
  double omega_ = 0.0;
  double u_ = 0.0;
};

}  // namespace concord::models
