#pragma once
// The ZBF-QP safe consensus controller of Chapter 6 for N planar double
// integrators (6.1), distributed form: each agent i solves its own QP (6.24)
//
//   u_i* = argmin ½‖u_i − û_i‖²
//          s.t. −Δp_ijᵀ u_i ≤ α_i/(α_i+α_j) b_ij    ∀ j ∈ N_i           (6.22)
//               −Δp_ioᵀ u_i ≤ b_io                  ∀ static obstacles o (α_o = 0, v_o = 0)
//               lo_{i,c} ≤ u_{i,c} ≤ hi_{i,c}   c = x, y   (‖u_i‖∞ ≤ α_i and the velocity barriers)
//
// with h_ij, b_ij from zbf.h (6.15), (6.21), û_i the nominal input (e.g. the
// LQR consensus law (6.3), lqr_consensus_controller.h), and N_i the agents
// within the neighbour radius (6.23) (corrected, docs/thesis_notes.md) or a larger
// sensing radius, found with a hashed uniform grid (not all pairs). A pair
// is a neighbour pair when ‖Δp_ij‖ ≤ max(R_i, R_j), so both agents enforce
// their share and the shares sum to the full constraint (6.19).
//
// Velocity limits ‖v_i‖∞ ≤ β_i (stated by the thesis but not enforced by
// (6.24)) are enforced by the first-order barriers h_v = β_i ∓ v_{i,c} with
// the linear class-K function k_v·h: u_{i,c} ≤ k_v(β_i − v_{i,c}) and
// −u_{i,c} ≤ k_v(β_i + v_{i,c}). With k_v·T ≤ 1 they keep |v_{i,c}| ≤ β_i
// exactly under a zero-order hold of period T (v⁺ = v + T u ≤ β). They are
// clamped into the box and merged with it into one hard interval
// lo_{i,c} ≤ u_{i,c} ≤ hi_{i,c} per coordinate, the same in all three QPs
// (per-agent, repair, centralized); the rule and why: zbf_rows.h, which
// builds every row of the three.
//
// Split of b_ij between the two agents (ZbfShareRule). The thesis' (6.22)
// gives agent i the share α_i/(α_i+α_j). With the velocity barriers that
// share can be impossible to meet: an agent already at its speed limit in
// the direction away from j cannot accelerate that way, so the pair's
// constraint is then infeasible for it while j could brake alone. The
// default rule kCapacity weights each agent by its capacity to push the
// pair apart this step, c_i = max ûᵀu_i over the box and the velocity
// barriers (û = Δp_ij/‖Δp_ij‖; closed form per coordinate:
// c_i = Σ_c |û_c| min(α_i, k_v(β_i ∓ v_{i,c})), sign by û_c), and gives i the
// share c_i/(c_i + c_j). Both agents compute both capacities from the states
// they exchange, the shares still sum to one (so (6.19) holds when both meet
// theirs), and when no velocity barrier binds c_i/(c_i+c_j) = α_i/(α_i+α_j):
// the rule is (6.22) whenever (6.22) is feasible for the pair. If c_i + c_j = 0
// (both at their limits) it falls back to (6.22).
//
// Neighbourhood repair (ZbfRepair::kNeighbourhood, the default). When an
// agent's QP (6.24) has no feasible point — it is squeezed between
// approaching neighbours, so its shares of two opposite pair constraints
// cannot both be met although the neighbours could brake for it — the split
// (6.22) is undone locally: the infeasible agents and every agent within
// `repair_hops` neighbour hops of them form groups (connected components of
// the neighbour relation), and each group solves one joint QP
//   minimise ½Σ_{k∈G}‖u_k − û_k‖²
//   s.t. (6.19) with the whole b_ij for every neighbour pair inside G,
//        the agent's own share (same rule as above) for pairs with agents
//        outside G (whose per-agent QPs were feasible and already meet the
//        other share, so (6.19) holds for those pairs too),
//        obstacles and the bounds (box and velocity barriers) of every member,
// by pairwise_projection.h. This is the centralized QP restricted to G, i.e.
// a one- to `repair_hops`-hop negotiation between neighbours. If a group's QP
// finds no feasible point the hop count grows by one, up to
// repair_max_hops; what is still infeasible then keeps the minimal-slack
// fallback below.
//
// Setup() checks everything and allocates; Step() never allocates or throws.
// When an agent's QP is infeasible and not repaired it gets the minimal-slack
// fallback of dense_qp2d.h with its bounds (box and velocity barriers) kept
// hard, its flag in fell_back() is set and the step's status is
// kPrimalInfeasible — never a silent unsafe input.

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "concord/models/status.h"
#include "concord/online/dense_qp2d.h"
#include "concord/online/neighbour_grid.h"
#include "concord/online/pairwise_projection.h"
#include "concord/online/sparse_qp.h"
#include "concord/online/zbf.h"
#include "concord/online/zbf_rows.h"

namespace concord::online {

namespace internal {
class WorkerPool;
}

enum class ZbfRepair {
  kNone,           // infeasible per-agent QPs go straight to the minimal-slack fallback
  kNeighbourhood,  // joint QP over the infeasible agents' neighbourhoods first (see above)
};

// CircularObstacle, ZbfShareRule, ZbfAgentModel and ZbfWall are declared in zbf_rows.h.

struct ZbfQpOptions {
  double safety_distance_m = 0.1;  // D_s > 0 of (6.15)
  double gamma = 0.1;              // γ > 0 of κ(h) = γh³ (6.18)
  std::vector<double> alpha;       // α_i > 0 per agent (m/s²): ‖u_i‖∞ ≤ α_i and the braking term of (6.15)
  std::vector<double> beta;  // β_i > 0 per agent (m/s): ‖v_i‖∞ ≤ β_i, used in (6.23) and the velocity barrier
  // 0: each agent uses the corrected (6.23) radius R_i. > 0: this radius for
  // every agent; it must be ≥ max_i R_i unless allow_short_radius (a shorter
  // radius cannot keep the guarantee: pairs can enter it already unsafe).
  double sensing_radius_m = 0.0;
  bool allow_short_radius = false;
  // Velocity barrier: enforce ‖v_i‖∞ ≤ β_i with gain k_v (1/s, > 0); use
  // k_v ≤ 1/T for a zero-order hold of period T.
  bool enforce_velocity_limits = true;
  double velocity_barrier_gain_per_s = 10.0;
  // ‖Δp‖ − D is floored at this (m, > 0) inside the square root of (6.15).
  double min_gap_m = 1e-9;
  ZbfShareRule share_rule = ZbfShareRule::kCapacity;
  DenseQp2dOptions qp;
  std::vector<CircularObstacle> obstacles;
  // Neighbourhood repair: first hop count, largest hop count, and the storage
  // reserved at Setup() (a group larger than repair_max_agents or with more
  // than repair_max_rows rows is not repaired and keeps the fallback).
  ZbfRepair repair = ZbfRepair::kNeighbourhood;
  int repair_hops = 1;
  int repair_max_hops = 3;
  int repair_max_agents = 256;
  int repair_max_rows = 32768;
  PairwiseProjectionOptions repair_solver;
  // The agents' model (zbf_rows.h). kSingleIntegrator (ṗ_i = u_i, the
  // Robotarium's barrier, single_integrator_barrier.h): gamma is the gain of
  // ḣ ≥ −γh³ with h = ‖Δp‖² − D_s², sensing_radius_m (> 0) is the one
  // neighbour radius, beta is not read, there are no obstacles and no
  // velocity barriers (enforce_velocity_limits = false), and `walls` with
  // ḣ_w ≥ −wall_gain·h_w³, h_w = c_w − wall_margin_m − n_wᵀp, may be given.
  ZbfAgentModel model = ZbfAgentModel::kDoubleIntegrator;
  std::vector<ZbfWall> walls;
  double wall_gain = 0.0;      // k_w > 0 when walls are given
  double wall_margin_m = 0.0;  // ≥ 0
  // Threads for Step()'s loop over the agents (rows and per-agent QP of each
  // agent), ≥ 1; the team is made in Setup(), the calling thread is one of
  // them. The agents are cut into `threads` contiguous parts; each agent's
  // input is computed from the same data whichever thread runs it, so Step()
  // gives the same bits for any count. (The repair runs on the calling thread.)
  int threads = 1;
  // Start each agent's QP (6.24) from the rows its QP ended with at the last
  // Step() (found again by neighbour, DenseQp2dHint): the same optimum, with
  // fewer passes over the rows when the active set persists from step to
  // step (dense_qp2d.h). false: every QP starts from scratch.
  bool warm_start_active_set = true;

  // kSolved, or kInvalidInput with *why naming the field, its value and the
  // rule (e.g. "ZbfQpOptions.gamma must be finite and > 0, got -1"): the
  // scalars above, alpha and beta of one size ≥ 1 with finite entries > 0,
  // the obstacles, qp, and (with repair = kNeighbourhood) the repair fields and
  // repair_solver; threads in [1, 256]; a sensing radius below some agent's
  // corrected (6.23) radius unless allow_short_radius; with kSingleIntegrator
  // the rules of `model` above (and no (6.23) radius).
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

// Diagnostics of the last Step().
struct ZbfStepStats {
  int infeasible = 0;            // agents whose own QP (6.24) had no feasible point
  int repaired = 0;              // of those, agents whose input came from a feasible neighbourhood repair
  int repair_groups = 0;         // joint QPs solved (counting retries with more hops)
  int repair_max_group = 0;      // agents in the largest group solved
  int fallbacks = 0;             // agents left on the minimal-slack fallback (infeasible − repaired)
  int pair_constraints = 0;      // agent–agent constraints formed (each pair counted from both sides)
  int obstacle_constraints = 0;  // agent–obstacle constraints formed
  int max_neighbours = 0;        // largest |N_i|
  int inside_margin = 0;         // constraints formed with ‖Δp‖ − D ≤ min_gap (already unsafe)
  double min_barrier = std::numeric_limits<double>::infinity();      // min h over constraints formed
  double min_clearance_m = std::numeric_limits<double>::infinity();  // min ‖Δp‖ − D over constraints formed
  double max_kkt_residual = 0.0;                                     // of the per-agent QPs that were solved
};

class ZbfQpController {
 public:
  ZbfQpController();
  ~ZbfQpController();
  ZbfQpController(const ZbfQpController&) = delete;
  ZbfQpController& operator=(const ZbfQpController&) = delete;
  ZbfQpController(ZbfQpController&&) noexcept;  // the team moves with it (a moved-from controller needs Setup())
  ZbfQpController& operator=(ZbfQpController&&) noexcept;

  // Checks the options for N agents and allocates. Returns kInvalidInput with
  // message() naming the field on a bad value.
  [[nodiscard]] Status Setup(int num_agents, const ZbfQpOptions& options);

  // Safe inputs u (size N) from positions p, velocities v and nominal inputs
  // û (size N each). kSolved: every QP solved; kPrimalInfeasible: at least one
  // agent fell back (see fell_back()); kInvalidInput: not set up, a size
  // mismatch or a non-finite number (then u_i = the box-clamped braking input
  // −k_v v_i where v_i is finite, else 0). Never allocates, never throws.
  [[nodiscard]] Status Step(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                            std::span<const Eigen::Vector2d> u_nominal, std::span<Eigen::Vector2d> u) noexcept;

  // The centralized QP (6.19)–(6.21) over all 2N inputs with the same
  // neighbour pairs, obstacles, velocity barriers and box as Step():
  // minimise ½Σ‖u_i − û_i‖² s.t. one row −Δp_ijᵀu_i + Δp_ijᵀu_j ≤ b_ij per
  // unordered neighbour pair. Rows: pairs (i < j) first, then obstacles, then
  // per agent the two coordinate bounds. Allocates (it is the reference and
  // benchmark path, not the embedded one). Returns false on invalid input.
  bool AssembleCentralized(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                           std::span<const Eigen::Vector2d> u_nominal, SparseQpProblem& qp);

  // Agent i's half-planes (pair shares, then obstacles) exactly as the last
  // Step() formed them (call it after Step() with the same p, v: it reuses
  // that step's neighbour grid); they stay valid until the next call. The
  // velocity barriers are not half-planes but part of the bounds: the second
  // form also returns them (lo ≤ u_i ≤ hi, see InputBounds()). For export,
  // tests and benchmarks. Returns the number of rows (0 when not set up or i
  // is out of range).
  int AgentConstraints(int i, std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                       std::span<const Eigen::Vector2d>& a, std::span<const double>& b) noexcept;
  // The neighbour of each row of the last AgentConstraints() call (−1 for an
  // obstacle row): how the warm start finds a row again at the next step.
  std::span<const int> constraint_neighbours() const { return {rows_ids_.data(), rows_ids_count_}; }
  int AgentConstraints(int i, std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                       std::span<const Eigen::Vector2d>& a, std::span<const double>& b, Eigen::Vector2d& lo,
                       Eigen::Vector2d& hi) noexcept;

  int num_agents() const { return n_; }
  // Neighbour radius R_i actually used for agent i (m).
  double radius(int i) const { return rows_.radius(i); }
  // Corrected (6.23) radius of agent i (m), whatever sensing_radius_m says.
  double corrected_radius(int i) const { return rows_.corrected_radius(i); }
  // Bounds lo ≤ u_{i,c} ≤ hi of agent i's coordinate c (0: x, 1: y) for
  // velocities v: the box and the velocity barrier by the rule of zbf_rows.h.
  // Valid after Setup() and a Step() or AssembleCentralized() (which note the
  // step's velocities); no check of i, c or v.
  void InputBounds(int i, int c, std::span<const Eigen::Vector2d> v, double& lo, double& hi) const noexcept;
  const ZbfStepStats& stats() const { return stats_; }
  // 1 where agent i is on the minimal-slack fallback after the last Step().
  const std::vector<unsigned char>& fell_back() const { return fell_back_; }
  const ZbfQpOptions& options() const { return options_; }
  const std::string& message() const { return message_; }

 private:
  bool Check(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
             std::span<const Eigen::Vector2d> u_nominal, std::size_t nu) const noexcept;
  // Neighbourhood repair of the agents flagged in fell_back_ (see above).
  void Repair(std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
              std::span<const Eigen::Vector2d> u_nominal, std::span<Eigen::Vector2d> u) noexcept;
  // Solves the joint QP of the agents group_[0 … size−1]; true when feasible.
  bool SolveGroup(int size, std::span<const Eigen::Vector2d> p, std::span<const Eigen::Vector2d> v,
                  std::span<const Eigen::Vector2d> u_nominal, std::span<Eigen::Vector2d> u) noexcept;

  ZbfQpOptions options_;
  int n_ = 0;
  bool set_up_ = false;
  ZbfRows rows_;  // every row of the three QPs (zbf_rows.h)
  // Per part of Step()'s agent loop (options.threads of them): the agent's
  // rows as arrays and the part's counters, merged in part order.
  struct alignas(64) Part {  // one cache line apart: the parts' counters are written by different threads
    std::vector<double> ax, ay, b;
    std::vector<int> ids;  // row k's neighbour (−1: obstacle), for the warm start
    ZbfRowStats rows;
    double max_kkt = 0.0;
    int infeasible = 0;
  };
  std::vector<Part> parts_;
  std::unique_ptr<internal::WorkerPool> pool_;
  std::vector<Eigen::Vector2d> rows_a_;  // AgentConstraints()' rows as Vector2d
  std::vector<double> rows_b_;
  std::vector<int> rows_ids_;
  std::size_t rows_ids_count_ = 0;
  std::vector<unsigned char> fell_back_;
  // Per agent: the neighbours whose rows its QP ended with at the last Step()
  // (two per agent, −1 when unused), in the order the solver added them.
  std::vector<int> warm_neighbours_;
  // Repair storage (allocated in Setup()): hop distance and group label per
  // agent, BFS queue, one group's members, local index per agent, rows,
  // multipliers and the group's nominal and repaired inputs.
  std::vector<int> hop_, label_, queue_, group_, local_;
  std::vector<PairwiseRow> repair_rows_;
  PairwiseProjector projector_;
  std::vector<Eigen::Vector2d> group_nominal_, group_u_;
  ZbfStepStats stats_;
  std::string message_;
};

}  // namespace concord::online
