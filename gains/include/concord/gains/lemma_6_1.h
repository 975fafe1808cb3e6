#pragma once
// Lemma 6.1 (Sun 2022, Ch. 6; Fax and Murray 2004), checked without a
// solver: the LQR consensus law u_i = −cK[Σ_j a_ij(x_i − x_j) + b_i(x_i − x_r)]
// of (6.3) makes the consensus error dynamics (6.6) stable iff every
// A − cλ_iBK is Hurwitz, λ_i the eigenvalues of L + B (complex for a
// directed graph). Zhang, Lewis and Das (2011) show that K = R⁻¹BᵀP from the
// CARE (6.4) with c ≥ c_min = 1 / (2 min_i Re λ_i(L + B)) achieves it. The
// design (concord/design/lqr_consensus.h) and the gains reader
// (gains_file.h) both check it with this function.

#include <Eigen/Core>

namespace concord::gains {

// Spectral abscissa max Re λ(A − cλ_iBK) for each λ_i (A n×n, B n×m, K m×n).
// Throws std::invalid_argument when the sizes disagree.
Eigen::VectorXd ConsensusModeAbscissae(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                       const Eigen::Ref<const Eigen::MatrixXd>& B,
                                       const Eigen::Ref<const Eigen::MatrixXd>& K, double c,
                                       const Eigen::Ref<const Eigen::VectorXcd>& eigenvalues);

}  // namespace concord::gains
