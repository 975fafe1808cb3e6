#pragma once
// The one wrapper around Ipopt (docs/style.md item 3): minimises the barrier
// function f_μ of an SdpBarrier over y (an unconstrained NLP with exact
// gradient and Hessian). When a trial point leaves the cone (Cholesky of
// F(y) fails), eval_f / eval_grad_f return false and Ipopt backtracks.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>

#include "internal/sdp_barrier.h"

namespace concord::design::internal {

struct CentringResult {
  bool converged = false;  // Ipopt reported Solve_Succeeded / Solved_To_Acceptable_Level, or stop() fired
  bool stopped_by_user = false;
  int iterations = 0;        // Ipopt iterations (Newton steps)
  int ipopt_status = -1000;  // Ipopt's ApplicationReturnStatus, kept as is
  std::string ipopt_status_name;
};

class IpoptCentring {
 public:
  IpoptCentring();
  ~IpoptCentring();
  IpoptCentring(const IpoptCentring&) = delete;
  IpoptCentring& operator=(const IpoptCentring&) = delete;

  // Minimises f_μ/μ from the strictly feasible y (in/out) until Ipopt's
  // dual infeasibility ‖∇f_μ/μ‖_∞ ≤ tol, `stop` fires, or max_iter
  // iterations. Successive calls on the same barrier re-optimise the same
  // Ipopt problem (ReOptimizeTNLP).
  // `stop`, when set, is called at every accepted iterate (and the start); returning true
  // stops Ipopt there (y is that iterate).
  CentringResult Centre(SdpBarrier& barrier, Eigen::VectorXd& y, double tol, int max_iter,
                        const std::function<bool(const Eigen::VectorXd&)>& stop = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The whole barrier path as one Ipopt run: minimise cᵀy s.t. one concave
// constraint g(y) = exp(φ(y)/ν) ≥ 0, the geometric mean of the eigenvalues of
// diag(F(y), s(y)) (φ = log det F + log s, ν = its order; s the trace-bound
// slack). Ipopt's own log barrier μ_I log g = (μ_I/ν) φ is then the log-det
// barrier with μ = μ_I/ν, and with Ipopt's slack equal to g its primal-dual
// Newton step is the Newton step of f_μ (the Lagrangian Hessian
// λ∇²g = −|λ|(g/ν)(∇²(−φ) − ∇φ∇φᵀ/ν) plus Ipopt's |λ|/g·∇g∇gᵀ gives
// μ∇²(−φ)). So Ipopt drives μ along the central path in one run. A trial
// point outside the cone makes the evaluation fail and Ipopt cuts the step
// back: every accepted iterate is strictly feasible.
struct WholeSolveSettings {
  double tol = 1e-12;    // Ipopt's tol (the caller's `stop` normally ends the run first)
  int max_iter = 200;    // Ipopt iterations
  double mu_init = 0.1;  // Ipopt's initial barrier parameter μ_I (= ν μ)
  double time_limit_s = 1e20;
};

struct WholeSolveResult {
  int iterations = 0;
  int ipopt_status = -1000;  // Ipopt's ApplicationReturnStatus, kept as is
  std::string ipopt_status_name;
  bool stopped_by_user = false;
};

class IpoptWholePath {
 public:
  IpoptWholePath();
  ~IpoptWholePath();
  IpoptWholePath(const IpoptWholePath&) = delete;
  IpoptWholePath& operator=(const IpoptWholePath&) = delete;

  // ν of the constraint for `barrier` (Σ|n_b|, plus 1 with a trace bound).
  static double Order(const SdpBarrier& barrier);
  // From the strictly feasible y (in/out), the multiplier started on the
  // central path (λ = −μ_I/g). `stop(y, μ)` is called at every accepted
  // iterate with the barrier set at y and μ = |λ| g/ν (the μ of the dual
  // estimate X = μ F⁻¹ that Ipopt's multiplier stands for); returning true
  // ends the run there. On return y is the last accepted iterate.
  WholeSolveResult Solve(SdpBarrier& barrier, Eigen::VectorXd& y, const WholeSolveSettings& settings,
                         const std::function<bool(const Eigen::VectorXd&, double)>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Ipopt's name of an ApplicationReturnStatus.
std::string IpoptStatusName(int status);

}  // namespace concord::design::internal
