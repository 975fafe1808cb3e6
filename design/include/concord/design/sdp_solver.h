#pragma once
// The in-house SDP solver: a log-det barrier path-following method whose
// Newton/line-search engine is Ipopt.
//
// Problem (SDPA primal form, sdp_problem.h):
//   minimise cᵀy  s.t.  F(y) = Σ y_i F_i − F_0 ⪰ 0;  dual: maximise F_0•X s.t. F_i•X = c_i, X ⪰ 0.
//
// Algorithm (both phases run the same path-following loop):
//  * Centring. For a barrier parameter μ > 0, Ipopt minimises
//      f_μ(y) = cᵀy − μ log det F(y) − μ log(R − tr F(y))
//    (unconstrained NLP, exact gradient c_i − μ F_i•F⁻¹ + μ tr F_i / s and
//    Hessian μ tr(F⁻¹F_iF⁻¹F_j) + μ trF_i trF_j / s², s = R − tr F(y); Ipopt
//    is given f_μ/μ so that its line search works on numbers of order 1). A
//    trial point outside the cone (Cholesky of a block fails) makes eval_f /
//    eval_grad_f return false, so Ipopt cuts the step back. A centring ends
//    at the first Ipopt iterate (tested in Ipopt's iterate callback) whose
//    Newton decrement δ = sqrt(ΔᵀHΔ/μ), Δ = −H⁻¹∇f_μ, is ≤
//    centring_decrement; the Hessian is assembled once per point and reused
//    by Ipopt. When a whole Ipopt run ends with δ ≥ 1, μ is raised tenfold
//    and the point re-centred. The trace bound R keeps f_μ bounded below
//    when the primal feasible set is unbounded in directions of zero cost
//    (gpp100, qap5: no strictly feasible X); R = trace_bound_factor ·
//    max(1, tr F(y₀)), enlarged by trace_bound_growth only when the bound
//    binds (s < 10⁻³ R) or, at the end of the path, its multiplier μ/s
//    spoils dual feasibility — growing it otherwise only worsens the
//    conditioning of F(y).
//  * Dual estimate. At the centred point the Newton step gives
//    X = μ (F⁻¹ − F⁻¹ (Σ Δ_i F_i) F⁻¹) (symmetrised), which satisfies
//    F_i•X = c_i up to rounding and the trace-bound term μ trF_i/s (a
//    primal-dual "corrector" on top of Ipopt's centring), refined on the true
//    residual; late on the path it is projected (least squares, Gram matrix
//    of the F_i) onto F_i•X = c_i when it stays PSD. X is accepted when
//    λ_min(X) ≥ −cone_tolerance/10; otherwise the estimate is X = μ F(y)⁻¹.
//  * Barrier update (predictor). With the central-path tangent
//    d = −H⁻¹c (dy/dμ = H⁻¹c/μ), the solver steps from y + Δ by β·d with
//    β = min(1 − min_mu_ratio, step_fraction · α_max) (α_max: largest step to
//    the boundary along d) and sets μ ← (1 − β) μ; Ipopt then re-centres.
//  * Stop (phase II). When that X is PSD and err1, |err5|, err6 ≤ the targets,
//    or when the best point (below) meets the optimal tolerances and three
//    barrier updates in a row have not improved it (rounding in F_i•X grows
//    as μ shrinks: control3/4).
//    A run that ends otherwise reports the best point seen whose λ_min(F(y))
//    exceeds the rounding bound ε‖Σ|y_i||F_i| + |F_0|‖_F.
//  * Phase I. If F(0) is not positive definite, the same loop runs on
//    minimise t s.t. F(y) + t I ⪰ 0 from (0, t₀) and stops at the first
//    Ipopt iterate with t < 0 (a strictly feasible y). Its trace bound grows
//    by the same rule; a phase I that breaks down is run once more with a
//    small bound (phase1_retry_trace_bound_factor). It always ends with one
//    of three answers (or a limit):
//     - a strictly feasible y (then phase II);
//     - kPrimalInfeasible, with a certificate tested in the original
//       problem's terms at every barrier update: the phase-I dual estimate
//       without its t ≥ −τ block, projected onto the PSD cone (eigenvalues
//       clipped at 0; a rebuilt block with λ_min < 0 by rounding shifted by
//       2|λ_min| I) and scaled to tr X = 1, passes when λ_min(X) ≥ 0 and
//       ‖(F_i•X)_i‖₂ + ρ ≤ infeasibility_tolerance · (F_0•X − ρ_0), ρ and ρ_0
//       bounding the rounding of the inner products (4ε Σ|F_i|•|X|). So the
//       claim and any independent re-check of ‖(F_i•X)_i‖ ≤ tol · F_0•X on
//       the returned X are the same rule. The message states what X proves:
//       no y with ‖y‖₂ < F_0•X / ‖(F_i•X)_i‖₂ has F(y) ⪰ 0;
//     - kIllPosed, when neither exists at the solver's precision: phase I
//       ended without a limit — its path converged (μ·n ≤ target_gap ·
//       max(|t|, phase1_boundary_tolerance · max(1, ‖F_0‖_F))) at t > 0
//       with no passing certificate, or its centrings broke down — and its
//       best point has λ_min(F(y)) ≥ −phase1_boundary_tolerance ·
//       max(1, ‖F_0‖_F). The LMI is on the boundary of feasibility: feasible
//       but not strictly, or infeasible by less than what a certificate can
//       show in double precision (e.g. by a strict margin of 1e-8, where
//       F_0•X ≤ 1e-8 while F_i•X rounds at ~1e-15). The message gives the
//       best point's λ_min(F(y)) and ‖y‖₂ and the best certificate
//       candidate's ratio against the tolerance.
//    A phase I that breaks down far from the boundary is kNumericalFailure;
//    one stopped by a limit, kIterationLimit.
//  * Dual infeasibility. Searched for only when phase II ends without its
//    targets and its best point is not `optimal` (an optimal pair rules it
//    out). When the trace bound stays active at R =
//    trace_bound_max_factor · max(1, tr F(y₀)), d = (y − y₀) normalised to
//    cᵀd = −1 is returned if λ_min(Σ d_i F_i) ≥ −infeasibility_tolerance ·
//    ‖Σ d_i F_i‖_F (Σ d_i F_i ⪰ 0 and cᵀd < 0 prove no X is feasible).
//  * Status (never folded): kSolved only when err1, err3, |err5|, err6 ≤
//    optimal_tolerance and err2, err4 ≤ cone_tolerance; kSolvedInaccurate
//    when all six ≤ inaccurate_tolerance; else kIterationLimit /
//    kNumericalFailure as the run ended. Phase I's answers: above.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "concord/design/sdp_problem.h"
#include "concord/models/status.h"

namespace concord::design {

struct SdpSolverOptions {
  // Stop phase II when the corrected dual estimate is PSD and err1 ≤ this
  // (relative dual feasibility).
  double target_feasibility = 1e-8;
  // ... and |err5| ≤ this and err6 ≤ this (relative duality gap).
  double target_gap = 1e-8;
  // kSolved only when err1, err3, |err5|, err6 ≤ this ...
  double optimal_tolerance = 1e-7;
  // ... and err2, err4 ≤ this.
  double cone_tolerance = 1e-12;
  // kSolvedInaccurate when all six DIMACS errors ≤ this (else a failure status).
  double inaccurate_tolerance = 1e-3;
  // Predictor: fraction of the step to the boundary along the tangent.
  double step_fraction = 0.9;
  // Smallest ratio μ_new / μ in one barrier update (largest reduction 1/this).
  double min_mu_ratio = 0.01;
  // Largest ratio μ_new / μ (used when the predictor step is short).
  double max_mu_ratio = 0.5;
  // A centring ends at the first Ipopt iterate whose Newton decrement
  // δ = sqrt(ΔᵀHΔ/μ) (Δ = −H⁻¹∇f_μ) is ≤ this; δ < 1 keeps the corrected dual
  // estimate positive definite.
  double centring_decrement = 0.5;
  // Ipopt iterations per centring (a centring that needs more is abandoned:
  // μ is raised, or the run ends after three in a row).
  int max_centring_iterations = 30;
  // Barrier updates (outer iterations), over both phases.
  int max_outer_iterations = 150;
  // Ipopt iterations (Newton steps), over all centrings and both phases.
  int max_newton_iterations = 800;
  // Wall-clock limit in seconds (kIterationLimit when exceeded).
  double time_limit_s = std::numeric_limits<double>::infinity();
  // Trace bound R = factor · max(1, tr F(y₀)); grown by `growth` while active up to `max_factor`.
  double trace_bound_factor = 1e4;
  double trace_bound_growth = 1e4;
  double trace_bound_max_factor = 1e12;
  // Phase I runs first with R = trace_bound_factor · max(1, tr of its start).
  // When that run ends with neither a feasible point nor a certificate, it is
  // run once more from the start with R = this · max(1, tr of its start): the
  // analytic centre of a trace-bounded set with a recession direction lies
  // near the bound (s ≈ R/(n+1)), and a far centre can take more Newton steps
  // than a centring allows (the Chapter 2 analysis LMIs at ε = 0, τ_M = 1).
  double phase1_retry_trace_bound_factor = 10.0;
  // Relative residual allowed in an infeasibility certificate (see above).
  double infeasibility_tolerance = 1e-8;
  // Phase I that ends with neither a strictly feasible point nor a
  // certificate (its centrings broke down, not a limit) reports kIllPosed
  // when its best point y has λ_min(F(y)) ≥ −this · max(1, ‖F_0‖_F): the LMI
  // is on the boundary of feasibility at the solver's precision. Otherwise
  // kNumericalFailure.
  double phase1_boundary_tolerance = 1e-6;

  // kSolved, or kInvalidInput with *why naming the field, its value and the
  // rule. SolveSdp() throws std::invalid_argument with that message.
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

struct SdpResult {
  Status status = Status::kNumericalFailure;
  Eigen::VectorXd y;               // primal point (empty unless a point was found)
  std::vector<Eigen::MatrixXd> Z;  // F(y), dense blocks (diagonal blocks as diagonal matrices)
  std::vector<Eigen::MatrixXd> X;  // dual estimate, dense blocks
  double primal_objective = std::numeric_limits<double>::quiet_NaN();  // cᵀy
  double dual_objective = std::numeric_limits<double>::quiet_NaN();    // F_0 • X
  DimacsErrors dimacs;                                                 // of (y, Z, X); all zero until computed
  bool dimacs_valid = false;
  int iterations = 0;         // Ipopt iterations (Newton steps), both phases
  int phase1_iterations = 0;  // of which in phase I
  int phase1_restarts = 0;    // phase-I runs that failed and were restarted (see phase1_retry_trace_bound_factor)
  int outer_iterations = 0;   // barrier-parameter updates, both phases
  double mu = 0.0;            // final barrier parameter
  double solve_time_s = 0.0;
  int ipopt_status = 0;  // last Ipopt ApplicationReturnStatus (backend detail)
  std::string ipopt_status_name;
  // kPrimalInfeasible: X ⪰ 0 with tr X = 1, F_0•X > 0 and
  // ‖(F_i•X)_i‖₂ ≤ infeasibility_tolerance · F_0•X (with the rounding margin
  // above). Empty for every other status (kIllPosed included).
  std::vector<Eigen::MatrixXd> primal_infeasibility_certificate;
  // kDualInfeasible: d with Σ d_i F_i ⪰ 0 (to tolerance) and cᵀd = −1.
  Eigen::VectorXd dual_infeasibility_certificate;
  std::string message;
  std::string Summary() const;
};

// Solves `problem` (validated first: throws std::invalid_argument on bad
// sizes or indices). An infeasible or unbounded problem, or a failed solve,
// is a status, never an exception.
SdpResult SolveSdp(const SdpProblem& problem, const SdpSolverOptions& options = {});

}  // namespace concord::design
