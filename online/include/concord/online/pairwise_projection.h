#pragma once
// Projection of a stack of planar inputs onto a polyhedron whose rows each
// involve at most two agents:
//
//   minimise    ½ Σ_k ‖u_k − û_k‖²
//   subject to  a_rᵀ u_{i_r} + c_rᵀ u_{j_r} ≤ b_r      r = 0 … m−1   (j_r = −1: no second agent)
//
// This is the shape of the centralized ZBF-QP (6.19)–(6.21) restricted to a
// group of agents (pair rows, obstacle rows, velocity barriers and the box as
// rows), which ZbfQpController solves to repair per-agent QPs (6.24) that have
// no feasible point.
//
// Method: a primal-dual interior-point method with Mehrotra's
// predictor-corrector on the dense reduced system (I + Mᵀ Z S⁻¹ M) Δu = r
// (n = 2·agents unknowns; each row adds one 4×4 outer product), factorised
// by an envelope (profile) Cholesky in dense storage reserved by Setup(). Feasibility is what the
// caller needs exactly, so safety rows are tightened by `margin` (relative)
// and a point is accepted only when it meets each of them exactly (rows
// marked tighten = false: to rounding). Setup() checks the options and
// allocates; Solve() neither allocates nor throws.

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "concord/models/status.h"

namespace concord::online {

struct PairwiseRow {
  int i = 0;                                    // first agent (local index)
  int j = -1;                                   // second agent or −1
  Eigen::Vector2d a = Eigen::Vector2d::Zero();  // coefficients of u_i
  Eigen::Vector2d c = Eigen::Vector2d::Zero();  // coefficients of u_j (ignored when j = −1)
  double b = 0.0;
  // true: tightened by the margin and accepted only when met exactly (a
  // safety row). false: solved as given and accepted when met to rounding,
  // rounding_tolerance·(1 + |b|) — for rows such as a box that the caller
  // enforces exactly afterwards by clamping, and which may leave no interior
  // (a velocity at its limit gives b = 0).
  bool tighten = true;
};

struct PairwiseProjectionOptions {
  int max_iterations = 60;
  // Rows are solved as a·u ≤ b − margin·(1 + |b|) (relative); the answer is
  // accepted only when it meets every original row exactly.
  double margin = 1e-9;
  // Stop when the stationarity and row residuals are ≤ tolerance·(1 + scale)
  // and the mean complementarity sᵀz/m ≤ tolerance (dimensionless).
  double tolerance = 1e-10;
  double rounding_tolerance = 1e-12;  // for rows with tighten = false (relative)
  double step_fraction = 0.995;       // of the step to the boundary of s, z > 0

  // kSolved, or kInvalidInput with *why naming the field, its value and the
  // rule: max_iterations ≥ 1, margin and rounding_tolerance finite and ≥ 0,
  // tolerance finite and > 0, step_fraction in (0, 1).
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

struct PairwiseProjectionResult {
  // kSolved: converged and every original row met; kSolvedInaccurate: every
  // original row met but not converged (feasible, not exactly the
  // projection, e.g. the reduced system broke down near the end);
  // kIterationLimit: not
  // converged within max_iterations (an empty polyhedron is the usual cause:
  // no proof is given); kNumericalFailure: the reduced system broke down at an
  // infeasible point;
  // kInvalidInput: sizes beyond Setup(), a row's agent index out of range, a
  // zero row or non-finite data.
  Status status = Status::kNumericalFailure;
  int iterations = 0;
  // max_r (a_rᵀu_i + c_rᵀu_j − b_r) over the safety rows at the returned point (≤ 0 when solved)
  double max_violation = 0.0;
  double max_violation_untightened = 0.0;  // the same over rows with tighten = false
};

class PairwiseProjector {
 public:
  // Reserves storage for up to max_agents agents and max_rows rows (both
  // ≥ 0) and keeps the options. kInvalidInput (reason in *why) when a size is
  // negative or the options fail Validate(); Solve() then returns
  // kInvalidInput.
  [[nodiscard]] Status Setup(int max_agents, int max_rows, const PairwiseProjectionOptions& options = {},
                             std::string* why = nullptr);
  int max_agents() const { return max_agents_; }
  int max_rows() const { return max_rows_; }
  const PairwiseProjectionOptions& options() const { return options_; }

  // u has u_nominal's size and receives the projection (or the last iterate).
  PairwiseProjectionResult Solve(std::span<const Eigen::Vector2d> u_nominal, std::span<const PairwiseRow> rows,
                                 std::span<Eigen::Vector2d> u) noexcept;

 private:
  int max_agents_ = 0, max_rows_ = 0;
  bool set_up_ = false;
  PairwiseProjectionOptions options_;
  // Reduced matrix, then its Cholesky factor (lower, row-major), and the
  // first column of each row's envelope.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> h_;
  std::vector<int> first_;
  Eigen::VectorXd x_, dx_, rhs_, rd_;
  Eigen::VectorXd s_, z_, b_, rp_, ds_, dz_, w_, rc_, ds_aff_, dz_aff_;
};

}  // namespace concord::online
