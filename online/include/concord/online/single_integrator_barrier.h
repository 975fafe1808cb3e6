#pragma once
// The Robotarium's barrier certificate for N single integrators ṗ_i = u_i
// (rps: rps/utilities/barrier_certificates.py,
// create_single_integrator_barrier_certificate and its _with_boundary
// variant), with the same meaning and exact solves:
//
//   1. each column of the requested velocities is scaled to 2-norm ≤ m:
//      ĉ_i = dxi_i · m/‖dxi_i‖ when ‖dxi_i‖ > m (magnitude_limit), else dxi_i;
//   2. u* = argmin Σ_i ‖u_i − ĉ_i‖²
//           s.t. 2Δp_ijᵀ(u_i − u_j) ≥ −γ h_ij³,  h_ij = ‖p_i − p_j‖² − r²,   every pair i < j
//                n_wᵀu_i ≤ k_w (c_w − r/2 − n_wᵀp_i)³                       every wall w, agent i
//      (walls only with a boundary [x_min, x_max, y_min, y_max]: y ≤ y_max,
//      −y ≤ −y_min, x ≤ x_max, −x ≤ −x_min, k_w = boundary_gain_factor·γ,
//      0.4γ in rps). No bound on u: the QP is a projection.
//
// The rows come from the one ZBF row builder (zbf_rows.h, its
// single-integrator kind). rps forms all C(N,2) pair rows; here only the pairs
// within a reach radius R, which loses nothing: for any inputs,
// |2Δp_ijᵀ(u_i − u_j)| ≤ 4d U (d = ‖Δp_ij‖, U = max_i ‖u_i‖), so every pair
// with γ(d² − r²)³ ≥ 4dU holds by itself; R(U) is the one root of
// γ(d² − r²)³ = 4dU above r (ReachRadius()).
//
//  * kCentralized (default): the joint QP above, solved by the sparse
//    interior-point solver (sparse_qp.h) at tolerance 1e-9 (rps: cvxopt at
//    reltol = feastol = 1e-2). R is chosen from U = max_i ‖ĉ_i‖, then
//    checked against the solution: if max_i ‖u*_i‖ > U, the QP is solved again
//    with R(max_i ‖u*_i‖), up to max_passes times, then with every pair. So the
//    answer is the optimum of the full QP. The safety rows are solved as
//    aᵀu ≤ b − row_margin·(1 + |b|), so the answer meets each original row exactly.
//  * kDistributed: the per-agent QPs (6.24) with the neighbourhood repair
//    (zbf_qp_controller.h), each agent holding half of every pair row, with
//    the box ‖u_i‖∞ ≤ 2m (which no agent's QP reaches while every h ≥ 0: u_i = 0
//    is feasible, so ‖u_i − ĉ_i‖ ≤ ‖ĉ_i‖ ≤ m) and R = R(2√2 m). The answer is
//    feasible but not the joint optimum (the split is fixed).
//
// Setup() checks the options and allocates; Apply() allocates too (the rows
// of the centralized QP, and the rows its diagnostics re-check in either mode:
// this is a filter called per step from Python, not the embedded
// allocation-free path, which is ZbfQpController::Step()). It throws nothing
// but std::bad_alloc and returns a status.

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "concord/models/status.h"
#include "concord/online/sparse_qp.h"
#include "concord/online/zbf_qp_controller.h"
#include "concord/online/zbf_rows.h"

namespace concord::online {

enum class BarrierMode {
  kCentralized,  // the joint QP, exact (the meaning of rps)
  kDistributed,  // per-agent QPs with the neighbourhood repair: feasible, not the joint optimum
};

struct SingleIntegratorBarrierOptions {
  double barrier_gain = 100.0;    // γ > 0 of ḣ_ij ≥ −γh_ij³ (rps barrier_gain; 1/(m⁴·s))
  double safety_radius_m = 0.17;  // r > 0: h_ij = ‖p_i − p_j‖² − r² (rps safety_radius)
  double magnitude_limit = 0.2;   // m > 0 (m/s): the scaling of step 1 (rps magnitude_limit)
  // The rps _with_boundary variant: walls at x_min, x_max, y_min, y_max (m),
  // with gain boundary_gain_factor·γ and the margin r/2.
  bool boundary = false;
  Eigen::Vector4d boundary_points = Eigen::Vector4d(-1.6, 1.6, -1.0, 1.0);
  double boundary_gain_factor = 0.4;
  BarrierMode mode = BarrierMode::kCentralized;
  // Centralized: the sparse QP (tolerance 1e-9 relative), the safety rows'
  // tightening (relative, ≥ 0) and the reach passes (≥ 1) before every pair is used.
  SparseQpOptions qp;
  double row_margin = 1e-9;
  int max_passes = 3;
  // Distributed: the repair (zbf_qp_controller.h).
  ZbfRepair repair = ZbfRepair::kNeighbourhood;

  // kSolved, or kInvalidInput with *why naming the field, its value and the
  // rule: γ, r, m finite and > 0; with a boundary x_min < x_max, y_min < y_max
  // (finite), each side at least r apart, boundary_gain_factor finite and > 0;
  // row_margin finite and ≥ 0; max_passes ≥ 1; qp valid.
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

// What the last Apply() did.
struct SingleIntegratorBarrierDiagnostics {
  // kSolved; kInvalidInput (sizes, non-finite input, not set up: u = ĉ where
  // finite, else 0); centralized: the sparse QP's status when it did not
  // solve (u = its last iterate); distributed: kPrimalInfeasible when an agent
  // is left on the minimal-slack fallback.
  Status status = Status::kNumericalFailure;
  int num_agents = 0;
  int clipped = 0;              // columns scaled by step 1
  double reach_radius_m = 0.0;  // R of the rows solved (pairs beyond it cannot bind)
  int passes = 0;               // centralized: QPs solved (R grown passes − 1 times)
  int pair_rows = 0, wall_rows = 0;
  // min h_ij over the pair rows formed (+∞ when none; a pair beyond R has h ≥ R² − r²)
  double min_barrier = std::numeric_limits<double>::infinity();
  double min_wall_barrier = std::numeric_limits<double>::infinity();  // min h_w over the wall rows
  // max over every pair and wall row formed of (aᵀu − b)₊ at the answer, in
  // rps' form of the rows (−2Δp_ijᵀ(u_i − u_j) ≤ γh_ij³), and how many rows
  // exceed b by more than the rounding of a double-precision solve of the row,
  // 16ε(|b| + Σ_k |a_k|(|u_k| + |ĉ_k|)) (the centralized rows are solved
  // tightened, so there max_violation is 0; a per-agent solve meets its active
  // rows with equality, to that rounding)
  double max_violation = 0.0;
  int violations = 0;
  // min over the same rows of the slack b − aᵀu in rps' form (≥ 0: met; the
  // rows that bind have slack ≈ 0; +∞ when no row was formed)
  double min_slack = std::numeric_limits<double>::infinity();
  double objective = 0.0;  // Σ_i ‖u_i − ĉ_i‖² (rps' objective without its constant)
  int qp_iterations = 0;   // centralized: interior-point iterations over the passes
  // Distributed: agents whose QP (6.24) was infeasible, repaired, left on the fallback.
  int infeasible = 0, repaired = 0, fallbacks = 0;
  std::string message;
};

class SingleIntegratorBarrierCertificate {
 public:
  SingleIntegratorBarrierCertificate();
  ~SingleIntegratorBarrierCertificate();

  // Checks the options (kInvalidInput with the reason in *why) and allocates for N ≥ 0 agents.
  [[nodiscard]] Status Setup(int num_agents, const SingleIntegratorBarrierOptions& options, std::string* why = nullptr);

  // u (size N) from the requested velocities dxi and positions x (size N
  // each). The status and the diagnostics are in diagnostics().
  Status Apply(std::span<const Eigen::Vector2d> dxi, std::span<const Eigen::Vector2d> x, std::span<Eigen::Vector2d> u);

  const SingleIntegratorBarrierDiagnostics& diagnostics() const { return diagnostics_; }
  int num_agents() const { return n_; }
  const SingleIntegratorBarrierOptions& options() const { return options_; }

  // R(U): the one d > r with γ(d² − r²)³ = 4dU (r for U = 0); every pair
  // farther apart than it holds for inputs of norm ≤ U.
  static double ReachRadius(double barrier_gain, double safety_radius_m, double max_input_norm);

 private:
  Status Centralized(std::span<const Eigen::Vector2d> x, std::span<Eigen::Vector2d> u);
  Status Distributed(std::span<const Eigen::Vector2d> x, std::span<Eigen::Vector2d> u);
  // The rows of x at neighbour radius `radius` (Setup of rows_); false when the grid cannot hold them.
  bool SetRadius(double radius);
  // Counts, extremes and violations of the rows at the answer u (untightened rows).
  void Check(std::span<const Eigen::Vector2d> x, std::span<const Eigen::Vector2d> u);
  ZbfQpOptions RowOptions(double radius, double box) const;

  SingleIntegratorBarrierOptions options_;
  int n_ = 0;
  bool set_up_ = false;
  ZbfRows rows_;
  double rows_radius_ = -1.0;
  std::unique_ptr<SparseQpSolver> solver_;
  ZbfQpController distributed_;
  std::vector<Eigen::Vector2d> clipped_, zeros_;
  SingleIntegratorBarrierDiagnostics diagnostics_;
};

}  // namespace concord::online
