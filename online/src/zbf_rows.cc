#include "concord/online/zbf_rows.h"

#include <cmath>

#include "concord/online/zbf_qp_controller.h"

namespace concord::online {

Status ZbfRows::Setup(int num_agents, const ZbfQpOptions& o, std::string* why) {
  n_ = 0;
  const std::size_t n = static_cast<std::size_t>(std::max(0, num_agents));
  const bool single = o.model == ZbfAgentModel::kSingleIntegrator;
  if (num_agents < 1 || o.alpha.size() != n || (!single && o.beta.size() != n)) {
    if (why != nullptr)
      *why = "ZbfRows::Setup expects N ≥ 1 agents and alpha, beta of size N, got N = " + std::to_string(num_agents) +
             ", sizes " + std::to_string(o.alpha.size()) + " and " + std::to_string(o.beta.size());
    return Status::kInvalidInput;
  }
  safety_distance_m_ = o.safety_distance_m;
  gamma_ = o.gamma;
  min_gap_m_ = o.min_gap_m;
  velocity_gain_ = o.velocity_barrier_gain_per_s;
  enforce_velocity_limits_ = o.enforce_velocity_limits;
  share_rule_ = o.share_rule;
  alpha_ = o.alpha;
  beta_ = single ? std::vector<double>(n, 0.0) : o.beta;
  obstacles_ = o.obstacles;
  single_integrator_ = single;
  walls_ = single ? o.walls : std::vector<ZbfWall>{};
  wall_gain_ = o.wall_gain;
  wall_margin_m_ = o.wall_margin_m;
  radius_.assign(n, 0.0);
  corrected_radius_.assign(n, 0.0);
  obstacle_radius_.assign(n, 0.0);
  max_radius_ = 0.0;
  // Single integrators: one neighbour radius, chosen by the caller (no (6.23)).
  if (single) radius_.assign(n, o.sensing_radius_m), corrected_radius_ = radius_, max_radius_ = o.sensing_radius_m;
  const double alpha_min = *std::min_element(alpha_.begin(), alpha_.end());
  const double beta_max = *std::max_element(beta_.begin(), beta_.end());
  for (std::size_t i = 0; i < n && !single; ++i) {
    corrected_radius_[i] = NeighbourRadius(o.safety_distance_m, alpha_[i], alpha_min, beta_[i], beta_max, o.gamma);
    // Obstacles: (6.23) with α_j = 0 and β_j = 0 (they neither brake nor move).
    const double obstacle_corrected = NeighbourRadius(o.safety_distance_m, alpha_[i], 0.0, beta_[i], 0.0, o.gamma);
    if (o.sensing_radius_m > 0.0) {
      radius_[i] = o.sensing_radius_m;
      obstacle_radius_[i] = std::max(o.sensing_radius_m, o.allow_short_radius ? 0.0 : obstacle_corrected);
    } else {
      radius_[i] = corrected_radius_[i];
      obstacle_radius_[i] = obstacle_corrected;
    }
    max_radius_ = std::max(max_radius_, radius_[i]);
  }
  if (!grid_.Setup(num_agents, max_radius_)) {
    if (why != nullptr) *why = "ZbfRows: neighbour grid setup failed (radius " + std::to_string(max_radius_) + " m)";
    return Status::kInvalidInput;
  }
  // α/(α + α) is 0.5 exactly while α + α is finite (an α of +∞, the single
  // integrators' "no box", keeps the division and its NaN as before).
  same_alpha_ = std::isfinite(alpha_[0] + alpha_[0]) &&
                std::all_of(alpha_.begin(), alpha_.end(), [&](double a) { return a == alpha_[0]; });
  same_radius_ = std::all_of(radius_.begin(), radius_.end(), [&](double r) { return r == max_radius_; });
  box_only_.assign(n, 0);
  max_agent_rows_ = static_cast<int>(n - 1 + obstacles_.size() + walls_.size());
  n_ = num_agents;
  return Status::kSolved;
}

bool ZbfRows::Prepare(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v) noexcept {
  const std::size_t n = static_cast<std::size_t>(n_);
  if (n == 0 || p.size() != n || v.size() != n || !grid_.Build(p)) return false;
  for (int i = 0; i < n_; ++i) {
    box_only_[i] =
        !enforce_velocity_limits_ || velocity_gain_ * (beta_[i] - v[i].lpNorm<Eigen::Infinity>()) >= alpha_[i];
  }
  return true;
}

void ZbfRows::ClampVelocityBarriers(int i, std::span<const Eigen::Vector2d> v, Eigen::Vector2d& lo,
                                    Eigen::Vector2d& hi) const noexcept {
  const double a = alpha_[i];
  for (int c = 0; c < 2; ++c) {
    hi[c] = std::min(a, std::max(-a, velocity_gain_ * (beta_[i] - v[i][c])));
    lo[c] = std::max(-a, std::min(a, -velocity_gain_ * (beta_[i] + v[i][c])));
  }
}

double ZbfRows::PushCapacity(int i, const Eigen::Vector2d& dir, std::span<const Eigen::Vector2d> v) const noexcept {
  Eigen::Vector2d lo, hi;
  InputBounds(i, v, lo, hi);
  double c = 0.0;
  for (int k = 0; k < 2; ++k) c += std::abs(dir[k]) * std::max(0.0, dir[k] >= 0.0 ? hi[k] : -lo[k]);
  return c;
}

double ZbfRows::CapacityShare(int i, int j, const ZbfPair& z, std::span<const Eigen::Vector2d> v,
                              double ratio) const noexcept {
  const Eigen::Vector2d away = z.dp / z.distance;  // pushes i away from j
  const double ci = PushCapacity(i, away, v), cj = PushCapacity(j, -away, v);
  return ci + cj > 0.0 ? ci / (ci + cj) : ratio;
}

int ZbfRows::AgentRows(int i, std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                       std::span<double> ax, std::span<double> ay, std::span<double> b, ZbfRowStats& stats,
                       std::span<int> ids) const noexcept {
  // The extremes are kept in locals (not in `stats`, which the row stores
  // could alias) and written once at the end: this is the hot loop of Step().
  int rows = 0, inside = 0;
  double min_h = stats.min_barrier, min_clearance = stats.min_clearance_m;
  auto note = [&](const ZbfPair& z, double offset) {
    min_h = std::min(min_h, z.h);
    min_clearance = std::min(min_clearance, z.distance - offset);
    inside += z.inside_margin;
  };
  ForEachNeighbour(i, [&](int j, double d) {
    const ZbfPair z = Pair(i, j, d, p, v);
    ax[rows] = -z.dp.x();  // Ā_ij = −Δp_ijᵀ (6.24)
    ay[rows] = -z.dp.y();
    b[rows] = Share(i, j, z, v) * z.b;  // b̄_ij (6.22), split by the share rule
    if (!ids.empty()) ids[rows] = j;
    ++rows;
    note(z, safety_distance_m_);
  });
  const int pairs = rows;

  ForEachObstacle(i, p, v, [&](const ZbfPair& z, double offset) {
    ax[rows] = -z.dp.x();
    ay[rows] = -z.dp.y();
    b[rows] = z.b;  // α_o = 0: the robot takes the whole b_io
    if (!ids.empty()) ids[rows] = -1;
    ++rows;
    note(z, offset);
  });
  stats.pair_constraints += pairs;
  stats.obstacle_constraints += rows - pairs;
  stats.max_neighbours = std::max(stats.max_neighbours, pairs);
  stats.inside_margin += inside;
  stats.min_barrier = min_h;
  stats.min_clearance_m = min_clearance;
  return rows;
}

int ZbfRows::GroupRows(std::span<const int> group, std::span<const int> local, std::span<const Eigen::Vector2d> p,
                       std::span<const Eigen::Vector2d> v, std::span<PairwiseRow> out) const noexcept {
  const int capacity = static_cast<int>(out.size());
  int rows = 0;
  bool overflow = false;
  auto add = [&](int li, int lj, const Eigen::Vector2d& a, const Eigen::Vector2d& c, double b, bool tighten) {
    if (rows == capacity) {
      overflow = true;
      return;
    }
    out[rows++] = PairwiseRow{li, lj, a, c, b, tighten};
  };
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < group.size() && !overflow; ++k) {
    const int i = group[k], li = static_cast<int>(k);
    ForEachNeighbour(i, [&](int j, double d) {
      const int lj = local[j];
      if (lj >= 0 && j < i) return;  // the pair row was added from j's side
      const ZbfPair z = Pair(i, j, d, p, v);
      if (lj >= 0) {
        add(li, lj, -z.dp, z.dp, z.b, true);  // (6.19)–(6.21), the whole b_ij
      } else {
        add(li, -1, -z.dp, zero, Share(i, j, z, v) * z.b, true);  // i's share; j meets the rest
      }
    });
    ForEachObstacle(i, p, v, [&](const ZbfPair& z, double) { add(li, -1, -z.dp, zero, z.b, true); });
    Eigen::Vector2d lo, hi;
    InputBounds(i, v, lo, hi);
    for (int c = 0; c < 2; ++c) {  // hard: solved as given, clamped exactly by the caller
      const Eigen::Vector2d e = Eigen::Vector2d::Unit(c);
      add(li, -1, e, zero, hi[c], false);
      add(li, -1, -e, zero, -lo[c], false);
    }
  }
  return overflow ? -1 : rows;
}

int ZbfRows::CentralizedRows(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                             std::vector<Eigen::Triplet<double>>& t, std::vector<double>& lower,
                             std::vector<double>& upper) const {
  const double inf = std::numeric_limits<double>::infinity();
  int row = 0;
  // Row `row`: a·u_i (+ c·u_j when j ≥ 0) ≤ b.
  auto half_plane = [&](int i, int j, const Eigen::Vector2d& a, double b) {
    t.emplace_back(row, 2 * i, a.x());
    t.emplace_back(row, 2 * i + 1, a.y());
    if (j >= 0) t.emplace_back(row, 2 * j, -a.x()), t.emplace_back(row, 2 * j + 1, -a.y());
    lower.push_back(-inf);
    upper.push_back(b);
    ++row;
  };
  for (int i = 0; i < n_; ++i) {
    ForEachNeighbour(i, [&](int j, double d) {
      if (j < i) return;
      const ZbfPair z = Pair(i, j, d, p, v);
      half_plane(i, j, -z.dp, z.b);  // (6.20): A_ij = [… −Δp_ijᵀ (agent i) … Δp_ijᵀ (agent j) …]
    });
  }
  for (int i = 0; i < n_; ++i) {
    ForEachObstacle(i, p, v, [&](const ZbfPair& z, double) { half_plane(i, -1, -z.dp, z.b); });
  }
  for (int i = 0; i < n_; ++i) {
    Eigen::Vector2d lo, hi;
    InputBounds(i, v, lo, hi);
    for (int c = 0; c < 2; ++c) {
      if (lo[c] == -inf && hi[c] == inf) continue;  // no box (single integrators with α_i = ∞)
      t.emplace_back(row, 2 * i + c, 1.0);
      lower.push_back(lo[c]);
      upper.push_back(hi[c]);
      ++row;
    }
  }
  return row;
}

void ZbfRows::CentralizedQp(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                            std::span<const Eigen::Vector2d> u_nominal, SparseQpProblem& qp) const {
  const int n = n_;
  std::vector<Eigen::Triplet<double>> t;
  std::vector<double> lo, up;
  const int rows = CentralizedRows(p, v, t, lo, up);
  qp.P.resize(2 * n, 2 * n);
  qp.P.setIdentity();
  qp.q.resize(2 * n);
  for (int i = 0; i < n; ++i) qp.q.segment<2>(2 * i) = -u_nominal[i];
  qp.r = 0.0;
  for (int i = 0; i < n; ++i) qp.r += 0.5 * u_nominal[i].squaredNorm();
  qp.A.resize(rows, 2 * n);
  qp.A.setFromTriplets(t.begin(), t.end());
  qp.A.makeCompressed();
  qp.l = Eigen::Map<Eigen::VectorXd>(lo.data(), rows);
  qp.u = Eigen::Map<Eigen::VectorXd>(up.data(), rows);
}

}  // namespace concord::online
