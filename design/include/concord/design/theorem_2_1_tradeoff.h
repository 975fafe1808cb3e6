#pragma once
// The trade-off of Theorem 2.1 (Sun 2022, Ch. 2) between transmissions and
// performance. The event threshold ε of (2.10) sets how rarely an agent
// transmits; the H∞ index γ how well the disturbance is attenuated; τ_M how
// long a delay is tolerated. The certificate is the analysis condition for
// a given gain K (theorem_2_1_analysis.h), so every point here is a gain and
// a re-checkable certificate.
//
//  * SearchMaxEpsilonGain: the gain that certifies the largest ε at
//    data.tau_max. Bisection over ε (feasibility is monotone in ε for a fixed
//    K, theorem_2_1_search.h); at each probe ε the best gain so far is tried
//    first, and only when it fails does an NLopt search (Nelder–Mead) over K
//    minimise the normalised infeasibility s(K) of the condition at that ε
//    (AnalysisInfeasibility: s < 0 ⇔ certified), stopping at the first K with
//    s < 0. So the result is a search result (a lower bound on the largest
//    certifiable ε), with its certificate; not a proof that no larger ε can be
//    certified.
//  * TradeoffFront: over a grid of τ_M, each point's ε_max, its gain and γ
//    (the front is non-increasing in τ_M: a larger delay bound never
//    certifies a larger ε for the same K, so each point's search is capped by
//    the previous point's ε); and along ε at one τ_M, γ(ε) = the smallest γ
//    the gain search finds at that ε (SearchTheorem21Gain), started from the
//    max-ε gain, made non-decreasing in ε by trying each point's gain at the
//    point below (a gain certified at ε certifies every smaller ε).

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "concord/design/theorem_2_1_analysis.h"
#include "concord/design/theorem_2_1_search.h"

namespace concord::design {

struct MaxEpsilonOptions {
  Theorem21Options lmi;
  // The bisection over ε: from `lower` (which must certify) to `upper`,
  // stopping when upper − lower ≤ tolerance·max(1, lower).
  double lower = 0.0;
  double upper = 0.999999;  // < 1 (2.10)
  double tolerance = 1e-3;
  int max_probes = 30;
  // The search over K at a probe ε that the best gain does not certify.
  int evaluations_per_probe = 24;  // objective evaluations (each one SDP) at most
  double initial_step = 0.25;      // first simplex step per entry, relative: step·max(1, |K_ij|)
  double xtol_abs = 1e-4;

  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

// A certified point of the trade-off: the gain K certifies ε at τ_M with γ.
struct TradeoffPoint {
  double tau_max = std::numeric_limits<double>::quiet_NaN();
  double epsilon = std::numeric_limits<double>::quiet_NaN();
  double gamma = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd K;
  AnalysisResult certificate;  // the analysis solve at (K, ε, τ_M); certified() is the point's status
  bool certified() const { return certificate.certified(); }
};

struct MaxEpsilonResult {
  Status status = Status::kNumericalFailure;  // kSolved: a certified point; kPrimalInfeasible: not even at `lower`
  TradeoffPoint point;                        // the largest certified ε found and its gain
  double first_uncertified = std::numeric_limits<double>::quiet_NaN();  // the smallest ε the search failed at
  int probes = 0;                                                       // ε probes
  int evaluations = 0;                                                  // SDP solves in all
  std::string message;
};

// `starts`: candidate gains (m×n, at least one); the best of them at
// options.lower starts the bisection. Throws std::invalid_argument for bad
// sizes, data or options.
MaxEpsilonResult SearchMaxEpsilonGain(const Theorem21Data& data, const std::vector<Eigen::MatrixXd>& starts,
                                      const MaxEpsilonOptions& options = {});

struct TradeoffOptions {
  MaxEpsilonOptions max_epsilon;
  std::vector<double> tau_grid = {0.25, 0.5, 0.75, 1.0};  // τ_M values (> 0), sorted increasingly
  // γ(ε) at data.tau_max: this many points ε_j = ε_max·j/points, j = 1 … points
  // (the last is the max-ε point itself, with its own gain re-optimised for γ).
  int epsilon_points = 4;
  GainSearchOptions gamma_search;  // the search for the smallest γ at each ε_j

  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

struct TradeoffFront {
  std::vector<TradeoffPoint> over_tau;  // one per tau_grid entry (uncertified where the search found nothing)
  double along_epsilon_tau_max = std::numeric_limits<double>::quiet_NaN();
  std::vector<TradeoffPoint> along_epsilon;  // γ(ε) at along_epsilon_tau_max
  int evaluations = 0;                       // SDP solves in all
};

// The front on `data` (data.epsilon ignored). Throws as SearchMaxEpsilonGain.
TradeoffFront ComputeTradeoffFront(const Theorem21Data& data, const std::vector<Eigen::MatrixXd>& starts,
                                   const TradeoffOptions& options = {});

// The knee of γ(ε) (CHOICE: the point farthest above the chord of the
// normalised curve, ε̂ − γ̂ largest with ε̂ = ε/ε_max and γ̂ = (γ − γ_min)/
// (γ_max − γ_min); the largest-ε point when γ is flat). Index into `points`
// (certified ones only), or −1 when none is certified.
int KneeIndex(const std::vector<TradeoffPoint>& points);

}  // namespace concord::design
