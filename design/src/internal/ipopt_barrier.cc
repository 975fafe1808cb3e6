#include "internal/ipopt_barrier.h"

#include <IpDenseVector.hpp>
#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpIteratesVector.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <cmath>
#include <limits>

namespace concord::design::internal {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Unconstrained NLP: variables y, objective f_μ(y), no constraints.
class BarrierTnlp : public Ipopt::TNLP {
 public:
  BarrierTnlp(SdpBarrier& barrier, Eigen::VectorXd& y, const std::function<bool(const Eigen::VectorXd&)>& stop)
      : barrier_(barrier), y_(&y), stop_(&stop), g_(barrier.num_variables()) {}
  // Next centring of the same barrier (Ipopt's ReOptimizeTNLP keeps its
  // algorithm objects and MUMPS' analysis of the dense Hessian pattern).
  void Reset(Eigen::VectorXd& y, const std::function<bool(const Eigen::VectorXd&)>& stop) {
    y_ = &y;
    stop_ = &stop;
    stopped_ = false;
  }
  SdpBarrier& barrier() const { return barrier_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = barrier_.num_variables();
    m = 0;
    nnz_jac_g = 0;
    nnz_h_lag = n * (n + 1) / 2;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number*, Number*) override {
    for (Index i = 0; i < n; ++i) x_l[i] = -1e30, x_u[i] = 1e30;  // no bounds (Ipopt's nlp_lower/upper_bound_inf)
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (init_x) {
      for (Index i = 0; i < n; ++i) x[i] = (*y_)(i);
    }
    return true;
  }
  // The barrier caches its point: asking for the point it holds is free.
  bool Set(const Number* x) {
    return barrier_.SetPoint(Eigen::Map<const Eigen::VectorXd>(x, barrier_.num_variables()));
  }
  // Ipopt sees f_μ / μ (gradient and Hessian likewise): the Newton steps are
  // the same, and its line search and step tests work on numbers of order 1
  // instead of order μ.
  bool eval_f(Index, const Number* x, bool, Number& obj_value) override {
    if (!Set(x)) return false;  // outside the cone: Ipopt cuts the step back
    obj_value = barrier_.Value() / barrier_.mu();
    return std::isfinite(obj_value);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    if (!Set(x)) return false;
    barrier_.Gradient(g_);
    const double inv_mu = 1.0 / barrier_.mu();
    for (Index i = 0; i < n; ++i) grad_f[i] = inv_mu * g_(i);
    return g_.allFinite();
  }
  bool eval_g(Index, const Number*, bool, Index, Number*) override { return true; }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index*, Index*, Number*) override { return true; }
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number*, bool, Index, Index* iRow,
              Index* jCol, Number* values) override {
    if (values == nullptr) {
      Index k = 0;
      for (Index i = 0; i < n; ++i) {
        for (Index j = 0; j <= i; ++j) iRow[k] = i, jCol[k] = j, ++k;
      }
      return true;
    }
    if (!Set(x)) return false;
    const Eigen::MatrixXd& H = barrier_.CachedHessian();
    const double f = obj_factor / barrier_.mu();
    Index k = 0;
    for (Index i = 0; i < n; ++i) {
      for (Index j = 0; j <= i; ++j) values[k++] = f * H(i, j);
    }
    return H.allFinite();
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number, Number, Number,
                             Number, Index, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (!*stop_) return true;
    // The current iterate: take it from Ipopt's data (accepted point).
    const Ipopt::DenseVector* dx = dynamic_cast<const Ipopt::DenseVector*>(Ipopt::GetRawPtr(ip_data->curr()->x()));
    if (dx == nullptr) return true;
    Eigen::VectorXd cur(barrier_.num_variables());
    if (dx->IsHomogeneous()) {
      cur.setConstant(dx->Scalar());
    } else {
      const Number* v = dx->Values();
      for (Index i = 0; i < cur.size(); ++i) cur(i) = v[i];
    }
    if ((*stop_)(cur)) {
      stopped_ = true;
      *y_ = cur;
      return false;
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    if (stopped_) return;
    Eigen::Map<const Eigen::VectorXd> xv(x, n);
    // Keep only a strictly feasible final point.
    SdpBarrier& b = barrier_;
    if (xv.allFinite() && b.SetPoint(xv)) *y_ = xv;
  }
  bool stopped() const { return stopped_; }

 private:
  SdpBarrier& barrier_;
  Eigen::VectorXd* y_;
  const std::function<bool(const Eigen::VectorXd&)>* stop_;
  Eigen::VectorXd g_;
  bool stopped_ = false;
};

}  // namespace

struct IpoptCentring::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<BarrierTnlp> nlp;  // the last problem given to Ipopt
};

IpoptCentring::IpoptCentring() : impl_(std::make_unique<Impl>()) {
  impl_->app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *impl_->app->Options();
  o.SetStringValue("sb", "yes");  // no banner on stdout (Ipopt 3.11 prints it even at print_level 0)
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("hessian_approximation", "exact");
  o.SetStringValue("nlp_scaling_method", "none");
  o.SetNumericValue("constr_viol_tol", 1.0);
  o.SetNumericValue("compl_inf_tol", 1.0);
  o.SetStringValue("mu_strategy", "monotone");
  o.SetIntegerValue("acceptable_iter", 1000000);  // only the strict test ends a centring
  // MUMPS' workspace beyond its estimate (Ipopt's default 1000%). MUMPS
  // allocates it at every factorisation; on the small SDPLIB instances
  // allocating and faulting in 11x the needed memory took a third of the
  // run. Ipopt doubles it and refactors if MUMPS reports too little.
  o.SetIntegerValue("mumps_mem_percent", 20);
  impl_->app->Initialize();
}

IpoptCentring::~IpoptCentring() = default;

CentringResult IpoptCentring::Centre(SdpBarrier& barrier, Eigen::VectorXd& y, double tol, int max_iter,
                                     const std::function<bool(const Eigen::VectorXd&)>& stop) {
  CentringResult r;
  Ipopt::OptionsList& o = *impl_->app->Options();
  o.SetNumericValue("tol", tol);
  o.SetNumericValue("dual_inf_tol", tol);
  o.SetIntegerValue("max_iter", max_iter);
  Ipopt::ApplicationReturnStatus st;
  if (Ipopt::IsValid(impl_->nlp) && &impl_->nlp->barrier() == &barrier) {
    impl_->nlp->Reset(y, stop);
    st = impl_->app->ReOptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(impl_->nlp)));
  } else {
    impl_->nlp = new BarrierTnlp(barrier, y, stop);
    st = impl_->app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(impl_->nlp)));
  }
  BarrierTnlp* nlp = GetRawPtr(impl_->nlp);
  r.ipopt_status = static_cast<int>(st);
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = impl_->app->Statistics();
  if (Ipopt::IsValid(stats)) r.iterations = stats->IterationCount();
  r.stopped_by_user = nlp->stopped();
  r.converged = st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level || r.stopped_by_user;
  r.ipopt_status_name = IpoptStatusName(r.ipopt_status);
  // Whatever Ipopt returned, leave the barrier at y.
  barrier.SetPoint(y);
  return r;
}

std::string IpoptStatusName(int status) {
  switch (static_cast<Ipopt::ApplicationReturnStatus>(status)) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    default:
      return "Ipopt status " + std::to_string(status);
  }
}

}  // namespace concord::design::internal
