#pragma once
// The gains contract between offline design and online control: one typed
// struct per controller family that has offline gains, each carrying the
// gains the online controller uses, where they came from, and the
// certificate that they do what the theorem says — enough to re-check it
// here, with Eigen only, without any solver.
//
//  * IsmcGains: Chapter 2, event-triggered integral sliding-mode scaled
//    consensus, certified by Theorem 2.1 (LMI (2.19) or its analysis
//    condition for the given K; theorem_2_1_certificate.h).
//  * LqrConsensusGains: Chapter 6, the LQR consensus law (6.3) with
//    K = R⁻¹BᵀP from the CARE (6.4), certified by the CARE residual and
//    Lemma 6.1 with c ≥ c_min (lemma_6_1.h).
//
// The file format (JSON) and its one reader are in gains_file.h and
// docs/gains_format.md.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "concord/gains/theorem_2_1_certificate.h"

namespace concord::gains {

// Where a gains file came from.
struct Provenance {
  std::string problem;          // problem name
  std::string problem_source;   // the problem file the design read
  std::string concord_version;  // the Concord that wrote it, e.g. "0.1.0"
  std::string created_utc;      // ISO 8601, e.g. "2026-12-22T01:30:00Z"
};

// The outcome of re-checking a certificate. `field` is the JSON pointer of
// the gains-file entry the first failed rule is about ("" when passed).
struct CertificateCheck {
  bool passed = false;
  std::vector<std::string> names;  // the blocks or conditions checked
  std::vector<double> margins;     // > 0 = satisfied, per name (λ_min, −abscissa, c − c_min, …)
  double worst = std::numeric_limits<double>::quiet_NaN();  // the smallest margin
  std::string field;
  std::string message;  // why it failed, one line
};

// ---- Chapter 2 -----------------------------------------------------------

enum class Theorem21Condition {
  kLmi219,    // (2.19): variables P̃, Q̃, R̃, Z̃, Ψ̃, F, γ²
  kAnalysis,  // the analysis condition for the stored K: P, Q, R, Z, Ψ, γ²
};
const char* ConditionName(Theorem21Condition c);  // "lmi_2_19" | "analysis"

struct IsmcGains {
  Provenance provenance;
  int num_agents = 0;
  // What the online controller uses ((2.10), (2.28)).
  Eigen::MatrixXd K;                                          // m×n
  Eigen::MatrixXd Psi;                                        // n×n trigger weight Ψ ≻ 0 of (2.10)
  Eigen::MatrixXd M;                                          // m×n with M B = I
  double epsilon = std::numeric_limits<double>::quiet_NaN();  // event threshold ε the certificate covers
  double tau_max = std::numeric_limits<double>::quiet_NaN();  // delay bound τ_M the certificate covers
  double gamma = std::numeric_limits<double>::quiet_NaN();    // H∞ index γ
  // The certificate: the condition, the plant and Laplacian eigenvalues it
  // was assembled with, its variables, and the solver's status word.
  Theorem21Condition condition = Theorem21Condition::kLmi219;
  Eigen::MatrixXd A, Ad, B, D;  // (2.1)
  std::vector<double> lambdas;  // non-zero Laplacian eigenvalues the LMI holds for
  Lmi219Variables lmi;          // condition == kLmi219
  AnalysisVariables analysis;   // condition == kAnalysis
  std::string solver_status;    // e.g. "optimal"

  int n() const { return static_cast<int>(A.rows()); }
  int m() const { return static_cast<int>(B.cols()); }
  // The LMI data at the stored ε, τ_M and M.
  Theorem21Data CertificateData() const;
};

// Re-checks an IsmcGains: M B = I; for (2.19) K = F P̃⁻¹, Ψ = P̃⁻¹Ψ̃P̃⁻¹
// and γ = √γ²; for the analysis condition Ψ and γ as stored; an ε = 0 form
// only at ε = 0; then every block of the condition assembled at the stored
// K, ε, τ_M, M and plant has λ_min > 0. Never throws.
CertificateCheck CheckCertificate(const IsmcGains& g);

// What the caller knows about the system the gains are for. Empty or −1
// entries are not checked.
struct IsmcExpectation {
  int num_agents = -1, state_dim = -1, input_dim = -1;
  Eigen::MatrixXd A, Ad, B, D;  // the caller's plant: must equal the certificate's (to 1e-12 relative)
  // The caller's non-zero Laplacian eigenvalues: the certificate must cover
  // the smallest and the largest (Remark 2.1: then it covers all of them).
  std::vector<double> laplacian_eigenvalues;
};

// ---- Chapter 6 -----------------------------------------------------------

struct LqrConsensusGains {
  Provenance provenance;
  int num_agents = 0;
  // What the online controller uses ((6.3)).
  Eigen::MatrixXd K;                                    // m×n, K = R⁻¹BᵀP (6.7)
  double c = std::numeric_limits<double>::quiet_NaN();  // coupling gain
  // The certificate.
  Eigen::MatrixXd P;             // n×n, the stabilising solution of the CARE (6.4)
  Eigen::MatrixXd A, B, Q, R;    // the CARE's data
  Eigen::VectorXcd eigenvalues;  // λ_i(L + B) of the graph the design used
  std::string riccati_status;    // e.g. "solved"

  int n() const { return static_cast<int>(A.rows()); }
  int m() const { return static_cast<int>(B.cols()); }
};

// Re-checks a LqrConsensusGains: P symmetric positive semidefinite, the CARE
// residual ‖AᵀP + PA − PBR⁻¹BᵀP + Q‖_F ≤ 1e-8 · (sum of the terms' norms),
// K = R⁻¹BᵀP (1e-9 relative), A − BK Hurwitz, every Re λ_i > 0, c ≥ c_min =
// 1/(2 min_i Re λ_i), and Lemma 6.1: every A − cλ_iBK Hurwitz. Never throws.
CertificateCheck CheckCertificate(const LqrConsensusGains& g);

struct LqrConsensusExpectation {
  int num_agents = -1, state_dim = -1, input_dim = -1;
  Eigen::MatrixXd A, B;          // the caller's plant (to 1e-12 relative)
  Eigen::VectorXcd eigenvalues;  // the caller's λ_i(L + B): the same multiset (to 1e-9 relative)
};

}  // namespace concord::gains
