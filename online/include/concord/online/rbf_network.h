#pragma once
// A Gaussian radial-basis-function layer (thesis Section 4.2.2 and 5.2):
//
//   φ(Z) = [φ_1(Z), …, φ_q(Z)]ᵀ,   φ_k(Z) = exp(−(Z − c_k)ᵀ(Z − c_k) / w_k²)
//
// with centres c_k ∈ ℝ^l and widths w_k > 0. The thesis' controllers use the
// network only through ‖φ(Z)‖² = Σ_k φ_k(Z)² (the single-parameter estimator
// (4.13) and the laws (4.14)–(4.26); (5.13)), which SquaredNorm() computes
// directly, without forming φ.
//
// Centre layouts (RbfCentreLayout):
//  * kDiagonal — q centres c_k = s_k·(1, …, 1) with s_k evenly spaced in
//    [lo, hi] (s_0 = lo, s_{q−1} = hi). This is the usual reading of "41
//    nodes evenly distributed in [−2, 2]" for a 3-dimensional input
//    (docs/thesis_notes.md, Chapter 4); q = nodes.
//  * kGrid — the full tensor grid, nodes points per axis: q = nodesˡ.
//  * kList — centres given explicitly.
//
// Evaluation (Evaluate, SquaredNorm, Output) never allocates or throws.

#include <Eigen/Core>
#include <string>

#include "concord/models/status.h"

namespace concord::online {

enum class RbfCentreLayout { kDiagonal, kGrid, kList };

struct RbfNetworkOptions {
  int input_size = 1;  // l ≥ 1
  RbfCentreLayout layout = RbfCentreLayout::kDiagonal;
  // kDiagonal / kGrid: number of points per axis (≥ 1; 1 puts the centre at
  // (lo + hi)/2) evenly spaced in [lo, hi] (lo ≤ hi, finite).
  int nodes = 41;
  double lo = -2.0;
  double hi = 2.0;
  // kList: the centres, one per column (l × q, finite, q ≥ 1).
  Eigen::MatrixXd centres;
  // Width w (> 0, finite) of every node, or per node when `widths` is not
  // empty (size q, each > 0). Thesis Section 4.4: w = 0.1.
  double width = 0.1;
  Eigen::VectorXd widths;
  // kGrid refuses more nodes than this (memory guard; ≥ 1).
  long max_nodes = 1'000'000;

  [[nodiscard]] Status Validate(std::string* message = nullptr) const;
};

// Centres c_k = s_k·1 (l × nodes), s_k = lo + k(hi − lo)/(nodes − 1).
Eigen::MatrixXd DiagonalRbfCentres(int input_size, int nodes, double lo, double hi);
// The tensor grid (l × nodesˡ), first coordinate varying fastest.
Eigen::MatrixXd GridRbfCentres(int input_size, int nodes, double lo, double hi);

class RbfNetwork {
 public:
  // Builds the centres and widths (allocates). kInvalidInput with `message`
  // naming the field when the options fail Validate().
  [[nodiscard]] Status Setup(const RbfNetworkOptions& options, std::string* message = nullptr);
  bool is_set_up() const { return node_count() > 0; }

  int input_size() const { return static_cast<int>(centres_.rows()); }
  int node_count() const { return static_cast<int>(centres_.cols()); }
  const Eigen::MatrixXd& centres() const { return centres_; }  // l × q
  const Eigen::VectorXd& widths() const { return widths_; }    // q

  // φ(Z) into `phi` (size q). `z` points to l numbers. No allocation.
  void Evaluate(const double* z, Eigen::Ref<Eigen::VectorXd> phi) const;
  // ‖φ(Z)‖² = Σ_k exp(−2‖Z − c_k‖²/w_k²), computed term by term. No allocation.
  double SquaredNorm(const double* z) const;
  double SquaredNorm(const Eigen::Ref<const Eigen::VectorXd>& z) const { return SquaredNorm(z.data()); }
  // Wᵀφ(Z) for a weight vector of size q. No allocation.
  double Output(const Eigen::Ref<const Eigen::VectorXd>& weights, const double* z) const;

 private:
  double SquaredDistance(const double* z, int k) const;

  Eigen::MatrixXd centres_;  // l × q, one centre per column
  Eigen::VectorXd widths_;   // w_k
  Eigen::VectorXd inv_w2_;   // 1 / w_k²
};

}  // namespace concord::online
