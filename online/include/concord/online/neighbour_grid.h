#pragma once
// Fixed-radius neighbour search in the plane with a hashed uniform grid:
// cells of side `cell_size` (the largest query radius), hashed into a table
// of fixed size, filled by a counting sort. Setup() allocates; Build() and
// ForEachNeighbour() never allocate and never throw. Hash collisions only
// add candidates, which the distance test removes, so results are exact.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace concord::online {

class NeighbourGrid {
 public:
  // Capacity for `max_points` points and cells of side `cell_size` (m, > 0).
  // Returns false on bad arguments.
  bool Setup(int max_points, double cell_size);

  // Sorts the points into cells. Returns false if more than max_points or a
  // coordinate is not finite (then no query returns anything).
  bool Build(std::span<const Eigen::Vector2d> points) noexcept;

  // Calls f(j, distance) for every point j ≠ i with ‖p_j − p_i‖ ≤ radius,
  // radius ≤ cell_size. Order: by cell, then by index.
  template <class F>
  void ForEachNeighbour(int i, double radius, F&& f) const noexcept {
    if (!built_) return;
    const Eigen::Vector2d& pi = points_[i];
    const std::int64_t cx = CellCoord(pi.x()), cy = CellCoord(pi.y());
    const double r2 = radius * radius;
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::uint32_t bucket = Hash(cx + dx, cy + dy);
        for (int k = start_[bucket]; k < start_[bucket + 1]; ++k) {
          const int j = order_[k];
          if (j == i || cell_x_[j] != cx + dx || cell_y_[j] != cy + dy) continue;
          const double d2 = (points_[j] - pi).squaredNorm();
          if (d2 <= r2) f(j, std::sqrt(d2));
        }
      }
    }
  }

  double cell_size() const { return cell_size_; }

 private:
  std::int64_t CellCoord(double x) const noexcept { return static_cast<std::int64_t>(std::floor(x / cell_size_)); }
  std::uint32_t Hash(std::int64_t x, std::int64_t y) const noexcept {
    const std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
                            (static_cast<std::uint64_t>(y) + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
    return static_cast<std::uint32_t>((h ^ (h >> 29)) & mask_);
  }

  double cell_size_ = 1.0;
  std::uint32_t mask_ = 0;
  int max_points_ = 0;
  bool built_ = false;
  std::span<const Eigen::Vector2d> points_;
  std::vector<int> start_;  // table_size + 1
  std::vector<int> order_;  // point indices sorted by bucket
  std::vector<std::uint32_t> bucket_;
  std::vector<std::int64_t> cell_x_, cell_y_;
};

}  // namespace concord::online
