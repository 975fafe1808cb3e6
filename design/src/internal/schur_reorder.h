#pragma once
// Reordering of a real Schur form T = Uᵀ M U (T quasi-upper-triangular with
// 1×1 and 2×2 diagonal blocks) by swapping adjacent diagonal blocks with
// orthogonal similarity transformations (Bai and Demmel 1993, "On swapping
// diagonal blocks in real Schur form", the direct method of LAPACK's
// dlaexc). Written for the ordered Schur method of the Riccati solvers: move
// the eigenvalues with negative real part to the leading block.

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace concord::design::internal {

// Size (1 or 2) of the diagonal block of T that starts at row `i`.
int SchurBlockSize(const Eigen::Ref<const Eigen::MatrixXd>& T, int i);

// Starts of the diagonal blocks of T, in order.
std::vector<int> SchurBlockStarts(const Eigen::Ref<const Eigen::MatrixXd>& T);

// Swaps the adjacent diagonal blocks T(k:k+p, k:k+p) and
// T(k+p:k+p+q, k+p:k+p+q) (p, q ∈ {1, 2}) by T ← Qᵀ T Q, U ← U Q with Q
// orthogonal. The p×q Sylvester equation T11 X − X T22 = −T12 gives the
// invariant subspace [X; I] of the trailing block; Q comes from its QR
// factorisation. Returns the norm of the part of T that the swap sets to
// zero (below the new diagonal blocks), relative to the norm of the
// (p+q)×(p+q) block: the backward error of the swap (≈ machine epsilon for a
// well-separated pair). Returns +inf when the two blocks share an eigenvalue
// (the Sylvester equation is singular) and leaves T, U unchanged.
double SwapSchurBlocks(Eigen::MatrixXd& T, Eigen::MatrixXd& U, int k, int p, int q);

struct SchurReorderResult {
  int num_selected = 0;         // dimension of the leading selected block
  int num_swaps = 0;            // adjacent-block swaps performed
  double max_swap_error = 0.0;  // the largest value returned by SwapSchurBlocks
  bool ok = false;              // false when a swap failed (shared eigenvalue)
};

// Moves every diagonal block whose eigenvalue(s) satisfy `select` (called with
// the real part and the imaginary part of one eigenvalue of the block) to the
// top, keeping the relative order of the selected blocks (as LAPACK's dtrsen).
// A 2×2 block is selected when its eigenvalue with positive imaginary part is.
SchurReorderResult ReorderSchur(Eigen::MatrixXd& T, Eigen::MatrixXd& U,
                                const std::function<bool(double re, double im)>& select);

// Eigenvalue (re, im) of the block starting at i (for a 2×2 block, the one
// with im ≥ 0).
void SchurBlockEigenvalue(const Eigen::Ref<const Eigen::MatrixXd>& T, int i, double* re, double* im);

// Real Schur decomposition M = U T Uᵀ (Eigen's RealSchur), with the entries
// below the first subdiagonal set to exactly zero and 2×2 blocks with real
// eigenvalues split. Returns false when the QR iteration did not converge.
bool ComputeRealSchur(const Eigen::Ref<const Eigen::MatrixXd>& M, Eigen::MatrixXd* T, Eigen::MatrixXd* U);

}  // namespace concord::design::internal
