#include "concord/online/sparse_qp.h"

#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <unordered_map>

#include "concord/models/options_check.h"
#include "internal/cholmod_factor.h"

namespace concord::online {
namespace {

using Clock = std::chrono::steady_clock;
using RowMajorSparse = Eigen::SparseMatrix<double, Eigen::RowMajor>;
constexpr double kInf = std::numeric_limits<double>::infinity();

double Seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double InfNorm(const Eigen::VectorXd& v) { return v.size() == 0 ? 0.0 : v.lpNorm<Eigen::Infinity>(); }

// Largest α ∈ (0, 1] with v + α dv ≥ 0.
double StepToBoundary(const Eigen::VectorXd& v, const Eigen::VectorXd& dv) {
  double alpha = 1.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (dv[i] < 0.0) alpha = std::min(alpha, -v[i] / dv[i]);
  }
  return alpha;
}

// CholmodFactor's ordering code: 0 AMD, 1 METIS, 2 both.
int OrderingCode(const SparseQpOptions& o, int columns) {
  switch (o.ordering) {
    case SparseQpOptions::Ordering::kAmd:
      return 0;
    case SparseQpOptions::Ordering::kMetis:
      return 1;
    case SparseQpOptions::Ordering::kBest:
      return 2;
    default:
      return columns >= o.metis_min_size ? 1 : 0;
  }
}

enum RowKind : signed char { kFree = 0, kEquality = 1, kUpper = 2, kLower = 3, kBoth = 4 };

}  // namespace

struct SparseQpSolver::Structure {
  int n = 0, m = 0, mE = 0, mG = 0;
  // Signature of the last analysed pattern.
  std::vector<int> P_outer, P_inner, A_outer, A_inner;
  std::vector<signed char> kind;
  // Reduced system pattern (upper CSC, size n + mE) and scatter maps.
  std::vector<int> k_ptr, k_ind;
  std::vector<int> p_map;     // per stored entry of P: K index, −1 below the diagonal
  std::vector<int> diag_map;  // per K column: index of its diagonal
  std::vector<int> ae_map;    // per stored entry of A_E (column-major): K index of (j, n + e)
  // GᵀWG: K index, G row, indices of the two factors in G's value array.
  std::vector<int> plan_k, plan_row, plan_a, plan_b;
};

Status SparseQpOptions::Validate(std::string* why) const {
  return models::OptionsCheck("SparseQpOptions", why)
      .Positive("tolerance", tolerance)
      .IntAtLeast("max_iterations", max_iterations, 1)
      .NonNegative("primal_regularization", primal_regularization)
      .NonNegative("dual_regularization", dual_regularization)
      .IntAtLeast("max_refinement_steps", max_refinement_steps, 0)
      .NonNegative("refinement_tolerance", refinement_tolerance)
      .IntAtLeast("metis_min_size", metis_min_size, 0)
      .NonNegative("centering_floor", centering_floor)
      .InRange("step_fraction", step_fraction, 0.0, false, 1.0, false)
      .Positive("infeasibility_tolerance", infeasibility_tolerance)
      .Positive("warm_start_interior_margin", warm_start_interior_margin)
      .status();
}

SparseQpSolver::SparseQpSolver(SparseQpOptions options)
    : options_(options), factor_(std::make_unique<internal::CholmodFactor>()) {
  options_status_ = options_.Validate(&options_message_);
}
SparseQpSolver::~SparseQpSolver() = default;

std::string SparseQpResult::Summary() const {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "SparseQp: %s, objective %.10g, %d iterations, primal residual %.2e, dual residual %.2e, gap %.2e, "
                "%.3g s (setup %.3g s%s)",
                std::string(StatusName(status)).c_str(), objective, iterations, primal_residual, dual_residual, gap,
                solve_time_s, setup_time_s, analysis_reused ? ", analysis reused" : "");
  return buf;
}

Eigen::VectorXd CarryRowMultipliers(const Eigen::SparseMatrix<double>& a_prev, const Eigen::VectorXd& y_prev,
                                    const Eigen::SparseMatrix<double>& a_new) {
  const RowMajorSparse P = a_prev, N = a_new;
  auto key = [](const RowMajorSparse& M, int r) {
    std::uint64_t h = 1469598103934665603ull;
    for (RowMajorSparse::InnerIterator it(M, r); it; ++it)
      h = (h ^ static_cast<std::uint64_t>(it.col())) * 1099511628211ull;
    return h;
  };
  auto same = [&](int rp, int rn) {
    RowMajorSparse::InnerIterator ip(P, rp), in(N, rn);
    for (; ip && in; ++ip, ++in)
      if (ip.col() != in.col()) return false;
    return !ip && !in;
  };
  const int mp = static_cast<int>(P.rows()), mn = static_cast<int>(N.rows());
  Eigen::VectorXd y = Eigen::VectorXd::Zero(mn);
  if (y_prev.size() != mp || P.cols() != N.cols()) return y;
  // Chains of previous rows per pattern hash, in row order.
  std::unordered_map<std::uint64_t, int> head;
  head.reserve(2 * mp);
  std::vector<int> next(mp, -1), tail_of(mp, -1);
  std::vector<char> used(mp, 0);
  for (int r = 0; r < mp; ++r) {
    auto [it, inserted] = head.emplace(key(P, r), r);
    if (inserted) {
      tail_of[r] = r;
    } else {
      next[tail_of[it->second]] = r;
      tail_of[it->second] = r;
    }
  }
  for (int r = 0; r < mn; ++r) {
    const auto it = head.find(key(N, r));
    if (it == head.end()) continue;
    for (int c = it->second; c >= 0; c = next[c]) {
      if (!used[c] && same(c, r)) {
        used[c] = 1;
        y[r] = y_prev[c];
        break;
      }
    }
  }
  return y;
}

Status CheckSparseQpProblem(const SparseQpProblem& pr, std::string* why) {
  auto invalid = [&](const std::string& reason) {
    if (why != nullptr) *why = reason;
    return Status::kInvalidInput;
  };
  const int n = static_cast<int>(pr.P.rows());
  const int m = static_cast<int>(pr.A.rows());
  if (pr.P.cols() != n)
    return invalid("SparseQpProblem.P must be square, got " + std::to_string(pr.P.rows()) + "×" +
                   std::to_string(pr.P.cols()));
  if (pr.q.size() != n)
    return invalid("SparseQpProblem.q expects size " + std::to_string(n) + ", got " + std::to_string(pr.q.size()));
  if (pr.A.cols() != n)
    return invalid("SparseQpProblem.A expects " + std::to_string(n) + " columns, got " + std::to_string(pr.A.cols()));
  if (pr.l.size() != m || pr.u.size() != m) return invalid("SparseQpProblem.l and .u expect size " + std::to_string(m));
  if (n == 0) return invalid("SparseQpProblem has no variables");
  for (int i = 0; i < m; ++i) {
    if (std::isnan(pr.l[i]) || std::isnan(pr.u[i]) || pr.l[i] > pr.u[i] || pr.l[i] == kInf || pr.u[i] == -kInf)
      return invalid("SparseQpProblem bounds of row " + std::to_string(i) + " are not l ≤ u with l < ∞, u > −∞");
  }
  if (!pr.q.allFinite() || !std::isfinite(pr.r)) return invalid("SparseQpProblem.q or .r is not finite");
  for (int k = 0; k < pr.P.nonZeros(); ++k)
    if (!std::isfinite(pr.P.valuePtr()[k])) return invalid("SparseQpProblem.P has a non-finite entry");
  for (int k = 0; k < pr.A.nonZeros(); ++k)
    if (!std::isfinite(pr.A.valuePtr()[k])) return invalid("SparseQpProblem.A has a non-finite entry");
  return Status::kSolved;
}

SparseQpResult SparseQpSolver::Solve(const SparseQpProblem& pr, const SparseQpWarmStart* warm,
                                     const SparseQpObserver* observer) {
  const auto t_start = Clock::now();
  SparseQpResult res;
  const SparseQpOptions& o = options_;
  const int n = static_cast<int>(pr.P.rows());
  const int m = static_cast<int>(pr.A.rows());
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

  Eigen::SparseMatrix<double> P = pr.P, A = pr.A;
  P.makeCompressed();
  A.makeCompressed();

  // Row classes, the equality block A_E x = b and the inequalities G x ≤ h.
  std::vector<signed char> kind(m);
  int mE = 0, mG = 0;
  for (int i = 0; i < m; ++i) {
    const bool fl = std::isfinite(pr.l[i]), fu = std::isfinite(pr.u[i]);
    if (fl && fu && pr.l[i] == pr.u[i]) {
      kind[i] = kEquality, ++mE;
    } else if (fl && fu) {
      kind[i] = kBoth, mG += 2;
    } else if (fu) {
      kind[i] = kUpper, ++mG;
    } else if (fl) {
      kind[i] = kLower, ++mG;
    } else {
      kind[i] = kFree;
    }
  }
  const RowMajorSparse Ar = A;
  std::vector<Eigen::Triplet<double>> tg, te;
  tg.reserve(2 * Ar.nonZeros());
  Eigen::VectorXd b(mE), h(mG);
  std::vector<int> e_row(mE), g_row(mG), g_sign(mG);
  {
    int e = 0, g = 0;
    for (int i = 0; i < m; ++i) {
      auto add_g = [&](double sign, double bound) {
        for (RowMajorSparse::InnerIterator it(Ar, i); it; ++it) tg.emplace_back(g, it.col(), sign * it.value());
        h[g] = sign * bound;
        g_row[g] = i;
        g_sign[g] = sign > 0 ? 1 : -1;
        ++g;
      };
      switch (kind[i]) {
        case kEquality:
          for (RowMajorSparse::InnerIterator it(Ar, i); it; ++it) te.emplace_back(e, it.col(), it.value());
          b[e] = pr.u[i];
          e_row[e] = i;
          ++e;
          break;
        case kUpper:
          add_g(1.0, pr.u[i]);
          break;
        case kLower:
          add_g(-1.0, pr.l[i]);
          break;
        case kBoth:
          add_g(1.0, pr.u[i]);
          add_g(-1.0, pr.l[i]);
          break;
        default:
          break;
      }
    }
  }
  RowMajorSparse G(mG, n);
  G.setFromTriplets(tg.begin(), tg.end());
  G.makeCompressed();
  Eigen::SparseMatrix<double> AE(mE, n);
  AE.setFromTriplets(te.begin(), te.end());
  AE.makeCompressed();
  const Eigen::SparseMatrix<double> AEt = AE.transpose();
  const Eigen::SparseMatrix<double> Gt = G.transpose();

  // Reuse the analysis when the pattern is unchanged.
  const int nk = n + mE;
  auto same = [](const int* p, std::size_t len, const std::vector<int>& v) {
    return v.size() == len && std::equal(v.begin(), v.end(), p);
  };
  const bool reuse = s_ != nullptr && factor_->analyzed() && s_->n == n && s_->m == m && s_->kind == kind &&
                     same(P.outerIndexPtr(), n + 1, s_->P_outer) &&
                     same(P.innerIndexPtr(), P.nonZeros(), s_->P_inner) &&
                     same(A.outerIndexPtr(), n + 1, s_->A_outer) && same(A.innerIndexPtr(), A.nonZeros(), s_->A_inner);
  if (!reuse) {
    const auto t_setup = Clock::now();
    auto st = std::make_unique<Structure>();
    st->n = n, st->m = m, st->mE = mE, st->mG = mG, st->kind = kind;
    st->P_outer.assign(P.outerIndexPtr(), P.outerIndexPtr() + n + 1);
    st->P_inner.assign(P.innerIndexPtr(), P.innerIndexPtr() + P.nonZeros());
    st->A_outer.assign(A.outerIndexPtr(), A.outerIndexPtr() + n + 1);
    st->A_inner.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
    std::vector<Eigen::Triplet<double>> tk;
    for (int j = 0; j < nk; ++j) tk.emplace_back(j, j, 1.0);
    for (int j = 0; j < n; ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(P, j); it; ++it)
        if (it.row() <= j) tk.emplace_back(it.row(), j, 1.0);
    for (int j = 0; j < n; ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(AE, j); it; ++it) tk.emplace_back(j, n + it.row(), 1.0);
    const int* gp = G.outerIndexPtr();
    const int* gi = G.innerIndexPtr();
    for (int r = 0; r < mG; ++r)
      for (int a = gp[r]; a < gp[r + 1]; ++a)
        for (int c = a; c < gp[r + 1]; ++c) tk.emplace_back(std::min(gi[a], gi[c]), std::max(gi[a], gi[c]), 1.0);
    Eigen::SparseMatrix<double> K(nk, nk);
    K.setFromTriplets(tk.begin(), tk.end());
    K.makeCompressed();
    st->k_ptr.assign(K.outerIndexPtr(), K.outerIndexPtr() + nk + 1);
    st->k_ind.assign(K.innerIndexPtr(), K.innerIndexPtr() + K.nonZeros());
    auto find = [&](int r, int c) {
      const int* begin = st->k_ind.data() + st->k_ptr[c];
      const int* end = st->k_ind.data() + st->k_ptr[c + 1];
      return static_cast<int>(std::lower_bound(begin, end, r) - st->k_ind.data());
    };
    st->diag_map.resize(nk);
    for (int j = 0; j < nk; ++j) st->diag_map[j] = find(j, j);
    st->p_map.assign(P.nonZeros(), -1);
    for (int j = 0; j < n; ++j)
      for (int k = P.outerIndexPtr()[j]; k < P.outerIndexPtr()[j + 1]; ++k)
        if (P.innerIndexPtr()[k] <= j) st->p_map[k] = find(P.innerIndexPtr()[k], j);
    st->ae_map.resize(AE.nonZeros());
    for (int j = 0; j < n; ++j)
      for (int k = AE.outerIndexPtr()[j]; k < AE.outerIndexPtr()[j + 1]; ++k)
        st->ae_map[k] = find(j, n + AE.innerIndexPtr()[k]);
    for (int r = 0; r < mG; ++r)
      for (int a = gp[r]; a < gp[r + 1]; ++a)
        for (int c = a; c < gp[r + 1]; ++c) {
          st->plan_k.push_back(find(std::min(gi[a], gi[c]), std::max(gi[a], gi[c])));
          st->plan_row.push_back(r);
          st->plan_a.push_back(a);
          st->plan_b.push_back(c);
        }
    s_ = std::move(st);
    if (!factor_->Analyze(nk, s_->k_ptr, s_->k_ind, mE > 0, o.supernodal_factorization, OrderingCode(o, nk),
                          o.reuse_ordering)) {
      s_.reset();
      res.status = Status::kNumericalFailure;
      res.message = "CHOLMOD symbolic analysis failed";
      res.solve_time_s = Seconds(t_start);
      return res;
    }
    res.setup_time_s = Seconds(t_setup);
    res.ordering_reused = factor_->ordering_reused();
  }
  res.analysis_reused = reuse;
  const Structure& st = *s_;

  double rho = o.primal_regularization, delta = o.dual_regularization;
  Eigen::VectorXd w = Eigen::VectorXd::Ones(mG);
  // K(w) = P + Gᵀ diag(w) G + ρI on the primal block, −δI on the equality block.
  auto assemble = [&]() {
    double* kv = factor_->values();
    std::fill_n(kv, st.k_ind.size(), 0.0);
    const double* pv = P.valuePtr();
    for (std::size_t k = 0; k < st.p_map.size(); ++k)
      if (st.p_map[k] >= 0) kv[st.p_map[k]] += pv[k];
    const double* gv = G.valuePtr();
    for (std::size_t k = 0; k < st.plan_k.size(); ++k)
      kv[st.plan_k[k]] += w[st.plan_row[k]] * gv[st.plan_a[k]] * gv[st.plan_b[k]];
    const double* av = AE.valuePtr();
    for (std::size_t k = 0; k < st.ae_map.size(); ++k) kv[st.ae_map[k]] += av[k];
    for (int j = 0; j < n; ++j) kv[st.diag_map[j]] += rho;
    for (int j = n; j < nk; ++j) kv[st.diag_map[j]] -= delta;
  };
  // Each factorisation starts from the configured regularisation; a failed
  // one (a pivot lost to rounding when z/s spans many decades) retries with
  // ρ, δ ×100 for that iteration only. (Keeping the raised ρ for the rest of
  // the solve, as before, ruined every later direction: seen on the N = 5000
  // bench scene, where ρ reached 1e14 and the dual residual never recovered.)
  auto factorize = [&]() {
    rho = o.primal_regularization, delta = o.dual_regularization;
    for (int attempt = 0; attempt < 8; ++attempt) {
      assemble();
      if (factor_->Factorize()) return true;
      rho = std::max(rho * 100.0, 1e-12);
      delta = std::max(delta * 100.0, 1e-12);
    }
    return false;
  };
  Eigen::VectorXd rhs(nk), sol(nk), corr(nk), kd(nk);
  // Solves the unregularised reduced system with refinement.
  Eigen::VectorXd dcorr(nk);
  auto solve = [&](const Eigen::VectorXd& r_in, Eigen::VectorXd& out) {
    if (!factor_->Solve(r_in.data(), out.data())) return false;
    const double scale = 1.0 + InfNorm(r_in);
    double last = kInf;
    for (int step = 0; step < o.max_refinement_steps; ++step) {
      factor_->Multiply(out.data(), kd.data());
      kd.head(n) -= rho * out.head(n);
      kd.tail(mE) += delta * out.tail(mE);
      corr = r_in - kd;
      const double res_norm = InfNorm(corr);
      // Stop at the tolerance, or when refinement stagnates (the residual
      // no longer halves: rounding level of the unregularised system).
      if (res_norm <= o.refinement_tolerance * scale || res_norm > 0.5 * last) break;
      last = res_norm;
      if (!factor_->Solve(corr.data(), dcorr.data())) return false;
      out += dcorr;
    }
    return out.allFinite();
  };

  Eigen::VectorXd x(n), y(mE), z(mG), s(mG);
  if (warm != nullptr && warm->x.size() == n && warm->y.size() == m && warm->x.allFinite() && warm->y.allFinite()) {
    x = warm->x;
    for (int e = 0; e < mE; ++e) y[e] = warm->y[e_row[e]];
    for (int g = 0; g < mG; ++g) z[g] = std::max(0.0, g_sign[g] * warm->y[g_row[g]]);
    s = h - G * x;
    const double ms = o.warm_start_interior_margin * (1.0 + InfNorm(s));
    const double mz = o.warm_start_interior_margin * (1.0 + InfNorm(z));
    s = s.cwiseMax(ms);
    z = z.cwiseMax(mz);
  } else {
    // CVXOPT's start: solve with W = I, then shift s and z into the interior.
    if (!factorize()) {
      res.status = Status::kNumericalFailure;
      res.message = "factorisation failed at the start";
      res.solve_time_s = Seconds(t_start);
      return res;
    }
    rhs.head(n) = -pr.q + Gt * h;
    rhs.tail(mE) = b;
    if (!solve(rhs, sol)) {
      res.status = Status::kNumericalFailure;
      res.message = "linear solve failed at the start";
      res.solve_time_s = Seconds(t_start);
      return res;
    }
    x = sol.head(n);
    y = sol.tail(mE);
    s = h - G * x;
    z = -s;
    if (mG > 0) {
      const double as = -s.minCoeff(), az = -z.minCoeff();
      if (as >= -1e-8 * (1.0 + InfNorm(s))) s.array() += 1.0 + as;
      if (az >= -1e-8 * (1.0 + InfNorm(z))) z.array() += 1.0 + az;
    }
  }

  const double q_norm = InfNorm(pr.q);
  const double bound_norm = std::max(InfNorm(b), InfNorm(h));
  Eigen::VectorXd Px(n), r_d(n), r_e(mE), r_g(mG), Gx(mG), r_sz(mG), dx(n), dy(mE), dz(mG), ds(mG), Gdx(mG);
  Eigen::VectorXd AEty(n), Gtz(n);
  double obj = 0.0, rel_d = kInf, rel_p = kInf, rel_gap = kInf;
  int it = 0;
  bool converged = false;
  int tiny_steps = 0;
  bool stopped = false;
  for (; it <= o.max_iterations; ++it) {
    Px = P.selfadjointView<Eigen::Upper>() * x;
    AEty = AEt * y;
    Gtz = Gt * z;
    Gx = G * x;
    r_d = Px + pr.q + AEty + Gtz;
    r_e = AE * x - b;
    r_g = Gx + s - h;
    obj = 0.5 * x.dot(Px) + pr.q.dot(x) + pr.r;
    const double gap = mG > 0 ? s.dot(z) : 0.0;
    rel_d = InfNorm(r_d) / (1.0 + std::max({InfNorm(Px), q_norm, InfNorm(AEty), InfNorm(Gtz)}));
    rel_p = std::max(InfNorm(r_e), InfNorm(r_g)) / (1.0 + std::max({InfNorm(AE * x), InfNorm(Gx), bound_norm}));
    rel_gap = gap / (1.0 + std::abs(obj));
    res.gap = gap;
    if (rel_d <= o.tolerance && rel_p <= o.tolerance && rel_gap <= o.tolerance) {
      converged = true;
      break;
    }
    if (observer != nullptr && observer->stop && std::max({rel_d, rel_p, rel_gap}) <= observer->start_below) {
      Eigen::VectorXd y_rows = Eigen::VectorXd::Zero(m);
      for (int e = 0; e < mE; ++e) y_rows[e_row[e]] += y[e];
      for (int g = 0; g < mG; ++g) y_rows[g_row[g]] += g_sign[g] * z[g];
      if (observer->stop(x, y_rows)) {
        stopped = true;
        break;
      }
    }
    if (it == o.max_iterations) break;
    // Certificates of infeasibility in the iterates.
    {
      const double yz = std::max(InfNorm(y), InfNorm(z));
      const double t = -(b.dot(y) + h.dot(z));
      if (yz > 0.0 && t > o.infeasibility_tolerance * yz && InfNorm(AEty + Gtz) <= o.infeasibility_tolerance * t) {
        res.status = Status::kPrimalInfeasible;
        res.message = "primal infeasibility certificate found";
        break;
      }
      const double xn = InfNorm(x);
      const double tq = -pr.q.dot(x);
      const double gmax = mG > 0 ? std::max(0.0, Gx.maxCoeff()) : 0.0;
      if (xn > 0.0 && tq > o.infeasibility_tolerance * xn &&
          std::max({InfNorm(Px), InfNorm(AE * x), gmax}) <= o.infeasibility_tolerance * tq) {
        res.status = Status::kDualInfeasible;
        res.message = "dual infeasibility certificate found";
        break;
      }
    }
    w = z.cwiseQuotient(s);
    if (!factorize()) {
      res.message = "factorisation failed";
      break;
    }
    const double mu = mG > 0 ? s.dot(z) / mG : 0.0;
    auto direction = [&](const Eigen::VectorXd& rsz) {
      // dz = W(r_g + G dx) − S⁻¹ r_sz,  ds = −r_g − G dx.
      Eigen::VectorXd t = w.cwiseProduct(r_g) - rsz.cwiseQuotient(s);
      rhs.head(n) = -r_d - Gt * t;
      rhs.tail(mE) = -r_e;
      if (!solve(rhs, sol)) return false;
      dx = sol.head(n);
      dy = sol.tail(mE);
      Gdx = G * dx;
      ds = -r_g - Gdx;
      dz = w.cwiseProduct(r_g + Gdx) - rsz.cwiseQuotient(s);
      return true;
    };
    r_sz = s.cwiseProduct(z);
    if (!direction(r_sz)) {
      res.message = "linear solve failed";
      break;
    }
    double sigma = 0.0;
    if (mG > 0) {
      const double a_aff = std::min(StepToBoundary(s, ds), StepToBoundary(z, dz));
      const double mu_aff = (s + a_aff * ds).dot(z + a_aff * dz) / mG;
      sigma = std::pow(std::max(0.0, mu_aff) / mu, 3);
      // Do not aim far below the gap the stopping test needs: a smaller μ only
      // widens the spread of z/s (the reduced matrix gets entries ~1/μ) and
      // costs accuracy of the dual residual without need.
      const double mu_floor = o.centering_floor * o.tolerance * (1.0 + std::abs(obj)) / mG;
      sigma = std::min(1.0, std::max(sigma, mu_floor / mu));
      r_sz = s.cwiseProduct(z) + ds.cwiseProduct(dz) - Eigen::VectorXd::Constant(mG, sigma * mu);
      if (!direction(r_sz)) {
        res.message = "linear solve failed";
        break;
      }
    }
    double alpha = 1.0;
    if (mG > 0) alpha = std::min(1.0, o.step_fraction * std::min(StepToBoundary(s, ds), StepToBoundary(z, dz)));
    x += alpha * dx;
    y += alpha * dy;
    z += alpha * dz;
    s += alpha * ds;
    tiny_steps = alpha < 1e-10 ? tiny_steps + 1 : 0;
    if (tiny_steps >= 5) {
      res.message = "step length collapsed";
      break;
    }
  }
  res.iterations = it;
  res.x = x;
  res.y = Eigen::VectorXd::Zero(m);
  for (int e = 0; e < mE; ++e) res.y[e_row[e]] += y[e];
  for (int g = 0; g < mG; ++g) res.y[g_row[g]] += g_sign[g] * z[g];
  res.objective = obj;
  const Eigen::VectorXd Ax = A * x;
  double viol = 0.0;
  for (int i = 0; i < m; ++i) viol = std::max({viol, pr.l[i] - Ax[i], Ax[i] - pr.u[i]});
  res.primal_residual = viol;
  res.dual_residual = InfNorm(P.selfadjointView<Eigen::Upper>() * x + pr.q + A.transpose() * res.y);
  res.factor_nonzeros = factor_->factor_nonzeros();
  if (converged) {
    res.status = Status::kSolved;
  } else if (stopped) {
    res.status = Status::kIterationLimit;
    res.message = "stopped by the observer at iteration " + std::to_string(it);
  } else if (res.status != Status::kPrimalInfeasible && res.status != Status::kDualInfeasible) {
    const double loose = 1e3 * o.tolerance;
    if (rel_d <= loose && rel_p <= loose && rel_gap <= loose) {
      res.status = Status::kSolvedInaccurate;
    } else if (it >= o.max_iterations) {
      res.status = Status::kIterationLimit;
    } else {
      res.status = Status::kNumericalFailure;
    }
  }
  res.solve_time_s = Seconds(t_start);
  return res;
}

}  // namespace concord::online
