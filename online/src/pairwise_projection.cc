#include "concord/online/pairwise_projection.h"

#include <algorithm>
#include <cmath>

#include "concord/models/options_check.h"

namespace concord::online {

namespace {

// Unknowns touched by a row (2 or 4) and their coefficients.
int RowEntries(const PairwiseRow& r, int idx[4], double coef[4]) noexcept {
  idx[0] = 2 * r.i, idx[1] = 2 * r.i + 1, coef[0] = r.a.x(), coef[1] = r.a.y();
  if (r.j < 0) return 2;
  idx[2] = 2 * r.j, idx[3] = 2 * r.j + 1, coef[2] = r.c.x(), coef[3] = r.c.y();
  return 4;
}

double RowDot(const PairwiseRow& r, const Eigen::VectorXd& x) noexcept {
  double s = r.a.x() * x[2 * r.i] + r.a.y() * x[2 * r.i + 1];
  if (r.j >= 0) s += r.c.x() * x[2 * r.j] + r.c.y() * x[2 * r.j + 1];
  return s;
}

void RowAxpy(const PairwiseRow& r, double alpha, Eigen::VectorXd& x) noexcept {
  x[2 * r.i] += alpha * r.a.x();
  x[2 * r.i + 1] += alpha * r.a.y();
  if (r.j >= 0) x[2 * r.j] += alpha * r.c.x(), x[2 * r.j + 1] += alpha * r.c.y();
}

// Largest step in (0, 1] keeping v + step·dv > 0.
double StepToBoundary(const Eigen::VectorXd& v, const Eigen::VectorXd& dv, int m) noexcept {
  double step = 1.0;
  for (int k = 0; k < m; ++k)
    if (dv[k] < 0.0) step = std::min(step, -v[k] / dv[k]);
  return step;
}

}  // namespace

Status PairwiseProjectionOptions::Validate(std::string* why) const {
  return models::OptionsCheck("PairwiseProjectionOptions", why)
      .IntAtLeast("max_iterations", max_iterations, 1)
      .NonNegative("margin", margin)
      .Positive("tolerance", tolerance)
      .NonNegative("rounding_tolerance", rounding_tolerance)
      .InRange("step_fraction", step_fraction, 0.0, false, 1.0, false)
      .status();
}

Status PairwiseProjector::Setup(int max_agents, int max_rows, const PairwiseProjectionOptions& options,
                                std::string* why) {
  set_up_ = false;
  max_agents_ = max_rows_ = 0;
  if (options.Validate(why) != Status::kSolved) return Status::kInvalidInput;
  if (max_agents < 0 || max_rows < 0) {
    if (why != nullptr)
      *why = "PairwiseProjector::Setup expects max_agents ≥ 0 and max_rows ≥ 0, got " + std::to_string(max_agents) +
             " and " + std::to_string(max_rows);
    return Status::kInvalidInput;
  }
  options_ = options;
  max_agents_ = max_agents;
  max_rows_ = max_rows;
  const int n = 2 * max_agents_;
  h_.setZero(n, n);
  first_.assign(static_cast<std::size_t>(n), 0);
  for (Eigen::VectorXd* v : {&x_, &dx_, &rhs_, &rd_}) v->setZero(n);
  for (Eigen::VectorXd* v : {&s_, &z_, &b_, &rp_, &ds_, &dz_, &w_, &rc_, &ds_aff_, &dz_aff_}) v->setZero(max_rows_);
  set_up_ = true;
  return Status::kSolved;
}

PairwiseProjectionResult PairwiseProjector::Solve(std::span<const Eigen::Vector2d> u_nominal,
                                                  std::span<const PairwiseRow> rows,
                                                  std::span<Eigen::Vector2d> u) noexcept {
  const PairwiseProjectionOptions& o = options_;
  PairwiseProjectionResult res;
  const int agents = static_cast<int>(u_nominal.size());
  const int n = 2 * agents, m = static_cast<int>(rows.size());
  auto invalid = [&] {
    res.status = Status::kInvalidInput;
    return res;
  };
  if (!set_up_ || u.size() != u_nominal.size() || agents > max_agents_ || m > max_rows_) return invalid();
  double b_scale = 0.0, x_scale = 0.0;
  for (int k = 0; k < m; ++k) {
    const PairwiseRow& r = rows[k];
    const bool second = r.j >= 0;
    if (r.i < 0 || r.i >= agents || r.j >= agents || r.j == r.i || !r.a.allFinite() || !std::isfinite(r.b) ||
        (second && !r.c.allFinite()) || r.a.squaredNorm() + (second ? r.c.squaredNorm() : 0.0) == 0.0)
      return invalid();
    b_[k] = r.tighten ? r.b - o.margin * (1.0 + std::abs(r.b)) : r.b;
    b_scale = std::max(b_scale, std::abs(r.b));
  }
  for (int k = 0; k < agents; ++k) {
    if (!u_nominal[k].allFinite()) return invalid();
    x_.segment<2>(2 * k) = u_nominal[k];
    x_scale = std::max(x_scale, u_nominal[k].lpNorm<Eigen::Infinity>());
  }
  if (m == 0) {
    for (int k = 0; k < agents; ++k) u[k] = u_nominal[k];
    res.status = Status::kSolved;
    return res;
  }
  auto nominal = [&](int k) { return u_nominal[k / 2][k % 2]; };
  for (int r = 0; r < n; ++r) first_[r] = r;
  for (int k = 0; k < m; ++k) {
    int idx[4];
    double coef[4];
    const int e = RowEntries(rows[k], idx, coef);
    for (int p = 0; p < e; ++p)
      for (int q = 0; q < e; ++q) first_[idx[p]] = std::min(first_[idx[p]], idx[q]);
  }
  // Cholesky fills only within each row's envelope first_[r] … r.
  for (int k = 0; k < m; ++k) {
    s_[k] = std::max(b_[k] - RowDot(rows[k], x_), 1.0);
    z_[k] = 1.0;
  }
  // One Newton direction for the complementarity right-hand side rc_ (the
  // factor of h_ is current): (I + MᵀWM)Δx = −r_d − Mᵀ(W r_p + S⁻¹ r_c),
  // Δz = W(MΔx + r_p) + S⁻¹r_c, Δs = (r_c − SΔz)/z.
  auto direction = [&] {
    rhs_.head(n) = -rd_.head(n);
    for (int k = 0; k < m; ++k) RowAxpy(rows[k], -(w_[k] * rp_[k] + rc_[k] / s_[k]), rhs_);
    for (int r = 0; r < n; ++r) {  // L y = rhs, within the envelope
      const int f = first_[r];
      double v = rhs_[r];
      for (int c = f; c < r; ++c) v -= h_(r, c) * rhs_[c];
      rhs_[r] = v / h_(r, r);
    }
    for (int r = n - 1; r >= 0; --r) {  // Lᵀ Δx = y, column by column
      dx_[r] = rhs_[r] / h_(r, r);
      for (int c = first_[r]; c < r; ++c) rhs_[c] -= h_(r, c) * dx_[r];
    }
    for (int k = 0; k < m; ++k) {
      dz_[k] = w_[k] * (RowDot(rows[k], dx_) + rp_[k]) + rc_[k] / s_[k];
      ds_[k] = (rc_[k] - s_[k] * dz_[k]) / z_[k];
    }
  };
  bool converged = false, broke_down = false;
  for (res.iterations = 0; res.iterations < o.max_iterations; ++res.iterations) {
    double rd_norm = 0.0, rp_norm = 0.0, mu = 0.0;
    for (int k = 0; k < n; ++k) rd_[k] = x_[k] - nominal(k);
    for (int k = 0; k < m; ++k) {
      RowAxpy(rows[k], z_[k], rd_);
      rp_[k] = RowDot(rows[k], x_) + s_[k] - b_[k];
      rp_norm = std::max(rp_norm, std::abs(rp_[k]));
      mu += s_[k] * z_[k];
    }
    for (int k = 0; k < n; ++k) rd_norm = std::max(rd_norm, std::abs(rd_[k]));
    mu = m > 0 ? mu / m : 0.0;
    if (rd_norm <= o.tolerance * (1.0 + x_scale) && rp_norm <= o.tolerance * (1.0 + b_scale) && mu <= o.tolerance) {
      converged = true;
      break;
    }
    // Reduced matrix I + Σ w_r m_r m_rᵀ (lower triangle) and its Cholesky factor.
    // Reduced matrix I + Σ w_r m_r m_rᵀ (lower triangle, row-major, only the
    // envelope first_[r] … r of each row) and its Cholesky factor in place.
    // The envelope is the profile of the rows' couplings; with the agents in
    // breadth-first order (as ZbfQpController passes them) it is narrow.
    for (int r = 0; r < n; ++r) h_.row(r).segment(first_[r], r - first_[r] + 1).setZero(), h_(r, r) = 1.0;
    for (int k = 0; k < m; ++k) {
      w_[k] = z_[k] / s_[k];
      int idx[4];
      double coef[4];
      const int e = RowEntries(rows[k], idx, coef);
      for (int p = 0; p < e; ++p)
        for (int q = 0; q < e; ++q)
          if (idx[p] >= idx[q]) h_(idx[p], idx[q]) += w_[k] * coef[p] * coef[q];
    }
    for (int r = 0; r < n && !broke_down; ++r) {
      const int fr = first_[r];
      for (int c = fr; c < r; ++c) {
        const int k0 = std::max(fr, first_[c]);
        double v = h_(r, c);
        for (int k = k0; k < c; ++k) v -= h_(r, k) * h_(c, k);
        h_(r, c) = v / h_(c, c);
      }
      double d = h_(r, r);
      for (int k = fr; k < r; ++k) d -= h_(r, k) * h_(r, k);
      if (!(d > 0.0) || !std::isfinite(d)) {
        broke_down = true;
        break;
      }
      h_(r, r) = std::sqrt(d);
    }
    if (broke_down) break;
    // Mehrotra predictor (affine scaling), then the centred corrector.
    for (int k = 0; k < m; ++k) rc_[k] = -s_[k] * z_[k];
    direction();
    const double step_aff = std::min(StepToBoundary(s_, ds_, m), StepToBoundary(z_, dz_, m));
    double mu_aff = 0.0;
    for (int k = 0; k < m; ++k) {
      mu_aff += (s_[k] + step_aff * ds_[k]) * (z_[k] + step_aff * dz_[k]);
      ds_aff_[k] = ds_[k], dz_aff_[k] = dz_[k];
    }
    mu_aff /= m;
    const double sigma = std::pow(mu_aff / mu, 3.0);
    for (int k = 0; k < m; ++k) rc_[k] = -s_[k] * z_[k] - ds_aff_[k] * dz_aff_[k] + sigma * mu;
    direction();
    const double step =
        std::min(1.0, o.step_fraction * std::min(StepToBoundary(s_, ds_, m), StepToBoundary(z_, dz_, m)));
    if (!(dx_.head(n).allFinite() && ds_.head(m).allFinite() && dz_.head(m).allFinite())) {
      broke_down = true;
      break;
    }
    x_.head(n) += step * dx_.head(n);
    s_.head(m) += step * ds_.head(m);
    z_.head(m) += step * dz_.head(m);
  }
  for (int k = 0; k < agents; ++k) u[k] = x_.segment<2>(2 * k);
  res.max_violation = res.max_violation_untightened = -INFINITY;
  bool feasible = true;
  for (int k = 0; k < m; ++k) {
    const PairwiseRow& r = rows[k];
    const double excess = RowDot(r, x_) - r.b;
    if (r.tighten) {
      res.max_violation = std::max(res.max_violation, excess);
      feasible = feasible && excess <= 0.0;
    } else {
      res.max_violation_untightened = std::max(res.max_violation_untightened, excess);
      feasible = feasible && excess <= o.rounding_tolerance * (1.0 + std::abs(r.b));
    }
  }
  if (!feasible) {
    res.status = converged || broke_down ? Status::kNumericalFailure : Status::kIterationLimit;
  } else {
    res.status = converged ? Status::kSolved : Status::kSolvedInaccurate;
  }
  return res;
}

}  // namespace concord::online
