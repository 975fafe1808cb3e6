#include "concord/online/neighbour_grid.h"

#include <algorithm>
#include <cmath>

namespace concord::online {

bool NeighbourGrid::Setup(int max_points, double cell_size) {
  built_ = false;
  if (max_points < 0 || !(cell_size > 0.0) || !std::isfinite(cell_size)) return false;
  max_points_ = max_points;
  cell_size_ = cell_size;
  std::uint32_t table = 16;
  while (table < 2u * static_cast<std::uint32_t>(max_points)) table *= 2;
  mask_ = table - 1;
  start_.assign(table + 1, 0);
  order_.assign(max_points, 0);
  bucket_.assign(max_points, 0);
  cell_x_.assign(max_points, 0);
  cell_y_.assign(max_points, 0);
  return true;
}

bool NeighbourGrid::Build(std::span<const Eigen::Vector2d> points) noexcept {
  built_ = false;
  if (static_cast<int>(points.size()) > max_points_) return false;
  const int n = static_cast<int>(points.size());
  // Cells far beyond 2⁵³·cell_size would overflow; such input is invalid.
  const double limit = 1e15 * cell_size_;
  for (int i = 0; i < n; ++i) {
    if (!points[i].allFinite() || std::abs(points[i].x()) > limit || std::abs(points[i].y()) > limit) return false;
  }
  points_ = points;
  std::fill(start_.begin(), start_.end(), 0);
  for (int i = 0; i < n; ++i) {
    cell_x_[i] = CellCoord(points[i].x());
    cell_y_[i] = CellCoord(points[i].y());
    bucket_[i] = Hash(cell_x_[i], cell_y_[i]);
    ++start_[bucket_[i] + 1];
  }
  for (std::size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
  // Counting sort, filled backwards from each bucket's end: afterwards
  // start_[b + 1] holds the start of bucket b; shift it into place.
  for (int i = n - 1; i >= 0; --i) order_[--start_[bucket_[i] + 1]] = i;
  for (std::size_t b = 0; b + 1 < start_.size(); ++b) start_[b] = start_[b + 1];
  start_.back() = n;
  built_ = true;
  return true;
}

}  // namespace concord::online
