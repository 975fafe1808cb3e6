#pragma once
// A semidefinite program in the SDPA "primal" standard form used by SDPLIB
// (tests/data/README.md):
//
//   minimise  cᵀy   subject to   F(y) = Σ_{i=1..m} y_i F_i − F_0 ⪰ 0,
//
// with block-diagonal symmetric F_i. Its dual is
//
//   maximise  F_0 • X   subject to   F_i • X = c_i (i = 1..m),   X ⪰ 0.
//
// `primal_infeasible` means no y with F(y) ⪰ 0; `dual_infeasible` means no
// feasible X (the primal is then unbounded when it is feasible).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "concord/models/status.h"

namespace concord::design {

// One stored entry of a block-diagonal symmetric matrix: block index
// (0-based), row ≤ col inside the block (0-based), value. The entry stands
// for both (row, col) and (col, row). In a diagonal block (negative size)
// row == col.
struct SdpEntry {
  int block = 0;
  int row = 0;
  int col = 0;
  double value = 0.0;
};

// Sparse block-diagonal symmetric matrix: a list of upper-triangle entries.
// Each (block, row, col) appears at most once (Canonicalize() merges).
struct SdpMatrix {
  std::vector<SdpEntry> entries;
  // Sorts entries by (block, row, col) and sums duplicates; drops zeros.
  void Canonicalize();
};

struct SdpProblem {
  // SDPA block structure: a positive size n is a dense symmetric n×n block,
  // a negative size −n is a diagonal block of n entries (an LP block).
  std::vector<int> block_sizes;
  // Objective vector c of length m.
  Eigen::VectorXd c;
  // F[0] = F_0, F[i] = F_i for i = 1..m (so F.size() == m + 1).
  std::vector<SdpMatrix> F;

  int num_variables() const { return static_cast<int>(c.size()); }
  int num_blocks() const { return static_cast<int>(block_sizes.size()); }
  // Σ |n_b|: the order of the whole block-diagonal matrix.
  int total_dimension() const;
  // Checks sizes, index ranges, row ≤ col, diagonal-block entries on the
  // diagonal, finiteness. Throws std::invalid_argument naming what is wrong.
  void Validate() const;

  // Dense copy of block b of matrix F_i (i = 0..m); a diagonal block is
  // returned as an |n_b|×|n_b| diagonal matrix.
  Eigen::MatrixXd DenseBlock(int i, int b) const;
  // Dense blocks of F(y) = Σ y_i F_i − F_0 (y of length m).
  std::vector<Eigen::MatrixXd> EvaluateF(const Eigen::Ref<const Eigen::VectorXd>& y) const;
  // Dense blocks of Σ d_i F_i (without F_0).
  std::vector<Eigen::MatrixXd> EvaluateLinear(const Eigen::Ref<const Eigen::VectorXd>& d) const;
  // F_i • X for block-diagonal X given as dense blocks (i = 0..m).
  double InnerProduct(int i, const std::vector<Eigen::MatrixXd>& X) const;
};

// The six DIMACS error measures (tests/data/README.md) of a primal point
// y, slack Z and dual X (dense blocks, block sizes of the problem):
//   err1 = ‖(F_i•X − c_i)_i‖₂ / (1 + ‖c‖₁)
//   err2 = max(0, −λ_min(X)) / (1 + ‖c‖₁)
//   err3 = ‖Σ y_i F_i − F_0 − Z‖_F / (1 + ‖F_0‖₁)
//   err4 = max(0, −λ_min(Z)) / (1 + ‖F_0‖₁)
//   err5 = (cᵀy − F_0•X) / (1 + |cᵀy| + |F_0•X|)   (signed)
//   err6 = X•Z / (1 + |cᵀy| + |F_0•X|)
// ‖F_0‖₁ is the sum of absolute entries of the full symmetric matrix.
struct DimacsErrors {
  double err[6] = {0, 0, 0, 0, 0, 0};
  // err1, err3, |err5|, |err6| ≤ tol and err2, err4 ≤ tol_cone.
  bool Within(double tol, double tol_cone) const;
};
DimacsErrors ComputeDimacsErrors(const SdpProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& y,
                                 const std::vector<Eigen::MatrixXd>& Z, const std::vector<Eigen::MatrixXd>& X);

// Smallest eigenvalue over the blocks of a block-diagonal symmetric matrix.
double MinEigenvalue(const std::vector<Eigen::MatrixXd>& blocks);

}  // namespace concord::design
