#pragma once
// Bench-only peer: the previous per-agent QP (6.24) solver (commit 785171a of
// online/src/dense_qp2d.cc, plain Seidel order over all rows with a norm per
// row), kept so bench/qp_per_agent.cc can time the current solver against it
// in the same process and check that both return the same point.
#include <algorithm>
#include <cmath>
#include <limits>

#include "concord/online/dense_qp2d.h"

namespace concord::bench::seidel_reference {
using online::DenseQp2dOptions;
using online::DenseQp2dResult;
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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

struct Point {
  Eigen::Vector2d x;
  int active[2];
  int num_active;
};

// Exact projection of u_nom onto {u in box : a_kᵀu ≤ b_k + shift·‖a_k‖}.
// Returns false when the set is empty.
bool Project(const Eigen::Vector2d& u_nom, std::span<const Eigen::Vector2d> a, std::span<const double> b,
             const Eigen::Vector2d& box, double shift, const DenseQp2dOptions& opt, Point& out) {
  out.num_active = 0;
  out.active[0] = out.active[1] = DenseQp2dResult::kNone;
  Eigen::Vector2d x;
  for (int c = 0; c < 2; ++c) {
    if (u_nom[c] > box[c]) {
      x[c] = box[c];
      out.active[out.num_active++] = -1 - (2 * c);
    } else if (u_nom[c] < -box[c]) {
      x[c] = -box[c];
      out.active[out.num_active++] = -1 - (2 * c + 1);
    } else {
      x[c] = u_nom[c];
    }
  }
  const int m = static_cast<int>(a.size());
  for (int k = 0; k < m; ++k) {
    const Eigen::Vector2d& ak = a[k];
    const double nk2 = ak.squaredNorm();
    const double nk = std::sqrt(nk2);
    const double bk = b[k] + shift * nk;
    if (ak.dot(x) <= bk) continue;
    if (nk2 == 0.0) return false;  // 0 ≤ b_k < 0
    // The new optimum lies on the line a_kᵀu = b_k: u(t) = p0 + t·d.
    const Eigen::Vector2d p0 = u_nom - ((ak.dot(u_nom) - bk) / nk2) * ak;
    const Eigen::Vector2d d(-ak.y() / nk, ak.x() / nk);
    double lo = -kInf, hi = kInf;
    int lo_id = DenseQp2dResult::kNone, hi_id = DenseQp2dResult::kNone;
    for (int c = 0; c < 2; ++c) {
      if (std::abs(d[c]) <= opt.parallel_tolerance) {
        const double excess = std::abs(p0[c]) - box[c];
        if (excess > opt.empty_interval_tolerance * (1.0 + box[c])) return false;
        continue;
      }
      const double t_plus = (box[c] - p0[c]) / d[c];    // side +c
      const double t_minus = (-box[c] - p0[c]) / d[c];  // side −c
      if (d[c] > 0.0) {
        if (t_plus < hi) hi = t_plus, hi_id = -1 - 2 * c;
        if (t_minus > lo) lo = t_minus, lo_id = -1 - (2 * c + 1);
      } else {
        if (t_minus < hi) hi = t_minus, hi_id = -1 - (2 * c + 1);
        if (t_plus > lo) lo = t_plus, lo_id = -1 - 2 * c;
      }
    }
    for (int j = 0; j < k; ++j) {
      const Eigen::Vector2d& aj = a[j];
      const double nj = aj.norm();
      const double bj = b[j] + shift * nj;
      const double denom = aj.dot(d);
      const double num = bj - aj.dot(p0);
      if (std::abs(denom) <= opt.parallel_tolerance * nj) {
        if (num < -opt.empty_interval_tolerance * (1.0 + std::abs(bj) + std::abs(aj.dot(p0)))) return false;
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
    x = (p0 + t * d).cwiseMax(-box).cwiseMin(box);
  }
  out.x = x;
  return true;
}

Eigen::Vector2d Normal(std::span<const Eigen::Vector2d> a, int id) { return id >= 0 ? a[id] : BoxNormal(-1 - id); }

// Multipliers of the active constraints and the KKT residual of `p` for the
// problem with the half-planes shifted by `shift`·‖a_k‖.
void FillKkt(const Eigen::Vector2d& u_nom, std::span<const Eigen::Vector2d> a, std::span<const double> b,
             const Eigen::Vector2d& box, double shift, const Point& p, DenseQp2dResult& r) {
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
    dual = std::max(0.0, -lambda) * n.norm();
  } else {
    const Eigen::Vector2d n1 = Normal(a, p.active[0]);
    const Eigen::Vector2d n2 = Normal(a, p.active[1]);
    const double det = n1.x() * n2.y() - n1.y() * n2.x();
    if (std::abs(det) > 1e-300) {
      const double l1 = (g.x() * n2.y() - g.y() * n2.x()) / det;
      const double l2 = (n1.x() * g.y() - n1.y() * g.x()) / det;
      stat = (g - l1 * n1 - l2 * n2).lpNorm<Eigen::Infinity>();
      dual = std::max(std::max(0.0, -l1) * n1.norm(), std::max(0.0, -l2) * n2.norm());
    } else {
      const double lambda = g.dot(n1) / n1.squaredNorm();
      stat = (g - lambda * n1).lpNorm<Eigen::Infinity>();
      dual = std::max(0.0, -lambda) * n1.norm();
    }
  }
  double viol = 0.0, viol_shifted = 0.0;
  for (int c = 0; c < 2; ++c) viol = std::max(viol, std::abs(p.x[c]) - box[c]);
  viol_shifted = viol;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double v = a[k].dot(p.x) - b[k];
    viol = std::max(viol, v);
    viol_shifted = std::max(viol_shifted, v - shift * a[k].norm());
  }
  r.max_violation = viol;
  r.kkt_residual = std::max({stat, dual, viol_shifted});
}

}  // namespace

inline DenseQp2dResult SolveDenseQp2d(const Eigen::Vector2d& u_nom, std::span<const Eigen::Vector2d> a,
                                      std::span<const double> b, const Eigen::Vector2d& box,
                                      const DenseQp2dOptions& options) noexcept {
  DenseQp2dResult r;
  const bool box_ok = box.allFinite() && box.minCoeff() >= 0.0;
  bool ok = box_ok && u_nom.allFinite() && a.size() == b.size();
  if (ok) {
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (!a[k].allFinite() || !std::isfinite(b[k]) || (a[k].squaredNorm() == 0.0 && b[k] < 0.0)) {
        ok = false;
        break;
      }
    }
  }
  if (!ok) {
    r.status = Status::kInvalidInput;
    if (box_ok && u_nom.allFinite()) {
      r.u = u_nom.cwiseMax(-box).cwiseMin(box);
    } else {
      r.u.setZero();
    }
    return r;
  }
  Point p;
  if (Project(u_nom, a, b, box, 0.0, options, p)) {
    FillKkt(u_nom, a, b, box, 0.0, p, r);
    r.status = Status::kSolved;
    return r;
  }
  // Fallback: smallest uniform slack s on the normalised half-planes, box hard.
  double lo = 0.0, hi = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double nk = a[k].norm();
    if (nk == 0.0) continue;
    const double worst = (std::abs(a[k].x()) * box.x() + std::abs(a[k].y()) * box.y() - b[k]) / nk;
    hi = std::max(hi, worst);
  }
  hi = hi * (1.0 + 1e-15) + 1e-300;  // the whole box is feasible at `hi`
  for (int it = 0; it < options.fallback_max_bisections && hi - lo > options.fallback_tolerance * (1.0 + hi); ++it) {
    const double mid = 0.5 * (lo + hi);
    Point trial;
    if (Project(u_nom, a, b, box, mid, options, trial)) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  if (!Project(u_nom, a, b, box, hi, options, p)) {
    // Cannot happen mathematically (the box is feasible at the initial hi);
    // keep the input safe-by-construction: the box-clamped nominal.
    r.status = Status::kNumericalFailure;
    r.u = u_nom.cwiseMax(-box).cwiseMin(box);
    r.fell_back = true;
    return r;
  }
  FillKkt(u_nom, a, b, box, hi, p, r);
  r.status = Status::kPrimalInfeasible;
  r.fell_back = true;
  r.slack = hi;
  return r;
}

}  // namespace concord::bench::seidel_reference
