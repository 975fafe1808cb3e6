#pragma once
// The certificate of Theorem 2.1 (Sun 2022, Ch. 2), checked without a
// solver: the data an LMI of the theorem is assembled from, its variables,
// and the direct assembly of its blocks in plain Eigen, so that a stored
// certificate can be re-checked by the smallest eigenvalue of each block.
// The design side solves these LMIs (concord/design/theorem_2_1.h,
// theorem_2_1_analysis.h, which state them in full) and uses the same
// assembly for its own independent re-check; the gains reader
// (gains_file.h) uses it to re-check a gains file.
//
//  * (2.19), the synthesis LMI in the variables P̃, Q̃, R̃, Z̃, Ψ̃ ≻ 0, F,
//    γ² (K = F P̃⁻¹, Ψ = P̃⁻¹Ψ̃P̃⁻¹): −Φ̃(λ_i) ≻ 0 for every λ_i.
//  * the analysis condition for a given K in P, Q, R, Z, Ψ ≻ 0, γ²:
//    −Φ_a(λ_i) ≻ 0 for every λ_i.
// At ε = 0 both may be in the form without the event row (Ψ̃, Ψ empty).

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace concord::gains {

struct Theorem21Data {
  Eigen::MatrixXd A;   // n×n
  Eigen::MatrixXd Ad;  // n×n, A_d
  Eigen::MatrixXd B;   // n×m, full column rank
  Eigen::MatrixXd D;   // n×p
  Eigen::MatrixXd M;   // m×n with M B = I (to 1e-9)
  // Non-zero Laplacian eigenvalues (> 0) the LMIs must hold for, e.g. {λ_1, λ_{N−1}}.
  std::vector<double> lambdas;
  double epsilon = 0.0;  // ε of (2.10), 0 ≤ ε < 1
  double tau_max = 1.0;  // τ_M > 0 (a real number)

  int n() const { return static_cast<int>(A.rows()); }
  int m() const { return static_cast<int>(B.cols()); }
  int p() const { return static_cast<int>(D.cols()); }
  // D̃ = (I − B M) D of (2.13).
  Eigen::MatrixXd Dtilde() const;
  // Throws std::invalid_argument naming the field: sizes ("expects A_d of
  // size 2×2, got 2×3"), finiteness, M B ≠ I, a λ ≤ 0, ε ∉ [0, 1), τ_M ≤ 0.
  void Validate() const;
};

// Independent re-check of an LMI certificate (docs/style.md item 16).
struct LmiCertificate {
  std::vector<std::string> names;       // e.g. "-Phi(lambda=1)", "Pt"
  std::vector<double> min_eigenvalues;  // λ_min of each block, oriented so that > 0 means satisfied
  bool passed = false;                  // every entry > 0 and finite
  double worst = std::numeric_limits<double>::quiet_NaN();  // the smallest of them
};

struct Lmi219Variables {
  Eigen::MatrixXd Pt, Qt, Rt, Zt, Psit;  // n×n (Psit empty in the ε = 0 form)
  Eigen::MatrixXd F;                     // m×n
  double gamma2 = std::numeric_limits<double>::quiet_NaN();
};

struct AnalysisVariables {
  Eigen::MatrixXd P, Q, R, Z, Psi;  // n×n (Psi empty in the ε = 0 form)
  double gamma2 = std::numeric_limits<double>::quiet_NaN();
};

// Φ̃(λ) of (2.19), assembled directly. An empty Psit means the ε = 0 form
// without block row/column e. Sizes are the caller's responsibility.
Eigen::MatrixXd AssembleLmi219(const Theorem21Data& data, const Lmi219Variables& v, double lambda);
// λ_min(−Φ̃(λ_i)) for each λ_i, and λ_min of P̃, Q̃, R̃, Z̃, Ψ̃.
LmiCertificate CheckLmi219(const Theorem21Data& data, const Lmi219Variables& v);

// Φ_a(λ) for gain K (m×n), assembled directly (Theorem 2.1's proof before
// the bound −P Z⁻¹ P ⪯ Z − 2P; see design/theorem_2_1_analysis.h).
Eigen::MatrixXd AssembleAnalysisLmi(const Theorem21Data& data, const Eigen::Ref<const Eigen::MatrixXd>& K,
                                    const AnalysisVariables& v, double lambda);
// λ_min(−Φ_a(λ_i)) for each λ_i and λ_min of P, Q, R, Z, Ψ (> 0 = satisfied).
LmiCertificate CheckAnalysisLmi(const Theorem21Data& data, const Eigen::Ref<const Eigen::MatrixXd>& K,
                                const AnalysisVariables& v);

}  // namespace concord::gains
