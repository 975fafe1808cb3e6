#pragma once
// The projection QP: a sparse convex QP whose Hessian is diagonal,
//
//   minimise    ½ xᵀ D x + qᵀ x + r,   D = diag(d), every d_j > 0,
//   subject to  l ≤ A x ≤ u,
//
// solved exactly (to rounding) by a primal–dual active-set method. It is the
// shape of the centralized ZBF-QP (6.19)–(6.21) (D = I: the nearest safe
// inputs to the nominal ones), whose active rows at the optimum are few and
// form small clusters even when the pair graph is one large component.
//
// Method (the primal–dual active-set strategy, Hintermüller, Ito & Kunisch,
// SIAM J. Optim. 13(3), 2002, a semismooth Newton method on the KKT system):
// with W the rows held at a bound c_r (u_r or l_r; equality rows always), the
// point and multipliers of the equality-constrained problem are
//
//   (A_W D⁻¹ A_Wᵀ) y_W = −A_W D⁻¹ q − c_W,     x = −D⁻¹ (q + A_Wᵀ y_W),
//
// and W is updated in one sweep: a held row whose multiplier has the wrong
// sign (y_r < 0 at u_r, y_r > 0 at l_r) is released, a free row that x
// violates is held at the bound it crosses. When a sweep changes nothing, x
// meets every row and the multipliers have the right signs: x is optimal
// (KKT holds to rounding). The normal matrix A_W D⁻¹ A_Wᵀ is block diagonal
// by the connected components of the held rows, so one sparse Cholesky
// (CHOLMOD, internal::CholmodFactor) factorises every cluster at once; dependent
// held rows (a degenerate vertex) are handled by a tiny diagonal shift
// removed again by iterative refinement against the unshifted matrix.
//
// A warm start (the previous control step's multipliers, carried to the new
// rows by CarryRowMultipliers) gives the first W; then one or two sweeps
// usually confirm it. The method is not guaranteed to terminate on every
// problem (from far away it can cycle or drift to ever more held rows), and
// an empty polyhedron has no point to converge to, so a cold start, or a
// warm one that does not settle within max_iterations sweeps (or drifts:
// see projection_qp.cc), goes to the interior-point solver (sparse_qp.h),
// warm-started from the caller's start. Once its residuals are below
// crossover_tolerance, after each of its iterations the sweeps restart from
// the active set its iterate indicates (Tapia's indicator: multiplier
// against slack); the first crossover that settles ends both with the exact
// point. If none does, the interior point's own answer is returned — its
// status (e.g. kPrimalInfeasible) is then the answer.
//
// Allocates (the reference and benchmark path, like SparseQpSolver).

#include <memory>
#include <string>

#include "concord/models/status.h"
#include "concord/online/sparse_qp.h"

namespace concord::online {

namespace internal {
class CholmodFactor;
}

struct ProjectionQpOptions {
  // Accept the active-set point when, all in the ∞-norm (the rule of
  // SparseQpOptions::tolerance),
  //   ‖Dx + q + Aᵀy‖ ≤ tolerance·(1 + max(‖Dx‖, ‖q‖, ‖Aᵀy‖)),
  //   max violation of l ≤ Ax ≤ u ≤ tolerance·(1 + max(‖Ax‖, ‖finite bounds‖)),
  //   Σ_r |y_r|·|a_rᵀx − c_r| ≤ tolerance·(1 + |objective|),
  // and every multiplier has its sign to tolerance·(1 + ‖y‖).
  double tolerance = 1e-9;
  // Sweeps of the active-set method from a warm start before the
  // interior-point solver takes over (a cold start goes to it directly).
  int max_iterations = 10;
  // Crossovers are tried once the interior point's largest relative
  // residual (the three of SparseQpOptions::tolerance) is ≤ this.
  double crossover_tolerance = 1e-3;
  // Sweeps per crossover attempt.
  int max_crossover_sweeps = 3;
  // A warm start holds row r at a bound when
  // |y_r| > start_multiplier_threshold·(1 + ‖y‖∞), with the bound its sign gives.
  double start_multiplier_threshold = 1e-7;
  // Diagonal shift of the normal matrix, relative to (1 + its largest
  // diagonal entry); removed by refinement (≤ max_refinement_steps, until the
  // unshifted residual is ≤ 1e-15·(1 + ‖rhs‖∞) or stops halving).
  double regularization = 1e-13;
  int max_refinement_steps = 8;
  // The interior-point solver for the fallback (tolerance taken from above).
  SparseQpOptions fallback;
  // false: no fallback; a problem the active-set method does not solve ends
  // kIterationLimit (or kNumericalFailure) with the last sweep's point.
  bool use_fallback = true;

  // kSolved, or kInvalidInput with *why naming the field, its value and the
  // rule: tolerance and crossover_tolerance finite and > 0, regularization finite and ≥ 0,
  // max_iterations, max_crossover_sweeps and max_refinement_steps ≥ 0,
  // start_multiplier_threshold finite and ≥ 0, and `fallback`'s rules.
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

struct ProjectionQpResult : SparseQpResult {
  int active_set_iterations = 0;  // sweeps (each one factorisation of the normal matrix)
  int active_rows = 0;            // rows held at a bound at the end of the active-set method
  bool used_interior_point = false;
  int interior_point_iterations = 0;
};

class ProjectionQpSolver {
 public:
  // Keeps the options, checked once here: options that fail Validate() make
  // every Solve() return kInvalidInput with that message.
  explicit ProjectionQpSolver(ProjectionQpOptions options = {});
  ~ProjectionQpSolver();
  ProjectionQpSolver(const ProjectionQpSolver&) = delete;
  ProjectionQpSolver& operator=(const ProjectionQpSolver&) = delete;

  // kSolved with x, y (Dx + q + Aᵀy = 0, y_r > 0 at u_r, y_r < 0 at l_r),
  // else the interior-point solver's status (see above). kInvalidInput, with
  // the reason in `message`, for the data rules of CheckSparseQpProblem() or
  // a P that is not diagonal with entries > 0 (naming the entry). `warm`
  // (x and y of the problem's sizes, finite; otherwise ignored): rows with
  // y_r > 0 start held at u_r, y_r < 0 at l_r.
  ProjectionQpResult Solve(const SparseQpProblem& problem, const SparseQpWarmStart* warm = nullptr);

  const ProjectionQpOptions& options() const { return options_; }

 private:
  ProjectionQpOptions options_;
  Status options_status_ = Status::kSolved;
  std::string options_message_;
  std::unique_ptr<internal::CholmodFactor> factor_;
  std::unique_ptr<SparseQpSolver> fallback_;  // the interior point (at `tolerance`)
};

}  // namespace concord::online
