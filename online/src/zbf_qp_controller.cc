#include "concord/online/zbf_qp_controller.h"

#include <algorithm>
#include <cmath>

#include "concord/models/options_check.h"
#include "concord/online/zbf.h"
#include "internal/worker_pool.h"

namespace concord::online {

Status ZbfQpOptions::Validate(std::string* why) const {
  models::OptionsCheck check("ZbfQpOptions", why);
  const bool single = model == ZbfAgentModel::kSingleIntegrator;
  check.Positive("safety_distance_m", safety_distance_m)
      .Positive("gamma", gamma)
      .Rule(!alpha.empty(), "alpha", "have one entry per agent (at least one)", "an empty vector");
  if (!single)
    check.Rule(beta.size() == alpha.size(), "beta", "have the size of alpha (" + std::to_string(alpha.size()) + ")",
               "size " + std::to_string(beta.size()));
  check.PositiveEach("alpha", alpha);
  if (!single) check.PositiveEach("beta", beta);
  check.NonNegative("sensing_radius_m", sensing_radius_m)
      .Positive("min_gap_m", min_gap_m)
      .Rule(threads >= 1 && threads <= 256, "threads", "be in [1, 256]", std::to_string(threads));
  if (single) {
    check.Positive("sensing_radius_m", sensing_radius_m)
        .Rule(obstacles.empty(), "obstacles", "be empty with model kSingleIntegrator (walls are its static rows)",
              std::to_string(obstacles.size()) + " obstacles")
        .Rule(!enforce_velocity_limits, "enforce_velocity_limits",
              "be false with model kSingleIntegrator (its input is a velocity)", "true")
        .NonNegative("wall_margin_m", wall_margin_m);
    if (!walls.empty()) check.Positive("wall_gain", wall_gain);
    for (std::size_t k = 0; k < walls.size() && check.ok(); ++k) {
      const std::string field = "walls[" + std::to_string(k) + "]";
      std::string got = "(";  // += (GCC 12's -Wrestrict misfires on chains of operator+)
      got += models::OptionsCheck::Format(walls[k].normal.x());
      got += ", ";
      got += models::OptionsCheck::Format(walls[k].normal.y());
      got += ")";
      check
          .Rule(walls[k].normal.allFinite() && walls[k].normal.norm() > 0.0, field + ".normal",
                "be finite and non-zero", got)
          .Finite(field + ".offset_m", walls[k].offset_m);
    }
  } else {
    check.Rule(walls.empty(), "walls", "be empty with model kDoubleIntegrator",
               std::to_string(walls.size()) + " walls");
  }
  if (enforce_velocity_limits) check.Positive("velocity_barrier_gain_per_s", velocity_barrier_gain_per_s);
  for (std::size_t k = 0; k < obstacles.size() && check.ok(); ++k) {
    const std::string field = "obstacles[" + std::to_string(k) + "]";
    check.Rule(obstacles[k].centre.allFinite(), field + ".centre", "be finite", "a non-finite entry")
        .NonNegative(field + ".radius_m", obstacles[k].radius_m);
  }
  std::string inner;
  check.Nested("qp", qp.Validate(&inner), inner);
  if (repair == ZbfRepair::kNeighbourhood) {
    check.IntAtLeast("repair_hops", repair_hops, 0)
        .Rule(repair_max_hops >= repair_hops, "repair_max_hops",
              "be ≥ repair_hops (" + std::to_string(repair_hops) + ")", std::to_string(repair_max_hops))
        .IntAtLeast("repair_max_agents", repair_max_agents, 1)
        .IntAtLeast("repair_max_rows", repair_max_rows, 1)
        .Nested("repair_solver", repair_solver.Validate(&inner), inner);
  }
  if (check.ok() && sensing_radius_m > 0.0 && !allow_short_radius && !single) {
    // A radius below (6.23) cannot keep the guarantee (pairs can enter it already unsafe).
    const double alpha_min = *std::min_element(alpha.begin(), alpha.end());
    const double beta_max = *std::max_element(beta.begin(), beta.end());
    for (std::size_t i = 0; i < alpha.size() && check.ok(); ++i) {
      const double r = NeighbourRadius(safety_distance_m, alpha[i], alpha_min, beta[i], beta_max, gamma);
      check.Rule(sensing_radius_m >= r, "sensing_radius_m",
                 "be ≥ the corrected (6.23) neighbour radius " + models::OptionsCheck::Format(r) + " m of agent " +
                     std::to_string(i) + " (or set allow_short_radius)",
                 sensing_radius_m);
    }
  }
  return check.status();
}

ZbfQpController::ZbfQpController() : pool_(std::make_unique<internal::WorkerPool>()) {}
ZbfQpController::~ZbfQpController() = default;
ZbfQpController::ZbfQpController(ZbfQpController&&) noexcept = default;
ZbfQpController& ZbfQpController::operator=(ZbfQpController&&) noexcept = default;

Status ZbfQpController::Setup(int num_agents, const ZbfQpOptions& o) {
  set_up_ = false;
  message_.clear();
  if (num_agents < 1) {
    message_ = "ZbfQpController::Setup expects at least one agent, got " + std::to_string(num_agents);
    return Status::kInvalidInput;
  }
  if (o.Validate(&message_) != Status::kSolved) return Status::kInvalidInput;
  const std::size_t n = static_cast<std::size_t>(num_agents);
  if (o.alpha.size() != n) {
    message_ = "ZbfQpOptions.alpha must have one entry per agent (" + std::to_string(n) + "), got size " +
               std::to_string(o.alpha.size());
    return Status::kInvalidInput;
  }
  if (rows_.Setup(num_agents, o, &message_) != Status::kSolved) return Status::kInvalidInput;
  const std::size_t capacity = static_cast<std::size_t>(rows_.max_agent_rows());
  if (!pool_) pool_ = std::make_unique<internal::WorkerPool>();  // moved from
  if (!pool_->Start(o.threads)) {
    message_ = "ZbfQpController::Setup could not start " + std::to_string(o.threads) + " threads";
    return Status::kInvalidInput;
  }
  parts_.assign(static_cast<std::size_t>(o.threads), Part{});
  for (Part& part : parts_) {
    part.ax.assign(capacity, 0.0);
    part.ay.assign(capacity, 0.0);
    part.b.assign(capacity, 0.0);
    part.ids.assign(capacity, -1);
  }
  warm_neighbours_.assign(2 * n, -1);
  rows_a_.assign(capacity, Eigen::Vector2d::Zero());
  rows_b_.assign(capacity, 0.0);
  rows_ids_.assign(capacity, -1);
  rows_ids_count_ = 0;
  fell_back_.assign(n, 0);
  if (o.repair == ZbfRepair::kNeighbourhood) {
    const std::size_t ga = static_cast<std::size_t>(std::min(o.repair_max_agents, num_agents));
    hop_.assign(n, -1);
    label_.assign(n, -1);
    queue_.assign(n, 0);
    local_.assign(n, -1);
    group_.assign(n, 0);
    repair_rows_.assign(static_cast<std::size_t>(o.repair_max_rows), PairwiseRow{});
    if (projector_.Setup(static_cast<int>(ga), o.repair_max_rows, o.repair_solver, &message_) != Status::kSolved)
      return Status::kInvalidInput;
    group_nominal_.assign(ga, Eigen::Vector2d::Zero());
    group_u_.assign(ga, Eigen::Vector2d::Zero());
  }
  options_ = o;
  n_ = num_agents;
  set_up_ = true;
  return Status::kSolved;
}

bool ZbfQpController::Check(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                            std::span<const Eigen::Vector2d> u_nominal, std::size_t nu) const noexcept {
  const std::size_t n = static_cast<std::size_t>(n_);
  if (!set_up_ || !pool_ || p.size() != n || v.size() != n || u_nominal.size() != n || nu != n) return false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!p[i].allFinite() || !v[i].allFinite() || !u_nominal[i].allFinite()) return false;
  }
  return true;
}

void ZbfQpController::InputBounds(int i, int c, std::span<const Eigen::Vector2d> v, double& lo,
                                  double& hi) const noexcept {
  Eigen::Vector2d l, h;
  rows_.InputBounds(i, v, l, h);
  lo = l[c], hi = h[c];
}

Status ZbfQpController::Step(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                             std::span<const Eigen::Vector2d> u_nominal, std::span<Eigen::Vector2d> u) noexcept {
  stats_ = ZbfStepStats{};
  if (!Check(p, v, u_nominal, u.size()) || !rows_.Prepare(p, v)) {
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
  // Each agent's rows and QP (6.24), part by part (one part per thread).
  auto agents = [&](int begin, int end, int which) {
    Part& part = parts_[which];
    part.rows = ZbfRowStats{};
    part.max_kkt = 0.0;
    part.infeasible = 0;
    for (int i = begin; i < end; ++i) {
      const bool warm = options_.warm_start_active_set;
      const int rows = rows_.AgentRows(i, p, v, part.ax, part.ay, part.b, part.rows,
                                       warm ? std::span<int>(part.ids) : std::span<int>());
      const std::size_t m = static_cast<std::size_t>(rows);
      const HalfPlanes half_planes({part.ax.data(), m}, {part.ay.data(), m}, {part.b.data(), m});
      // The last step's rows of this agent, found again by neighbour.
      DenseQp2dHint hint;
      int* last = warm_neighbours_.data() + 2 * i;
      for (int h = 0; warm && h < 2 && last[h] >= 0; ++h) {
        const int* at = std::find(part.ids.data(), part.ids.data() + rows, last[h]);
        if (at == part.ids.data() + rows) break;
        hint.row[hint.count++] = static_cast<int>(at - part.ids.data());
      }
      DenseQp2dResult r;
      if (rows_.box_only(i)) {  // the bounds are the box: its symmetric form (same bits, a little cheaper)
        r = SolveDenseQp2d(u_nominal[i], half_planes, Eigen::Vector2d::Constant(options_.alpha[i]), hint, options_.qp);
      } else {
        Eigen::Vector2d lo, hi;
        rows_.InputBounds(i, v, lo, hi);
        r = SolveDenseQp2d(u_nominal[i], half_planes, lo, hi, hint, options_.qp);
      }
      if (warm) {
        const DenseQp2dHint next = DenseQp2dHint::From(r);
        last[0] = last[1] = -1;
        for (int h = 0; h < next.count; ++h) last[h] = part.ids[next.row[h]];
      }
      u[i] = r.u;
      fell_back_[i] = r.status == Status::kSolved ? 0 : 1;
      if (r.status == Status::kSolved) {
        part.max_kkt = std::max(part.max_kkt, r.kkt_residual);
      } else {
        ++part.infeasible;
      }
    }
  };
  pool_->Run(n_, agents);
  ZbfRowStats row_stats;
  for (const Part& part : parts_) {  // in part order; sums, minima and maxima: the same for any count
    stats_.infeasible += part.infeasible;
    stats_.max_kkt_residual = std::max(stats_.max_kkt_residual, part.max_kkt);
    row_stats.pair_constraints += part.rows.pair_constraints;
    row_stats.obstacle_constraints += part.rows.obstacle_constraints;
    row_stats.max_neighbours = std::max(row_stats.max_neighbours, part.rows.max_neighbours);
    row_stats.inside_margin += part.rows.inside_margin;
    row_stats.min_barrier = std::min(row_stats.min_barrier, part.rows.min_barrier);
    row_stats.min_clearance_m = std::min(row_stats.min_clearance_m, part.rows.min_clearance_m);
  }
  stats_.pair_constraints = row_stats.pair_constraints;
  stats_.obstacle_constraints = row_stats.obstacle_constraints;
  stats_.max_neighbours = row_stats.max_neighbours;
  stats_.inside_margin = row_stats.inside_margin;
  stats_.min_barrier = row_stats.min_barrier;
  stats_.min_clearance_m = row_stats.min_clearance_m;
  stats_.fallbacks = stats_.infeasible;
  if (stats_.infeasible > 0 && options_.repair == ZbfRepair::kNeighbourhood) Repair(p, v, u_nominal, u);
  return stats_.fallbacks > 0 ? Status::kPrimalInfeasible : Status::kSolved;
}

bool ZbfQpController::SolveGroup(int size, std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                                 std::span<const Eigen::Vector2d> u_nominal, std::span<Eigen::Vector2d> u) noexcept {
  if (size > static_cast<int>(group_u_.size())) return false;
  for (int k = 0; k < size; ++k) local_[group_[k]] = k, group_nominal_[k] = u_nominal[group_[k]];
  const int rows = rows_.GroupRows(std::span<const int>(group_.data(), size), local_, p, v, repair_rows_);
  bool ok = false;
  if (rows >= 0) {
    const PairwiseProjectionResult r = projector_.Solve(std::span<const Eigen::Vector2d>(group_nominal_.data(), size),
                                                        std::span<const PairwiseRow>(repair_rows_.data(), rows),
                                                        std::span<Eigen::Vector2d>(group_u_.data(), size));
    ++stats_.repair_groups;
    stats_.repair_max_group = std::max(stats_.repair_max_group, size);
    ok = r.status == Status::kSolved || r.status == Status::kSolvedInaccurate;
  }
  for (int k = 0; k < size; ++k) {
    const int i = group_[k];
    local_[i] = -1;
    if (!ok) continue;
    // The bounds hold to rounding (≤ 1e-12 relative); clamp to them exactly.
    // The change is far below the safety rows' margin.
    Eigen::Vector2d lo, hi;
    rows_.InputBounds(i, v, lo, hi);
    u[i] = group_u_[k].cwiseMax(lo).cwiseMin(hi);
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
      rows_.ForEachNeighbour(i, [&](int j, double) {
        if (hop_[j] < 0) hop_[j] = hop_[i] + 1, queue_[tail++] = j;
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
        rows_.ForEachNeighbour(i, [&](int j, double) {
          if (hop_[j] >= 0 && label_[j] < 0) label_[j] = s, group_[size++] = j;
        });
      }
      if (needs) SolveGroup(size, p, v, u_nominal, u);
    }
  }
}

int ZbfQpController::AgentConstraints(int i, std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                                      std::span<const Eigen::Vector2d>& a, std::span<const double>& b,
                                      Eigen::Vector2d& lo, Eigen::Vector2d& hi) noexcept {
  a = {};
  b = {};
  lo.setZero();
  hi.setZero();
  rows_ids_count_ = 0;
  if (!set_up_ || !pool_ || i < 0 || i >= n_ || p.size() != static_cast<std::size_t>(n_) ||
      v.size() != static_cast<std::size_t>(n_))
    return 0;
  ZbfRowStats ignored;
  Part& part = parts_[0];
  const int rows = rows_.AgentRows(i, p, v, part.ax, part.ay, part.b, ignored, rows_ids_);
  for (int k = 0; k < rows; ++k) rows_a_[k] = {part.ax[k], part.ay[k]}, rows_b_[k] = part.b[k];
  rows_ids_count_ = static_cast<std::size_t>(rows);
  rows_.InputBounds(i, v, lo, hi);
  a = std::span<const Eigen::Vector2d>(rows_a_.data(), rows);
  b = std::span<const double>(rows_b_.data(), rows);
  return rows;
}

int ZbfQpController::AgentConstraints(int i, std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                                      std::span<const Eigen::Vector2d>& a, std::span<const double>& b) noexcept {
  Eigen::Vector2d lo, hi;
  return AgentConstraints(i, p, v, a, b, lo, hi);
}

bool ZbfQpController::AssembleCentralized(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                                          std::span<const Eigen::Vector2d> u_nominal, SparseQpProblem& qp) {
  if (!Check(p, v, u_nominal, static_cast<std::size_t>(n_)) || !rows_.Prepare(p, v)) return false;
  rows_.CentralizedQp(p, v, u_nominal, qp);
  return true;
}

}  // namespace concord::online
