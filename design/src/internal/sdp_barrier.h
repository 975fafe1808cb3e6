#pragma once
// The log-det barrier of an SDP in SDPA primal form (private helper of the
// SDP solver; see concord/design/sdp_solver.h for the algorithm):
//
//   f_μ(y) = cᵀy − μ log det F(y) − μ log s(y),   F(y) = Σ y_i F_i − F_0,
//   s(y)   = R − tr F(y)                            (trace bound, R = ∞ off)
//
//   ∇f_i   = c_i − μ F_i • F⁻¹ + μ tr F_i / s
//   ∇²f_ij = μ tr(F⁻¹ F_i F⁻¹ F_j) + μ tr F_i tr F_j / s²
//
// Block-diagonal structure is kept (dense blocks, diagonal blocks as
// vectors) and the sparsity of the F_i is used in the Hessian assembly:
// for each dense block, a variable with many entries gets G_i = W F_i W
// (W = F⁻¹) and H_ij = G_i • F_j; pairs of sparse variables use
// tr(W E_pq W E_rs) = W_qr W_sp summed over their entries.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "concord/design/sdp_problem.h"

namespace concord::design::internal {

class SdpBarrier {
 public:
  explicit SdpBarrier(const SdpProblem& problem);

  int num_variables() const { return m_; }
  const Eigen::VectorXd& c() const { return c_; }
  void set_mu(double mu) {
    if (mu != mu_) hessian_ready_ = factor_ready_ = false;
    mu_ = mu;
  }
  double mu() const { return mu_; }
  // R of the trace bound; infinity disables it.
  void set_trace_bound(double R) {
    R_ = R;
    valid_ = hessian_ready_ = factor_ready_ = false;
  }
  double trace_bound() const { return R_; }
  // Σ |n_b| (the barrier's "degree" without the trace bound).
  int degree() const { return degree_; }

  // Evaluates F(y), factors every block. Returns false when F(y) is not
  // positive definite (or s(y) ≤ 0): the point is outside the cone.
  bool SetPoint(const Eigen::Ref<const Eigen::VectorXd>& y);
  bool point_valid() const { return valid_; }
  const Eigen::VectorXd& point() const { return y_; }

  // At the current (valid) point:
  double Value() const;                                // f_μ(y)
  void Gradient(Eigen::Ref<Eigen::VectorXd> g) const;  // ∇f_μ
  // a_i = F_i • F⁻¹ (without μ), and the trace-bound term.
  void BarrierGradient(Eigen::Ref<Eigen::VectorXd> a) const;
  // Full symmetric ∇²f_μ (m×m).
  void Hessian(Eigen::MatrixXd& H) const;
  // ∇²f_μ at the current point, assembled once per point (and per μ).
  const Eigen::MatrixXd& CachedHessian();
  // Newton step Δ = −H⁻¹∇f_μ at the current point (H factored once per
  // point, Jacobi-scaled Cholesky) and the Newton decrement
  // δ = sqrt(Δᵀ H Δ / μ), the centring measure in the local norm: δ < 1
  // makes the corrected dual estimate μ(W − W (Σ Δ_i F_i) W) positive
  // definite. Returns false when H is not positive definite.
  bool NewtonStep(Eigen::VectorXd& step, double& decrement);
  // H⁻¹ b with the factor of the last NewtonStep (same point).
  Eigen::VectorXd SolveHessian(const Eigen::VectorXd& b) const;
  double slack_trace() const { return s_; }                // s(y)
  const Eigen::VectorXd& trace_F() const { return trF_; }  // tr F_i, i = 1..m

  // Blocks of F(y) and of W = F(y)⁻¹ (diagonal blocks as diagonal matrices).
  std::vector<Eigen::MatrixXd> FBlocks() const;
  std::vector<Eigen::MatrixXd> InverseBlocks() const;
  // W (Σ d_i F_i) W per block, used for the corrected dual estimate.
  std::vector<Eigen::MatrixXd> WDW(const Eigen::Ref<const Eigen::VectorXd>& d) const;
  // Largest α ≤ alpha_cap with F(y + α d) ⪰ 0 (and s ≥ 0) at the current
  // point, from the eigenvalues of L⁻¹ (Σ d_i F_i) L⁻ᵀ per block.
  double MaxStep(const Eigen::Ref<const Eigen::VectorXd>& d, double alpha_cap) const;

 private:
  struct Entry {
    int row, col;
    double value;
  };
  struct VarBlock {  // entries of one F_i (i ≥ 1) in one block
    int var;
    std::vector<Entry> entries;
    std::vector<int> rows;  // distinct rows touched (for G_i = W F_i W)
  };
  struct Block {
    int n = 0;
    bool diagonal = false;
    std::vector<Entry> f0;       // F_0 entries in this block
    std::vector<VarBlock> vars;  // sorted by decreasing number of entries
    std::vector<bool> use_g;     // per vars[k]: assemble with G = W F W
    // State at the current point.
    Eigen::MatrixXd F, W;
    Eigen::LLT<Eigen::MatrixXd> llt;
    Eigen::VectorXd f, w;  // diagonal blocks
    double logdet = 0.0;
  };

  int m_ = 0;
  int degree_ = 0;
  Eigen::VectorXd c_;
  Eigen::VectorXd trF_;
  double trF0_ = 0.0;
  std::vector<Block> blocks_;
  double mu_ = 1.0;
  double R_ = 0.0;
  Eigen::VectorXd y_;
  double s_ = 0.0;
  bool valid_ = false;
  // Caches at the current point.
  Eigen::MatrixXd H_;
  bool hessian_ready_ = false;
  Eigen::VectorXd hd_;  // Jacobi scaling diag(H)^(-1/2)
  Eigen::LLT<Eigen::MatrixXd> hllt_;
  bool factor_ready_ = false;
  bool factor_ok_ = false;
};

}  // namespace concord::design::internal
