#pragma once
// ZbfRows: the one builder of the Chapter 6 ZBF constraint rows, shared by the
// three QPs of zbf_qp_controller.h:
//
//  * the per-agent QP (6.24) of agent i: AgentRows() (half-planes in u_i) and
//    InputBounds() (the box of the 2-D solver, dense_qp2d.h);
//  * the neighbourhood repair's joint QP over a group G of agents:
//    GroupRows() (rows of pairwise_projection.h);
//  * the centralized QP (6.19)–(6.21) over all 2N inputs: CentralizedRows()
//    (rows of sparse_qp.h).
//
// The rows, for positions p and velocities v, Δp_ij = p_i − p_j:
//
//  pair      −Δp_ijᵀu_i + Δp_ijᵀu_j ≤ b_ij  (6.19)/(6.20), b_ij of (6.21) with α_i + α_j,
//            for every neighbour pair: ‖Δp_ij‖ ≤ max(R_i, R_j), R_i the neighbour
//            radius (the corrected (6.23), or the sensing radius). A QP that
//            holds u_i but not u_j takes agent i's share (6.22):
//            −Δp_ijᵀu_i ≤ s_ij b_ij with s_ij from the share rule (ZbfShareRule,
//            zbf_qp_controller.h), s_ij + s_ji = 1;
//  obstacle  −Δp_ioᵀu_i ≤ b_io with α_o = 0, v_o = 0 and D = D_s + r_o, for every
//            obstacle with ‖p_i − c_o‖ − r_o within agent i's obstacle radius
//            ((6.23) with α_j = β_j = 0); the robot takes the whole b_io;
//  bounds    lo_{i,c} ≤ u_{i,c} ≤ hi_{i,c}, c = x, y: the box ‖u_i‖∞ ≤ α_i and the
//            velocity barrier, by the rule below.
//
// Velocity rows: one rule for all three QPs. The first-order barriers
// h = β_i ∓ v_{i,c} with the linear class-K gain k_v give
// u_{i,c} ≤ k_v(β_i − v_{i,c}) and −u_{i,c} ≤ k_v(β_i + v_{i,c}). Each is clamped
// into the box and intersected with it:
//
//   hi_{i,c} = min(α_i, max(−α_i,  k_v(β_i − v_{i,c})))
//   lo_{i,c} = max(−α_i, min(α_i, −k_v(β_i + v_{i,c})))
//
// one interval per coordinate, never empty (β_i > 0 gives k_v(β_i − v) > −k_v(β_i + v)),
// and it is a HARD bound in every QP: the box of the per-agent 2-D solver
// (which keeps its box hard, also in its minimal-slack fallback), two rows
// with tighten = false and an exact clamp afterwards in the group QP, one
// ranged row lo ≤ u_{i,c} ≤ hi in the centralized QP. With
// enforce_velocity_limits = false the interval is the box alone. Why this rule:
//  (a) the interval can always be met, so the velocity limit never makes a QP
//      infeasible and never needs relaxing: an agent already faster than
//      β_i + α_i/k_v gets full braking in that coordinate (the clamp) instead of
//      an empty set;
//  (b) hard everywhere keeps ‖v_i‖∞ ≤ β_i (under a zero-order hold of period
//      T with k_v·T ≤ 1) for every agent, including one on the fallback — and
//      the neighbour radius (6.23) and the capacity share are computed from
//      exactly that bound, so a relaxed velocity row would void them for the
//      other agents;
//  (c) the three QPs give an agent the same feasible set of inputs, so the
//      answer of the group or the centralized QP meets the per-agent bounds.
// (Before this builder the per-agent QP formed the barriers as half-planes,
// relaxed by its fallback together with the safety rows, and the group and
// centralized QPs used the unclamped interval, empty when |v_{i,c}| > β_i + α_i/k_v.)
//
// Agent models (ZbfAgentModel). Everything above is the double integrator of
// (6.1), the default. The single-integrator kind (ṗ_i = u_i; the barrier of
// the Robotarium's certificate, rps create_single_integrator_barrier_certificate,
// single_integrator_barrier.h) changes only the terms of a row:
//
//  pair      −Δp_ijᵀu_i + Δp_ijᵀu_j ≤ b_ij = γh_ij³/2 with h_ij = ‖Δp_ij‖² − D_s²
//            (zbf.h, ComputeSingleIntegratorZbfPair), for every pair within the
//            one neighbour radius sensing_radius_m (the caller chooses it so
//            that the pairs beyond it cannot bind: single_integrator_barrier.h),
//            split by the share rule as above;
//  wall      n_wᵀu_i ≤ k_w h_w³ with h_w = c_w − margin − n_wᵀp_i for every wall
//            n_wᵀp ≤ c_w (ZbfWall; the rps boundary: k_w = 0.4γ, margin D_s/2),
//            formed where obstacle rows are (the robot takes the whole b);
//  bounds    the box ‖u_i‖∞ ≤ α_i alone (no velocity barrier); α_i may be +∞
//            here (no box: CentralizedRows() then writes no bound rows).
//
// Setup() allocates; Prepare() and the row functions (but CentralizedRows()
// and CentralizedQp()) neither allocate nor throw.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "concord/models/status.h"
#include "concord/online/neighbour_grid.h"
#include "concord/online/pairwise_projection.h"
#include "concord/online/sparse_qp.h"
#include "concord/online/zbf.h"

namespace concord::online {

struct CircularObstacle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // m
  double radius_m = 0.0;                             // ≥ 0; enters the distance: D = D_s + radius
};

// The agents' model: which barrier the rows come from (see above).
enum class ZbfAgentModel {
  kDoubleIntegrator,  // ṗ = v, v̇ = u (6.1), h_ij of (6.15) (the default)
  kSingleIntegrator,  // ṗ = u, h_ij = ‖Δp_ij‖² − D_s², ḣ_ij ≥ −γh_ij³
};

// A straight wall nᵀp ≤ c the agents stay behind (kSingleIntegrator only).
struct ZbfWall {
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();  // n, finite and non-zero (outward: the side to stay off)
  double offset_m = 0.0;                              // c (m for a unit normal)
};

enum class ZbfShareRule {
  kCapacity,    // c_i/(c_i + c_j), see zbf_qp_controller.h (default)
  kAlphaRatio,  // α_i/(α_i + α_j), (6.22) as printed
};

struct ZbfQpOptions;  // zbf_qp_controller.h

// Counters and extremes of the rows AgentRows() formed.
struct ZbfRowStats {
  int pair_constraints = 0;      // agent–agent rows (each pair counted from both sides)
  int obstacle_constraints = 0;  // agent–obstacle rows
  int max_neighbours = 0;        // largest number of pair rows of one agent
  int inside_margin = 0;         // rows formed with ‖Δp‖ − D ≤ min_gap (already unsafe)
  double min_barrier = std::numeric_limits<double>::infinity();      // min h over the rows
  double min_clearance_m = std::numeric_limits<double>::infinity();  // min ‖Δp‖ − D over the rows
};

class ZbfRows {
 public:
  // Per-agent radii (6.23), obstacles and the neighbour grid for N agents
  // from options that passed ZbfQpOptions::Validate() with alpha and beta of
  // size N (with kSingleIntegrator: alpha of size N, entries > 0 or +∞; beta
  // is not read). Allocates. Returns kInvalidInput (reason in *why) when
  // N < 1, alpha or beta is not of size N, or the neighbour grid cannot be set up.
  [[nodiscard]] Status Setup(int num_agents, const ZbfQpOptions& options, std::string* why);

  // Sorts the positions p into the neighbour grid and notes, per agent,
  // whether a velocity barrier can bind this step. Call once per step before
  // the row functions, with p and v of size N (finite); p must stay alive and
  // unchanged while rows are formed. False when not set up, a size differs
  // or the grid rejects p.
  bool Prepare(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v) noexcept;

  // Agent i's half-planes of (6.24): its share of every pair row, then its
  // obstacle rows, as (ax[k], ay[k])ᵀu_i ≤ b[k] (three arrays: the layout of
  // dense_qp2d.h's HalfPlanes); each holds at least max_agent_rows()
  // entries. Adds to `stats`. Returns the number of rows. Safe to call for
  // different agents from several threads at once (it reads the grid and
  // writes only its arguments). With `ids` (as long as ax), row k's
  // neighbour j goes to ids[k] (−1 for an obstacle row): the rows' identity
  // from one step to the next, whose order may change.
  int AgentRows(int i, std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v, std::span<double> ax,
                std::span<double> ay, std::span<double> b, ZbfRowStats& stats, std::span<int> ids = {}) const noexcept;

  // Agent i's bounds lo ≤ u_i ≤ hi (componentwise; the velocity-row rule
  // above). Inline: it runs once per agent and step.
  void InputBounds(int i, std::span<const Eigen::Vector2d> v, Eigen::Vector2d& lo, Eigen::Vector2d& hi) const noexcept {
    hi.setConstant(alpha_[i]);  // the box ‖u_i‖∞ ≤ α_i
    lo.setConstant(-alpha_[i]);
    if (!box_only_[i]) ClampVelocityBarriers(i, v, lo, hi);
  }

  // The joint QP of the agents group[0 … G−1] (local index k = position in
  // `group`; local[j] = j's local index, −1 outside the group): the whole pair
  // row once for each pair inside the group, agent i's share for each pair
  // with an agent outside it, obstacle rows, and the bounds as two rows per
  // coordinate with tighten = false. Returns the number of rows written to
  // `out`, or −1 when they do not fit.
  int GroupRows(std::span<const int> group, std::span<const int> local, std::span<const Eigen::Vector2d> p,
                std::span<const Eigen::Vector2d> v, std::span<PairwiseRow> out) const noexcept;

  // The rows of the centralized QP over x = (u_0, …, u_{N−1}) as triplets of
  // A (row, column 2i + c, value) and bounds lower ≤ A x ≤ upper, appended:
  // pair rows (i < j) first, then obstacle rows, then per agent the two
  // coordinate bounds. Allocates (reference and benchmark path). Returns the
  // number of rows.
  int CentralizedRows(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                      std::vector<Eigen::Triplet<double>>& triplets, std::vector<double>& lower,
                      std::vector<double>& upper) const;

  // The centralized QP: minimise ½Σ‖u_i − û_i‖² (P = I, q = −û, r = ½‖û‖²)
  // subject to CentralizedRows(), over x = (u_0, …, u_{N−1}). After
  // Prepare(p, v); u_nominal of size N. Allocates.
  void CentralizedQp(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                     std::span<const Eigen::Vector2d> u_nominal, SparseQpProblem& qp) const;

  // Share of b_ij that agent i takes under the share rule, for the pair terms
  // z of (i, j). Inline: it runs once per row; the capacities are computed
  // only when a velocity barrier can bind one of the two agents.
  double Share(int i, int j, const ZbfPair& z, std::span<const Eigen::Vector2d> v) const noexcept {
    // (6.22); with one α for all agents it is α/(α + α) = 0.5 exactly, without the division.
    const double ratio = same_alpha_ ? 0.5 : alpha_[i] / (alpha_[i] + alpha_[j]);
    if (share_rule_ != ZbfShareRule::kCapacity || !(z.distance > 0.0) || (box_only_[i] && box_only_[j])) return ratio;
    return CapacityShare(i, j, z, v, ratio);
  }

  // Calls f(j, ‖p_j − p_i‖) for every neighbour j of agent i: ‖Δp_ij‖ ≤ max(R_i, R_j).
  // Uses the grid of the last Prepare().
  template <class F>
  void ForEachNeighbour(int i, F&& f) const noexcept {
    if (same_radius_) {  // the grid's radius is every R_i (and √(fl(R²)) = R: the same pairs)
      grid_.ForEachNeighbour(i, max_radius_, f);
      return;
    }
    grid_.ForEachNeighbour(i, max_radius_, [&](int j, double d) {
      if (d <= std::max(radius_[i], radius_[j])) f(j, d);
    });
  }

  int num_agents() const { return n_; }
  // Neighbour radius R_i used for agent i, and its corrected (6.23) radius (m).
  double radius(int i) const { return radius_[i]; }
  double corrected_radius(int i) const { return corrected_radius_[i]; }
  // True when no velocity barrier can bind agent i this step (last Prepare()):
  // its bounds are then the box ‖u_i‖∞ ≤ α_i.
  bool box_only(int i) const { return box_only_[i] != 0; }
  // Upper bound on AgentRows() (N − 1 pairs plus every obstacle).
  int max_agent_rows() const { return max_agent_rows_; }

 private:
  // The pair terms of (i, j) at distance d = ‖p_i − p_j‖ (the neighbour search's;
  // the single-integrator terms are computed from p alone, as before).
  ZbfPair Pair(int i, int j, double d, std::span<const Eigen::Vector2d> p,
               std::span<const Eigen::Vector2d> v) const noexcept {
    if (single_integrator_) return ComputeSingleIntegratorZbfPair(p[i], p[j], safety_distance_m_, gamma_);
    return ComputeZbfPair(p[i] - p[j], v[i] - v[j], d, alpha_[i] + alpha_[j], safety_distance_m_, gamma_, min_gap_m_);
  }
  // The row of wall w for an agent at p (kSingleIntegrator): −dpᵀu ≤ b is
  // n_wᵀu ≤ k_w h_w³; `distance` is h_w, the clearance the statistics report.
  ZbfPair WallPair(const Eigen::Vector2d& p, const ZbfWall& w) const noexcept {
    ZbfPair z;
    z.h = w.offset_m - wall_margin_m_ - w.normal.dot(p);
    z.dp = -w.normal;
    z.distance = z.h;
    z.b = wall_gain_ * z.h * z.h * z.h;
    z.inside_margin = !(z.h > 0.0);
    return z;
  }
  // f(z, D) for every obstacle within agent i's obstacle radius, D = D_s + r_o,
  // then f(z, 0) for every wall.
  template <class F>
  void ForEachObstacle(int i, std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                       F&& f) const noexcept {
    for (const CircularObstacle& ob : obstacles_) {
      const double offset = safety_distance_m_ + ob.radius_m;
      if ((p[i] - ob.centre).norm() - ob.radius_m > obstacle_radius_[i]) continue;
      f(ComputeZbfPair(p[i], v[i], ob.centre, Eigen::Vector2d::Zero(), alpha_[i], offset, gamma_, min_gap_m_), offset);
    }
    for (const ZbfWall& w : walls_) f(WallPair(p[i], w), 0.0);  // empty for double integrators
  }
  // The velocity barriers of agent i clamped into the box [lo, hi] (the rule above).
  void ClampVelocityBarriers(int i, std::span<const Eigen::Vector2d> v, Eigen::Vector2d& lo,
                             Eigen::Vector2d& hi) const noexcept;
  // c_i/(c_i + c_j) with the push capacities below; `ratio` when c_i + c_j = 0.
  double CapacityShare(int i, int j, const ZbfPair& z, std::span<const Eigen::Vector2d> v, double ratio) const noexcept;
  // Capacity c_i of agent i to accelerate along the unit vector `dir` this
  // step within its bounds (≥ 0): Σ_c |dir_c| max(0, hi_c or −lo_c by the sign of dir_c).
  double PushCapacity(int i, const Eigen::Vector2d& dir, std::span<const Eigen::Vector2d> v) const noexcept;

  int n_ = 0;
  int max_agent_rows_ = 0;
  double safety_distance_m_ = 0.0, gamma_ = 0.0, min_gap_m_ = 0.0, velocity_gain_ = 0.0, max_radius_ = 0.0;
  bool enforce_velocity_limits_ = true;
  bool single_integrator_ = false;  // ZbfAgentModel::kSingleIntegrator
  double wall_gain_ = 0.0, wall_margin_m_ = 0.0;
  std::vector<ZbfWall> walls_;
  bool same_alpha_ = false, same_radius_ = false;  // one α_i (one R_i) for every agent
  ZbfShareRule share_rule_ = ZbfShareRule::kCapacity;
  std::vector<double> alpha_, beta_;
  std::vector<double> radius_, corrected_radius_, obstacle_radius_;
  std::vector<CircularObstacle> obstacles_;
  NeighbourGrid grid_;
  // 1 where no velocity barrier can bind agent i this step (k_v(β_i − ‖v_i‖∞)
  // ≥ α_i): its bounds are the box, its push capacity α_i‖dir‖₁, and a pair of
  // two such agents gets the (6.22) share without computing capacities.
  std::vector<unsigned char> box_only_;
};

}  // namespace concord::online
