#pragma once
// A sparse convex QP solver whose linear algebra is SuiteSparse CHOLMOD:
//
//   minimise    ½ xᵀ P x + qᵀ x + r
//   subject to  l ≤ A x ≤ u
//
// with P ⪰ 0 (n×n), A (m×n), l_i ∈ [−∞, ∞), u_i ∈ (−∞, ∞]; rows with
// l_i = u_i are equalities. It is the form of the Maros–Mészáros set and of
// the centralized ZBF-QP (6.19)–(6.21) over all 2N inputs.
//
// Method: Mehrotra predictor–corrector primal–dual interior point on
//   minimise ½xᵀPx + qᵀx  s.t.  A_E x = b,  G x + s = h,  s ≥ 0,
// G stacking +a_i for finite u_i and −a_i for finite l_i. Each Newton step
// solves the reduced quasidefinite system
//   [P + Gᵀ W G + ρI   A_Eᵀ] [dx]   [r₁]
//   [A_E               −δI ] [dy] = [r₂],   W = diag(z/s),
// factorised by CHOLMOD (LLᵀ when there are no equalities, simplicial LDLᵀ
// otherwise; AMD ordering) with iterative refinement against the
// unregularised system. The symbolic analysis is kept while the sparsity
// patterns of P and A do not change, so a trajectory of QPs with the same
// pattern (the ZBF-QP with unchanged neighbour sets) pays for it once.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "concord/models/status.h"

namespace concord::online {

namespace internal {
class CholmodFactor;
}

struct SparseQpProblem {
  Eigen::SparseMatrix<double> P;  // n×n, symmetric PSD; only the upper triangle (incl. diagonal) is read
  Eigen::VectorXd q;              // n
  double r = 0.0;                 // constant term of the objective
  Eigen::SparseMatrix<double> A;  // m×n
  Eigen::VectorXd l, u;           // m each, l ≤ u; ±infinity for no bound
};

struct SparseQpOptions {
  // Stop (kSolved) when, all in the ∞-norm,
  //   ‖Px + q + Aᵀy‖ ≤ tolerance·(1 + max(‖Px‖, ‖q‖, ‖Aᵀy‖)),
  //   ‖primal residual‖ ≤ tolerance·(1 + max(‖Ax‖, ‖bounds‖)),
  //   sᵀz ≤ tolerance·(1 + |objective|)   (dimensionless, relative).
  double tolerance = 1e-9;
  int max_iterations = 200;
  // Static regularisation of the reduced system (ρ on the primal block, δ on
  // the equality block), removed again by iterative refinement. Units of P.
  double primal_regularization = 1e-8;
  double dual_regularization = 1e-8;
  // At most this many refinement steps per solve; stop when the unregularised
  // residual ‖r‖∞ ≤ refinement_tolerance·(1 + ‖rhs‖∞) or when a step fails to
  // halve it (refinement has reached the rounding level).
  int max_refinement_steps = 20;
  double refinement_tolerance = 1e-14;
  // Allow CHOLMOD's supernodal LLᵀ when there are no equality rows (CHOLMOD
  // then picks supernodal or simplicial by the flop count per factor entry).
  // On the bench scene (bench/qp_centralized.cc, CPU time, OMP_THREAD_LIMIT=1)
  // supernodal took 84 ms per warm step at N = 1000 against 135 ms
  // simplicial; at N = 100 both were alike.
  bool supernodal_factorization = true;
  // Fill-reducing ordering of the reduced system; kAuto: METIS nested
  // dissection from `metis_min_size` columns on, AMD below (N = 5000 bench
  // scene: factor 1.46e6 entries with METIS, 1.68e6 with AMD; N ≤ 1000: AMD
  // as good and cheaper to compute).
  enum class Ordering { kAmd, kMetis, kBest, kAuto };
  Ordering ordering = Ordering::kAuto;
  int metis_min_size = 5000;
  // When the pattern changes but the number of variables and equality rows
  // does not, keep the previous fill-reducing ordering and redo only the
  // symbolic factorisation (cheaper than a new AMD/METIS ordering; the factor
  // may fill a little more).
  bool reuse_ordering = true;
  // The centring target σμ is kept at or above this times the mean
  // complementarity the gap test needs, tolerance·(1 + |objective|)/m_G
  // (dimensionless).
  double centering_floor = 0.1;
  // Fraction of the step to the boundary of s ≥ 0, z ≥ 0 taken each iteration.
  double step_fraction = 0.99;
  // Declare primal (dual) infeasibility when a certificate with relative
  // residual ≤ this is found in the iterates (dimensionless).
  double infeasibility_tolerance = 1e-9;
  // Warm start: slacks and multipliers are lifted to at least this times
  // (1 + their ∞-norm) so the start is interior (dimensionless).
  double warm_start_interior_margin = 1e-3;

  // kSolved, or kInvalidInput with *why naming the field, its value and the
  // rule: tolerance, infeasibility_tolerance and warm_start_interior_margin
  // finite and > 0; the regularisations, refinement_tolerance and
  // centering_floor finite and ≥ 0; max_iterations ≥ 1,
  // max_refinement_steps ≥ 0, metis_min_size ≥ 0; step_fraction in (0, 1).
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

// kSolved, or kInvalidInput with *why naming the field and the rule: P
// square n×n with n ≥ 1, q of size n, A with n columns, l and u of A's row
// count with l ≤ u, l < ∞, u > −∞ and no NaN; q, r, P and A finite.
[[nodiscard]] Status CheckSparseQpProblem(const SparseQpProblem& problem, std::string* why = nullptr);

// Start point for Solve(): x (n) and the row multipliers y (m) of a previous
// solution, e.g. the last control step.
struct SparseQpWarmStart {
  Eigen::VectorXd x;
  Eigen::VectorXd y;
};

// Row multipliers of a previous solution carried over to a new problem whose
// rows may have changed (the ZBF-QP gains and loses neighbour pairs from step
// to step): a row of `a_new` takes the multiplier of the row of `a_prev`
// with the same column pattern (sorted column indices; the k-th such row of
// a_new the k-th of a_prev), 0 when there is none. Returns a_new.rows()
// values; y_prev must have a_prev.rows().
Eigen::VectorXd CarryRowMultipliers(const Eigen::SparseMatrix<double>& a_prev, const Eigen::VectorXd& y_prev,
                                    const Eigen::SparseMatrix<double>& a_new);

// Watches the iterates of SparseQpSolver::Solve(): once the largest of the
// three relative residuals of SparseQpOptions::tolerance is ≤ start_below,
// `stop` is called after each iteration's residuals with the iterate in the
// problem's terms (x, and y as in SparseQpResult); returning true ends the
// solve there (status kIterationLimit, message "stopped by the observer").
// For a caller that can finish the job from an approximate point, e.g. the
// crossover of projection_qp.h.
struct SparseQpObserver {
  double start_below = 0.0;
  std::function<bool(const Eigen::VectorXd& x, const Eigen::VectorXd& y)> stop;
};

struct SparseQpResult {
  Status status = Status::kNumericalFailure;
  Eigen::VectorXd x;  // n
  // Row multipliers: Px + q + Aᵀy = 0 at the optimum; y_i > 0 where row i is
  // at u_i, y_i < 0 where it is at l_i.
  Eigen::VectorXd y;
  double objective = 0.0;
  int iterations = 0;
  double primal_residual = 0.0;  // max violation of l ≤ Ax ≤ u (absolute)
  double dual_residual = 0.0;    // ‖Px + q + Aᵀy‖∞ (absolute)
  double gap = 0.0;              // sᵀz
  double setup_time_s = 0.0;     // pattern and symbolic analysis (0 when reused)
  double solve_time_s = 0.0;
  bool analysis_reused = false;
  bool ordering_reused = false;  // new symbolic analysis with the previous ordering
  double factor_nonzeros = 0.0;
  std::string message;
  std::string Summary() const;
};

class SparseQpSolver {
 public:
  // Keeps the options, checked once here: options that fail Validate() make
  // every Solve() return kInvalidInput with that message.
  explicit SparseQpSolver(SparseQpOptions options = {});
  ~SparseQpSolver();
  SparseQpSolver(const SparseQpSolver&) = delete;
  SparseQpSolver& operator=(const SparseQpSolver&) = delete;

  // Solves the problem; invalid data (sizes, l > u, non-finite P, q, A) or
  // options give kInvalidInput with the reason in `message`. Reuses the previous symbolic
  // analysis when the patterns of P and A and the bound classes are unchanged.
  SparseQpResult Solve(const SparseQpProblem& problem, const SparseQpWarmStart* warm = nullptr,
                       const SparseQpObserver* observer = nullptr);

  const SparseQpOptions& options() const { return options_; }

 private:
  struct Structure;
  SparseQpOptions options_;
  Status options_status_ = Status::kSolved;
  std::string options_message_;
  std::unique_ptr<Structure> s_;
  std::unique_ptr<internal::CholmodFactor> factor_;
};

}  // namespace concord::online
