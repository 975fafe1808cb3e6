#include "concord/online/dense_qp2d.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "concord/models/options_check.h"

namespace concord::online {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Rows the working-set method keeps before it hands over to the plain
// incremental order (a bound for the stack array; each added row strictly
// raises the objective, so the bound is reached only on contrived data).
constexpr int kMaxWorking = 24;

// The bounds lo ≤ u ≤ hi (componentwise, lo ≤ hi). Every function below is
// a template over the two kinds, so the symmetric box |u_c| ≤ box_c (the
// common case) costs what it did before general bounds existed; both give
// the same bits for lo = −box, hi = box.
struct Box {
  Eigen::Vector2d lower, upper;
  double lo(int c) const { return lower[c]; }
  double hi(int c) const { return upper[c]; }
  Eigen::Vector2d Clamp(const Eigen::Vector2d& x) const { return x.cwiseMax(lower).cwiseMin(upper); }
  bool Valid() const {
    return lower.allFinite() && upper.allFinite() && lower.x() <= upper.x() && lower.y() <= upper.y();
  }
  // max of aᵀu over the bounds
  double MaxDot(const Eigen::Vector2d& a) const {
    return std::max(a.x() * lower.x(), a.x() * upper.x()) + std::max(a.y() * lower.y(), a.y() * upper.y());
  }
  // How far x lies outside coordinate c's bounds (≤ 0 inside).
  double Excess(const Eigen::Vector2d& x, int c) const { return std::max(x[c] - upper[c], lower[c] - x[c]); }
  double Scale(int c) const { return std::max(upper[c], -lower[c]); }
};

struct SymmetricBox {
  Eigen::Vector2d half;
  double lo(int c) const { return -half[c]; }
  double hi(int c) const { return half[c]; }
  Eigen::Vector2d Clamp(const Eigen::Vector2d& x) const { return x.cwiseMax(-half).cwiseMin(half); }
  bool Valid() const { return half.allFinite() && half.minCoeff() >= 0.0; }
  double MaxDot(const Eigen::Vector2d& a) const { return std::abs(a.x()) * half.x() + std::abs(a.y()) * half.y(); }
  double Excess(const Eigen::Vector2d& x, int c) const { return std::abs(x[c]) - half[c]; }
  double Scale(int c) const { return half[c]; }
};

// The half-planes a_kᵀu ≤ b_k in either layout: normals as Vector2d beside
// b (AosRows), or three arrays (SoaRows, what ZbfRows writes). Every function
// below is a template over the two, so both run the same code.
struct AosRows {
  std::span<const Eigen::Vector2d> a;
  std::span<const double> bv;
  int size() const { return static_cast<int>(a.size()); }
  double x(int k) const { return a[k].x(); }
  double y(int k) const { return a[k].y(); }
  double b(int k) const { return bv[k]; }
  Eigen::Vector2d n(int k) const { return a[k]; }
#if defined(__SSE2__)
  // Rows k and k + 1 as (ax_k, ax_k+1), (ay_k, ay_k+1), (b_k, b_k+1).
  void Load2(int k, __m128d& x, __m128d& y, __m128d& c) const {
    const __m128d r0 = _mm_loadu_pd(a[k].data()), r1 = _mm_loadu_pd(a[k + 1].data());
    x = _mm_unpacklo_pd(r0, r1);
    y = _mm_unpackhi_pd(r0, r1);
    c = _mm_loadu_pd(bv.data() + k);
  }
#endif
};

struct SoaRows {
  const double* ax;
  const double* ay;
  const double* bv;
  int m;
  int size() const { return m; }
  double x(int k) const { return ax[k]; }
  double y(int k) const { return ay[k]; }
  double b(int k) const { return bv[k]; }
  Eigen::Vector2d n(int k) const { return {ax[k], ay[k]}; }
#if defined(__SSE2__)
  void Load2(int k, __m128d& x, __m128d& y, __m128d& c) const {
    x = _mm_loadu_pd(ax + k);
    y = _mm_loadu_pd(ay + k);
    c = _mm_loadu_pd(bv + k);
  }
#endif
};

struct Point {
  Eigen::Vector2d x;
  int active[2];
  int num_active;
};

// Right-hand side of row k with the fallback's uniform shift on the
// normalised row (shift = 0 outside the fallback: no square root).
template <class R>
inline double Rhs(const R& rows, double shift, int k) {
  return shift == 0.0 ? rows.b(k) : rows.b(k) + shift * rows.n(k).norm();
}

// Box-projected nominal point and the box sides it rests on.
template <class B>
void BoxPoint(const Eigen::Vector2d& u_nom, const B& box, Point& out) {
  out.num_active = 0;
  out.active[0] = out.active[1] = DenseQp2dResult::kNone;
  for (int c = 0; c < 2; ++c) {
    if (u_nom[c] > box.hi(c)) {
      out.x[c] = box.hi(c);
      out.active[out.num_active++] = -1 - (2 * c);
    } else if (u_nom[c] < box.lo(c)) {
      out.x[c] = box.lo(c);
      out.active[out.num_active++] = -1 - (2 * c + 1);
    } else {
      out.x[c] = u_nom[c];
    }
  }
}

// The line a_kᵀu = b_k (shifted) of the one-dimensional step below, as
// u(t) = p0 + t·d with p0 the projection of u_nom and d the unit direction,
// and the interval lo ≤ t ≤ hi the box and the rows clipped so far leave
// (lo_id, hi_id: the constraint at each end).
struct Line {
  Eigen::Vector2d p0, d;
  double lo = -kInf, hi = kInf;
  int lo_id = DenseQp2dResult::kNone, hi_id = DenseQp2dResult::kNone;
};

// Line of row k cut by the box. False when row k has a zero normal or the
// line runs parallel to a box side outside the box (beyond the tolerance).
template <class B, class R>
bool StartLine(const Eigen::Vector2d& u_nom, const R& rows, const B& box, double shift, const DenseQp2dOptions& opt,
               int k, Line& line) {
  const Eigen::Vector2d ak = rows.n(k);
  const double nk2 = ak.squaredNorm();
  if (nk2 == 0.0) return false;  // 0 ≤ b_k < 0
  const double bk = Rhs(rows, shift, k);
  const double inv_nk = 1.0 / std::sqrt(nk2);
  line.p0 = u_nom - ((ak.dot(u_nom) - bk) / nk2) * ak;
  line.d = Eigen::Vector2d(-ak.y() * inv_nk, ak.x() * inv_nk);
  const Eigen::Vector2d& p0 = line.p0;
  const Eigen::Vector2d& d = line.d;
  for (int c = 0; c < 2; ++c) {
    if (std::abs(d[c]) <= opt.parallel_tolerance) {
      if (box.Excess(p0, c) > opt.empty_interval_tolerance * (1.0 + box.Scale(c))) return false;
      continue;
    }
    const double inv = 1.0 / d[c];
    const double t_plus = (box.hi(c) - p0[c]) * inv;   // side +c
    const double t_minus = (box.lo(c) - p0[c]) * inv;  // side −c
    if (d[c] > 0.0) {
      if (t_plus < line.hi) line.hi = t_plus, line.hi_id = -1 - 2 * c;
      if (t_minus > line.lo) line.lo = t_minus, line.lo_id = -1 - (2 * c + 1);
    } else {
      if (t_minus < line.hi) line.hi = t_minus, line.hi_id = -1 - (2 * c + 1);
      if (t_plus > line.lo) line.lo = t_plus, line.lo_id = -1 - 2 * c;
    }
  }
  return true;
}

// Cuts the line's interval by row j (par2 = parallel_tolerance²). False when
// j runs parallel to the line and excludes it (beyond the tolerance).
template <class R>
inline bool ClipByRow(const R& rows, double shift, double par2, double tol, int j, Line& line) {
  const double ajx = rows.x(j), ajy = rows.y(j);
  const double bj = Rhs(rows, shift, j);
  const double denom = ajx * line.d.x() + ajy * line.d.y();
  const double ajp0 = ajx * line.p0.x() + ajy * line.p0.y();
  const double num = bj - ajp0;
  // |a_jᵀd| ≤ tol·‖a_j‖, compared in squares (no root).
  if (denom * denom <= par2 * (ajx * ajx + ajy * ajy)) return !(num < -tol * (1.0 + std::abs(bj) + std::abs(ajp0)));
  const double t = num / denom;
  const bool up = denom > 0.0;  // selects, not branches: the sign is a coin toss row by row
  const double t_hi = up ? t : kInf, t_lo = up ? -kInf : t;
  if (t_hi < line.hi) line.hi = t_hi, line.hi_id = j;
  if (t_lo > line.lo) line.lo = t_lo, line.lo_id = j;
  return true;
}

// The minimiser on the line: t = 0 clamped to the interval (the objective
// is ½t² + const along it). False when the interval is empty beyond the
// tolerance; a smaller gap is rounding and its midpoint is taken.
template <class B>
bool FinishLine(const B& box, const DenseQp2dOptions& opt, int k, const Line& line, Point& out) {
  double t = 0.0;
  out.num_active = 1;
  out.active[0] = k;
  out.active[1] = DenseQp2dResult::kNone;
  if (line.lo > line.hi) {
    if (line.lo - line.hi > opt.empty_interval_tolerance * (1.0 + std::abs(line.lo) + std::abs(line.hi))) return false;
    t = 0.5 * (line.lo + line.hi);
    out.active[1] = line.hi_id;
    out.num_active = 2;
  } else if (t < line.lo) {
    t = line.lo;
    out.active[1] = line.lo_id;
    out.num_active = 2;
  } else if (t > line.hi) {
    t = line.hi;
    out.active[1] = line.hi_id;
    out.num_active = 2;
  }
  // The box is kept exactly: the clamp only removes rounding of p0 + t·d.
  out.x = box.Clamp(line.p0 + t * line.d);
  return true;
}

// The one-dimensional step of the working-set method: the minimiser of
// ½‖u − u_nom‖² on the line a_kᵀu = b_k (shifted) subject to the box and the
// rows ids(0 … count−1). Returns false when that interval is empty.
template <class B, class R, class Ids>
bool SolveOnLine(const Eigen::Vector2d& u_nom, const R& rows, const B& box, double shift, const DenseQp2dOptions& opt,
                 int k, const Ids& ids, int count, Point& out) {
  Line line;
  if (!StartLine(u_nom, rows, box, shift, opt, k, line)) return false;
  const double par2 = opt.parallel_tolerance * opt.parallel_tolerance;
  for (int r = 0; r < count; ++r)
    if (!ClipByRow(rows, shift, par2, opt.empty_interval_tolerance, ids(r), line)) return false;
  return FinishLine(box, opt, k, line, out);
}

// Plain incremental (Seidel) order over all rows: row k, when violated,
// moves the optimum onto its line with rows 0 … k−1 as constraints. Used when
// the working set below would outgrow its stack array.
template <class B, class R>
bool ProjectInOrder(const Eigen::Vector2d& u_nom, const R& rows, const B& box, double shift,
                    const DenseQp2dOptions& opt, Point& out) {
  BoxPoint(u_nom, box, out);
  const int m = rows.size();
  for (int k = 0; k < m; ++k) {
    if (rows.n(k).dot(out.x) <= Rhs(rows, shift, k)) continue;
    if (!SolveOnLine(
            u_nom, rows, box, shift, opt, k, [](int r) { return r; }, k, out))
      return false;
  }
  return true;
}

// One pass of the working-set method at the point x: v_k = a_kᵀx − b_k
// (shifted) for every row; among the violated rows outside the working set
// the best maximises v²/‖a_k‖² (the squared distance beyond the line),
// compared by cross-multiplying; a violated zero normal (0ᵀu ≤ b_k < 0) is
// flagged. vmax = max_k v_k, sum = Σ v_k (finite unless the data are not).
struct Selection {
  int best = -1;
  double best_vv = 0.0, best_n2 = 1.0, vmax = -kInf, sum = 0.0;
  bool zero_normal = false;
};

// Row k of the pass with its v and ‖a_k‖². A row that is not violated enters
// with v² = 0, which never wins, so there is no branch on the sign of v
// (about half the rows are violated at the box point on the ZBF scenes, a
// coin toss for the branch predictor): the one branch is taken only by a new
// best (or a violated zero normal).
inline void SelectRow(int k, double v, double n2, std::span<const int> work, Selection& s) {
  const double vp = std::max(v, 0.0);
  const double vv = vp * vp;
  if (!(vv * s.best_n2 > s.best_vv * n2)) return;
  if (n2 == 0.0) {
    s.zero_normal = true;
    return;
  }
  for (const int w : work)
    if (w == k) return;  // a working row violated by rounding only
  s.best = k, s.best_vv = vv, s.best_n2 = n2;
}

template <class R>
void SelectionPass(const R& rows, double shift, const Eigen::Vector2d& x, std::span<const int> work, Selection& s) {
  const int m = rows.size();
  const double x0 = x.x(), x1 = x.y();
  auto scalar = [&](int k, auto shifted) {
    const double ax = rows.x(k), ay = rows.y(k);
    const double v = ax * x0 + ay * x1 - (shifted ? Rhs(rows, shift, k) : rows.b(k));
    s.vmax = std::max(s.vmax, v);
    s.sum += v;
    SelectRow(k, v, ax * ax + ay * ay, work, s);
  };
  int k = 0;
  if (shift != 0.0) {
    for (; k < m; ++k) scalar(k, std::true_type{});
    return;
  }
#if defined(__SSE2__)
  {
    // Two rows at a time; a pair in which a row may become the new best is
    // redone by the scalar code, row by row in order, so the choice is the
    // scalar loop's to the bit. (vmax and sum do not depend on the order.)
    const __m128d vx0 = _mm_set1_pd(x0), vx1 = _mm_set1_pd(x1), zero = _mm_setzero_pd();
    __m128d vmax = _mm_set1_pd(-kInf), sum = zero;
    __m128d best_vv = _mm_set1_pd(s.best_vv), best_n2 = _mm_set1_pd(s.best_n2);
    for (; k + 2 <= m; k += 2) {
      __m128d ax, ay, b;
      rows.Load2(k, ax, ay, b);
      const __m128d v = _mm_sub_pd(_mm_add_pd(_mm_mul_pd(ax, vx0), _mm_mul_pd(ay, vx1)), b);
      const __m128d n2 = _mm_add_pd(_mm_mul_pd(ax, ax), _mm_mul_pd(ay, ay));
      vmax = _mm_max_pd(v, vmax);
      sum = _mm_add_pd(sum, v);
      const __m128d vp = _mm_max_pd(v, zero);
      const __m128d wins = _mm_cmpgt_pd(_mm_mul_pd(_mm_mul_pd(vp, vp), best_n2), _mm_mul_pd(best_vv, n2));
      if (_mm_movemask_pd(wins) == 0) continue;
      double vs[2], ns[2];
      _mm_storeu_pd(vs, v);
      _mm_storeu_pd(ns, n2);
      SelectRow(k, vs[0], ns[0], work, s);
      SelectRow(k + 1, vs[1], ns[1], work, s);
      best_vv = _mm_set1_pd(s.best_vv);
      best_n2 = _mm_set1_pd(s.best_n2);
    }
    double lanes[2];
    _mm_storeu_pd(lanes, vmax);
    s.vmax = std::max(s.vmax, std::max(lanes[0], lanes[1]));
    _mm_storeu_pd(lanes, sum);
    s.sum += lanes[0] + lanes[1];
  }
#endif
  for (; k < m; ++k) scalar(k, std::false_type{});
}

enum class Outcome { kOptimal, kEmpty, kInvalid };

// Working-set order of the same incremental method: start at the
// box-projected nominal; while some row is violated, add the most violated
// one (largest (a_kᵀx − b_k)/‖a_k‖, compared in squares) and move to the
// optimum on its line subject to the box and the rows added before. Each
// addition is exact by the same argument as Seidel's (the optimum over the
// enlarged set lies on the new row's line), each strictly raises the
// objective, and the loop ends when no row is violated: the point is then the
// optimum over the rows added, feasible for all, hence optimal. On the ZBF
// scenes two or three additions suffice, so the work is a few passes of one
// dot product per row instead of a pass over all earlier rows per violated row.
// `max_violation` receives max_k (a_kᵀx − b_k) of the last pass (shifted).
// With `validate`, the first pass also detects non-finite data and zero
// normals with b_k < 0 (Outcome::kInvalid).
//
// A hint (the rows an earlier, similar QP ended with, in the order they were
// added) is tried first: each hinted row still violated at the current point
// is added as the method would add it — it is violated at the optimum over
// the rows added so far, so the invariant holds and the answer is the same
// optimum — without the selection pass that would have found it. A hint that
// leads to an empty line is dropped and the method starts again without it.
template <class B, class R>
Outcome Project(const Eigen::Vector2d& u_nom, const R& rows, const B& box, double shift, const DenseQp2dOptions& opt,
                bool validate, Point& out, double& max_violation, std::span<const int> hint = {}) {
  BoxPoint(u_nom, box, out);
  const int m = rows.size();
  int work[kMaxWorking];
  int nwork = 0;
  for (const int k : hint) {
    if (k < 0 || k >= m || nwork == kMaxWorking) break;
    if (std::find(work, work + nwork, k) != work + nwork) break;
    if (!(rows.x(k) * out.x.x() + rows.y(k) * out.x.y() - Rhs(rows, shift, k) > 0.0)) break;
    if (!SolveOnLine(
            u_nom, rows, box, shift, opt, k, [&](int r) { return work[r]; }, nwork, out)) {
      BoxPoint(u_nom, box, out);
      nwork = 0;
      break;
    }
    work[nwork++] = k;
  }
  for (bool first = true;; first = false) {
    Selection sel;
    SelectionPass(rows, shift, out.x, std::span<const int>(work, nwork), sel);
    const int best = sel.best;
    const double vmax = sel.vmax, sum = sel.sum;
    const bool zero_normal = sel.zero_normal;
    if (first && validate && (zero_normal || !std::isfinite(sum))) return Outcome::kInvalid;
    if (zero_normal) return Outcome::kEmpty;  // 0ᵀu ≤ b_k < 0
    if (best < 0) {
      max_violation = m > 0 ? vmax : -kInf;
      return Outcome::kOptimal;
    }
    if (nwork == kMaxWorking) {
      if (!ProjectInOrder(u_nom, rows, box, shift, opt, out)) return Outcome::kEmpty;
      max_violation = -kInf;
      for (int k = 0; k < m; ++k) max_violation = std::max(max_violation, rows.n(k).dot(out.x) - Rhs(rows, shift, k));
      return Outcome::kOptimal;
    }
    if (!SolveOnLine(
            u_nom, rows, box, shift, opt, best, [&](int r) { return work[r]; }, nwork, out))
      return Outcome::kEmpty;
    work[nwork++] = best;
  }
}

// Multipliers λ1, λ2 of g = λ1 n1 + λ2 n2; false when n1 ∥ n2 (|det| ≤ 1e-300).
inline bool TwoMultipliers(const Eigen::Vector2d& g, const Eigen::Vector2d& n1, const Eigen::Vector2d& n2, double& l1,
                           double& l2) {
  const double det = n1.x() * n2.y() - n1.y() * n2.x();
  if (!(std::abs(det) > 1e-300)) return false;
  l1 = (g.x() * n2.y() - g.y() * n2.x()) / det;
  l2 = (n1.x() * g.y() - n1.y() * g.x()) / det;
  return true;
}

// Stationarity and dual feasibility of p: g = u_nom − x must be Σ λ_k n_k
// with λ ≥ 0 over the constraints active at x. The candidates are the (at
// most two) half-planes the method recorded and every side of the bounds x
// lies on — a corner of the bounds has two sides, and a recorded side is
// among them, but a half-plane through that corner may be recorded in place
// of one of them, so the recorded pair alone can misstate an optimal point.
// Each subset of the recorded half-planes gets its multipliers fitted (below);
// a tight side then takes what pushes outward across it. The residual is the
// best subset's (the recorded set first: on nearly every solve it is exact
// and the others are not tried).
template <class B, class R>
double StationarityResidual(const Eigen::Vector2d& u_nom, const R& rows, const B& box, const Point& p) {
  const Eigen::Vector2d g = u_nom - p.x;
  Eigen::Vector2d n[2];
  int nr = 0;
  // tight[c]: +1 on the upper side of coordinate c, −1 on the lower, 2 on both (lo = hi), 0 free.
  int tight[2] = {0, 0};
  for (int c = 0; c < 2; ++c) {
    const double scale = 1e-12 * (1.0 + box.Scale(c));
    const bool up = p.x[c] >= box.hi(c) - scale, down = p.x[c] <= box.lo(c) + scale;
    tight[c] = up && down ? 2 : up ? 1 : down ? -1 : 0;
  }
  for (int k = 0; k < p.num_active; ++k) {
    const int id = p.active[k];
    if (id >= 0) {
      n[nr++] = rows.n(id);
    } else if (id != DenseQp2dResult::kNone) {
      const int side = -1 - id, c = side / 2;  // 0:+x, 1:−x, 2:+y, 3:−y
      const int sign = side % 2 == 0 ? 1 : -1;
      if (tight[c] == 0) tight[c] = sign;  // recorded on the line's clipped end: within rounding of it
    }
  }
  // Residual of multipliers `lambda` on the half-planes in `mask`: what is
  // left of g on a free coordinate, or pushes inward across a tight side, and
  // the negative multipliers (weighted by ‖a_k‖).
  auto residual = [&](int mask, const double* lambda) {
    Eigen::Vector2d r = g;
    double dual = 0.0;
    for (int k = 0; k < nr; ++k) {
      if ((mask & (1 << k)) == 0) continue;
      r -= lambda[k] * n[k];
      if (lambda[k] < 0.0) dual = std::max(dual, -lambda[k] * n[k].norm());
    }
    double stat = 0.0;
    for (int c = 0; c < 2; ++c) {
      const bool absorbed = tight[c] == 2 || (tight[c] == 1 && r[c] >= 0.0) || (tight[c] == -1 && r[c] <= 0.0);
      if (!absorbed) stat = std::max(stat, std::abs(r[c]));
    }
    return std::max(stat, dual);
  };
  // The best multipliers for one subset: two half-planes fitted on both
  // coordinates; one fitted on either coordinate alone or in least squares.
  auto best_for = [&](int mask) {
    double lambda[2] = {0.0, 0.0};
    if (mask == 0) return residual(mask, lambda);
    if (mask == 3) {
      if (!TwoMultipliers(g, n[0], n[1], lambda[0], lambda[1])) return kInf;
      return residual(mask, lambda);
    }
    const int k = mask == 1 ? 0 : 1;
    const Eigen::Vector2d& a = n[k];
    double out = kInf;
    lambda[k] = g.dot(a) / a.squaredNorm();
    out = residual(mask, lambda);
    for (int c = 0; c < 2; ++c) {
      if (a[c] == 0.0) continue;
      lambda[k] = g[c] / a[c];
      out = std::min(out, residual(mask, lambda));
    }
    return out;
  };
  const int recorded = (1 << nr) - 1;
  double best = best_for(recorded);
  if (best <= 1e-14 * (1.0 + g.lpNorm<Eigen::Infinity>())) return best;
  for (int mask = 0; mask < recorded; ++mask) best = std::min(best, best_for(mask));
  return best;
}

// The KKT residual of `p` for the problem with the half-planes shifted by
// `shift`·‖a_k‖; `max_shifted` is max_k (a_kᵀx − b_k − shift‖a_k‖) from
// Project().
template <class B, class R>
void FillKkt(const Eigen::Vector2d& u_nom, const R& rows, const B& box, double shift, const Point& p,
             double max_shifted, DenseQp2dResult& r) {
  r.u = p.x;
  r.num_active = p.num_active;
  r.active[0] = p.active[0];
  r.active[1] = p.active[1];
  const double stationarity = StationarityResidual(u_nom, rows, box, p);
  double box_viol = 0.0;
  for (int c = 0; c < 2; ++c) box_viol = std::max(box_viol, box.Excess(p.x, c));
  double viol = std::max(box_viol, max_shifted);
  const double viol_shifted = viol;
  if (shift != 0.0) {  // the unshifted violation (fallback only)
    viol = box_viol;
    for (int k = 0; k < rows.size(); ++k) viol = std::max(viol, rows.n(k).dot(p.x) - rows.b(k));
  }
  r.max_violation = viol;
  r.kkt_residual = std::max(stationarity, viol_shifted);
}

// The exact input check (also run when the fused check in Project() flags a
// row: a non-finite a_kᵀx − b_k can also come from overflow of finite data).
template <class R>
bool RowsValid(const R& rows) {
  for (int k = 0; k < rows.size(); ++k) {
    const Eigen::Vector2d a = rows.n(k);
    if (!a.allFinite() || !std::isfinite(rows.b(k)) || (a.squaredNorm() == 0.0 && rows.b(k) < 0.0)) return false;
  }
  return true;
}

// SolveDenseQp2d() for either kind of bounds and either row layout.
template <class B, class R>
DenseQp2dResult Solve(const Eigen::Vector2d& u_nom, const R& rows, bool sizes_ok, const B& box,
                      const DenseQp2dOptions& options, std::span<const int> hint = {}) noexcept {
  DenseQp2dResult r;
  const bool box_ok = box.Valid();
  auto invalid = [&]() {
    r.status = Status::kInvalidInput;
    if (box_ok && u_nom.allFinite()) {
      r.u = box.Clamp(u_nom);
    } else {
      r.u.setZero();
    }
    return r;
  };
  if (!box_ok || !u_nom.allFinite() || !sizes_ok) return invalid();
  Point p;
  double max_v = 0.0;
  Outcome out = Project(u_nom, rows, box, 0.0, options, /*validate=*/true, p, max_v, hint);
  if (out == Outcome::kInvalid) {
    if (!RowsValid(rows)) return invalid();
    // Finite data whose products overflowed: solve again without the check.
    out = Project(u_nom, rows, box, 0.0, options, /*validate=*/false, p, max_v);
  }
  if (out == Outcome::kOptimal) {
    FillKkt(u_nom, rows, box, 0.0, p, max_v, r);
    r.status = Status::kSolved;
    return r;
  }
  // Fallback: smallest uniform slack s on the normalised half-planes, box hard.
  double lo = 0.0, hi = 0.0;
  for (int k = 0; k < rows.size(); ++k) {
    const double nk = rows.n(k).norm();
    if (nk == 0.0) continue;
    const double worst = (box.MaxDot(rows.n(k)) - rows.b(k)) / nk;
    hi = std::max(hi, worst);
  }
  hi = hi * (1.0 + 1e-15) + 1e-300;  // the whole box is feasible at `hi`
  for (int it = 0; it < options.fallback_max_bisections && hi - lo > options.fallback_tolerance * (1.0 + hi); ++it) {
    const double mid = 0.5 * (lo + hi);
    Point trial;
    double v = 0.0;
    if (Project(u_nom, rows, box, mid, options, false, trial, v) == Outcome::kOptimal) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  if (Project(u_nom, rows, box, hi, options, false, p, max_v) != Outcome::kOptimal) {
    // Cannot happen mathematically (the box is feasible at the initial hi);
    // keep the input safe-by-construction: the box-clamped nominal.
    r.status = Status::kNumericalFailure;
    r.u = box.Clamp(u_nom);
    r.fell_back = true;
    return r;
  }
  FillKkt(u_nom, rows, box, hi, p, max_v, r);
  r.status = Status::kPrimalInfeasible;
  r.fell_back = true;
  r.slack = hi;
  return r;
}

bool SameSize(const HalfPlanes& h) { return h.ax.size() == h.b.size() && h.ay.size() == h.b.size(); }
SoaRows Soa(const HalfPlanes& h) { return {h.ax.data(), h.ay.data(), h.b.data(), static_cast<int>(h.b.size())}; }

}  // namespace

DenseQp2dResult SolveDenseQp2d(const Eigen::Vector2d& u_nom, std::span<const Eigen::Vector2d> a,
                               std::span<const double> b, const Eigen::Vector2d& box,
                               const DenseQp2dOptions& options) noexcept {
  return Solve(u_nom, AosRows{a, b}, a.size() == b.size(), SymmetricBox{box}, options);
}

DenseQp2dResult SolveDenseQp2d(const Eigen::Vector2d& u_nom, std::span<const Eigen::Vector2d> a,
                               std::span<const double> b, const Eigen::Vector2d& lower, const Eigen::Vector2d& upper,
                               const DenseQp2dOptions& options) noexcept {
  return Solve(u_nom, AosRows{a, b}, a.size() == b.size(), Box{lower, upper}, options);
}

DenseQp2dResult SolveDenseQp2d(const Eigen::Vector2d& u_nom, const HalfPlanes& rows, const Eigen::Vector2d& box,
                               const DenseQp2dOptions& options) noexcept {
  return Solve(u_nom, Soa(rows), SameSize(rows), SymmetricBox{box}, options);
}

DenseQp2dResult SolveDenseQp2d(const Eigen::Vector2d& u_nom, const HalfPlanes& rows, const Eigen::Vector2d& lower,
                               const Eigen::Vector2d& upper, const DenseQp2dOptions& options) noexcept {
  return Solve(u_nom, Soa(rows), SameSize(rows), Box{lower, upper}, options);
}

DenseQp2dResult SolveDenseQp2d(const Eigen::Vector2d& u_nom, const HalfPlanes& rows, const Eigen::Vector2d& box,
                               const DenseQp2dHint& hint, const DenseQp2dOptions& options) noexcept {
  return Solve(u_nom, Soa(rows), SameSize(rows), SymmetricBox{box}, options, hint.rows());
}

DenseQp2dResult SolveDenseQp2d(const Eigen::Vector2d& u_nom, const HalfPlanes& rows, const Eigen::Vector2d& lower,
                               const Eigen::Vector2d& upper, const DenseQp2dHint& hint,
                               const DenseQp2dOptions& options) noexcept {
  return Solve(u_nom, Soa(rows), SameSize(rows), Box{lower, upper}, options, hint.rows());
}

DenseQp2dHint DenseQp2dHint::From(const DenseQp2dResult& r) {
  DenseQp2dHint h;
  if (r.status != Status::kSolved) return h;
  // active[0] is the row whose line holds the point (added last), active[1]
  // the row or side that clipped it (added before).
  if (r.num_active == 2 && r.active[1] >= 0) h.row[h.count++] = r.active[1];
  if (r.num_active >= 1 && r.active[0] >= 0) h.row[h.count++] = r.active[0];
  return h;
}

Status DenseQp2dOptions::Validate(std::string* why) const {
  return models::OptionsCheck("DenseQp2dOptions", why)
      .NonNegative("parallel_tolerance", parallel_tolerance)
      .NonNegative("empty_interval_tolerance", empty_interval_tolerance)
      .NonNegative("fallback_tolerance", fallback_tolerance)
      .IntAtLeast("fallback_max_bisections", fallback_max_bisections, 0)
      .status();
}

}  // namespace concord::online
