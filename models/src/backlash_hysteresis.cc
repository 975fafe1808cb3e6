#include "concord/models/backlash_hysteresis.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace concord::models {

Status BacklashHysteresisParameters::Validate() const {
  if (!std::isfinite(a) || !std::isfinite(c) || !std::isfinite(H)) return Status::kInvalidInput;
  if (a < 0.0 || c <= 0.0) return Status::kInvalidInput;
  return Status::kSolved;
}

BacklashHysteresisParameters ThesisFigure31Parameters(int curve) {
  if (curve == 0) return {1.0, 3.2, 0.35};
  if (curve == 1) return {1.0, 4.5, 0.6};
  throw std::out_of_range("ThesisFigure31Parameters expects curve 0 or 1, got " + std::to_string(curve));
}

BacklashHysteresisParameters ThesisChapter3HysteresisParameters(int agent) {
  static constexpr double ka[] = {2.0, 2.2, 2.4, 2.5};
  static constexpr double kc[] = {0.5, 0.6, 0.4, 0.7};
  static constexpr double kH[] = {1.0, 1.0, 0.9, 0.8};
  if (agent < 0 || agent > 3) {
    throw std::out_of_range("ThesisChapter3HysteresisParameters expects agent 0…3, got " + std::to_string(agent));
  }
  return {ka[agent], kc[agent], kH[agent]};
}

BacklashHysteresis::BacklashHysteresis(const BacklashHysteresisParameters& parameters) : p_(parameters) {
  if (p_.Validate() != Status::kSolved) {
    std::ostringstream msg;
    msg << "BacklashHysteresisParameters: expects finite a ≥ 0, c > 0, H; got a = " << p_.a << ", c = " << p_.c
        << ", H = " << p_.H;
    throw std::invalid_argument(msg.str());
  }
}

double BacklashHysteresis::Derivative(double omega, double omega_dot, double u) const {
  return p_.a * std::abs(omega_dot) * (p_.c * omega - u) + p_.H * omega_dot;  // (3.2)
}

double BacklashHysteresis::ClosedForm(double omega0, double u0, double omega) const {
  // (3.3) with its integral in closed form (see the header).
  const double delta = omega - omega0;
  const double g0 = u0 - p_.c * omega0;
  double g = 0.0;
  if (p_.a == 0.0) {
    g = g0 + (p_.H - p_.c) * delta;
  } else {
    const double s = delta >= 0.0 ? 1.0 : -1.0;
    const double decay = std::exp(-p_.a * std::abs(delta));
    const double one_minus = -std::expm1(-p_.a * std::abs(delta));  // 1 − e^{−a|Δ|}, accurate for small |Δ|
    g = g0 * decay + (p_.H - p_.c) * s * one_minus / p_.a;
  }
  return p_.c * omega + g;
}

void BacklashHysteresis::Reset(double omega, double u) {
  omega_ = omega;
  u_ = u;
}

double BacklashHysteresis::Advance(double omega_new) {
  u_ = ClosedForm(omega_, u_, omega_new);
  omega_ = omega_new;
  return u_;
}

}  // namespace concord::models
