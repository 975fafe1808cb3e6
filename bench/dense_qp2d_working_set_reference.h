#pragma once
// Bench-only peer: the per-agent QP (6.24) solver as it was before issue 23
// (online/src/dense_qp2d.cc at commit 6b15e33, the working-set order with a
// branch on every row's violation, rows as Vector2d), kept so
// bench/qp_per_agent.cc can time the current solver against it in the same
// process and check that both return the same point. Frozen: do not edit.
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "concord/online/dense_qp2d.h"

namespace concord::bench::working_set_reference {
using online::DenseQp2dOptions;
using online::DenseQp2dResult;
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Rows the working-set method keeps before it hands over to the plain
// incremental order (a bound for the stack array; each added row strictly
// raises the objective, so the bound is reached only on contrived data).
constexpr int kMaxWorking = 24;

// Outward normal of box side `side` (0:+x, 1:−x, 2:+y, 3:−y).
Eigen::Vector2d BoxNormal(int side) {
  switch (side) {
    case 0:
      return {1.0, 0.0};
    case 1:
      return {-1.0, 0.0};
    case 2:
      return {0.0, 1.0};
    default:
      return {0.0, -1.0};
  }
}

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

struct Point {
  Eigen::Vector2d x;
  int active[2];
  int num_active;
};

// Right-hand side of row k with the fallback's uniform shift on the
// normalised row (shift = 0 outside the fallback: no square root).
inline double Rhs(std::span<const Eigen::Vector2d> a, std::span<const double> b, double shift, int k) {
  return shift == 0.0 ? b[k] : b[k] + shift * a[k].norm();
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

// The one-dimensional step shared by both orders: the minimiser of
// ½‖u − u_nom‖² on the line a_kᵀu = b_k (shifted) subject to the box and the
// rows rows(0 … count−1). On the line u(t) = p0 + t·d with p0 the projection
// of u_nom and d the unit direction, the objective is ½t² + const, so the
// answer is t = 0 clamped to the interval the other constraints cut out.
// Returns false when that interval is empty (beyond the tolerance).
template <class B, class Rows>
bool SolveOnLine(const Eigen::Vector2d& u_nom, std::span<const Eigen::Vector2d> a, std::span<const double> b,
                 const B& box, double shift, const DenseQp2dOptions& opt, int k, const Rows& rows, int count,
                 Point& out) {
  const Eigen::Vector2d& ak = a[k];
  const double nk2 = ak.squaredNorm();
  if (nk2 == 0.0) return false;  // 0 ≤ b_k < 0
  const double bk = Rhs(a, b, shift, k);
  const double inv_nk = 1.0 / std::sqrt(nk2);
  const Eigen::Vector2d p0 = u_nom - ((ak.dot(u_nom) - bk) / nk2) * ak;
  const Eigen::Vector2d d(-ak.y() * inv_nk, ak.x() * inv_nk);
  double lo = -kInf, hi = kInf;
  int lo_id = DenseQp2dResult::kNone, hi_id = DenseQp2dResult::kNone;
  for (int c = 0; c < 2; ++c) {
    if (std::abs(d[c]) <= opt.parallel_tolerance) {
      if (box.Excess(p0, c) > opt.empty_interval_tolerance * (1.0 + box.Scale(c))) return false;
      continue;
    }
    const double inv = 1.0 / d[c];
    const double t_plus = (box.hi(c) - p0[c]) * inv;   // side +c
    const double t_minus = (box.lo(c) - p0[c]) * inv;  // side −c
    if (d[c] > 0.0) {
      if (t_plus < hi) hi = t_plus, hi_id = -1 - 2 * c;
      if (t_minus > lo) lo = t_minus, lo_id = -1 - (2 * c + 1);
    } else {
      if (t_minus < hi) hi = t_minus, hi_id = -1 - (2 * c + 1);
      if (t_plus > lo) lo = t_plus, lo_id = -1 - 2 * c;
    }
  }
  const double par2 = opt.parallel_tolerance * opt.parallel_tolerance;
  for (int r = 0; r < count; ++r) {
    const int j = rows(r);
    const Eigen::Vector2d& aj = a[j];
    const double bj = Rhs(a, b, shift, j);
    const double denom = aj.dot(d);
    const double ajp0 = aj.dot(p0);
    const double num = bj - ajp0;
    // |a_jᵀd| ≤ tol·‖a_j‖, compared in squares (no root).
    if (denom * denom <= par2 * aj.squaredNorm()) {
      if (num < -opt.empty_interval_tolerance * (1.0 + std::abs(bj) + std::abs(ajp0))) return false;
      continue;
    }
    const double t = num / denom;
    if (denom > 0.0) {
      if (t < hi) hi = t, hi_id = j;
    } else {
      if (t > lo) lo = t, lo_id = j;
    }
  }
  double t = 0.0;
  out.num_active = 1;
  out.active[0] = k;
  out.active[1] = DenseQp2dResult::kNone;
  if (lo > hi) {
    if (lo - hi > opt.empty_interval_tolerance * (1.0 + std::abs(lo) + std::abs(hi))) return false;
    t = 0.5 * (lo + hi);
    out.active[1] = hi_id;
    out.num_active = 2;
  } else if (t < lo) {
    t = lo;
    out.active[1] = lo_id;
    out.num_active = 2;
  } else if (t > hi) {
    t = hi;
    out.active[1] = hi_id;
    out.num_active = 2;
  }
  // The box is kept exactly: the clamp only removes rounding of p0 + t·d.
  out.x = box.Clamp(p0 + t * d);
  return true;
}

// Plain incremental (Seidel) order over all rows: row k, when violated,
// moves the optimum onto its line with rows 0 … k−1 as constraints. Used when
// the working set below would outgrow its stack array.
template <class B>
bool ProjectInOrder(const Eigen::Vector2d& u_nom, std::span<const Eigen::Vector2d> a, std::span<const double> b,
                    const B& box, double shift, const DenseQp2dOptions& opt, Point& out) {
  BoxPoint(u_nom, box, out);
  const int m = static_cast<int>(a.size());
  for (int k = 0; k < m; ++k) {
    if (a[k].dot(out.x) <= Rhs(a, b, shift, k)) continue;
    if (!SolveOnLine(
            u_nom, a, b, box, shift, opt, k, [](int r) { return r; }, k, out))
      return false;
  }
  return true;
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
template <class B>
Outcome Project(const Eigen::Vector2d& u_nom, std::span<const Eigen::Vector2d> a, std::span<const double> b,
                const B& box, double shift, const DenseQp2dOptions& opt, bool validate, Point& out,
                double& max_violation) {
  BoxPoint(u_nom, box, out);
  const int m = static_cast<int>(a.size());
  int work[kMaxWorking];
  int nwork = 0;
  for (bool first = true;; first = false) {
    // One pass: v_k = a_kᵀx − b_k for every row; among the violated rows
    // outside the working set the best maximises v²/‖a_k‖² (the squared
    // distance beyond the line), compared by cross-multiplying. A violated
    // zero normal (0ᵀu ≤ b_k < 0) is reported through best_n2 = 0.
    int best = -1;
    double best_v = 0.0, best_n2 = 1.0, vmax = -kInf, sum = 0.0;
    bool zero_normal = false;
    const double x0 = out.x.x(), x1 = out.x.y();
    for (int k = 0; k < m; ++k) {
      const double v = a[k].x() * x0 + a[k].y() * x1 - Rhs(a, b, shift, k);
      vmax = std::max(vmax, v);
      sum += v;
      if (!(v > 0.0)) continue;
      const double n2 = a[k].squaredNorm();
      if (n2 == 0.0) {
        zero_normal = true;
        continue;
      }
      if (best >= 0 && v * v * best_n2 <= best_v * best_v * n2) continue;
      bool in_work = false;  // a working row violated by rounding only
      for (int w = 0; w < nwork; ++w) in_work = in_work || work[w] == k;
      if (in_work) continue;
      best = k, best_v = v, best_n2 = n2;
    }
    if (first && validate && (zero_normal || !std::isfinite(sum))) return Outcome::kInvalid;
    if (zero_normal) return Outcome::kEmpty;  // 0ᵀu ≤ b_k < 0
    if (best < 0) {
      max_violation = m > 0 ? vmax : -kInf;
      return Outcome::kOptimal;
    }
    if (nwork == kMaxWorking) {
      if (!ProjectInOrder(u_nom, a, b, box, shift, opt, out)) return Outcome::kEmpty;
      max_violation = -kInf;
      for (int k = 0; k < m; ++k) max_violation = std::max(max_violation, a[k].dot(out.x) - Rhs(a, b, shift, k));
      return Outcome::kOptimal;
    }
    if (!SolveOnLine(
            u_nom, a, b, box, shift, opt, best, [&](int r) { return work[r]; }, nwork, out))
      return Outcome::kEmpty;
    work[nwork++] = best;
  }
}

Eigen::Vector2d Normal(std::span<const Eigen::Vector2d> a, int id) { return id >= 0 ? a[id] : BoxNormal(-1 - id); }

// Multipliers of the active constraints and the KKT residual of `p` for the
// problem with the half-planes shifted by `shift`·‖a_k‖; `max_shifted` is
// max_k (a_kᵀx − b_k − shift‖a_k‖) from Project().
template <class B>
void FillKkt(const Eigen::Vector2d& u_nom, std::span<const Eigen::Vector2d> a, std::span<const double> b, const B& box,
             double shift, const Point& p, double max_shifted, DenseQp2dResult& r) {
  r.u = p.x;
  r.num_active = p.num_active;
  r.active[0] = p.active[0];
  r.active[1] = p.active[1];
  const Eigen::Vector2d g = u_nom - p.x;  // must equal Σ λ_k n_k with λ ≥ 0
  double stat = 0.0, dual = 0.0;
  if (p.num_active == 0) {
    stat = g.lpNorm<Eigen::Infinity>();
  } else if (p.num_active == 1) {
    const Eigen::Vector2d n = Normal(a, p.active[0]);
    const double lambda = g.dot(n) / n.squaredNorm();
    stat = (g - lambda * n).lpNorm<Eigen::Infinity>();
    if (lambda < 0.0) dual = -lambda * n.norm();
  } else {
    const Eigen::Vector2d n1 = Normal(a, p.active[0]);
    const Eigen::Vector2d n2 = Normal(a, p.active[1]);
    const double det = n1.x() * n2.y() - n1.y() * n2.x();
    if (std::abs(det) > 1e-300) {
      const double l1 = (g.x() * n2.y() - g.y() * n2.x()) / det;
      const double l2 = (n1.x() * g.y() - n1.y() * g.x()) / det;
      stat = (g - l1 * n1 - l2 * n2).lpNorm<Eigen::Infinity>();
      if (l1 < 0.0) dual = -l1 * n1.norm();
      if (l2 < 0.0) dual = std::max(dual, -l2 * n2.norm());
    } else {
      const double lambda = g.dot(n1) / n1.squaredNorm();
      stat = (g - lambda * n1).lpNorm<Eigen::Infinity>();
      if (lambda < 0.0) dual = -lambda * n1.norm();
    }
  }
  double box_viol = 0.0;
  for (int c = 0; c < 2; ++c) box_viol = std::max(box_viol, box.Excess(p.x, c));
  double viol = std::max(box_viol, max_shifted);
  const double viol_shifted = viol;
  if (shift != 0.0) {  // the unshifted violation (fallback only)
    viol = box_viol;
    for (std::size_t k = 0; k < a.size(); ++k) viol = std::max(viol, a[k].dot(p.x) - b[k]);
  }
  r.max_violation = viol;
  r.kkt_residual = std::max({stat, dual, viol_shifted});
}

// The exact input check (also run when the fused check in Project() flags a
// row: a non-finite a_kᵀx − b_k can also come from overflow of finite data).
bool RowsValid(std::span<const Eigen::Vector2d> a, std::span<const double> b) {
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!a[k].allFinite() || !std::isfinite(b[k]) || (a[k].squaredNorm() == 0.0 && b[k] < 0.0)) return false;
  }
  return true;
}

// SolveDenseQp2d() for either kind of bounds.
template <class B>
DenseQp2dResult Solve(const Eigen::Vector2d& u_nom, std::span<const Eigen::Vector2d> a, std::span<const double> b,
                      const B& box, const DenseQp2dOptions& options) noexcept {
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
  if (!box_ok || !u_nom.allFinite() || a.size() != b.size()) return invalid();
  Point p;
  double max_v = 0.0;
  Outcome out = Project(u_nom, a, b, box, 0.0, options, /*validate=*/true, p, max_v);
  if (out == Outcome::kInvalid) {
    if (!RowsValid(a, b)) return invalid();
    // Finite data whose products overflowed: solve again without the check.
    out = Project(u_nom, a, b, box, 0.0, options, /*validate=*/false, p, max_v);
  }
  if (out == Outcome::kOptimal) {
    FillKkt(u_nom, a, b, box, 0.0, p, max_v, r);
    r.status = Status::kSolved;
    return r;
  }
  // Fallback: smallest uniform slack s on the normalised half-planes, box hard.
  double lo = 0.0, hi = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double nk = a[k].norm();
    if (nk == 0.0) continue;
    const double worst = (box.MaxDot(a[k]) - b[k]) / nk;
    hi = std::max(hi, worst);
  }
  hi = hi * (1.0 + 1e-15) + 1e-300;  // the whole box is feasible at `hi`
  for (int it = 0; it < options.fallback_max_bisections && hi - lo > options.fallback_tolerance * (1.0 + hi); ++it) {
    const double mid = 0.5 * (lo + hi);
    Point trial;
    double v = 0.0;
    if (Project(u_nom, a, b, box, mid, options, false, trial, v) == Outcome::kOptimal) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  if (Project(u_nom, a, b, box, hi, options, false, p, max_v) != Outcome::kOptimal) {
    // Cannot happen mathematically (the box is feasible at the initial hi);
    // keep the input safe-by-construction: the box-clamped nominal.
    r.status = Status::kNumericalFailure;
    r.u = box.Clamp(u_nom);
    r.fell_back = true;
    return r;
  }
  FillKkt(u_nom, a, b, box, hi, p, max_v, r);
  r.status = Status::kPrimalInfeasible;
  r.fell_back = true;
  r.slack = hi;
  return r;
}

}  // namespace

inline DenseQp2dResult SolveDenseQp2d(const Eigen::Vector2d& u_nom, std::span<const Eigen::Vector2d> a,
                                      std::span<const double> b, const Eigen::Vector2d& box,
                                      const DenseQp2dOptions& options) noexcept {
  return Solve(u_nom, a, b, SymmetricBox{box}, options);
}

}  // namespace concord::bench::working_set_reference
