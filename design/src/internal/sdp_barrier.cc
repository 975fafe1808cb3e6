#include "internal/sdp_barrier.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace concord::design::internal {

SdpBarrier::SdpBarrier(const SdpProblem& problem) {
  m_ = problem.num_variables();
  c_ = problem.c;
  degree_ = problem.total_dimension();
  R_ = std::numeric_limits<double>::infinity();
  trF_ = Eigen::VectorXd::Zero(m_);
  blocks_.resize(problem.num_blocks());
  for (int b = 0; b < problem.num_blocks(); ++b) {
    blocks_[b].n = std::abs(problem.block_sizes[b]);
    blocks_[b].diagonal = problem.block_sizes[b] < 0;
  }
  for (const SdpEntry& e : problem.F[0].entries) {
    blocks_[e.block].f0.push_back({e.row, e.col, e.value});
    if (e.row == e.col) trF0_ += e.value;
  }
  for (int i = 1; i <= m_; ++i) {
    for (const SdpEntry& e : problem.F[i].entries) {
      Block& B = blocks_[e.block];
      if (B.vars.empty() || B.vars.back().var != i - 1) B.vars.push_back(VarBlock{i - 1, {}, {}});
      B.vars.back().entries.push_back({e.row, e.col, e.value});
      if (e.row == e.col) trF_(i - 1) += e.value;
    }
  }
  for (Block& B : blocks_) {
    std::stable_sort(B.vars.begin(), B.vars.end(),
                     [](const VarBlock& a, const VarBlock& b) { return a.entries.size() > b.entries.size(); });
    std::vector<char> mark(B.n, 0);
    for (VarBlock& v : B.vars) {
      for (const Entry& e : v.entries) {
        for (int r : {e.row, e.col}) {
          if (!mark[r]) mark[r] = 1, v.rows.push_back(r);
        }
      }
      for (int r : v.rows) mark[r] = 0;
    }
    // Cost model for the Hessian assembly of each variable against the
    // variables after it: G_i costs n²·|rows_i| + Σ nnz_j, direct costs 4·nnz_i·Σ nnz_j.
    B.use_g.assign(B.vars.size(), false);
    if (!B.diagonal) {
      double tail = 0.0;
      for (const VarBlock& v : B.vars) tail += static_cast<double>(v.entries.size());
      for (size_t k = 0; k < B.vars.size(); ++k) {
        const double nnz = static_cast<double>(B.vars[k].entries.size());
        const double cost_g = static_cast<double>(B.n) * B.n * B.vars[k].rows.size() + tail;
        const double cost_direct = 4.0 * nnz * tail;
        B.use_g[k] = cost_g < cost_direct;
        tail -= nnz;
      }
    }
  }
}

bool SdpBarrier::SetPoint(const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (valid_ && y_.size() == y.size() && y_ == y) return true;  // same point: keep the caches
  y_ = y;
  valid_ = hessian_ready_ = factor_ready_ = false;
  if (!y.allFinite()) return false;
  s_ = std::numeric_limits<double>::infinity();
  if (std::isfinite(R_)) {
    s_ = R_ + trF0_ - trF_.dot(y);
    if (!(s_ > 0.0)) return false;
  }
  for (Block& B : blocks_) {
    if (B.diagonal) {
      B.f = Eigen::VectorXd::Zero(B.n);
      for (const Entry& e : B.f0) B.f(e.row) -= e.value;
      for (const VarBlock& v : B.vars) {
        const double yi = y(v.var);
        for (const Entry& e : v.entries) B.f(e.row) += yi * e.value;
      }
      if (!(B.f.array() > 0.0).all()) return false;
      B.w = B.f.cwiseInverse();
      B.logdet = B.f.array().log().sum();
    } else {
      B.F = Eigen::MatrixXd::Zero(B.n, B.n);
      for (const Entry& e : B.f0) B.F(e.row, e.col) -= e.value;
      for (const VarBlock& v : B.vars) {
        const double yi = y(v.var);
        if (yi == 0.0) continue;
        for (const Entry& e : v.entries) B.F(e.row, e.col) += yi * e.value;
      }
      B.F.triangularView<Eigen::StrictlyLower>() = B.F.transpose().triangularView<Eigen::StrictlyLower>();
      B.llt.compute(B.F);
      if (B.llt.info() != Eigen::Success) return false;
      const auto d = B.llt.matrixLLT().diagonal();
      if (!(d.array() > 0.0).all() || !d.allFinite()) return false;
      B.logdet = 2.0 * d.array().log().sum();
      B.W = B.llt.solve(Eigen::MatrixXd::Identity(B.n, B.n));
      B.W = 0.5 * (B.W + B.W.transpose()).eval();
      if (!B.W.allFinite()) return false;
    }
  }
  valid_ = true;
  return true;
}

double SdpBarrier::Value() const {
  double logdet = 0.0;
  for (const Block& B : blocks_) logdet += B.logdet;
  double v = c_.dot(y_) - mu_ * logdet;
  if (std::isfinite(R_)) v -= mu_ * std::log(s_);
  return v;
}

void SdpBarrier::BarrierGradient(Eigen::Ref<Eigen::VectorXd> a) const {
  a.setZero();
  for (const Block& B : blocks_) {
    for (const VarBlock& v : B.vars) {
      double s = 0.0;
      if (B.diagonal) {
        for (const Entry& e : v.entries) s += e.value * B.w(e.row);
      } else {
        for (const Entry& e : v.entries)
          s += e.row == e.col ? e.value * B.W(e.row, e.row) : 2.0 * e.value * B.W(e.row, e.col);
      }
      a(v.var) += s;
    }
  }
  if (std::isfinite(R_)) a -= trF_ / s_;
}

void SdpBarrier::Gradient(Eigen::Ref<Eigen::VectorXd> g) const {
  BarrierGradient(g);
  g = c_ - mu_ * g;
}

void SdpBarrier::Hessian(Eigen::MatrixXd& H) const {
  H.setZero(m_, m_);
  std::vector<int> pos;
  Eigen::MatrixXd T, G;
  for (const Block& B : blocks_) {
    if (B.diagonal) {
      // Σ_k F_i(k) F_j(k) w_k²: gather, per variable, entries and use dense
      // products over the variables that touch this block.
      const int K = static_cast<int>(B.vars.size());
      if (K == 0) continue;
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(B.n, K);
      for (int k = 0; k < K; ++k) {
        for (const Entry& e : B.vars[k].entries) A(e.row, k) = e.value * B.w(e.row);
      }
      const Eigen::MatrixXd S = A.transpose() * A;
      for (int k = 0; k < K; ++k) {
        for (int l = 0; l < K; ++l) H(B.vars[k].var, B.vars[l].var) += S(k, l);
      }
      continue;
    }
    const Eigen::MatrixXd& W = B.W;
    pos.assign(B.n, -1);
    const int K = static_cast<int>(B.vars.size());
    for (int k = 0; k < K; ++k) {
      const VarBlock& vi = B.vars[k];
      const int i = vi.var;
      if (B.use_g[k]) {
        const int nr = static_cast<int>(vi.rows.size());
        for (int r = 0; r < nr; ++r) pos[vi.rows[r]] = r;
        T.setZero(nr, B.n);
        Eigen::MatrixXd Wr(B.n, nr);
        for (int r = 0; r < nr; ++r) Wr.col(r) = W.col(vi.rows[r]);
        for (const Entry& e : vi.entries) {
          T.row(pos[e.row]) += e.value * W.row(e.col);
          if (e.row != e.col) T.row(pos[e.col]) += e.value * W.row(e.row);
        }
        G.noalias() = Wr * T;  // W F_i W
        for (int r = 0; r < nr; ++r) pos[vi.rows[r]] = -1;
        for (int l = k; l < K; ++l) {
          const VarBlock& vj = B.vars[l];
          double s = 0.0;
          for (const Entry& e : vj.entries) {
            s += e.row == e.col ? e.value * G(e.row, e.row) : e.value * (G(e.row, e.col) + G(e.col, e.row));
          }
          H(i, vj.var) += s;
          if (l != k) H(vj.var, i) += s;
        }
      } else {
        for (int l = k; l < K; ++l) {
          const VarBlock& vj = B.vars[l];
          double s = 0.0;
          for (const Entry& a : vi.entries) {
            const int p = a.row, q = a.col;
            for (const Entry& b : vj.entries) {
              const int r = b.row, t = b.col;
              double v;
              if (p == q) {
                v = r == t ? W(p, r) * W(p, r) : 2.0 * W(p, r) * W(p, t);
              } else if (r == t) {
                v = 2.0 * W(p, r) * W(q, r);
              } else {
                v = 2.0 * (W(q, r) * W(p, t) + W(q, t) * W(p, r));
              }
              s += a.value * b.value * v;
            }
          }
          H(i, vj.var) += s;
          if (l != k) H(vj.var, i) += s;
        }
      }
    }
  }
  H *= mu_;
  if (std::isfinite(R_)) H.noalias() += (mu_ / (s_ * s_)) * trF_ * trF_.transpose();
}

const Eigen::MatrixXd& SdpBarrier::CachedHessian() {
  if (!hessian_ready_) {
    Hessian(H_);
    hessian_ready_ = true;
  }
  return H_;
}

bool SdpBarrier::NewtonStep(Eigen::VectorXd& step, double& decrement) {
  const Eigen::MatrixXd& H = CachedHessian();
  if (!factor_ready_) {
    factor_ready_ = true;
    // Jacobi scaling first: the barrier Hessian is badly scaled near the boundary.
    hd_ = H.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd S = hd_.asDiagonal() * H * hd_.asDiagonal();
    hllt_.compute(S);
    if (hllt_.info() != Eigen::Success) hllt_.compute(S + 1e-13 * Eigen::MatrixXd::Identity(m_, m_));
    factor_ok_ = hllt_.info() == Eigen::Success && hd_.allFinite();
  }
  if (!factor_ok_) return false;
  Eigen::VectorXd g(m_);
  Gradient(g);
  step = -SolveHessian(g);
  decrement = std::sqrt(std::max(0.0, -g.dot(step)) / mu_);
  return step.allFinite();
}

Eigen::VectorXd SdpBarrier::SolveHessian(const Eigen::VectorXd& b) const {
  const Eigen::VectorXd sb = hd_.asDiagonal() * b;
  return hd_.asDiagonal() * hllt_.solve(sb);
}

std::vector<Eigen::MatrixXd> SdpBarrier::FBlocks() const {
  std::vector<Eigen::MatrixXd> out;
  for (const Block& B : blocks_) out.push_back(B.diagonal ? Eigen::MatrixXd(B.f.asDiagonal()) : B.F);
  return out;
}

std::vector<Eigen::MatrixXd> SdpBarrier::InverseBlocks() const {
  std::vector<Eigen::MatrixXd> out;
  for (const Block& B : blocks_) out.push_back(B.diagonal ? Eigen::MatrixXd(B.w.asDiagonal()) : B.W);
  return out;
}

namespace {
// Dense Σ d_i F_i of one block.
template <class BlockT>
Eigen::MatrixXd LinearBlock(const BlockT& B, const Eigen::Ref<const Eigen::VectorXd>& d) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(B.n, B.n);
  for (const auto& v : B.vars) {
    const double di = d(v.var);
    if (di == 0.0) continue;
    for (const auto& e : v.entries) {
      D(e.row, e.col) += di * e.value;
      if (e.row != e.col) D(e.col, e.row) += di * e.value;
    }
  }
  return D;
}
}  // namespace

std::vector<Eigen::MatrixXd> SdpBarrier::WDW(const Eigen::Ref<const Eigen::VectorXd>& d) const {
  std::vector<Eigen::MatrixXd> out;
  for (const Block& B : blocks_) {
    const Eigen::MatrixXd D = LinearBlock(B, d);
    if (B.diagonal) {
      out.push_back(Eigen::MatrixXd((D.diagonal().array() * B.w.array().square()).matrix().asDiagonal()));
    } else {
      out.push_back(B.W * D * B.W);
    }
  }
  return out;
}

double SdpBarrier::MaxStep(const Eigen::Ref<const Eigen::VectorXd>& d, double alpha_cap) const {
  double alpha = alpha_cap;
  for (const Block& B : blocks_) {
    const Eigen::MatrixXd D = LinearBlock(B, d);
    double lmin;
    if (B.diagonal) {
      lmin = (D.diagonal().array() * B.w.array()).minCoeff();
    } else {
      Eigen::MatrixXd M = B.llt.matrixL().solve(D);
      M = B.llt.matrixL().solve(M.transpose().eval());
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly);
      lmin = es.eigenvalues()(0);
    }
    if (lmin < 0.0) alpha = std::min(alpha, -1.0 / lmin);
  }
  if (std::isfinite(R_)) {
    const double ds = -trF_.dot(d);
    if (ds < 0.0) alpha = std::min(alpha, -s_ / ds);
  }
  return alpha;
}

}  // namespace concord::design::internal
