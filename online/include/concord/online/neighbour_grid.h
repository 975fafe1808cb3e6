#pragma once
// Fixed-radius neighbour search in the plane with a uniform grid: cells of
// side `cell_size` (the largest query radius), filled by a counting sort.
// When the points' cells span a rectangle of at most 4·max_points + 1024
// cells the table is that rectangle, column by column (a query then scans
// three contiguous runs of points, one per column of its 3×3 block, with no
// cell test); otherwise the cells are hashed into a table of fixed size (hash
// collisions only add candidates, which the cell test removes). Either way
// the points are visited in the same order, so results are exact and the
// same. Setup() allocates; Build() and ForEachNeighbour() never allocate and
// never throw.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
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
    const double px = pi.x(), py = pi.y();
    const std::int64_t cx = CellCoord(px), cy = CellCoord(py);
    const double r2 = radius * radius;
    auto visit = [&](const Sorted& q) {
      const double ex = q.x - px, ey = q.y - py;
      const double d2 = ex * ex + ey * ey;  // ‖p_j − p_i‖², as (p_j − p_i).squaredNorm()
      if (d2 <= r2 && q.index != i) f(q.index, std::sqrt(d2));
    };
    if (dense_) {
      // Column cx + dx holds the cells cy − 1, cy, cy + 1 side by side. The
      // run is filtered in chunks without a branch on the distance test (a
      // third of the candidates pass it, which no branch predictor guesses),
      // then f is called for the survivors in order.
      const std::int64_t r0 = std::max<std::int64_t>(cy - 1 - y0_, 0),
                         r1 = std::min<std::int64_t>(cy + 1 - y0_, h_ - 1);
      constexpr int kChunk = 64;
      int hit[kChunk];
      double hit_d2[kChunk];
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        const std::int64_t c = cx + dx - x0_;
        if (c < 0 || c >= w_ || r0 > r1) continue;
        const int end = start_[c * h_ + r1 + 1];
        for (int k0 = start_[c * h_ + r0]; k0 < end; k0 += kChunk) {
          const int k1 = std::min(end, k0 + kChunk);
          int hits = 0;
          for (int k = k0; k < k1; ++k) {
            const Sorted& q = sorted_[k];
            const double ex = q.x - px, ey = q.y - py;
            const double d2 = ex * ex + ey * ey;  // ‖p_j − p_i‖², as (p_j − p_i).squaredNorm()
            hit[hits] = k;
            hit_d2[hits] = d2;
            hits += (d2 <= r2) & (q.index != i);
          }
          for (int h = 0; h < hits; ++h) f(sorted_[hit[h]].index, std::sqrt(hit_d2[h]));
        }
      }
      return;
    }
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::uint32_t bucket = Hash(cx + dx, cy + dy);
        for (int k = start_[bucket]; k < start_[bucket + 1]; ++k) {
          const Sorted& q = sorted_[k];
          if (q.cell_x == cx + dx && q.cell_y == cy + dy) visit(q);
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
  // The dense table: cells [x0_, x0_ + w_) × [y0_, y0_ + h_), cell (x, y) at (x − x0_)·h_ + (y − y0_).
  bool dense_ = false;
  std::int64_t x0_ = 0, y0_ = 0, w_ = 0, h_ = 0, dense_cells_ = 0;
  int max_points_ = 0;
  bool built_ = false;
  // A point in bucket order: its cell, coordinates and index.
  struct Sorted {
    std::int64_t cell_x, cell_y;
    double x, y;
    int index;
  };
  std::span<const Eigen::Vector2d> points_;
  std::vector<int> start_;      // table_size + 1
  std::vector<Sorted> sorted_;  // the points sorted by bucket (by index within a bucket)
  std::vector<std::uint32_t> bucket_;
  std::vector<std::int64_t> cell_x_, cell_y_;
};

}  // namespace concord::online
