#include "internal/cholmod_factor.h"

#include <cholmod.h>

#include <cmath>
#include <cstring>

namespace concord::online::internal {

CholmodFactor::CholmodFactor() {
  common_ = new cholmod_common;
  cholmod_start(common_);
  common_->print = 0;
  common_->error_handler = nullptr;
}

CholmodFactor::~CholmodFactor() {
  Release();
  cholmod_finish(common_);
  delete common_;
}

void CholmodFactor::Release() {
  if (factor_ != nullptr) cholmod_free_factor(&factor_, common_);
  if (matrix_ != nullptr) cholmod_free_sparse(&matrix_, common_);
  if (rhs_ != nullptr) cholmod_free_dense(&rhs_, common_);
  if (sol_ != nullptr) cholmod_free_dense(&sol_, common_);
  if (work_y_ != nullptr) cholmod_free_dense(&work_y_, common_);
  if (work_e_ != nullptr) cholmod_free_dense(&work_e_, common_);
  factor_ = nullptr;
  matrix_ = nullptr;
  rhs_ = sol_ = work_y_ = work_e_ = nullptr;
  n_ = 0;
}

bool CholmodFactor::Analyze(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_ind, bool quasidefinite,
                            bool supernodal, int ordering, bool reuse_ordering) {
  supernodal_ = supernodal;
  const bool given = reuse_ordering && factor_ != nullptr && n_ == n && static_cast<int>(perm_.size()) == n;
  Release();
  ordering_reused_ = false;
  if (n <= 0 || static_cast<int>(col_ptr.size()) != n + 1) return false;
  const std::size_t nnz = static_cast<std::size_t>(col_ptr[n]);
  matrix_ = cholmod_allocate_sparse(n, n, nnz, /*sorted=*/1, /*packed=*/1, /*stype=*/1, CHOLMOD_REAL, common_);
  if (matrix_ == nullptr) return false;
  std::memcpy(matrix_->p, col_ptr.data(), sizeof(int) * (n + 1));
  std::memcpy(matrix_->i, row_ind.data(), sizeof(int) * nnz);
  std::fill_n(static_cast<double*>(matrix_->x), nnz, 0.0);
  quasidefinite_ = quasidefinite;
  // Quasidefinite matrices need LDLᵀ (negative pivots), which CHOLMOD does
  // only in simplicial form; definite ones take CHOLMOD's automatic choice.
  common_->supernodal = (quasidefinite || !supernodal_) ? CHOLMOD_SIMPLICIAL : CHOLMOD_AUTO;
  common_->final_ll = quasidefinite ? 0 : 1;
  // Ordering (SparseQpOptions::ordering): AMD, METIS or both.
  if (ordering == 2) {
    common_->nmethods = 2;
    common_->method[0].ordering = CHOLMOD_AMD;
    common_->method[1].ordering = CHOLMOD_METIS;
  } else {
    common_->nmethods = 1;
    common_->method[0].ordering = ordering == 1 ? CHOLMOD_METIS : CHOLMOD_AMD;
  }
  common_->postorder = 1;
  if (given) {
    common_->nmethods = 1;
    common_->method[0].ordering = CHOLMOD_GIVEN;
    factor_ = cholmod_analyze_p(matrix_, perm_.data(), nullptr, 0, common_);
  } else {
    factor_ = cholmod_analyze(matrix_, common_);
  }
  if (factor_ == nullptr || common_->status < CHOLMOD_OK) {
    Release();
    perm_.clear();
    return false;
  }
  ordering_reused_ = given;
  perm_.assign(static_cast<const int*>(factor_->Perm), static_cast<const int*>(factor_->Perm) + n);
  rhs_ = cholmod_allocate_dense(n, 1, n, CHOLMOD_REAL, common_);
  n_ = n;
  return rhs_ != nullptr;
}

double* CholmodFactor::values() { return matrix_ == nullptr ? nullptr : static_cast<double*>(matrix_->x); }

bool CholmodFactor::Factorize() {
  if (factor_ == nullptr) return false;
  const int ok = cholmod_factorize(matrix_, factor_, common_);
  if (!ok || common_->status != CHOLMOD_OK) return false;
  if (quasidefinite_ && factor_->is_super == 0 && factor_->is_ll == 0) {
    // CHOLMOD's LDLᵀ accepts negative pivots; reject zero or non-finite ones.
    const int* Lp = static_cast<const int*>(factor_->p);
    const double* Lx = static_cast<const double*>(factor_->x);
    for (int j = 0; j < n_; ++j) {
      const double d = Lx[Lp[j]];
      if (!(std::isfinite(d)) || d == 0.0) return false;
    }
  }
  return true;
}

bool CholmodFactor::Solve(const double* b, double* x) {
  if (factor_ == nullptr) return false;
  std::memcpy(rhs_->x, b, sizeof(double) * n_);
  const int ok = cholmod_solve2(CHOLMOD_A, factor_, rhs_, nullptr, &sol_, nullptr, &work_y_, &work_e_, common_);
  if (!ok || sol_ == nullptr) return false;
  std::memcpy(x, sol_->x, sizeof(double) * n_);
  return true;
}

void CholmodFactor::Multiply(const double* x, double* y) const {
  std::fill_n(y, n_, 0.0);
  const int* p = static_cast<const int*>(matrix_->p);
  const int* i = static_cast<const int*>(matrix_->i);
  const double* v = static_cast<const double*>(matrix_->x);
  for (int j = 0; j < n_; ++j) {
    for (int k = p[j]; k < p[j + 1]; ++k) {
      const int r = i[k];
      y[r] += v[k] * x[j];
      if (r != j) y[j] += v[k] * x[r];
    }
  }
}

double CholmodFactor::factor_nonzeros() const { return common_ == nullptr ? 0.0 : common_->lnz; }

}  // namespace concord::online::internal
