#include "concord/online/single_integrator_barrier.h"

#include <algorithm>
#include <cmath>

#include "concord/models/options_check.h"

namespace concord::online {

Status SingleIntegratorBarrierOptions::Validate(std::string* why) const {
  models::OptionsCheck check("SingleIntegratorBarrierOptions", why);
  check.Positive("barrier_gain", barrier_gain)
      .Positive("safety_radius_m", safety_radius_m)
      .Positive("magnitude_limit", magnitude_limit)
      .NonNegative("row_margin", row_margin)
      .IntAtLeast("max_passes", max_passes, 1);
  if (boundary) {
    const Eigen::Vector4d& b = boundary_points;
    // Built with += (GCC 12's -Wrestrict misfires on chains of operator+).
    std::string rule = "be [x_min, x_max, y_min, y_max] with x_max − x_min and y_max − y_min ≥ safety_radius_m (";
    rule += models::OptionsCheck::Format(safety_radius_m);
    rule += ")";
    std::string got = "[";
    for (int k = 0; k < 4; ++k) {
      got += models::OptionsCheck::Format(b[k]);
      got += k < 3 ? ", " : "]";
    }
    check.Rule(b.allFinite(), "boundary_points", "be finite", "a non-finite entry")
        .Rule(b[1] - b[0] >= safety_radius_m && b[3] - b[2] >= safety_radius_m, "boundary_points", rule, got)
        .Positive("boundary_gain_factor", boundary_gain_factor);
  }
  std::string inner;
  check.Nested("qp", qp.Validate(&inner), inner);
  return check.status();
}

SingleIntegratorBarrierCertificate::SingleIntegratorBarrierCertificate() = default;
SingleIntegratorBarrierCertificate::~SingleIntegratorBarrierCertificate() = default;

double SingleIntegratorBarrierCertificate::ReachRadius(double gamma, double r, double max_input_norm) {
  const double U = std::max(0.0, max_input_norm);
  // g(d) = γ(d² − r²)³ − 4dU is negative at d = r and convex above it: one root.
  auto g = [&](double d) {
    const double h = d * d - r * r;
    return gamma * h * h * h - 4.0 * d * U;
  };
  if (U == 0.0) return r;
  double lo = r, hi = 2.0 * r;
  while (g(hi) < 0.0) lo = hi, hi *= 2.0;
  for (int k = 0; k < 200 && hi - lo > 1e-15 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < 0.0 ? lo : hi) = mid;
  }
  return hi;
}

ZbfQpOptions SingleIntegratorBarrierCertificate::RowOptions(double radius, double box) const {
  const SingleIntegratorBarrierOptions& o = options_;
  ZbfQpOptions z;
  z.model = ZbfAgentModel::kSingleIntegrator;
  z.safety_distance_m = o.safety_radius_m;
  z.gamma = o.barrier_gain;
  z.alpha.assign(static_cast<std::size_t>(std::max(1, n_)), box);
  z.sensing_radius_m = radius;
  z.enforce_velocity_limits = false;
  z.repair = o.repair;
  if (o.boundary) {
    const Eigen::Vector4d& b = o.boundary_points;  // y ≤ y_max, −y ≤ −y_min, x ≤ x_max, −x ≤ −x_min (rps' order)
    z.walls = {{Eigen::Vector2d(0.0, 1.0), b[3]},
               {Eigen::Vector2d(0.0, -1.0), -b[2]},
               {Eigen::Vector2d(1.0, 0.0), b[1]},
               {Eigen::Vector2d(-1.0, 0.0), -b[0]}};
    z.wall_gain = o.boundary_gain_factor * o.barrier_gain;
    z.wall_margin_m = 0.5 * o.safety_radius_m;
  }
  return z;
}

Status SingleIntegratorBarrierCertificate::Setup(int num_agents, const SingleIntegratorBarrierOptions& options,
                                                 std::string* why) {
  set_up_ = false;
  if (num_agents < 0) {
    if (why != nullptr)
      *why = "SingleIntegratorBarrierCertificate::Setup expects N ≥ 0 agents, got " + std::to_string(num_agents);
    return Status::kInvalidInput;
  }
  if (options.Validate(why) != Status::kSolved) return Status::kInvalidInput;
  options_ = options;
  n_ = num_agents;
  rows_radius_ = -1.0;
  solver_ = std::make_unique<SparseQpSolver>(options.qp);
  clipped_.assign(n_, Eigen::Vector2d::Zero());
  zeros_.assign(n_, Eigen::Vector2d::Zero());
  if (options.mode == BarrierMode::kDistributed && n_ > 0) {
    const double box = 2.0 * options.magnitude_limit;
    const double radius = ReachRadius(options.barrier_gain, options.safety_radius_m, std::sqrt(2.0) * box);
    if (distributed_.Setup(n_, RowOptions(radius, box)) != Status::kSolved || !SetRadius(radius)) {
      if (why != nullptr) *why = distributed_.message();
      return Status::kInvalidInput;
    }
  }
  set_up_ = true;
  return Status::kSolved;
}

bool SingleIntegratorBarrierCertificate::SetRadius(double radius) {
  if (radius == rows_radius_) return true;
  const double box = options_.mode == BarrierMode::kDistributed ? 2.0 * options_.magnitude_limit
                                                                : std::numeric_limits<double>::infinity();
  if (rows_.Setup(n_, RowOptions(radius, box), nullptr) != Status::kSolved) return false;
  rows_radius_ = radius;
  return true;
}

Status SingleIntegratorBarrierCertificate::Apply(std::span<const Eigen::Vector2d> dxi,
                                                 std::span<const Eigen::Vector2d> x, std::span<Eigen::Vector2d> u) {
  SingleIntegratorBarrierDiagnostics& d = diagnostics_;
  d = SingleIntegratorBarrierDiagnostics{};
  d.num_agents = n_;
  const std::size_t n = static_cast<std::size_t>(n_);
  bool ok = set_up_ && dxi.size() == n && x.size() == n && u.size() == n;
  for (std::size_t i = 0; ok && i < n; ++i) ok = dxi[i].allFinite() && x[i].allFinite();
  // 1. The scaling to magnitude_limit (rps: dxi[:, k] *= m / ‖dxi[:, k]‖ where ‖dxi[:, k]‖ > m).
  for (std::size_t i = 0; i < std::min(n, dxi.size()); ++i) {
    const double norm = dxi[i].norm();
    const bool clip = norm > options_.magnitude_limit;
    clipped_[i] = clip ? Eigen::Vector2d(dxi[i] * (options_.magnitude_limit / norm)) : dxi[i];
    d.clipped += clip;
  }
  if (!ok) {
    for (std::size_t i = 0; i < u.size(); ++i)
      u[i] = i < n && i < dxi.size() && clipped_[i].allFinite() ? clipped_[i] : Eigen::Vector2d::Zero();
    d.status = Status::kInvalidInput;
    d.message = set_up_ ? "expects dxi, x and u of N = " + std::to_string(n_) + " finite columns each" : "not set up";
    return d.status;
  }
  if (n_ == 0) return d.status = Status::kSolved;
  d.status = options_.mode == BarrierMode::kCentralized ? Centralized(x, u) : Distributed(x, u);
  Check(x, u);
  for (int i = 0; i < n_; ++i) d.objective += (u[i] - clipped_[i]).squaredNorm();
  return d.status;
}

Status SingleIntegratorBarrierCertificate::Centralized(std::span<const Eigen::Vector2d> x,
                                                       std::span<Eigen::Vector2d> u) {
  SingleIntegratorBarrierDiagnostics& d = diagnostics_;
  const SingleIntegratorBarrierOptions& o = options_;
  double U = 0.0;
  for (const Eigen::Vector2d& c : clipped_) U = std::max(U, c.norm());
  // The farthest apart two agents can be: beyond it, "every pair".
  Eigen::Vector2d lo = x[0], hi = x[0];
  for (const Eigen::Vector2d& p : x) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double all_pairs = (hi - lo).norm() * (1.0 + 1e-9) + o.safety_radius_m;
  SparseQpProblem qp;
  SparseQpResult r;
  for (int pass = 0; pass <= o.max_passes; ++pass) {
    // 1 % beyond R(U): the pairs there hold with room for rounding.
    double radius = 1.01 * ReachRadius(o.barrier_gain, o.safety_radius_m, U);
    if (pass == o.max_passes || radius >= all_pairs) radius = all_pairs;
    if (!SetRadius(radius) || !rows_.Prepare(x, zeros_)) {
      d.message = "the neighbour grid cannot hold these positions";
      for (int i = 0; i < n_; ++i) u[i] = clipped_[i];
      return Status::kInvalidInput;
    }
    d.reach_radius_m = radius;
    rows_.CentralizedQp(x, zeros_, clipped_, qp);
    for (Eigen::Index k = 0; k < qp.u.size(); ++k)  // every row is a safety row (no bounds: no box)
      if (std::isfinite(qp.u[k])) qp.u[k] -= o.row_margin * (1.0 + std::abs(qp.u[k]));
    r = solver_->Solve(qp);
    ++d.passes;
    d.qp_iterations += r.iterations;
    if (r.x.size() == 2 * n_) {
      for (int i = 0; i < n_; ++i) u[i] = r.x.segment<2>(2 * i);
    } else {
      for (int i = 0; i < n_; ++i) u[i] = clipped_[i];
    }
    double U_out = 0.0;
    for (int i = 0; i < n_; ++i) U_out = std::max(U_out, u[i].norm());
    if (r.status != Status::kSolved || U_out <= U || radius == all_pairs) break;
    U = U_out;
  }
  d.message = r.message;
  return r.status;
}

Status SingleIntegratorBarrierCertificate::Distributed(std::span<const Eigen::Vector2d> x,
                                                       std::span<Eigen::Vector2d> u) {
  SingleIntegratorBarrierDiagnostics& d = diagnostics_;
  const Status s = distributed_.Step(x, zeros_, clipped_, u);
  const ZbfStepStats& st = distributed_.stats();
  d.reach_radius_m = rows_radius_;
  d.infeasible = st.infeasible;
  d.repaired = st.repaired;
  d.fallbacks = st.fallbacks;
  d.message = s == Status::kSolved ? "" : distributed_.message();
  if (s == Status::kPrimalInfeasible)
    d.message = std::to_string(st.fallbacks) + " agents on the minimal-slack fallback";
  return s;
}

void SingleIntegratorBarrierCertificate::Check(std::span<const Eigen::Vector2d> x, std::span<const Eigen::Vector2d> u) {
  SingleIntegratorBarrierDiagnostics& d = diagnostics_;
  if (!rows_.Prepare(x, zeros_)) return;
  std::vector<Eigen::Triplet<double>> t;
  std::vector<double> lower, upper;
  const int m = rows_.CentralizedRows(x, zeros_, t, lower, upper);
  std::vector<double> lhs(m, 0.0), scale(m, 0.0);
  std::vector<int> entries(m, 0);
  for (const Eigen::Triplet<double>& e : t) {
    const int i = e.col() / 2, c = e.col() % 2;
    lhs[e.row()] += e.value() * u[i][c];
    scale[e.row()] += std::abs(e.value()) * (std::abs(u[i][c]) + std::abs(clipped_[i][c]));
    ++entries[e.row()];
  }
  const double wall_gain = options_.boundary_gain_factor * options_.barrier_gain;
  for (int k = 0; k < m; ++k) {
    if (std::isfinite(lower[k])) continue;  // a box row (distributed mode)
    const bool pair = entries[k] == 4;
    // b = γh³/2 (pairs), k_w h³ (walls): h from b.
    const double h = std::cbrt(pair ? 2.0 * upper[k] / options_.barrier_gain : upper[k] / wall_gain);
    if (pair) {
      ++d.pair_rows;
      d.min_barrier = std::min(d.min_barrier, h);
    } else {
      ++d.wall_rows;
      d.min_wall_barrier = std::min(d.min_wall_barrier, h);
    }
    // In rps' units: its pair rows are twice these (−2Δpᵀ(u_i − u_j) ≤ γh³).
    const double excess = (pair ? 2.0 : 1.0) * (lhs[k] - upper[k]);
    d.max_violation = std::max(d.max_violation, excess);
    d.min_slack = std::min(d.min_slack, -excess);
    // Beyond the rounding of a double-precision solve of the row at the data's scale.
    const double rounding =
        16.0 * std::numeric_limits<double>::epsilon() * (pair ? 2.0 : 1.0) * (std::abs(upper[k]) + scale[k]);
    if (excess > rounding) ++d.violations;
  }
}

}  // namespace concord::online
