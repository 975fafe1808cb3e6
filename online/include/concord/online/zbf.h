#pragma once
// The distributed zeroing barrier function of Chapter 6 for double
// integrators ṗ = v, v̇ = u (6.1).
//
//   h_ij = √(2(α_i+α_j)(‖Δp_ij‖ − D)) + Δp_ijᵀΔv_ij/‖Δp_ij‖                (6.15)
//
// with Δp_ij = p_i − p_j, Δv_ij = v_i − v_j, D = D_s (+ the obstacle radius
// when j is a static circular obstacle). The ZBF condition ḣ + γh³ ≥ 0 (6.18)
// is linear in (u_i, u_j):
//
//   −Δp_ijᵀ(u_i − u_j) ≤ b_ij                                              (6.19)–(6.20)
//   b_ij = γh³‖Δp‖ − (Δvᵀ Δp)²/‖Δp‖² + ‖Δv‖² + (α_i+α_j)ΔvᵀΔp/√(2(α_i+α_j)(‖Δp‖ − D))  (6.21)
//
// and is split between the two agents in proportion to their acceleration
// limits (6.22): −Δp_ijᵀu_i ≤ α_i/(α_i+α_j)·b_ij. A static obstacle is an
// agent with α_j = 0 and v_j = 0, so the robot takes the whole b_ij.

#include <Eigen/Core>
#include <cmath>

namespace concord::online {

struct ZbfPair {
  double h = 0.0;                                // h_ij (6.15)
  double b = 0.0;                                // b_ij (6.21)
  Eigen::Vector2d dp = Eigen::Vector2d::Zero();  // Δp_ij
  double distance = 0.0;                         // ‖Δp_ij‖
  // False when ‖Δp‖ − D ≤ min_gap (the pair is at or inside the unsafe set):
  // h and b are then computed with ‖Δp‖ − D replaced by min_gap.
  bool inside_margin = false;
};

// h_ij and b_ij from Δp_ij, Δv_ij and ‖Δp_ij‖ (the caller's, e.g. the
// neighbour search's: it must be dp.norm()). The other arguments as below.
inline ZbfPair ComputeZbfPair(const Eigen::Vector2d& dp, const Eigen::Vector2d& dv, double distance, double alpha_sum,
                              double distance_offset, double gamma, double min_gap) noexcept {
  ZbfPair r;
  r.dp = dp;
  r.distance = distance;
  double gap = r.distance - distance_offset;
  if (!(gap > min_gap)) {
    r.inside_margin = true;
    gap = min_gap;
  }
  const double d = r.distance > min_gap ? r.distance : min_gap;
  const double root = std::sqrt(2.0 * alpha_sum * gap);
  const double dvdp = dv.dot(r.dp);
  r.h = root + dvdp / d;                                                          // (6.15)
  r.b = gamma * r.h * r.h * r.h * d - (dvdp * dvdp) / (d * d) + dv.squaredNorm()  // (6.21)
        + alpha_sum * dvdp / root;
  return r;
}

// h_ij and b_ij for agents (or agent and obstacle) i, j. `alpha_sum` is
// α_i + α_j > 0 (m/s²), `distance_offset` is D (m), `gamma` the ZBF gain of
// κ(h) = γh³ (6.18), `min_gap` (m, > 0) guards the square root. No throw.
// Inline: it is the inner loop of every control step.
inline ZbfPair ComputeZbfPair(const Eigen::Vector2d& p_i, const Eigen::Vector2d& v_i, const Eigen::Vector2d& p_j,
                              const Eigen::Vector2d& v_j, double alpha_sum, double distance_offset, double gamma,
                              double min_gap = 1e-9) noexcept {
  const Eigen::Vector2d dp = p_i - p_j;
  return ComputeZbfPair(dp, v_i - v_j, dp.norm(), alpha_sum, distance_offset, gamma, min_gap);
}

// The same terms for single integrators ṗ = u (the Robotarium's barrier
// certificate, not a thesis equation): h_ij = ‖Δp_ij‖² − D², and ḣ_ij ≥ −γh³,
// i.e. 2Δp_ijᵀ(u_i − u_j) ≥ −γh³, written in the form of (6.19):
//
//   −Δp_ijᵀ(u_i − u_j) ≤ b_ij = γh³/2.
//
// `inside_margin` is set when h ≤ 0 (at or inside the unsafe set); `distance` = ‖Δp‖.
inline ZbfPair ComputeSingleIntegratorZbfPair(const Eigen::Vector2d& p_i, const Eigen::Vector2d& p_j,
                                              double distance_offset, double gamma) noexcept {
  ZbfPair r;
  r.dp = p_i - p_j;
  r.distance = r.dp.norm();
  r.h = r.dp.squaredNorm() - distance_offset * distance_offset;
  r.b = 0.5 * gamma * r.h * r.h * r.h;
  r.inside_margin = !(r.h > 0.0);
  return r;
}

// h_ij alone (6.15), NaN inside the unsafe set (‖Δp‖ < D).
double BarrierValue(const Eigen::Vector2d& p_i, const Eigen::Vector2d& v_i, const Eigen::Vector2d& p_j,
                    const Eigen::Vector2d& v_j, double alpha_sum, double distance_offset) noexcept;

// The neighbour radius of Corollary 6.2 (6.23) with the square the printed
// formula lacks (see docs/thesis_notes.md):
//   D_N = D_s + (∛(2(α_i+α_min)/γ) + β_i + β_max)² / (2(α_i+α_min))
// (m). About 4.98 m for α = 1, β = 0.5, γ = 0.1, D_s = 0.1.
double NeighbourRadius(double d_s, double alpha_i, double alpha_min, double beta_i, double beta_max,
                       double gamma) noexcept;

}  // namespace concord::online
