#include "concord/online/projection_qp.h"

#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "concord/models/options_check.h"
#include "internal/cholmod_factor.h"

namespace concord::online {
namespace {

using Clock = std::chrono::steady_clock;
using RowMajorSparse = Eigen::SparseMatrix<double, Eigen::RowMajor>;
constexpr double kInf = std::numeric_limits<double>::infinity();

double Seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double InfNorm(const Eigen::VectorXd& v) { return v.size() == 0 ? 0.0 : v.lpNorm<Eigen::Infinity>(); }

// Where a row stands in the working set W.
enum RowState : signed char {
  kFree = 0,      // not held (y_r = 0)
  kAtUpper = 1,   // held at u_r (y_r ≥ 0)
  kAtLower = -1,  // held at l_r (y_r ≤ 0)
  kEquality = 2,  // l_r = u_r: always held, y_r of either sign
  kUnbounded = 3  // l_r = −∞, u_r = +∞: never held
};

bool Held(signed char s) { return s == kAtUpper || s == kAtLower || s == kEquality; }

// The normal matrix N = B Bᵀ of the held rows, B = A_W D^{-1/2}, factorised
// with a diagonal shift and solved with refinement against the unshifted N.
class NormalSystem {
 public:
  explicit NormalSystem(internal::CholmodFactor& f) : factor_(f) {}

  // Builds and factorises N for the rows `held` of `a` (row-major) scaled by
  // `sqrt_dinv`. False when CHOLMOD fails even with the shift raised.
  bool Factorize(const RowMajorSparse& a, const std::vector<int>& held, const Eigen::VectorXd& sqrt_dinv,
                 double regularization) {
    const int k = static_cast<int>(held.size());
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(4 * k);
    for (int w = 0; w < k; ++w)
      for (RowMajorSparse::InnerIterator it(a, held[w]); it; ++it)
        t.emplace_back(w, static_cast<int>(it.col()), it.value() * sqrt_dinv[it.col()]);
    b_.resize(k, a.cols());
    b_.setFromTriplets(t.begin(), t.end());
    b_.makeCompressed();
    bt_ = b_.transpose();
    // Upper triangle of B Bᵀ in compressed columns with sorted rows (the
    // double transpose of a storage-order change sorts them).
    const Eigen::SparseMatrix<double> full = (b_ * bt_).pruned();
    const Eigen::SparseMatrix<double> upper_unsorted = full.triangularView<Eigen::Upper>();
    const RowMajorSparse upper_rows = upper_unsorted;
    Eigen::SparseMatrix<double> upper = upper_rows;
    upper.makeCompressed();
    const std::vector<int> ptr(upper.outerIndexPtr(), upper.outerIndexPtr() + k + 1);
    const std::vector<int> ind(upper.innerIndexPtr(), upper.innerIndexPtr() + upper.nonZeros());
    if (!factor_.Analyze(k, ptr, ind, /*quasidefinite=*/false, /*supernodal=*/false)) return false;
    double max_diag = 0.0;
    std::vector<int> diag(k, -1);
    for (int j = 0; j < k; ++j)
      for (int p = ptr[j]; p < ptr[j + 1]; ++p)
        if (ind[p] == j) diag[j] = p, max_diag = std::max(max_diag, upper.valuePtr()[p]);
    if (std::any_of(diag.begin(), diag.end(), [](int p) { return p < 0; })) return false;  // a zero row
    double shift = regularization * (1.0 + max_diag);
    for (int tries = 0; tries < 4; ++tries, shift *= 100.0) {
      double* v = factor_.values();
      std::copy(upper.valuePtr(), upper.valuePtr() + upper.nonZeros(), v);
      for (int j = 0; j < k; ++j) v[diag[j]] += shift;
      if (factor_.Factorize()) return true;
    }
    return false;
  }

  // y = N⁻¹ rhs with refinement against N = B Bᵀ.
  bool Solve(const Eigen::VectorXd& rhs, int max_refinement, Eigen::VectorXd& y) {
    const Eigen::Index k = rhs.size();
    y.resize(k);
    if (k == 0) return true;
    if (!factor_.Solve(rhs.data(), y.data())) return false;
    const double scale = 1e-15 * (1.0 + InfNorm(rhs));
    Eigen::VectorXd r = rhs - b_ * (bt_ * y), d(k);
    double norm = InfNorm(r);
    for (int it = 0; it < max_refinement && norm > scale; ++it) {
      if (!factor_.Solve(r.data(), d.data())) return false;
      const Eigen::VectorXd y_next = y + d;
      const Eigen::VectorXd r_next = rhs - b_ * (bt_ * y_next);
      const double next = InfNorm(r_next);
      if (!(next < norm)) break;
      const bool halved = next <= 0.5 * norm;
      y = y_next, r = r_next, norm = next;
      if (!halved) break;
    }
    return y.allFinite();
  }

 private:
  internal::CholmodFactor& factor_;
  RowMajorSparse b_;
  Eigen::SparseMatrix<double> bt_;
};

}  // namespace

Status ProjectionQpOptions::Validate(std::string* why) const {
  std::string inner;
  const Status fallback_status = fallback.Validate(&inner);
  return models::OptionsCheck("ProjectionQpOptions", why)
      .Positive("tolerance", tolerance)
      .IntAtLeast("max_iterations", max_iterations, 0)
      .IntAtLeast("max_crossover_sweeps", max_crossover_sweeps, 0)
      .NonNegative("start_multiplier_threshold", start_multiplier_threshold)
      .Positive("crossover_tolerance", crossover_tolerance)
      .NonNegative("regularization", regularization)
      .IntAtLeast("max_refinement_steps", max_refinement_steps, 0)
      .Nested("fallback", fallback_status, inner)
      .status();
}

ProjectionQpSolver::ProjectionQpSolver(ProjectionQpOptions options)
    : options_(std::move(options)), factor_(std::make_unique<internal::CholmodFactor>()) {
  options_status_ = options_.Validate(&options_message_);
  SparseQpOptions ip = options_.fallback;
  ip.tolerance = options_.tolerance;
  fallback_ = std::make_unique<SparseQpSolver>(ip);
}

ProjectionQpSolver::~ProjectionQpSolver() = default;

ProjectionQpResult ProjectionQpSolver::Solve(const SparseQpProblem& pr, const SparseQpWarmStart* warm) {
  const auto t_start = Clock::now();
  ProjectionQpResult res;
  auto invalid = [&](const std::string& why) {
    res.status = Status::kInvalidInput;
    res.message = why;
    res.solve_time_s = Seconds(t_start);
    return res;
  };
  if (options_status_ != Status::kSolved) return invalid(options_message_);
  {
    std::string why;
    if (CheckSparseQpProblem(pr, &why) != Status::kSolved) return invalid(why);
  }
  const int n = static_cast<int>(pr.P.rows());
  const int m = static_cast<int>(pr.A.rows());
  const ProjectionQpOptions& o = options_;

  // D from the stored entries of P (upper triangle and diagonal are read).
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  for (int j = 0; j < pr.P.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(pr.P, j); it; ++it) {
      const int i = static_cast<int>(it.row());
      if (i == j) {
        d[j] += it.value();
      } else if (i < j && it.value() != 0.0) {
        return invalid("ProjectionQpSolver needs a diagonal P; SparseQpProblem.P(" + std::to_string(i) + ", " +
                       std::to_string(j) + ") = " + std::to_string(it.value()));
      }
    }
  for (int j = 0; j < n; ++j)
    if (!(d[j] > 0.0))
      return invalid("ProjectionQpSolver needs P's diagonal > 0; SparseQpProblem.P(" + std::to_string(j) + ", " +
                     std::to_string(j) + ") = " + std::to_string(d[j]));
  const Eigen::VectorXd dinv = d.cwiseInverse();
  const Eigen::VectorXd sqrt_dinv = dinv.cwiseSqrt();
  const RowMajorSparse A = pr.A;
  const Eigen::SparseMatrix<double> At = pr.A.transpose();

  // Row classes; every equality row is always held.
  std::vector<signed char> state(m, kFree), base(m, kFree);
  double bound_scale = 0.0;
  for (int r = 0; r < m; ++r) {
    const bool fl = std::isfinite(pr.l[r]), fu = std::isfinite(pr.u[r]);
    if (fl) bound_scale = std::max(bound_scale, std::abs(pr.l[r]));
    if (fu) bound_scale = std::max(bound_scale, std::abs(pr.u[r]));
    if (fl && fu && pr.l[r] == pr.u[r]) {
      base[r] = kEquality;
    } else if (!fl && !fu) {
      base[r] = kUnbounded;
    }
  }
  // Holds the rows whose multiplier in `yy` is clearly signed (a row the
  // start's multiplier leaves at rounding level, as an interior point's
  // inactive rows, stays free).
  auto hold_by_sign = [&](const Eigen::VectorXd& yy) {
    const double thr = o.start_multiplier_threshold * (1.0 + InfNorm(yy));
    for (int r = 0; r < m; ++r) {
      state[r] = base[r];
      if (base[r] != kFree) continue;
      if (yy[r] > thr && std::isfinite(pr.u[r])) state[r] = kAtUpper;
      if (yy[r] < -thr && std::isfinite(pr.l[r])) state[r] = kAtLower;
    }
  };

  // Holds the rows an interior point (x, y) marks active by Tapia's
  // indicator: the multiplier outweighs the slack, |y_r|·‖a_r‖²_{D⁻¹} >
  // slack_r (both in the units of the row), which separates active from
  // inactive rows long before the multipliers of the inactive ones vanish.
  // The row norms are formed on the first crossover only: a warm start that
  // settles (the common case along a trajectory) never needs them.
  Eigen::VectorXd row_norm2;
  auto hold_by_indicator = [&](const Eigen::VectorXd& xx, const Eigen::VectorXd& yy) {
    if (row_norm2.size() != m) {
      row_norm2 = Eigen::VectorXd::Zero(m);
      for (int r = 0; r < m; ++r)
        for (RowMajorSparse::InnerIterator it(A, r); it; ++it) row_norm2[r] += it.value() * it.value() * dinv[it.col()];
    }
    const Eigen::VectorXd axx = A * xx;
    for (int r = 0; r < m; ++r) {
      state[r] = base[r];
      if (base[r] != kFree) continue;
      if (yy[r] > 0.0 && std::isfinite(pr.u[r]) && yy[r] * row_norm2[r] > pr.u[r] - axx[r]) state[r] = kAtUpper;
      if (yy[r] < 0.0 && std::isfinite(pr.l[r]) && -yy[r] * row_norm2[r] > axx[r] - pr.l[r]) state[r] = kAtLower;
    }
  };

  NormalSystem normal(*factor_);
  std::vector<int> held;
  Eigen::VectorXd x(n), y = Eigen::VectorXd::Zero(m), ax(m), yw, rhs;
  const Eigen::VectorXd dq = dinv.cwiseProduct(pr.q);  // D⁻¹q
  const Eigen::VectorXd a_dq = A * dq;

  // The KKT test of the active-set point (the rule in ProjectionQpOptions).
  auto accept = [&]() {
    const Eigen::VectorXd dx = d.cwiseProduct(x);
    const Eigen::VectorXd aty = At * y;
    const double dual = InfNorm(dx + pr.q + aty);
    double viol = 0.0, comp = 0.0;
    bool signs = true;
    const double y_tol = o.tolerance * (1.0 + InfNorm(y));
    for (int r = 0; r < m; ++r) {
      viol = std::max({viol, ax[r] - pr.u[r], pr.l[r] - ax[r]});
      if (y[r] > 0.0) comp += y[r] * std::abs(ax[r] - pr.u[r]);
      if (y[r] < 0.0) comp += -y[r] * std::abs(ax[r] - pr.l[r]);
      if ((y[r] > y_tol && !std::isfinite(pr.u[r])) || (y[r] < -y_tol && !std::isfinite(pr.l[r]))) signs = false;
      if (state[r] == kAtUpper && y[r] < -y_tol) signs = false;
      if (state[r] == kAtLower && y[r] > y_tol) signs = false;
    }
    res.objective = 0.5 * x.dot(dx) + pr.q.dot(x) + pr.r;
    res.primal_residual = viol;
    res.dual_residual = dual;
    res.gap = comp;
    const double tol = o.tolerance;
    return signs && dual <= tol * (1.0 + std::max({InfNorm(dx), InfNorm(pr.q), InfNorm(aty)})) &&
           viol <= tol * (1.0 + std::max(InfNorm(ax), bound_scale)) && comp <= tol * (1.0 + std::abs(res.objective));
  };

  // Up to `sweeps` sweeps from the current `state`; kSolved when a sweep
  // changes nothing and the point passes the KKT test.
  enum class Sweeps { kSolved, kNotFixed, kKktFailed, kLinearAlgebra };
  // The method has no global convergence guarantee; it is stopped early when
  // it drifts away (a sweep that changes at least as many rows as the one
  // before, twice in a row, or more rows held than there are variables: the
  // held rows are then dependent and cannot all carry a positive multiplier
  // at a vertex the method could settle on).
  auto sweep_from_state = [&](int sweeps) {
    int previous_changes = std::numeric_limits<int>::max(), stalled = 0;
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      held.clear();
      for (int r = 0; r < m; ++r)
        if (Held(state[r])) held.push_back(r);
      const int k = static_cast<int>(held.size());
      if (k > n) return Sweeps::kNotFixed;
      ++res.active_set_iterations;
      res.active_rows = k;
      y.setZero();
      if (k > 0) {
        if (!normal.Factorize(A, held, sqrt_dinv, o.regularization)) return Sweeps::kLinearAlgebra;
        rhs.resize(k);
        for (int w = 0; w < k; ++w) {
          const int r = held[w];
          rhs[w] = -a_dq[r] - (state[r] == kAtLower ? pr.l[r] : pr.u[r]);
        }
        // N = B Bᵀ with B = A_W D^{-1/2} is A_W D⁻¹ A_Wᵀ.
        if (!normal.Solve(rhs, o.max_refinement_steps, yw)) return Sweeps::kLinearAlgebra;
        for (int w = 0; w < k; ++w) y[held[w]] = yw[w];
      }
      x = -(dq + dinv.cwiseProduct(At * y));
      ax = A * x;
      const double y_tol = 1e-3 * o.tolerance * (1.0 + InfNorm(y));
      int changes = 0;
      for (int r = 0; r < m; ++r) {
        switch (state[r]) {
          case kAtUpper:
            if (y[r] < -y_tol) state[r] = kFree, ++changes;
            break;
          case kAtLower:
            if (y[r] > y_tol) state[r] = kFree, ++changes;
            break;
          case kFree:
            if (ax[r] > pr.u[r] + 1e-3 * o.tolerance * (1.0 + std::abs(pr.u[r]))) {
              state[r] = kAtUpper, ++changes;
            } else if (ax[r] < pr.l[r] - 1e-3 * o.tolerance * (1.0 + std::abs(pr.l[r]))) {
              state[r] = kAtLower, ++changes;
            }
            break;
          default:
            break;
        }
      }
      if (changes == 0) return accept() ? Sweeps::kSolved : Sweeps::kKktFailed;
      stalled = changes >= previous_changes ? stalled + 1 : 0;
      if (stalled >= 2) return Sweeps::kNotFixed;
      previous_changes = changes;
    }
    return Sweeps::kNotFixed;
  };
  auto solved = [&]() {
    res.status = Status::kSolved;
    res.x = x;
    res.y = y;
    res.iterations = res.active_set_iterations + res.interior_point_iterations;
    res.factor_nonzeros = factor_->analyzed() ? factor_->factor_nonzeros() : 0.0;
    res.solve_time_s = Seconds(t_start);
    return res;
  };
  auto reason = [](Sweeps s) {
    switch (s) {
      case Sweeps::kLinearAlgebra:
        return "the normal matrix of the held rows could not be factorised";
      case Sweeps::kKktFailed:
        return "the active-set point failed the KKT test";
      default:
        return "no fixed active set within the sweeps allowed";
    }
  };

  // 1. From the warm start's active set.
  const bool use_warm =
      warm != nullptr && warm->x.size() == n && warm->y.size() == m && warm->x.allFinite() && warm->y.allFinite();
  Sweeps outcome = Sweeps::kNotFixed;
  if (use_warm) {
    hold_by_sign(warm->y);
    outcome = sweep_from_state(o.max_iterations);
    if (outcome == Sweeps::kSolved) return solved();
  }
  if (!o.use_fallback) {
    if (!use_warm) {
      hold_by_sign(Eigen::VectorXd::Zero(m));
      outcome = sweep_from_state(o.max_iterations);
      if (outcome == Sweeps::kSolved) return solved();
    }
    res.status = outcome == Sweeps::kLinearAlgebra ? Status::kNumericalFailure : Status::kIterationLimit;
    res.x = x;
    res.y = y;
    res.iterations = res.active_set_iterations;
    res.message = std::string("ProjectionQp: ") + reason(outcome);
    res.solve_time_s = Seconds(t_start);
    return res;
  }
  // 2. The interior point; once its residuals are below crossover_tolerance,
  // after each of its iterations the sweeps start from the active set its
  // iterate indicates (the crossover to the exact point); the first that
  // settles ends both. 3. Else one more crossover from its final point.
  res.used_interior_point = true;
  bool crossed = false;
  SparseQpObserver watch;
  watch.start_below = o.crossover_tolerance;
  watch.stop = [&](const Eigen::VectorXd& xi, const Eigen::VectorXd& yi) {
    hold_by_indicator(xi, yi);
    outcome = sweep_from_state(o.max_crossover_sweeps);
    crossed = outcome == Sweeps::kSolved;
    return crossed;
  };
  const SparseQpResult ip = fallback_->Solve(pr, use_warm ? warm : nullptr, &watch);
  res.interior_point_iterations = ip.iterations;
  if (crossed) return solved();
  if (ip.status == Status::kSolved || ip.status == Status::kSolvedInaccurate) {
    hold_by_indicator(ip.x, ip.y);
    outcome = sweep_from_state(o.max_crossover_sweeps);
    if (outcome == Sweeps::kSolved) return solved();
  }
  const int sweeps = res.active_set_iterations, rows = res.active_rows, ip_iterations = res.interior_point_iterations;
  static_cast<SparseQpResult&>(res) = ip;
  res.active_set_iterations = sweeps;
  res.active_rows = rows;
  res.used_interior_point = true;
  res.interior_point_iterations = ip_iterations;
  res.iterations = sweeps + res.interior_point_iterations;
  res.message = std::string("ProjectionQp: ") + reason(outcome) +
                "; the interior point's answer: " + (ip.message.empty() ? ip.Summary() : ip.message);
  res.solve_time_s = Seconds(t_start);
  return res;
}

}  // namespace concord::online
