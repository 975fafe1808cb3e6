#include "concord/online/zbf.h"

#include <cmath>
#include <limits>

namespace concord::online {

ZbfPair ComputeZbfPair(const Eigen::Vector2d& p_i, const Eigen::Vector2d& v_i, const Eigen::Vector2d& p_j,
                       const Eigen::Vector2d& v_j, double alpha_sum, double distance_offset, double gamma,
                       double min_gap) noexcept {
  ZbfPair r;
  r.dp = p_i - p_j;
  const Eigen::Vector2d dv = v_i - v_j;
  r.distance = r.dp.norm();
  double gap = r.distance - distance_offset;
  if (!(gap > min_gap)) {
    r.inside_margin = true;
    gap = min_gap;
  }
  const double d = std::max(r.distance, min_gap);
  const double root = std::sqrt(2.0 * alpha_sum * gap);
  const double dvdp = dv.dot(r.dp);
  r.h = root + dvdp / d;                                                          // (6.15)
  r.b = gamma * r.h * r.h * r.h * d - (dvdp * dvdp) / (d * d) + dv.squaredNorm()  // (6.21)
        + alpha_sum * dvdp / root;
  return r;
}

double BarrierValue(const Eigen::Vector2d& p_i, const Eigen::Vector2d& v_i, const Eigen::Vector2d& p_j,
                    const Eigen::Vector2d& v_j, double alpha_sum, double distance_offset) noexcept {
  const Eigen::Vector2d dp = p_i - p_j;
  const double d = dp.norm();
  if (d < distance_offset) return std::numeric_limits<double>::quiet_NaN();
  return std::sqrt(2.0 * alpha_sum * (d - distance_offset)) + dp.dot(v_i - v_j) / d;
}

double NeighbourRadius(double d_s, double alpha_i, double alpha_min, double beta_i, double beta_max,
                       double gamma) noexcept {
  const double a = alpha_i + alpha_min;
  const double t = std::cbrt(2.0 * a / gamma) + beta_i + beta_max;
  return d_s + t * t / (2.0 * a);  // (6.23), corrected
}

}  // namespace concord::online
