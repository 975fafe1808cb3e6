#include "concord/models/time_function.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace concord::models {

double TimeFunction::operator()(double t) const {
  switch (kind) {
    case Kind::kConstant:
      return c;
    case Kind::kLinear:
      return a * t + c;
    case Kind::kSine:
      return a * std::sin(b * t + phase) + c;
    case Kind::kExponential:
      return a * std::exp(b * t) + c;
  }
  return c;
}

double TimeFunction::Derivative(double t) const {
  switch (kind) {
    case Kind::kConstant:
      return 0.0;
    case Kind::kLinear:
      return a;
    case Kind::kSine:
      return a * b * std::cos(b * t + phase);
    case Kind::kExponential:
      return a * b * std::exp(b * t);
  }
  return 0.0;
}

bool TimeFunction::IsConstant(double* value) const {
  bool constant = false;
  double v = c;
  switch (kind) {
    case Kind::kConstant:
      constant = true;
      break;
    case Kind::kLinear:
      constant = (a == 0.0);
      break;
    case Kind::kSine:
      constant = (a == 0.0 || b == 0.0);
      if (constant) v = a * std::sin(phase) + c;
      break;
    case Kind::kExponential:
      constant = (a == 0.0 || b == 0.0);
      if (constant) v = a + c;
      break;
  }
  if (constant && value != nullptr) *value = v;
  return constant;
}

std::pair<double, double> TimeFunction::Range(double t0, double t1) const {
  if (!std::isfinite(t0) || !std::isfinite(t1) || t0 > t1) {
    std::ostringstream msg;
    msg << "TimeFunction::Range expects finite t0 ≤ t1, got [" << t0 << ", " << t1 << "]";
    throw std::invalid_argument(msg.str());
  }
  double lo = std::min((*this)(t0), (*this)(t1));
  double hi = std::max((*this)(t0), (*this)(t1));
  if (kind == Kind::kSine && a != 0.0 && b != 0.0) {
    // Extrema where b t + φ = π/2 + kπ, i.e. t_k = (π/2 + kπ − φ)/b.
    const double pi = std::numbers::pi;
    const double s0 = b * t0 + phase, s1 = b * t1 + phase;
    const double smin = std::min(s0, s1), smax = std::max(s0, s1);
    const double k_first = std::ceil((smin - pi / 2.0) / pi);
    const double k_last = std::floor((smax - pi / 2.0) / pi);
    if (k_last >= k_first) {
      if (k_last > k_first) {  // both a maximum and a minimum of sin inside
        lo = std::min(lo, c - std::abs(a));
        hi = std::max(hi, c + std::abs(a));
      } else {
        const double value = a * std::sin(pi / 2.0 + k_first * pi) + c;  // ±a + c
        lo = std::min(lo, value);
        hi = std::max(hi, value);
      }
    }
  }
  return {lo, hi};
}

Status TimeFunction::Validate() const {
  for (double v : {a, b, c, phase}) {
    if (!std::isfinite(v)) return Status::kInvalidInput;
  }
  return Status::kSolved;
}

std::string TimeFunction::ToString() const {
  std::ostringstream out;
  switch (kind) {
    case Kind::kConstant:
      out << c;
      break;
    case Kind::kLinear:
      out << a << " t + " << c;
      break;
    case Kind::kSine:
      out << a << " sin(" << b << " t + " << phase << ") + " << c;
      break;
    case Kind::kExponential:
      out << a << " exp(" << b << " t) + " << c;
      break;
  }
  return out.str();
}

}  // namespace concord::models
