#include "concord/online/time_varying_constraint_transform.h"

#include <cmath>
#include <sstream>

namespace concord::online {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// χ (5.3) for x strictly inside; no checks.
double ChiUnchecked(double x, double ka, double kb, double ka_bar, double kb_bar) {
  return (ka * x + ka_bar) / (2.0 * (ka + x)) + (kb * x - kb_bar) / (2.0 * (kb - x));
}

double PsiUnchecked(double x, double ka, double kb, double ka_bar, double kb_bar) {
  const double da = ka + x;
  const double db = kb - x;
  return (ka * ka - ka_bar) / (2.0 * da * da) + (kb * kb - kb_bar) / (2.0 * db * db);
}

}  // namespace

Status TimeVaryingConstraintTransformOptions::Validate(std::string* message) const {
  std::ostringstream why;
  if (!std::isfinite(ka_bar)) {
    why << "TimeVaryingConstraintTransformOptions.ka_bar = " << ka_bar << " must be finite";
  } else if (!std::isfinite(kb_bar)) {
    why << "TimeVaryingConstraintTransformOptions.kb_bar = " << kb_bar << " must be finite";
  } else if (!(std::isfinite(min_gap) && min_gap > 0.0)) {
    why << "TimeVaryingConstraintTransformOptions.min_gap = " << min_gap << " must be finite and > 0";
  }
  if (why.tellp() == 0) return Status::kSolved;
  if (message != nullptr) *message = why.str();
  return Status::kInvalidInput;
}

Status TimeVaryingConstraintTransform::Setup(const TimeVaryingConstraintTransformOptions& options,
                                             std::string* message) {
  set_up_ = false;
  const Status s = options.Validate(message);
  if (s != Status::kSolved) return s;
  options_ = options;
  set_up_ = true;
  return Status::kSolved;
}

bool TimeVaryingConstraintTransform::BoundsAdmissible(const ConstraintBounds& b) const {
  if (!(std::isfinite(b.ka) && std::isfinite(b.kb) && std::isfinite(b.ka_dot) && std::isfinite(b.kb_dot))) {
    return false;
  }
  const double g = options_.min_gap;
  return b.ka + b.kb >= g && b.ka * b.ka - options_.ka_bar >= g && b.kb * b.kb - options_.kb_bar >= g;
}

TransformedOutput TimeVaryingConstraintTransform::Evaluate(double x, const ConstraintBounds& b) const {
  TransformedOutput out;
  out.margin = std::fmin(x + b.ka, b.kb - x);
  if (std::isnan(x)) out.margin = kNaN;
  if (!set_up_ || !std::isfinite(x) || !BoundsAdmissible(b)) return out;
  if (!(x > -b.ka && x < b.kb)) return out;
  const double ka_bar = options_.ka_bar;
  const double kb_bar = options_.kb_bar;
  const double da = b.ka + x;
  const double db = b.kb - x;
  out.chi = ChiUnchecked(x, b.ka, b.kb, ka_bar, kb_bar);
  out.psi = PsiUnchecked(x, b.ka, b.kb, ka_bar, kb_bar);
  out.omega = (x * x - ka_bar) * b.ka_dot / (2.0 * da * da) - (x * x - kb_bar) * b.kb_dot / (2.0 * db * db);
  out.inside = std::isfinite(out.chi) && std::isfinite(out.psi) && std::isfinite(out.omega);
  if (!out.inside) out.chi = out.psi = out.omega = kNaN;
  return out;
}

double TimeVaryingConstraintTransform::Inverse(double chi, const ConstraintBounds& b) const {
  if (!set_up_ || std::isnan(chi) || !BoundsAdmissible(b)) return kNaN;
  const double lo = -b.ka;
  const double hi = b.kb;
  if (chi == std::numeric_limits<double>::infinity()) return hi;
  if (chi == -std::numeric_limits<double>::infinity()) return lo;
  const double ka_bar = options_.ka_bar;
  const double kb_bar = options_.kb_bar;
  const double inside_lo = std::nextafter(lo, hi);
  const double inside_hi = std::nextafter(hi, lo);

  // The quadratic of the header, divided by s = max(1, |χ|) so that nothing
  // overflows for huge |χ|.
  const double s = std::fmax(1.0, std::fabs(chi));
  const double cs = chi / s;
  const double qa = 2.0 * cs + (b.kb - b.ka) / s;
  const double qb = (2.0 * b.ka * b.kb - ka_bar - kb_bar) / s - 2.0 * cs * (b.kb - b.ka);
  const double qc = (ka_bar * b.kb - kb_bar * b.ka) / s - 2.0 * cs * b.ka * b.kb;
  double x = kNaN;
  auto take = [&](double r) {
    if (std::isfinite(r) && r > lo && r < hi && !std::isfinite(x)) x = r;
  };
  const double scale = std::fabs(qb) + std::fabs(qc) + 1e-300;
  if (std::fabs(qa) <= 1e-14 * scale) {
    if (qb != 0.0) take(-qc / qb);
  } else {
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc >= 0.0) {
      const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
      if (q != 0.0) take(qc / q);
      take(q / qa);
    }
  }

  // Safeguarded Newton on f(x) = χ(x) − chi, increasing on (lo, hi), with a
  // bracket that shrinks at every evaluation; bisection when Newton leaves it.
  double a = lo;
  double c = hi;
  if (!std::isfinite(x)) x = 0.5 * (lo + hi);
  auto f = [&](double t) { return ChiUnchecked(t, b.ka, b.kb, ka_bar, kb_bar) - chi; };
  for (int it = 0; it < 200; ++it) {
    x = std::fmin(std::fmax(x, inside_lo), inside_hi);
    const double fx = f(x);
    if (fx == 0.0) return x;
    if (fx < 0.0) {
      a = x;
    } else {
      c = x;
    }
    double next = x - fx / PsiUnchecked(x, b.ka, b.kb, ka_bar, kb_bar);
    if (!(next > a && next < c)) next = 0.5 * (a + c);
    const bool small_step =
        std::fabs(next - x) <= 4.0 * std::numeric_limits<double>::epsilon() * std::fabs(x) || next == x;
    x = next;
    if (small_step || std::nextafter(a, c) >= c) break;
  }
  // Finish at the last bit: walk to the double whose χ brackets chi (f is
  // increasing; a few ulps at most after Newton).
  x = std::fmin(std::fmax(x, inside_lo), inside_hi);
  for (int k = 0; k < 64 && x < inside_hi && f(std::nextafter(x, hi)) <= 0.0; ++k) x = std::nextafter(x, hi);
  for (int k = 0; k < 64 && x > inside_lo && f(x) > 0.0; ++k) x = std::nextafter(x, lo);
  // Of x and its upper neighbour, the one with the smaller residual.
  const double up = std::nextafter(x, hi);
  if (up <= inside_hi && std::fabs(f(up)) < std::fabs(f(x))) x = up;
  return x;
}

}  // namespace concord::online
