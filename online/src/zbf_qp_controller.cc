#include "concord/online/zbf_qp_controller.h"

#include <algorithm>
#include <cmath>

#include "concord/online/zbf.h"

namespace concord::online {

Status ZbfQpController::Setup(int num_agents, const ZbfQpOptions& o) {
  set_up_ = false;
  auto fail = [&](std::string why) {
    message_ = "ZbfQpOptions: " + std::move(why);
    return Status::kInvalidInput;
  };
  if (num_agents < 1) return fail("expects at least one agent, got " + std::to_string(num_agents));
  const std::size_t n = static_cast<std::size_t>(num_agents);
  if (!(o.safety_distance_m > 0.0) || !std::isfinite(o.safety_distance_m))
    return fail("safety_distance_m must be finite and > 0, got " + std::to_string(o.safety_distance_m));
  if (!(o.gamma > 0.0) || !std::isfinite(o.gamma))
    return fail("gamma must be finite and > 0, got " + std::to_string(o.gamma));
  if (o.alpha.size() != n)
    return fail("expects alpha of size " + std::to_string(n) + ", got " + std::to_string(o.alpha.size()));
  if (o.beta.size() != n)
    return fail("expects beta of size " + std::to_string(n) + ", got " + std::to_string(o.beta.size()));
  for (std::size_t i = 0; i < n; ++i) {
    if (!(o.alpha[i] > 0.0) || !std::isfinite(o.alpha[i]))
      return fail("alpha[" + std::to_string(i) + "] must be finite and > 0, got " + std::to_string(o.alpha[i]));
    if (!(o.beta[i] > 0.0) || !std::isfinite(o.beta[i]))
      return fail("beta[" + std::to_string(i) + "] must be finite and > 0, got " + std::to_string(o.beta[i]));
  }
  if (!(o.sensing_radius_m >= 0.0) || !std::isfinite(o.sensing_radius_m))
    return fail("sensing_radius_m must be finite and ≥ 0, got " + std::to_string(o.sensing_radius_m));
  if (o.enforce_velocity_limits &&
      (!(o.velocity_barrier_gain_per_s > 0.0) || !std::isfinite(o.velocity_barrier_gain_per_s)))
    return fail("velocity_barrier_gain_per_s must be finite and > 0, got " +
                std::to_string(o.velocity_barrier_gain_per_s));
  if (!(o.min_gap_m > 0.0)) return fail("min_gap_m must be > 0");
  if (o.repair == ZbfRepair::kNeighbourhood) {
    if (o.repair_hops < 0 || o.repair_max_hops < o.repair_hops)
      return fail("repair_hops must be ≥ 0 and ≤ repair_max_hops, got " + std::to_string(o.repair_hops) + " and " +
                  std::to_string(o.repair_max_hops));
    if (o.repair_max_agents < 1 || o.repair_max_rows < 1)
      return fail("repair_max_agents and repair_max_rows must be ≥ 1");
    const PairwiseProjectionOptions& r = o.repair_solver;
    if (r.max_iterations < 1 || !(r.margin >= 0.0) || !(r.tolerance > 0.0) ||
        !(r.step_fraction > 0.0 && r.step_fraction < 1.0))
      return fail("repair_solver needs max_iterations ≥ 1, margin ≥ 0, tolerance > 0 and step_fraction in (0, 1)");
  }
  for (std::size_t k = 0; k < o.obstacles.size(); ++k) {
    if (!o.obstacles[k].centre.allFinite() || !(o.obstacles[k].radius_m >= 0.0) ||
        !std::isfinite(o.obstacles[k].radius_m))
      return fail("obstacles[" + std::to_string(k) + "] needs a finite centre and a finite radius ≥ 0");
  }
  const double alpha_min = *std::min_element(o.alpha.begin(), o.alpha.end());
  const double beta_max = *std::max_element(o.beta.begin(), o.beta.end());
  radius_.assign(n, 0.0);
  corrected_radius_.assign(n, 0.0);
  obstacle_radius_.assign(n, 0.0);
  max_radius_ = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    corrected_radius_[i] = NeighbourRadius(o.safety_distance_m, o.alpha[i], alpha_min, o.beta[i], beta_max, o.gamma);
    // Obstacles: (6.23) with α_j = 0 and β_j = 0 (they neither brake nor move).
    const double obstacle_corrected = NeighbourRadius(o.safety_distance_m, o.alpha[i], 0.0, o.beta[i], 0.0, o.gamma);
    if (o.sensing_radius_m > 0.0) {
      if (o.sensing_radius_m < corrected_radius_[i] && !o.allow_short_radius)
        return fail("sensing_radius_m " + std::to_string(o.sensing_radius_m) +
                    " is below the corrected (6.23) neighbour radius " + std::to_string(corrected_radius_[i]) +
                    " of agent " + std::to_string(i) + " (set allow_short_radius to accept it)");
      radius_[i] = o.sensing_radius_m;
      obstacle_radius_[i] = std::max(o.sensing_radius_m, o.allow_short_radius ? 0.0 : obstacle_corrected);
    } else {
      radius_[i] = corrected_radius_[i];
      obstacle_radius_[i] = obstacle_corrected;
    }
    max_radius_ = std::max(max_radius_, radius_[i]);
  }
  if (!grid_.Setup(num_agents, max_radius_)) return fail("neighbour grid setup failed");
  const std::size_t capacity = n + o.obstacles.size() + 4;
  rows_a_.assign(capacity, Eigen::Vector2d::Zero());
  rows_b_.assign(capacity, 0.0);
  fell_back_.assign(n, 0);
  box_only_.assign(n, 0);
  if (o.repair == ZbfRepair::kNeighbourhood) {
    const std::size_t ga = static_cast<std::size_t>(std::min(o.repair_max_agents, num_agents));
    hop_.assign(n, -1);
    label_.assign(n, -1);
    queue_.assign(n, 0);
    local_.assign(n, -1);
    group_.assign(n, 0);
    repair_rows_.assign(static_cast<std::size_t>(o.repair_max_rows), PairwiseRow{});
    projector_.Setup(static_cast<int>(ga), o.repair_max_rows);
    group_nominal_.assign(ga, Eigen::Vector2d::Zero());
    group_u_.assign(ga, Eigen::Vector2d::Zero());
  }
  options_ = o;
  n_ = num_agents;
  set_up_ = true;
  message_.clear();
  return Status::kSolved;
}

bool ZbfQpController::Check(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                            std::span<const Eigen::Vector2d> u_nominal, std::size_t nu) const noexcept {
  const std::size_t n = static_cast<std::size_t>(n_);
  if (!set_up_ || p.size() != n || v.size() != n || u_nominal.size() != n || nu != n) return false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!p[i].allFinite() || !v[i].allFinite() || !u_nominal[i].allFinite()) return false;
  }
  return true;
}

double ZbfQpController::PushCapacity(int i, const Eigen::Vector2d& dir,
                                     std::span<const Eigen::Vector2d> v) const noexcept {
  const ZbfQpOptions& o = options_;
  double c = 0.0;
  for (int k = 0; k < 2; ++k) {
    double reach = o.alpha[i];  // |u_k| ≤ α_i
    if (o.enforce_velocity_limits) {
      const double room = dir[k] >= 0.0 ? o.beta[i] - v[i][k] : o.beta[i] + v[i][k];
      reach = std::min(reach, o.velocity_barrier_gain_per_s * room);
    }
    c += std::abs(dir[k]) * std::max(0.0, reach);
  }
  return c;
}

void ZbfQpController::InputBounds(int i, int c, std::span<const Eigen::Vector2d> v, double& lo,
                                  double& hi) const noexcept {
  const ZbfQpOptions& o = options_;
  hi = o.alpha[i], lo = -o.alpha[i];  // the box ‖u_i‖∞ ≤ α_i
  if (o.enforce_velocity_limits) {
    hi = std::min(hi, o.velocity_barrier_gain_per_s * (o.beta[i] - v[i][c]));
    lo = std::max(lo, -o.velocity_barrier_gain_per_s * (o.beta[i] + v[i][c]));
  }
}

double ZbfQpController::Share(int i, int j, const ZbfPair& z, std::span<const Eigen::Vector2d> v) const noexcept {
  const ZbfQpOptions& o = options_;
  double share = o.alpha[i] / (o.alpha[i] + o.alpha[j]);  // (6.22)
  if (o.share_rule == ZbfShareRule::kCapacity && z.distance > 0.0 && !(box_only_[i] && box_only_[j])) {
    const Eigen::Vector2d away = z.dp / z.distance;  // pushes i away from j
    const double ci = PushCapacity(i, away, v), cj = PushCapacity(j, -away, v);
    if (ci + cj > 0.0) share = ci / (ci + cj);
  }
  return share;
}

int ZbfQpController::AgentRows(int i, std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v) noexcept {
  const ZbfQpOptions& o = options_;
  int rows = 0, neighbours = 0;
  const double ai = o.alpha[i];
  grid_.ForEachNeighbour(i, max_radius_, [&](int j, double d) {
    if (d > std::max(radius_[i], radius_[j])) return;
    const double asum = ai + o.alpha[j];
    const ZbfPair z = ComputeZbfPair(p[i], v[i], p[j], v[j], asum, o.safety_distance_m, o.gamma, o.min_gap_m);
    rows_a_[rows] = -z.dp;                    // Ā_ij = −Δp_ijᵀ (6.24)
    rows_b_[rows] = Share(i, j, z, v) * z.b;  // b̄_ij (6.22), split by the share rule
    ++rows;
    ++neighbours;
    stats_.min_barrier = std::min(stats_.min_barrier, z.h);
    stats_.min_clearance_m = std::min(stats_.min_clearance_m, z.distance - o.safety_distance_m);
    if (z.inside_margin) ++stats_.inside_margin;
  });
  stats_.pair_constraints += neighbours;
  stats_.max_neighbours = std::max(stats_.max_neighbours, neighbours);
  for (const CircularObstacle& ob : o.obstacles) {
    const double offset = o.safety_distance_m + ob.radius_m;
    const double d = (p[i] - ob.centre).norm();
    if (d - ob.radius_m > obstacle_radius_[i]) continue;
    const ZbfPair z = ComputeZbfPair(p[i], v[i], ob.centre, Eigen::Vector2d::Zero(), ai, offset, o.gamma, o.min_gap_m);
    rows_a_[rows] = -z.dp;
    rows_b_[rows] = z.b;  // α_o = 0: the robot takes the whole b_io
    ++rows;
    ++stats_.obstacle_constraints;
    stats_.min_barrier = std::min(stats_.min_barrier, z.h);
    stats_.min_clearance_m = std::min(stats_.min_clearance_m, z.distance - offset);
    if (z.inside_margin) ++stats_.inside_margin;
  }
  if (o.enforce_velocity_limits) {
    const double k = o.velocity_barrier_gain_per_s, beta = o.beta[i];
    for (int c = 0; c < 2; ++c) {
      Eigen::Vector2d e = Eigen::Vector2d::Zero();
      e[c] = 1.0;
      const double upper = k * (beta - v[i][c]);  // u_c ≤ k_v(β − v_c)
      const double lower = k * (beta + v[i][c]);  // −u_c ≤ k_v(β + v_c)
      if (upper < ai) rows_a_[rows] = e, rows_b_[rows] = upper, ++rows;
      if (lower < ai) rows_a_[rows] = -e, rows_b_[rows] = lower, ++rows;
    }
  }
  return rows;
}

Status ZbfQpController::Step(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                             std::span<const Eigen::Vector2d> u_nominal, std::span<Eigen::Vector2d> u) noexcept {
  stats_ = ZbfStepStats{};
  if (!Check(p, v, u_nominal, u.size()) || !grid_.Build(p)) {
    for (std::size_t i = 0; i < u.size(); ++i) {
      const bool ok = set_up_ && i < v.size() && i < static_cast<std::size_t>(n_) && v[i].allFinite();
      if (ok) {
        const double a = options_.alpha[i];
        u[i] = (-options_.velocity_barrier_gain_per_s * v[i]).cwiseMax(-a).cwiseMin(a);
      } else {
        u[i].setZero();
      }
    }
    return Status::kInvalidInput;
  }
  for (int i = 0; i < n_; ++i) {
    const ZbfQpOptions& o = options_;
    box_only_[i] = !o.enforce_velocity_limits ||
                   o.velocity_barrier_gain_per_s * (o.beta[i] - v[i].lpNorm<Eigen::Infinity>()) >= o.alpha[i];
  }
  for (int i = 0; i < n_; ++i) {
    const int rows = AgentRows(i, p, v);
    const double a = options_.alpha[i];
    const DenseQp2dResult r =
        SolveDenseQp2d(u_nominal[i], std::span<const Eigen::Vector2d>(rows_a_.data(), rows),
                       std::span<const double>(rows_b_.data(), rows), Eigen::Vector2d(a, a), options_.qp);
    u[i] = r.u;
    fell_back_[i] = r.status == Status::kSolved ? 0 : 1;
    if (r.status == Status::kSolved) {
      stats_.max_kkt_residual = std::max(stats_.max_kkt_residual, r.kkt_residual);
    } else {
      ++stats_.infeasible;
    }
  }
  stats_.fallbacks = stats_.infeasible;
  if (stats_.infeasible > 0 && options_.repair == ZbfRepair::kNeighbourhood) Repair(p, v, u_nominal, u);
  return stats_.fallbacks > 0 ? Status::kPrimalInfeasible : Status::kSolved;
}

bool ZbfQpController::SolveGroup(int size, std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                                 std::span<const Eigen::Vector2d> u_nominal, std::span<Eigen::Vector2d> u) noexcept {
  const ZbfQpOptions& o = options_;
  if (size > static_cast<int>(group_u_.size())) return false;
  for (int k = 0; k < size; ++k) local_[group_[k]] = k;
  const int capacity = static_cast<int>(repair_rows_.size());
  int rows = 0;
  bool overflow = false;
  auto add = [&](int li, int lj, const Eigen::Vector2d& a, const Eigen::Vector2d& c, double b) {
    if (rows == capacity) {
      overflow = true;
      return;
    }
    repair_rows_[rows++] = PairwiseRow{li, lj, a, c, b, true};
  };
  for (int k = 0; k < size && !overflow; ++k) {
    const int i = group_[k];
    const double ai = o.alpha[i];
    grid_.ForEachNeighbour(i, max_radius_, [&](int j, double d) {
      if (d > std::max(radius_[i], radius_[j])) return;
      const int lj = local_[j];
      if (lj >= 0 && j < i) return;  // the pair row was added from j's side
      const ZbfPair z =
          ComputeZbfPair(p[i], v[i], p[j], v[j], ai + o.alpha[j], o.safety_distance_m, o.gamma, o.min_gap_m);
      if (lj >= 0) {
        add(k, lj, -z.dp, z.dp, z.b);  // (6.19)–(6.21), the whole b_ij
      } else {
        add(k, -1, -z.dp, Eigen::Vector2d::Zero(), Share(i, j, z, v) * z.b);  // i's share; j meets the rest
      }
    });
    for (const CircularObstacle& ob : o.obstacles) {
      const double offset = o.safety_distance_m + ob.radius_m;
      if ((p[i] - ob.centre).norm() - ob.radius_m > obstacle_radius_[i]) continue;
      const ZbfPair z =
          ComputeZbfPair(p[i], v[i], ob.centre, Eigen::Vector2d::Zero(), ai, offset, o.gamma, o.min_gap_m);
      add(k, -1, -z.dp, Eigen::Vector2d::Zero(), z.b);
    }
    for (int c = 0; c < 2; ++c) {
      double lo = 0.0, upper = 0.0;
      InputBounds(i, c, v, lo, upper);
      const double lower = -lo;
      Eigen::Vector2d e = Eigen::Vector2d::Zero();
      e[c] = 1.0;
      add(k, -1, e, Eigen::Vector2d::Zero(), upper);
      repair_rows_[rows - 1].tighten = false;  // clamped exactly below
      add(k, -1, -e, Eigen::Vector2d::Zero(), lower);
      repair_rows_[rows - 1].tighten = false;
    }
    group_nominal_[k] = u_nominal[i];
  }
  bool ok = false;
  if (!overflow) {
    const PairwiseProjectionResult r =
        projector_.Solve(std::span<const Eigen::Vector2d>(group_nominal_.data(), size),
                         std::span<const PairwiseRow>(repair_rows_.data(), rows),
                         std::span<Eigen::Vector2d>(group_u_.data(), size), o.repair_solver);
    ++stats_.repair_groups;
    stats_.repair_max_group = std::max(stats_.repair_max_group, size);
    ok = r.status == Status::kSolved || r.status == Status::kSolvedInaccurate;
  }
  for (int k = 0; k < size; ++k) {
    const int i = group_[k];
    local_[i] = -1;
    if (!ok) continue;
    // The box and velocity rows hold to rounding (≤ 1e-12 relative); clamp to
    // them exactly. The change is far below the safety rows' margin.
    for (int c = 0; c < 2; ++c) {
      double lo = 0.0, hi = 0.0;
      InputBounds(i, c, v, lo, hi);
      group_u_[k][c] = std::min(std::max(group_u_[k][c], lo), hi);
    }
    u[i] = group_u_[k];
    if (fell_back_[i]) {
      fell_back_[i] = 0;
      ++stats_.repaired;
      --stats_.fallbacks;
    }
  }
  return ok;
}

void ZbfQpController::Repair(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                             std::span<const Eigen::Vector2d> u_nominal, std::span<Eigen::Vector2d> u) noexcept {
  const ZbfQpOptions& o = options_;
  auto linked = [&](int i, int j, double d) { return d <= std::max(radius_[i], radius_[j]); };
  int marked_before = -1;
  for (int hops = o.repair_hops; hops <= o.repair_max_hops && stats_.fallbacks > 0; ++hops) {
    // Multi-source breadth-first search from the agents still on the fallback.
    std::fill(hop_.begin(), hop_.end(), -1);
    int head = 0, tail = 0;
    for (int i = 0; i < n_; ++i)
      if (fell_back_[i]) hop_[i] = 0, queue_[tail++] = i;
    while (head < tail) {
      const int i = queue_[head++];
      if (hop_[i] == hops) continue;
      grid_.ForEachNeighbour(i, max_radius_, [&](int j, double d) {
        if (hop_[j] < 0 && linked(i, j, d)) hop_[j] = hop_[i] + 1, queue_[tail++] = j;
      });
    }
    if (tail == marked_before) break;  // one more hop reaches no new agent: the same groups again
    marked_before = tail;
    // Connected components of the marked agents; one joint QP each, only for
    // components that still contain an agent on the fallback.
    std::fill(label_.begin(), label_.end(), -1);
    for (int s = 0; s < n_; ++s) {
      if (hop_[s] < 0 || label_[s] >= 0) continue;
      int size = 0, scan = 0;
      bool needs = false;
      label_[s] = s;
      group_[size++] = s;
      while (scan < size) {
        const int i = group_[scan++];
        needs = needs || fell_back_[i];
        grid_.ForEachNeighbour(i, max_radius_, [&](int j, double d) {
          if (hop_[j] >= 0 && label_[j] < 0 && linked(i, j, d)) label_[j] = s, group_[size++] = j;
        });
      }
      if (needs) SolveGroup(size, p, v, u_nominal, u);
    }
  }
}

int ZbfQpController::AgentConstraints(int i, std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                                      std::span<const Eigen::Vector2d>& a, std::span<const double>& b) noexcept {
  a = {};
  b = {};
  if (!set_up_ || i < 0 || i >= n_ || p.size() != static_cast<std::size_t>(n_) ||
      v.size() != static_cast<std::size_t>(n_))
    return 0;
  const ZbfStepStats saved = stats_;
  const int rows = AgentRows(i, p, v);
  stats_ = saved;
  a = std::span<const Eigen::Vector2d>(rows_a_.data(), rows);
  b = std::span<const double>(rows_b_.data(), rows);
  return rows;
}

bool ZbfQpController::AssembleCentralized(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                                          std::span<const Eigen::Vector2d> u_nominal, SparseQpProblem& qp) {
  if (!Check(p, v, u_nominal, static_cast<std::size_t>(n_)) || !grid_.Build(p)) return false;
  const ZbfQpOptions& o = options_;
  const int n = n_;
  std::vector<Eigen::Triplet<double>> t;
  std::vector<double> lo, up;
  const double inf = std::numeric_limits<double>::infinity();
  int row = 0;
  for (int i = 0; i < n; ++i) {
    grid_.ForEachNeighbour(i, max_radius_, [&](int j, double d) {
      if (j < i || d > std::max(radius_[i], radius_[j])) return;
      const ZbfPair z =
          ComputeZbfPair(p[i], v[i], p[j], v[j], o.alpha[i] + o.alpha[j], o.safety_distance_m, o.gamma, o.min_gap_m);
      // (6.20): A_ij = [… −Δp_ijᵀ (agent i) … Δp_ijᵀ (agent j) …]
      t.emplace_back(row, 2 * i, -z.dp.x());
      t.emplace_back(row, 2 * i + 1, -z.dp.y());
      t.emplace_back(row, 2 * j, z.dp.x());
      t.emplace_back(row, 2 * j + 1, z.dp.y());
      lo.push_back(-inf);
      up.push_back(z.b);
      ++row;
    });
  }
  for (int i = 0; i < n; ++i) {
    for (const CircularObstacle& ob : o.obstacles) {
      const double d = (p[i] - ob.centre).norm();
      if (d - ob.radius_m > obstacle_radius_[i]) continue;
      const ZbfPair z = ComputeZbfPair(p[i], v[i], ob.centre, Eigen::Vector2d::Zero(), o.alpha[i],
                                       o.safety_distance_m + ob.radius_m, o.gamma, o.min_gap_m);
      t.emplace_back(row, 2 * i, -z.dp.x());
      t.emplace_back(row, 2 * i + 1, -z.dp.y());
      lo.push_back(-inf);
      up.push_back(z.b);
      ++row;
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 2; ++c) {
      double l = 0.0, h = 0.0;
      InputBounds(i, c, v, l, h);
      t.emplace_back(row, 2 * i + c, 1.0);
      lo.push_back(l);
      up.push_back(h);
      ++row;
    }
  }
  qp.P.resize(2 * n, 2 * n);
  qp.P.setIdentity();
  qp.q.resize(2 * n);
  for (int i = 0; i < n; ++i) qp.q.segment<2>(2 * i) = -u_nominal[i];
  qp.r = 0.0;
  for (int i = 0; i < n; ++i) qp.r += 0.5 * u_nominal[i].squaredNorm();
  qp.A.resize(row, 2 * n);
  qp.A.setFromTriplets(t.begin(), t.end());
  qp.A.makeCompressed();
  qp.l = Eigen::Map<Eigen::VectorXd>(lo.data(), row);
  qp.u = Eigen::Map<Eigen::VectorXd>(up.data(), row);
  return true;
}

}  // namespace concord::online
