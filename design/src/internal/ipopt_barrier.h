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

// Ipopt's name of an ApplicationReturnStatus.
std::string IpoptStatusName(int status);

}  // namespace concord::design::internal
