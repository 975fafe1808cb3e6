#include "concord/online/zbf.h"

#include <cmath>
#include <limits>

namespace concord::online {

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
