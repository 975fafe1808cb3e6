#pragma once
// Exact solver for the per-agent ZBF-QP (6.24): a two-variable, strictly
// convex QP with a few dozen half-planes and a box,
//
//   minimise    ½‖u − u_nom‖²
//   subject to  a_kᵀ u ≤ b_k          k = 0 … m−1
//               |u_x| ≤ box_x, |u_y| ≤ box_y        (‖u‖∞ ≤ α_i in (6.24))
//
// The method is the incremental (Seidel-type) algorithm for a projection onto
// a convex polygon, in a working-set order: start from the projection of
// u_nom onto the box; while some half-plane is violated by the current point,
// add the most violated one (distance to its line) to the working set — the
// optimum of the enlarged set lies on that half-plane's line, where it is the
// nominal point's projection clamped to an interval cut by the box and the
// earlier working rows (a one-dimensional problem solved exactly). The loop
// ends when no row is violated; on the ZBF scenes after two or three
// additions, so a solve costs a few passes of one dot product per row. Every
// step is closed form, so the answer is optimal to rounding; O(m²) worst case
// (past 24 working rows it continues in plain index order), no allocation, no
// throw.
//
// The passes are written for the machine: no branch on the sign of a row's
// violation (about half the rows are violated at the box point on the ZBF
// scenes, which no branch predictor guesses), and the rows may come as three
// arrays (HalfPlanes, the layout ZbfRows writes) as well as Vector2d normals.
//
// When the half-planes and the box have no common point the solver falls back
// (documented, never silent) to the minimal-slack relaxation with the box kept
// hard: with â_k = a_k/‖a_k‖, b̂_k = b_k/‖a_k‖ it finds
//   s* = min { s ≥ 0 : ∃u in the box with â_kᵀu ≤ b̂_k + s ∀k }
// (bisection on s, each trial an exact feasibility solve) and returns the point
// of that relaxed set closest to u_nom. The status is then kPrimalInfeasible,
// `fell_back` is true and `slack` holds s* (metres·(m/s²) per unit normal).

#include <Eigen/Core>
#include <span>
#include <string>

#include "concord/models/status.h"

namespace concord::online {

struct DenseQp2dOptions {
  // Two half-plane normals count as parallel when |sin(angle)|·‖a_j‖ is at or
  // below this (units of a_j); a parallel pair only bounds the line's offset.
  double parallel_tolerance = 1e-13;
  // Declare the one-dimensional interval [lo, hi] on a line empty only when
  // lo > hi + this·(1 + |lo| + |hi|) (dimensionless, relative); a smaller gap is
  // rounding and the midpoint is taken.
  double empty_interval_tolerance = 1e-13;
  // Fallback bisection on the slack s stops when hi − lo ≤ this·(1 + hi)
  // (relative, units of the normalised constraint) or after
  // `fallback_max_bisections` halvings.
  double fallback_tolerance = 1e-13;
  int fallback_max_bisections = 200;

  // kSolved, or kInvalidInput with *why naming the field, its value and the
  // rule: the tolerances finite and ≥ 0, fallback_max_bisections ≥ 0.
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

struct DenseQp2dResult {
  // kSolved: optimal; kPrimalInfeasible: no feasible point, `u` is the
  // minimal-slack fallback; kInvalidInput: non-finite data, negative box or a
  // zero normal with b < 0 (then `u` is u_nom clamped to the box if finite, else 0).
  Status status = Status::kNumericalFailure;
  Eigen::Vector2d u = Eigen::Vector2d::Zero();
  bool fell_back = false;
  double slack = 0.0;  // s* of the fallback (0 when solved)
  // Indices of the half-planes (0…m−1) or box sides (−1 − side, side = 0:+x,
  // 1:−x, 2:+y, 3:−y) that define `u`; −1000 when unused.
  int active[2] = {kNone, kNone};
  int num_active = 0;
  // KKT residual of the returned point: max of the stationarity residual
  // ‖u − u_nom + Σ λ_k a_k‖∞ (λ from the active constraints), the dual
  // infeasibility max(0, −λ_k) weighted by ‖a_k‖ and the primal violation
  // max_k(a_kᵀu − b_k)₊ (with the fallback's slack added to b̂_k).
  double kkt_residual = 0.0;
  double max_violation = 0.0;  // max_k (a_kᵀu − b_k)₊, box included, without slack
  static constexpr int kNone = -1000;
};

// The half-planes a_kᵀu ≤ b_k as three arrays of one length m (structure of
// arrays, a_k = (ax[k], ay[k]); the layout ZbfRows writes). A length mismatch
// is invalid input. (No default constructor: a braced `{}` argument keeps
// meaning the AoS rows of the calls below.)
struct HalfPlanes {
  HalfPlanes(std::span<const double> ax_, std::span<const double> ay_, std::span<const double> b_)
      : ax(ax_), ay(ay_), b(b_) {}
  std::span<const double> ax, ay, b;
};

// Solves the QP above. `a` and `b` have the same length m (m may be 0);
// `box` holds (box_x, box_y) ≥ 0. Never allocates, never throws.
DenseQp2dResult SolveDenseQp2d(const Eigen::Vector2d& u_nom, std::span<const Eigen::Vector2d> a,
                               std::span<const double> b, const Eigen::Vector2d& box,
                               const DenseQp2dOptions& options = {}) noexcept;

// The same QP with the box replaced by general bounds lower ≤ u ≤ upper
// (componentwise, lower ≤ upper, finite), e.g. the box intersected with the
// velocity barriers of zbf_rows.h; "box side" above means a side of these
// bounds, and the fallback keeps them hard. With lower = −box, upper = box it
// is the call above, to the last bit.
DenseQp2dResult SolveDenseQp2d(const Eigen::Vector2d& u_nom, std::span<const Eigen::Vector2d> a,
                               std::span<const double> b, const Eigen::Vector2d& lower, const Eigen::Vector2d& upper,
                               const DenseQp2dOptions& options) noexcept;

// Rows to try first (DenseQp2dHint::From(previous result): the rows an
// earlier, similar QP ended with, e.g. the same agent's QP at the last
// control step, as row indices of this QP). The answer is the same optimum
// with or without a hint (the method adds a hinted row only while it is
// violated, as it would add it; see dense_qp2d.cc); a good hint saves the
// selection passes that would find those rows. Indices out of range end the
// hint.
struct DenseQp2dHint {
  int row[2] = {-1, -1};
  int count = 0;
  std::span<const int> rows() const { return {row, static_cast<std::size_t>(count)}; }
  static DenseQp2dHint From(const DenseQp2dResult& result);
};

// The same two problems with the rows in structure-of-arrays layout (the same
// algorithm and the same bits as the calls above on the same rows).
DenseQp2dResult SolveDenseQp2d(const Eigen::Vector2d& u_nom, const HalfPlanes& rows, const Eigen::Vector2d& box,
                               const DenseQp2dOptions& options = {}) noexcept;
DenseQp2dResult SolveDenseQp2d(const Eigen::Vector2d& u_nom, const HalfPlanes& rows, const Eigen::Vector2d& lower,
                               const Eigen::Vector2d& upper, const DenseQp2dOptions& options) noexcept;
// The structure-of-arrays calls with a hint.
DenseQp2dResult SolveDenseQp2d(const Eigen::Vector2d& u_nom, const HalfPlanes& rows, const Eigen::Vector2d& box,
                               const DenseQp2dHint& hint, const DenseQp2dOptions& options) noexcept;
DenseQp2dResult SolveDenseQp2d(const Eigen::Vector2d& u_nom, const HalfPlanes& rows, const Eigen::Vector2d& lower,
                               const Eigen::Vector2d& upper, const DenseQp2dHint& hint,
                               const DenseQp2dOptions& options) noexcept;

}  // namespace concord::online
