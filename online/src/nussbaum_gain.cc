#include "concord/online/nussbaum_gain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace concord::online {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;

// 8-point Gauss–Legendre nodes and weights on [−1, 1].
constexpr double kGlNodes[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
constexpr double kGlWeights[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

}  // namespace

std::string_view NussbaumTypeName(NussbaumType type) {
  switch (type) {
    case NussbaumType::kZeta2Sin:
      return "zeta2_sin";
    case NussbaumType::kZeta2Cos:
      return "zeta2_cos";
    case NussbaumType::kExpZeta2Cos:
      return "exp_zeta2_cos";
  }
  return "unknown";
}

bool ParseNussbaumType(std::string_view name, NussbaumType* type) {
  for (NussbaumType t : {NussbaumType::kZeta2Sin, NussbaumType::kZeta2Cos, NussbaumType::kExpZeta2Cos}) {
    if (name == NussbaumTypeName(t)) {
      *type = t;
      return true;
    }
  }
  return false;
}

Status NussbaumGainOptions::Validate(std::string* message) const {
  std::ostringstream why;
  if (!std::isfinite(zeta0)) {
    why << "NussbaumGainOptions.zeta0 = " << zeta0 << " must be finite";
  } else if (!(std::isfinite(max_initial_envelope) && max_initial_envelope > 0.0)) {
    why << "NussbaumGainOptions.max_initial_envelope = " << max_initial_envelope << " must be finite and > 0";
  } else {
    const double envelope =
        type == NussbaumType::kExpZeta2Cos ? std::exp(zeta0 * zeta0) : zeta0 * zeta0;  // may be +Inf
    if (!(envelope <= max_initial_envelope)) {
      why << "NussbaumGainOptions: N(ζ) = " << NussbaumTypeName(type) << " with zeta0 = " << zeta0 << " has envelope "
          << envelope << " > max_initial_envelope = " << max_initial_envelope
          << (type == NussbaumType::kExpZeta2Cos ? " (e^{ζ²} overflows the closed loop; use zeta2_sin or |zeta0| ≤ " +
                                                       std::to_string(std::sqrt(std::log(max_initial_envelope))) + ")"
                                                 : std::string());
    }
  }
  if (why.tellp() == 0) return Status::kSolved;
  if (message != nullptr) *message = why.str();
  return Status::kInvalidInput;
}

Status NussbaumGain::Setup(const NussbaumGainOptions& options, std::string* message) {
  set_up_ = false;
  const Status s = options.Validate(message);
  if (s != Status::kSolved) return s;
  options_ = options;
  set_up_ = true;
  return Status::kSolved;
}

double NussbaumGain::Value(double zeta) const {
  switch (options_.type) {
    case NussbaumType::kZeta2Sin:
      return zeta * zeta * std::sin(zeta);
    case NussbaumType::kZeta2Cos:
      return zeta * zeta * std::cos(zeta);
    case NussbaumType::kExpZeta2Cos:
      return std::exp(zeta * zeta) * std::cos(kHalfPi * zeta);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double NussbaumGain::Derivative(double zeta) const {
  switch (options_.type) {
    case NussbaumType::kZeta2Sin:
      return 2.0 * zeta * std::sin(zeta) + zeta * zeta * std::cos(zeta);
    case NussbaumType::kZeta2Cos:
      return 2.0 * zeta * std::cos(zeta) - zeta * zeta * std::sin(zeta);
    case NussbaumType::kExpZeta2Cos:
      return std::exp(zeta * zeta) * (2.0 * zeta * std::cos(kHalfPi * zeta) - kHalfPi * std::sin(kHalfPi * zeta));
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double NussbaumGain::Envelope(double zeta) const {
  return options_.type == NussbaumType::kExpZeta2Cos ? std::exp(zeta * zeta) : zeta * zeta;
}

double NussbaumGain::Integral(double s) const {
  switch (options_.type) {
    case NussbaumType::kZeta2Sin:
      return -s * s * std::cos(s) + 2.0 * s * std::sin(s) + 2.0 * std::cos(s) - 2.0;
    case NussbaumType::kZeta2Cos:
      return s * s * std::sin(s) + 2.0 * s * std::cos(s) - 2.0 * std::sin(s);
    case NussbaumType::kExpZeta2Cos:
      break;
  }
  if (!std::isfinite(s)) return std::numeric_limits<double>::quiet_NaN();
  const long panels = std::max(1L, static_cast<long>(std::ceil(std::fabs(s) / 0.05)));
  const double h = s / static_cast<double>(panels);
  double sum = 0.0;
  for (long p = 0; p < panels; ++p) {
    const double mid = (static_cast<double>(p) + 0.5) * h;
    double panel = 0.0;
    for (int k = 0; k < 4; ++k) {
      const double d = 0.5 * h * kGlNodes[k];
      panel += kGlWeights[k] * (Value(mid - d) + Value(mid + d));
    }
    sum += 0.5 * h * panel;
  }
  return sum;
}

}  // namespace concord::online
