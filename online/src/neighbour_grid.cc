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
  dense_cells_ = 4 * static_cast<std::int64_t>(max_points) + 1024;
  start_.assign(std::max<std::size_t>(table, static_cast<std::size_t>(dense_cells_)) + 1, 0);
  sorted_.assign(max_points, Sorted{});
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
  for (int i = 0; i < n; ++i) {
    cell_x_[i] = CellCoord(points[i].x());
    cell_y_[i] = CellCoord(points[i].y());
  }
  std::int64_t x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  if (n > 0) x_lo = x_hi = cell_x_[0], y_lo = y_hi = cell_y_[0];
  for (int i = 1; i < n; ++i) {
    x_lo = std::min(x_lo, cell_x_[i]), x_hi = std::max(x_hi, cell_x_[i]);
    y_lo = std::min(y_lo, cell_y_[i]), y_hi = std::max(y_hi, cell_y_[i]);
  }
  // Dense when the rectangle of cells is small (its sides compared first: no overflow).
  const std::int64_t w = n > 0 ? x_hi - x_lo + 1 : 0, h = n > 0 ? y_hi - y_lo + 1 : 0;
  dense_ = n > 0 && w <= dense_cells_ && h <= dense_cells_ && w * h <= dense_cells_;
  x0_ = x_lo, y0_ = y_lo, w_ = w, h_ = h;
  const std::size_t cells = dense_ ? static_cast<std::size_t>(w * h) : static_cast<std::size_t>(mask_) + 1;
  std::fill(start_.begin(), start_.begin() + cells + 1, 0);
  for (int i = 0; i < n; ++i) {
    bucket_[i] = dense_ ? static_cast<std::uint32_t>((cell_x_[i] - x0_) * h_ + (cell_y_[i] - y0_))
                        : Hash(cell_x_[i], cell_y_[i]);
    ++start_[bucket_[i] + 1];
  }
  for (std::size_t b = 1; b <= cells; ++b) start_[b] += start_[b - 1];
  // Counting sort, filled backwards from each bucket's end: afterwards
  // start_[b + 1] holds the start of bucket b; shift it into place.
  for (int i = n - 1; i >= 0; --i)
    sorted_[--start_[bucket_[i] + 1]] = Sorted{cell_x_[i], cell_y_[i], points[i].x(), points[i].y(), i};
  for (std::size_t b = 0; b < cells; ++b) start_[b] = start_[b + 1];
  start_[cells] = n;
  built_ = true;
  return true;
}

}  // namespace concord::online
