#pragma once
// Scalar functions of time from a small closed set, enough for the thesis'
// fault severities and gains (ρ_i(t), h_i(t) of Section 4.4, η_i(t) of
// Section 3.5). A plain value type: evaluation allocates nothing.
//
//   kConstant:     f(t) = c
//   kLinear:       f(t) = a t + c
//   kSine:         f(t) = a sin(b t + φ) + c
//   kExponential:  f(t) = a e^{b t} + c

#include <string>
#include <utility>

#include "concord/models/status.h"

namespace concord::models {

struct TimeFunction {
  enum class Kind { kConstant, kLinear, kSine, kExponential };

  Kind kind = Kind::kConstant;
  double a = 0.0;
  double b = 0.0;
  double c = 0.0;
  double phase = 0.0;  // φ, rad (kSine only)

  static TimeFunction Constant(double c) { return {Kind::kConstant, 0.0, 0.0, c, 0.0}; }
  static TimeFunction Linear(double a, double c) { return {Kind::kLinear, a, 0.0, c, 0.0}; }
  static TimeFunction Sine(double a, double b, double c, double phase = 0.0) { return {Kind::kSine, a, b, c, phase}; }
  static TimeFunction Exponential(double a, double b, double c) { return {Kind::kExponential, a, b, c, 0.0}; }

  double operator()(double t) const;
  double Derivative(double t) const;  // df/dt

  // True when f does not depend on t (then *value, when given, gets it).
  bool IsConstant(double* value = nullptr) const;

  // {min f, max f} over [t0, t1] (t0 ≤ t1), exact: end points plus the
  // extrema of the sine inside the interval. Throws std::invalid_argument
  // for t0 > t1 or non-finite times.
  std::pair<double, double> Range(double t0, double t1) const;

  // kInvalidInput when a coefficient is not finite.
  [[nodiscard]] Status Validate() const;
  // E.g. "0.4 sin(1 t + 0) + 0.3".
  std::string ToString() const;
};

}  // namespace concord::models
