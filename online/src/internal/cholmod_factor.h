#pragma once
// The one CHOLMOD wrapper (docs/style.md item 3): a sparse symmetric factorisation
// whose symbolic analysis (fill-reducing ordering, elimination tree, factor
// pattern) is computed once per sparsity pattern and reused by every
// numerical factorisation with new values.
//
// Two modes:
//  * positive definite: simplicial LLᵀ, or CHOLMOD's supernodal/simplicial
//    choice when asked;
//  * quasidefinite [H Aᵀ; A −D] with H ≻ 0, D ≻ 0: simplicial LDLᵀ without
//    pivoting, which exists for every symmetric ordering (Vanderbei 1995).

#include <cstddef>
#include <vector>

struct cholmod_common_struct;
struct cholmod_factor_struct;
struct cholmod_sparse_struct;
struct cholmod_dense_struct;

namespace concord::online::internal {

class CholmodFactor {
 public:
  CholmodFactor();
  ~CholmodFactor();
  CholmodFactor(const CholmodFactor&) = delete;
  CholmodFactor& operator=(const CholmodFactor&) = delete;

  // Symbolic analysis of the n×n symmetric matrix whose upper triangle has
  // the compressed-column pattern (col_ptr: n+1 entries, row_ind: sorted row
  // indices per column, each ≤ its column). Allocates. Returns false when
  // CHOLMOD fails (out of memory, bad pattern).
  // `supernodal` allows CHOLMOD's supernodal LLᵀ (BLAS-3) for definite
  // matrices; otherwise the simplicial form is used.
  // `ordering`: 0 AMD, 1 METIS nested dissection, 2 both (CHOLMOD keeps the
  // one with the smaller factor; the analysis costs both).
  // `reuse_ordering`: when the previous analysis had the same n, keep its
  // fill-reducing permutation (CHOLMOD_GIVEN) and redo only the symbolic
  // factorisation for the new pattern — for patterns that change a little
  // from one call to the next (neighbour pairs of the ZBF-QP).
  bool Analyze(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_ind, bool quasidefinite,
               bool supernodal = false, int ordering = 0, bool reuse_ordering = false);
  // Whether the last Analyze() reused the previous ordering.
  bool ordering_reused() const { return ordering_reused_; }

  // Numerical values of the upper triangle, in the order of row_ind; write
  // them, then call Factorize().
  double* values();
  // Numerical factorisation with the current values. Returns false when a
  // pivot is not of the expected sign (LLᵀ: ≤ 0; LDLᵀ: zero or non-finite).
  bool Factorize();
  // x = M⁻¹ b with the last factorisation; b and x have n entries (may alias).
  // Allocation-free after the first call.
  bool Solve(const double* b, double* x);
  // y = M x with the current values (upper triangle mirrored).
  void Multiply(const double* x, double* y) const;

  int n() const { return n_; }
  bool analyzed() const { return factor_ != nullptr; }
  // Non-zeros of the factor L (after Factorize()).
  double factor_nonzeros() const;

 private:
  void Release();
  cholmod_common_struct* common_ = nullptr;
  cholmod_sparse_struct* matrix_ = nullptr;
  cholmod_factor_struct* factor_ = nullptr;
  cholmod_dense_struct* rhs_ = nullptr;
  cholmod_dense_struct* sol_ = nullptr;
  cholmod_dense_struct* work_y_ = nullptr;
  cholmod_dense_struct* work_e_ = nullptr;
  int n_ = 0;
  std::vector<int> perm_;  // ordering of the last analysis
  bool ordering_reused_ = false;
  bool quasidefinite_ = false;
  bool supernodal_ = false;
};

}  // namespace concord::online::internal
