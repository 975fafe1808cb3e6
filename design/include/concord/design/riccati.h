#pragma once
// Algebraic Riccati equations: the continuous (CARE) and the discrete (DARE)
// one, in the generalised forms that scipy and SLICOT solve, so that
// residuals compare like with like.
//
//   CARE  AᵀXE + EᵀXA − (EᵀXB + S) R⁻¹ (BᵀXE + Sᵀ) + Q = 0
//   DARE  AᵀXA − EᵀXE − (AᵀXB + S)(R + BᵀXB)⁻¹(BᵀXA + Sᵀ) + Q = 0
//
// The thesis uses the CARE with E = I, S = 0 in (6.4).
//
// Method (both equations): the stable invariant subspace of a 2n×2n matrix
// from a real Schur form that Concord reorders itself (internal/schur_reorder),
// then Newton refinement on the original equation (Kleinman 1968 for the CARE,
// Hewer 1971 for the DARE) with Bartels–Stewart Lyapunov/Stein solves.
//  * CARE: E and S are eliminated (Â = E⁻¹(A − BR⁻¹Sᵀ), B̂ = E⁻¹B,
//    Q̂ = Q − SR⁻¹Sᵀ, Y = EᵀXE), the Hamiltonian [Â −ρĜ; −Q̂/ρ −Âᵀ] with
//    Ĝ = B̂R⁻¹B̂ᵀ and the scaling ρ = √(‖Q̂‖_F/‖Ĝ‖_F) is reduced to real Schur
//    form and its eigenvalues with Re λ < 0 are moved to the top.
//  * DARE: the (2n+m)×(2n+m) extended symplectic pencil (which needs no R⁻¹,
//    so a singular R is allowed) is compressed to 2n×2n by a QR
//    factorisation of its last block column (Van Dooren 1981), then turned
//    into a matrix by the Cayley transform T = (L ± M)⁻¹(L ∓ M), which maps
//    |λ| < 1 to Re μ < 0; the sign with the better-conditioned inverse is used.
// The solution is X = E⁻ᵀ (ρ U₂U₁⁻¹) E⁻¹ from the leading n Schur vectors [U₁; U₂].
//
// Definiteness rules (checked at the boundary, std::invalid_argument):
//  * Q = Qᵀ (indefinite Q is allowed, e.g. CAREX 2.5, DAREX 1.4), R = Rᵀ,
//    E nonsingular (descriptor systems with singular E are not supported).
//  * CARE: R ≻ 0 (λ_min(R) > 0).
//  * DARE: R ⪰ 0 (λ_min(R) ≥ −symmetry_tolerance·max(1, ‖R‖_F)); R may be
//    singular. R + BᵀXB must be nonsingular at the solution (checked after
//    the solve, kNoStabilizingSolution when not); it need not be definite —
//    it is indefinite at the stabilising solutions of DAREX 1.2 and 1.4.
// Complex data are not supported (the matrices are real).

#include <Eigen/Core>
#include <limits>
#include <string>

#include "concord/models/status.h"

namespace concord::design {

struct RiccatiOptions {
  // Scale the Hamiltonian (CARE) or the pencil (DARE) before the Schur
  // decomposition, X = ρX̃ with ρ = √(‖Q̂‖_F/‖Ĝ‖_F) (CARE) or
  // ρ = √(‖Q‖_F‖R‖_F)/‖B̂‖_F² (DARE); ρ = 1 when a norm is zero.
  bool scale = true;
  // When the first passes do not meet rel_residual_target, repeat them after a
  // symplectic diagonal balancing of the Hamiltonian (state scaling x = Dz,
  // D diagonal, powers of 2; the DARE computes D from Â, B̂B̂ᵀ/‖R‖_F, Q).
  bool balance = true;
  // Schur passes: when a pass does not meet rel_residual_target and ‖X‖_F/ρ from it is
  // outside [1e-2, 1e2], the next pass uses ρ = ‖X‖_F (a badly chosen ρ hides
  // X in rounding, e.g. DAREX 2.5). The best result is returned.
  int max_scaling_passes = 3;
  // Newton steps after the Schur solution (0: none), per precision phase (see
  // extended_precision_max_n). A step is accepted only if it lowers
  // ‖residual‖_F; otherwise refinement stops.
  int max_newton_iterations = 8;
  // Refinement also stops when the Newton correction satisfies
  // ‖N‖_F ≤ newton_step_tolerance·‖X‖_F (dimensionless).
  double newton_step_tolerance = 1e-15;
  // Status kSolved when ‖residual‖_F ≤ rel_residual_tolerance·‖X‖_F, or when the
  // backward error ‖residual‖_F / (sum of the Frobenius norms of the terms of
  // the equation) ≤ backward_error_tolerance; otherwise kSolvedInaccurate.
  // The default 1e-8 is the accuracy the issue asks of the hardest public
  // cases (CAREX 2.6, CAREX 4.4 with n = 421, ‖A‖ ≈ 6e11).
  double rel_residual_tolerance = 1e-8;
  double backward_error_tolerance = 1e-13;
  // What the solver aims for: the Schur passes and configurations (scaling,
  // balancing) are tried until ‖residual‖_F ≤ rel_residual_target·‖X‖_F (or
  // the backward error meets backward_error_tolerance). The search stops
  // earlier only when the best result is within rel_residual_tolerance and
  // its Newton refinement stagnated (a step no longer lowered the residual).
  double rel_residual_target = 1e-10;
  // Balance first (instead of as the fallback) when balancing shrinks the
  // Hamiltonian's size ‖Â‖_F + 2√(‖Ĝ‖_F‖Q̂‖_F) by more than this factor.
  double balance_first_ratio = 1e4;
  // For n ≤ this, Newton refinement continues with residuals evaluated in
  // long double (the residual reported is then that one); the double
  // evaluation loses up to cond(R)·u (CAREX 2.2). Costs O(n³) long-double
  // operations per step, hence the limit.
  int extended_precision_max_n = 200;
  // The closed loop counts as stable when its spectral abscissa is
  // < −stability_tolerance (CARE) or its spectral radius is
  // < 1 − stability_tolerance (DARE). 0: strict (CAREX 2.8 has abscissa −5e-11).
  double stability_tolerance = 0.0;
  // Q and R count as symmetric when ‖M − Mᵀ‖_F ≤ symmetry_tolerance·max(1, ‖M‖_F).
  double symmetry_tolerance = 1e-12;
  // E counts as singular when the reciprocal 1-norm condition estimate of
  // its LU factorisation is ≤ this.
  double singular_e_tolerance = 1e-14;

  // kSolved, or kInvalidInput with *why naming the field, its value and the rule.
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

struct RiccatiResult {
  Status status = Status::kNumericalFailure;
  Eigen::MatrixXd X;  // n×n symmetric solution (empty when none was formed)
  Eigen::MatrixXd K;  // the gain at X: R⁻¹(BᵀXE + Sᵀ) (CARE) or (R + BᵀXB)⁻¹(BᵀXA + Sᵀ) (DARE)
  double rel_residual = std::numeric_limits<double>::infinity();    // ‖Res(X)‖_F / ‖X‖_F
  double backward_error = std::numeric_limits<double>::infinity();  // ‖Res‖_F / Σ‖terms‖_F
  // Linearised forward-error estimate ‖N‖_F/‖X‖_F, N the Newton correction at
  // the returned X (one extra Lyapunov/Stein solve).
  double accuracy_estimate = std::numeric_limits<double>::infinity();
  double schur_rel_residual = std::numeric_limits<double>::infinity();  // before refinement
  // CARE: max Re λ(E⁻¹(A − BK)); DARE: NaN.
  double closed_loop_spectral_abscissa = std::numeric_limits<double>::quiet_NaN();
  // DARE: max |λ(E⁻¹(A − BK))|; CARE: NaN.
  double closed_loop_spectral_radius = std::numeric_limits<double>::quiet_NaN();
  double solve_time_s = 0.0;
  int newton_iterations = 0;                 // accepted Newton steps (both precision phases)
  bool extended_precision_residual = false;  // rel_residual was evaluated in long double
  bool refinement_stagnated = false;         // the last Newton step tried did not lower the residual
  // Backend details.
  double scaling = 1.0;             // ρ of the pass whose X was refined
  int scaling_passes = 0;           // Schur passes run
  bool balanced = false;            // the returned X came from a balanced pass
  int num_stable_eigenvalues = -1;  // of the 2n×2n matrix; n when a stabilising solution can exist
  int num_swaps = 0;                // Schur block swaps
  double max_swap_error = 0.0;      // largest backward error of one swap
  double u1_rcond = 0.0;            // reciprocal condition estimate of U₁
  std::string method;
  std::string message;

  // One line: equation, status, residual, closed loop, estimate, time.
  std::string Summary() const;
};

// Solves the CARE above for the stabilising X (E⁻¹(A − BK) Hurwitz).
// A n×n, B n×m, Q n×n symmetric, R m×m symmetric positive definite, S n×m
// (an empty 0×0 matrix means S = 0), E n×n nonsingular (empty means I).
// Throws std::invalid_argument for wrong sizes, non-finite entries,
// non-symmetric Q or R, R not ≻ 0, singular E, invalid options. A problem
// without a stabilising solution is a status (kNoStabilizingSolution), not an
// exception.
RiccatiResult SolveContinuousAlgebraicRiccati(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                              const Eigen::Ref<const Eigen::MatrixXd>& B,
                                              const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                              const Eigen::Ref<const Eigen::MatrixXd>& R,
                                              const Eigen::Ref<const Eigen::MatrixXd>& S,
                                              const Eigen::Ref<const Eigen::MatrixXd>& E,
                                              const RiccatiOptions& options = {});
RiccatiResult SolveContinuousAlgebraicRiccati(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                              const Eigen::Ref<const Eigen::MatrixXd>& B,
                                              const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                              const Eigen::Ref<const Eigen::MatrixXd>& R,
                                              const RiccatiOptions& options = {});

// Solves the DARE above for the stabilising X (spectral radius of
// E⁻¹(A − BK) < 1). Sizes as for the CARE; R m×m symmetric positive
// semidefinite (may be singular); R + BᵀXB nonsingular is required of the solution.
// Throws std::invalid_argument as the CARE solver (R indefinite instead of
// R not ≻ 0).
RiccatiResult SolveDiscreteAlgebraicRiccati(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                            const Eigen::Ref<const Eigen::MatrixXd>& B,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                            const Eigen::Ref<const Eigen::MatrixXd>& R,
                                            const Eigen::Ref<const Eigen::MatrixXd>& S,
                                            const Eigen::Ref<const Eigen::MatrixXd>& E,
                                            const RiccatiOptions& options = {});
RiccatiResult SolveDiscreteAlgebraicRiccati(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                            const Eigen::Ref<const Eigen::MatrixXd>& B,
                                            const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                            const Eigen::Ref<const Eigen::MatrixXd>& R,
                                            const RiccatiOptions& options = {});

// Residuals of the two equations at a given X (same conventions for empty S
// and E). Sizes are checked (std::invalid_argument); R must be invertible
// (CARE), R + BᵀXB invertible (DARE).
Eigen::MatrixXd ContinuousRiccatiResidual(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                          const Eigen::Ref<const Eigen::MatrixXd>& B,
                                          const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                          const Eigen::Ref<const Eigen::MatrixXd>& R,
                                          const Eigen::Ref<const Eigen::MatrixXd>& S,
                                          const Eigen::Ref<const Eigen::MatrixXd>& E,
                                          const Eigen::Ref<const Eigen::MatrixXd>& X);
Eigen::MatrixXd DiscreteRiccatiResidual(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                        const Eigen::Ref<const Eigen::MatrixXd>& B,
                                        const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                        const Eigen::Ref<const Eigen::MatrixXd>& R,
                                        const Eigen::Ref<const Eigen::MatrixXd>& S,
                                        const Eigen::Ref<const Eigen::MatrixXd>& E,
                                        const Eigen::Ref<const Eigen::MatrixXd>& X);

}  // namespace concord::design
