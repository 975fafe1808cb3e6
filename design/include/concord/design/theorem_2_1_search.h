#pragma once
// Non-convex outer searches around the convex conditions of Theorem 2.1:
//
//  * SearchTheorem21Gain: NLopt (derivative-free, Nelder–Mead) over the
//    entries of K minimising γ(K) of the exact analysis condition
//    (theorem_2_1_analysis.h). Where the condition is infeasible for K the
//    objective is 10³ + the normalised infeasibility s(K) ≥ 0
//    (AnalysisInfeasibility), so the search can move towards feasibility.
//  * MaxEpsilon… / MaxTau…: the largest ε (resp. τ_M) for which a
//    certificate exists, by bisection. Valid because feasibility is
//    monotone: in ε, Ỹ11 grows with εΨ̃ (Ψ̃ ≻ 0), so a point feasible at ε is
//    feasible at every smaller ε; in τ_M, τ_M⁻²(Z̃ − 2P̃) (≺ 0 at a feasible
//    point) and −τ_M⁻² Z only move towards 0 as τ_M grows. Each probe is
//    one convex solve, certified by the independent re-check.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "concord/design/theorem_2_1.h"
#include "concord/design/theorem_2_1_analysis.h"

namespace concord::design {

struct GainSearchOptions {
  Theorem21Options lmi;
  int max_evaluations = 120;   // objective evaluations of the NLopt run (each one or two SDP solves)
  double xtol_abs = 1e-3;      // stop when a step changes every entry of K by less than this (absolute)
  double initial_step = 0.25;  // first simplex step per entry, relative: step · max(1, |K_ij|)
  // kSolved, or kInvalidInput with *why naming the field, its value and the
  // rule. SearchTheorem21Gain() throws std::invalid_argument with that message.
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

struct GainSearchResult {
  Status status = Status::kNumericalFailure;  // kSolved: a certified K; kPrimalInfeasible: none found (no proof)
  Eigen::MatrixXd K0;                         // start the NLopt run used (best of the given starts)
  Eigen::MatrixXd K;                          // best certified gain (empty when none)
  double gamma = std::numeric_limits<double>::quiet_NaN();
  AnalysisResult best;                           // the analysis solve at K
  int evaluations = 0;                           // objective evaluations, starts included
  std::vector<Eigen::MatrixXd> evaluated_gains;  // the K of each evaluation, in order (starts first)
  int nlopt_result = 0;                          // NLopt's return code (backend detail)
  std::string message;
  bool certified() const { return status == Status::kSolved && best.certified(); }
};

// `starts`: candidate gains (m×n each, at least one). Throws std::invalid_argument
// on bad sizes or options.
GainSearchResult SearchTheorem21Gain(const Theorem21Data& data, const std::vector<Eigen::MatrixXd>& starts,
                                     const GainSearchOptions& options = {});

// A start for the gain search that needs no SDP: NLopt (Nelder–Mead from
// K = 0) minimising max_i ρ(A − λ_i B K), the delay-free, disturbance-free
// spectral radius of the consensus modes. Returns that K (m×n).
Eigen::MatrixXd SpectralRadiusStartGain(const Theorem21Data& data, int max_evaluations = 400);

struct ParameterSearchOptions {
  Theorem21Options lmi;
  double lower = 0.0;       // first probe (ε: 0; τ_M: a small positive value)
  double upper = 0.999999;  // ε: < 1; τ_M: initial upper end, doubled while certified (up to upper_max)
  double upper_max = 64.0;  // τ_M only
  double tolerance = 1e-3;  // stop when upper − lower ≤ tolerance · max(1, lower)
  int max_probes = 30;
  // kSolved, or kInvalidInput with *why naming the field, its value and the
  // rule: lower finite and ≥ 0, upper finite and > lower, upper_max ≥ upper,
  // tolerance finite and > 0, max_probes ≥ 1, lmi valid. The searches below
  // throw std::invalid_argument with that message.
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

struct ParameterSearchResult {
  Status status = Status::kNumericalFailure;  // kSolved: value certified; kPrimalInfeasible: not even at `lower`
  std::string condition;                      // "lmi_2_19" or "analysis"
  double value = std::numeric_limits<double>::quiet_NaN();  // largest certified parameter found
  double upper = std::numeric_limits<double>::quiet_NaN();  // smallest probed parameter without a certificate
  double gamma = std::numeric_limits<double>::quiet_NaN();  // at `value`
  Eigen::MatrixXd K, Psi;                                   // at `value`
  int probes = 0;
  std::string message;
};

// Largest ε (data.epsilon ignored) with a certified (2.19) design.
ParameterSearchResult MaxEpsilonLmi219(const Theorem21Data& data, const ParameterSearchOptions& options = {});
// Largest τ_M (data.tau_max ignored) with a certified (2.19) design.
ParameterSearchResult MaxTauLmi219(const Theorem21Data& data, const ParameterSearchOptions& options = {});
// The same for the analysis condition with the gain K fixed.
ParameterSearchResult MaxEpsilonAnalysis(const Theorem21Data& data, const Eigen::Ref<const Eigen::MatrixXd>& K,
                                         const ParameterSearchOptions& options = {});
ParameterSearchResult MaxTauAnalysis(const Theorem21Data& data, const Eigen::Ref<const Eigen::MatrixXd>& K,
                                     const ParameterSearchOptions& options = {});

}  // namespace concord::design
