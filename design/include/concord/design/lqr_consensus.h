#pragma once
// LQR-based leader-follower consensus design of Chapter 6, (6.3)–(6.8).
//
// Agents ẋ_i = Ax_i + Bu_i with u_i = −cK[Σ_j a_ij(x_i − x_j) + b_i(x_i − x_r)]
// ((6.3) with its brackets restored, docs/thesis_notes.md). K = R⁻¹BᵀP with P the
// stabilising solution of AᵀP + PA + Q − PBR⁻¹BᵀP = 0 (6.4), (6.7). The
// coupling gain c ≥ 1 / (2 min_i Re λ_i(L + B)) (Zhang, Lewis and Das 2011,
// Corollary 6.1) makes every A − cλ_iBK Hurwitz, which by Lemma 6.1 (Fax and
// Murray 2004) is equivalent to stability of the consensus error dynamics
// ė = A_c e, A_c = I_N ⊗ A − c(L + B) ⊗ BK (6.6). For a directed graph the
// λ_i are complex. The design re-checks Lemma 6.1 independently of the
// argument and reports its margin.

#include <Eigen/Core>
#include <limits>
#include <string>

#include "concord/design/riccati.h"
#include "concord/gains/lemma_6_1.h"
#include "concord/models/graph.h"

namespace concord::design {

struct LqrConsensusOptions {
  // c = coupling_gain_factor · c_min, c_min = 1 / (2 min_i Re λ_i(L + B)).
  // ≥ 1 keeps c at or above the bound of Corollary 6.1 (dimensionless, > 0).
  double coupling_gain_factor = 1.0;
  RiccatiOptions riccati;

  // kSolved, or kInvalidInput with *why naming the field, its value and the rule.
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

struct LqrConsensusResult {
  Status status = Status::kNumericalFailure;
  Eigen::MatrixXd K;                                        // m×n, (6.7)
  Eigen::MatrixXd P;                                        // n×n, the CARE (6.4) solution
  double c = std::numeric_limits<double>::quiet_NaN();      // coupling gain
  double c_min = std::numeric_limits<double>::quiet_NaN();  // 1 / (2 min Re λ_i(L + B))
  Eigen::VectorXcd eigenvalues;                             // λ_i(L + B), sorted
  // Lemma 6.1: max_i max Re λ(A − cλ_iBK) and whether it is < 0; per λ_i too.
  bool lemma_6_1_hurwitz = false;
  double lemma_6_1_max_real_part = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd lemma_6_1_abscissa;  // spectral abscissa of A − cλ_iBK for each λ_i
  RiccatiResult riccati;
  std::string message;
  std::string Summary() const;
};

// A n×n, B n×m, Q n×n symmetric, R m×m symmetric positive definite, `graph`
// with a leader (pinning b_i) such that every Re λ_i(L + B) > 0 (the leader
// reaches every agent). Throws std::invalid_argument when the graph has no
// leader, when min Re λ_i(L + B) ≤ 0, for invalid options, and as
// SolveContinuousAlgebraicRiccati for the matrices. Status: the CARE's status
// when it is not kSolved; kNoStabilizingSolution when Lemma 6.1 fails (only
// possible with coupling_gain_factor < 1); kSolved otherwise.
LqrConsensusResult DesignLqrConsensus(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                      const Eigen::Ref<const Eigen::MatrixXd>& B,
                                      const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                      const Eigen::Ref<const Eigen::MatrixXd>& R, const models::Graph& graph,
                                      const LqrConsensusOptions& options = {});

// Lemma 6.1 on its own (shared with the gains reader).
using gains::ConsensusModeAbscissae;

}  // namespace concord::design
