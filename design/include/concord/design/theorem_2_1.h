#pragma once
// Theorem 2.1 (thesis Chapter 2): H∞ scaled-consensus synthesis for the
// reduced-order system (2.18) of the event-triggered ISMC loop, LMI (2.19).
//
// Data: agents x(k+1) = A x(k) + A_d x(k − d(k)) + B u(k) + D w(k) (2.1),
// 0 ≤ d(k) ≤ τ_M (τ_M real, it scales a block by τ_M⁻²), M with M B = I,
// D̃ = (I − B M) D (2.13), event threshold ε ∈ [0, 1) of (2.10), and the
// non-zero Laplacian eigenvalues λ_i the LMI must hold for with common
// variables (Remark 2.1: the smallest and the largest suffice by convexity).
//
// Unknowns: P̃, Q̃, R̃, Z̃, Ψ̃ ≻ 0 (n×n symmetric), F (m×n), g = γ².
// For each λ_i, Φ̃(λ_i) ≺ 0 with, in block rows (x, x_d, x_τ, e, w, z, x⁺, η),
//
//   Φ̃ = [ Ỹ11  Z̃   0   0    0    P̃   P̃Aᵀ−λFᵀBᵀ  P̃Aᵀ−λFᵀBᵀ−P̃
//          ⋆   Ỹ22  Z̃   0    0    0   P̃A_dᵀ      P̃A_dᵀ
//          ⋆    ⋆  Ỹ33  0    0    0   0           0
//          ⋆    ⋆   ⋆  −Ψ̃    0    0   λFᵀBᵀ       λFᵀBᵀ
//          ⋆    ⋆   ⋆   ⋆  −γ²I   0   D̃ᵀ          D̃ᵀ
//          ⋆    ⋆   ⋆   ⋆    ⋆   −I   0           0
//          ⋆    ⋆   ⋆   ⋆    ⋆    ⋆  −P̃           0
//          ⋆    ⋆   ⋆   ⋆    ⋆    ⋆   ⋆           τ_M⁻²(Z̃ − 2P̃) ]      (2.19)
//
//   Ỹ11 = −P̃ + Q̃ + R̃ − Z̃ + εΨ̃,  Ỹ22 = −Q̃ − 2Z̃,  Ỹ33 = −Z̃ − R̃.
//
// (The sign of the e-row coupling λFᵀBᵀ is immaterial: the congruence
// diag(I, I, I, −I, I, …) flips it.) The design minimises g and returns
// K = F P̃⁻¹ (the thesis' Fᵀ = P̃Kᵀ), Ψ = P̃⁻¹Ψ̃P̃⁻¹, γ = √g.
//
// The certificate is recomputed from the returned variables by code that
// does not use the LMI modelling layer: the smallest eigenvalue of −Φ̃(λ_i)
// for each λ_i and of each of P̃, Q̃, R̃, Z̃, Ψ̃. A gain is returned only when
// the solve succeeded and every one of them is > 0 (strict, as the theorem).

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "concord/design/lmi_model.h"
#include "concord/design/sdp_solver.h"
#include "concord/gains/theorem_2_1_certificate.h"
#include "concord/models/status.h"

namespace concord::design {

// The data, the variables and the independent certificate check live in the
// gains contract (concord/gains/theorem_2_1_certificate.h), which the online
// side's gains reader shares; the design side uses them under these names.
using gains::AnalysisVariables;
using gains::AssembleLmi219;
using gains::CheckLmi219;
using gains::Lmi219Variables;
using gains::LmiCertificate;
using gains::Theorem21Data;

// M = (BᵀB)⁻¹Bᵀ (the usual choice, docs/thesis_notes.md). Throws when B is not full column rank.
Eigen::MatrixXd PseudoInverseM(const Eigen::Ref<const Eigen::MatrixXd>& B);

struct Theorem21Options {
  // Strictness of every ≺ 0 / ≻ 0 in the SDP: imposed as λ_min ≥ this (absolute).
  double strict_margin = 1e-8;
  // At ε = 0 the rule (2.10) transmits whenever e ≠ 0, so e ≡ 0 and the
  // S-procedure term −eᵀΨe only forces e = 0: (2.19)'s infimum over Ψ̃ is then
  // approached as Ψ̃ → ∞ and not attained (the SDP has no optimum; solvers
  // stall near it). true: at ε = 0 drop block row/column e (the limit
  // Ψ̃ → ∞, same infimum of γ), and return Ψ = I (any Ψ ≻ 0 gives the same
  // trigger at ε = 0). false: solve (2.19) exactly as printed.
  bool drop_event_row_at_zero_epsilon = true;
  SdpSolverOptions sdp;
  // kSolved, or kInvalidInput with *why naming the field, its value and the
  // rule (strict_margin finite and ≥ 0, sdp valid). The entry points taking
  // these options throw std::invalid_argument with that message.
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

struct Lmi219Result {
  Status status = Status::kNumericalFailure;                 // of the SDP, downgraded when the certificate fails
  double gamma = std::numeric_limits<double>::quiet_NaN();   // √g (NaN unless certified)
  double gamma2 = std::numeric_limits<double>::quiet_NaN();  // g
  Eigen::MatrixXd K;                                         // m×n, F P̃⁻¹ (empty unless certified)
  Eigen::MatrixXd Psi;                                       // n×n, P̃⁻¹Ψ̃P̃⁻¹ (empty unless certified)
  Eigen::MatrixXd P;                                         // n×n, P̃⁻¹ (empty unless certified)
  Lmi219Variables variables;                                 // the solver's point (set whenever it returned one)
  LmiCertificate certificate;
  SdpResult sdp;  // the solver's full result (status, DIMACS errors, infeasibility certificate)
  std::string message;
  bool certified() const { return status == Status::kSolved && certificate.passed; }
  std::string Summary() const;
};

// The LMI problem (2.19) (constraints in the order −Φ̃(λ_1), …, P̃, Q̃, R̃, Z̃, Ψ̃;
// objective g). Throws as Theorem21Data::Validate.
LmiProblem BuildLmi219(const Theorem21Data& data, const Theorem21Options& options = {});
// Solves (2.19) minimising γ². Infeasibility is a status (kPrimalInfeasible,
// with the solver's certificate in sdp.primal_infeasibility_certificate).
// When the SDP reports kSolved but the independent check fails, the status
// becomes kSolvedInaccurate and no gain is returned.
Lmi219Result SolveLmi219(const Theorem21Data& data, const Theorem21Options& options = {});
// Writes the SDP of (2.19) in SDPA sparse format (objective = γ²).
void ExportLmi219Sdpa(const Theorem21Data& data, const std::string& path, const Theorem21Options& options = {});

}  // namespace concord::design
