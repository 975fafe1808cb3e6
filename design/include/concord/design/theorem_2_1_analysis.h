#pragma once
// The analysis condition of Theorem 2.1 for a *given* gain K: the LMI of the
// proof before the bound −P Z⁻¹ P ⪯ Z − 2P that (2.19) uses, with the
// τ_M² ηᵀZη term of ΔV_4 kept exact by a Schur complement in Z. For fixed K
// it is linear in P, Q, R, Z, Ψ ≻ 0 and g = γ²; for each λ_i, Φ_a(λ_i) ≺ 0
// with block rows (x, x_d, x_τ, e, w, z, x⁺, η), A_c = A − λBK, B_e = −λBK,
//
//   Φ_a = [ Y11  Z    0    0    0    I   A_cᵀP    (A_c − I)ᵀZ
//           ⋆   Y22   Z    0    0    0   A_dᵀP    A_dᵀZ
//           ⋆    ⋆   Y33   0    0    0   0        0
//           ⋆    ⋆    ⋆   −Ψ    0    0   B_eᵀP    B_eᵀZ
//           ⋆    ⋆    ⋆    ⋆  −γ²I   0   D̃ᵀP      D̃ᵀZ
//           ⋆    ⋆    ⋆    ⋆    ⋆   −I   0        0
//           ⋆    ⋆    ⋆    ⋆    ⋆    ⋆  −P        0
//           ⋆    ⋆    ⋆    ⋆    ⋆    ⋆   ⋆       −τ_M⁻² Z ]
//
// Y11 = −P + Q + R − Z + εΨ, Y22 = −Q − 2Z, Y33 = −Z − R (as in (2.19)).
// The Schur complement of the last three blocks is ΔV + zᵀz − γ²wᵀw + ℰ(k)
// of (2.25)–(2.27) with ΔV_4's first term τ_M² ηᵀZη exact. (2.19) at
// (P̃, F, …) implies this condition at K = F P̃⁻¹, P = P̃⁻¹, Q = P Q̃ P, … with
// the same γ (congruence of the last block row by Z⁻¹P and −PZ⁻¹P ⪯ Z − 2P),
// so γ_analysis(K) ≤ γ_(2.19) for that K. Ψ is the trigger weight directly.
// At ε = 0 the e row is dropped as in Theorem21Options (Ψ = I returned).

#include <Eigen/Core>
#include <limits>
#include <string>

#include "concord/design/theorem_2_1.h"

namespace concord::design {

using gains::AssembleAnalysisLmi;
using gains::CheckAnalysisLmi;

struct AnalysisResult {
  Status status = Status::kNumericalFailure;                // downgraded to kSolvedInaccurate when the check fails
  double gamma = std::numeric_limits<double>::quiet_NaN();  // NaN unless certified
  double gamma2 = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd K;    // the gain analysed
  Eigen::MatrixXd Psi;  // trigger weight (empty unless certified)
  AnalysisVariables variables;
  LmiCertificate certificate;
  SdpResult sdp;
  std::string message;
  bool certified() const { return status == Status::kSolved && certificate.passed; }
  std::string Summary() const;
};

// The SDP (min γ² s.t. Φ_a(λ_i) ≺ 0, P, Q, R, Z, Ψ ≻ 0) for the gain K (m×n).
LmiProblem BuildAnalysisLmi(const Theorem21Data& data, const Eigen::Ref<const Eigen::MatrixXd>& K,
                            const Theorem21Options& options = {});
AnalysisResult SolveAnalysisLmi(const Theorem21Data& data, const Eigen::Ref<const Eigen::MatrixXd>& K,
                                const Theorem21Options& options = {});
// Writes the SDP of the analysis condition for K in SDPA sparse format
// (objective γ²), so that CSDP or SDPA can re-solve it.
void ExportAnalysisLmiSdpa(const Theorem21Data& data, const Eigen::Ref<const Eigen::MatrixXd>& K,
                           const std::string& path, const Theorem21Options& options = {});
// Infeasibility measure for a gain search: min s s.t. Φ_a(λ_i) ⪯ s I,
// P, Q, R, Z, Ψ ⪰ I, tr(P + Q + R + Z + Ψ) ≤ trace_bound, 0 ≤ γ² ≤ 1e4
// (s < 0 ⇔ the condition is feasible up to that normalisation). NaN when
// the solve fails.
double AnalysisInfeasibility(const Theorem21Data& data, const Eigen::Ref<const Eigen::MatrixXd>& K,
                             const Theorem21Options& options = {}, double trace_bound = 1e4);

}  // namespace concord::design
