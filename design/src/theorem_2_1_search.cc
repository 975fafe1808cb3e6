#include "concord/design/theorem_2_1_search.h"

#include <nlopt.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "concord/models/options_check.h"
#include "internal/validate_or_throw.h"

namespace concord::design {
namespace {

constexpr double kInfeasiblePenalty = 1e3;

struct Probe {
  bool certified = false;
  double gamma = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd K, Psi;
};

ParameterSearchResult Bisect(const std::function<Probe(double)>& probe, const ParameterSearchOptions& o,
                             bool grow_upper, const std::string& condition) {
  internal::ValidateOrThrow(o);
  ParameterSearchResult r;
  r.condition = condition;
  auto take = [&](double x, const Probe& p) {
    r.value = x;
    r.gamma = p.gamma;
    r.K = p.K;
    r.Psi = p.Psi;
  };
  Probe p = probe(o.lower);
  ++r.probes;
  if (!p.certified) {
    r.status = Status::kPrimalInfeasible;
    r.upper = o.lower;
    r.message = "no certificate at the lower end " + std::to_string(o.lower);
    return r;
  }
  take(o.lower, p);
  double lo = o.lower, hi = o.upper;
  for (;;) {
    if (r.probes >= o.max_probes) break;
    Probe q = probe(hi);
    ++r.probes;
    if (!q.certified) break;
    take(hi, q);
    lo = hi;
    if (!grow_upper || hi >= o.upper_max) {
      r.status = Status::kSolved;
      r.upper = std::numeric_limits<double>::quiet_NaN();
      r.message = "certified at the upper end of the search range";
      return r;
    }
    hi = std::min(2.0 * hi, o.upper_max);
  }
  while (hi - lo > o.tolerance * std::max(1.0, lo) && r.probes < o.max_probes) {
    const double mid = 0.5 * (lo + hi);
    Probe q = probe(mid);
    ++r.probes;
    if (q.certified) {
      take(mid, q);
      lo = mid;
    } else {
      hi = mid;
    }
  }
  r.upper = hi;
  r.status = Status::kSolved;
  return r;
}

Probe FromLmi219(const Lmi219Result& s) {
  Probe p;
  p.certified = s.certified();
  if (p.certified) {
    p.gamma = s.gamma;
    p.K = s.K;
    p.Psi = s.Psi;
  }
  return p;
}

Probe FromAnalysis(const AnalysisResult& s) {
  Probe p;
  p.certified = s.certified();
  if (p.certified) {
    p.gamma = s.gamma;
    p.K = s.K;
    p.Psi = s.Psi;
  }
  return p;
}

struct SearchContext {
  const Theorem21Data* data;
  const GainSearchOptions* options;
  int m, n;
  int evaluations = 0;
  GainSearchResult* result;
};

double Objective(const Eigen::MatrixXd& K, SearchContext& ctx) {
  ++ctx.evaluations;
  ctx.result->evaluated_gains.push_back(K);
  const AnalysisResult a = SolveAnalysisLmi(*ctx.data, K, ctx.options->lmi);
  if (a.certified()) {
    if (!ctx.result->best.certified() || a.gamma < ctx.result->best.gamma) ctx.result->best = a;
    return a.gamma;
  }
  const double s = AnalysisInfeasibility(*ctx.data, K, ctx.options->lmi);
  return std::isfinite(s) ? kInfeasiblePenalty + std::max(0.0, s) : 10.0 * kInfeasiblePenalty;
}

double NloptObjective(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;  // derivative-free algorithm
  auto& ctx = *static_cast<SearchContext*>(data);
  Eigen::MatrixXd K = Eigen::Map<const Eigen::MatrixXd>(x, ctx.m, ctx.n);
  (void)n;
  return Objective(K, ctx);
}

struct RadiusContext {
  const Theorem21Data* data;
};

double MaxRadius(unsigned n, const double* x, double* grad, void* p) {
  (void)grad;
  (void)n;
  const Theorem21Data& d = *static_cast<RadiusContext*>(p)->data;
  const Eigen::MatrixXd K = Eigen::Map<const Eigen::MatrixXd>(x, d.m(), d.n());
  double worst = 0.0;
  for (double lambda : d.lambdas) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(d.A - lambda * d.B * K, false);
    worst = std::max(worst, es.eigenvalues().cwiseAbs().maxCoeff());
  }
  return worst;
}

}  // namespace

Eigen::MatrixXd SpectralRadiusStartGain(const Theorem21Data& data, int max_evaluations) {
  data.Validate();
  const unsigned dim = static_cast<unsigned>(data.m() * data.n());
  RadiusContext ctx{&data};
  nlopt_opt opt = nlopt_create(NLOPT_LN_NELDERMEAD, dim);
  std::vector<double> x(dim, 0.0), step(dim, 1.0);
  nlopt_set_min_objective(opt, MaxRadius, &ctx);
  nlopt_set_initial_step(opt, step.data());
  nlopt_set_xtol_abs1(opt, 1e-6);
  nlopt_set_maxeval(opt, std::max(1, max_evaluations));
  double f = 0.0;
  (void)nlopt_optimize(opt, x.data(), &f);
  nlopt_destroy(opt);
  return Eigen::Map<const Eigen::MatrixXd>(x.data(), data.m(), data.n());
}

Status GainSearchOptions::Validate(std::string* why) const {
  std::string inner;
  return models::OptionsCheck("GainSearchOptions", why)
      .Nested("lmi", lmi.Validate(&inner), inner)
      .IntAtLeast("max_evaluations", max_evaluations, 1)
      .Positive("xtol_abs", xtol_abs)
      .Positive("initial_step", initial_step)
      .status();
}

Status ParameterSearchOptions::Validate(std::string* why) const {
  std::string inner;
  return models::OptionsCheck("ParameterSearchOptions", why)
      .Nested("lmi", lmi.Validate(&inner), inner)
      .NonNegative("lower", lower)
      .AtLeast("upper", upper, lower, /*strict=*/true)
      .AtLeast("upper_max", upper_max, upper)
      .Positive("tolerance", tolerance)
      .IntAtLeast("max_probes", max_probes, 1)
      .status();
}

GainSearchResult SearchTheorem21Gain(const Theorem21Data& data, const std::vector<Eigen::MatrixXd>& starts,
                                     const GainSearchOptions& options) {
  data.Validate();
  internal::ValidateOrThrow(options);
  if (starts.empty()) throw std::invalid_argument("SearchTheorem21Gain: no start gain given");
  GainSearchResult r;
  SearchContext ctx{&data, &options, data.m(), data.n(), 0, &r};
  double best_f = std::numeric_limits<double>::infinity();
  for (const Eigen::MatrixXd& K : starts) {
    if (K.rows() != data.m() || K.cols() != data.n())
      throw std::invalid_argument("SearchTheorem21Gain: a start gain has size " + std::to_string(K.rows()) + "×" +
                                  std::to_string(K.cols()) + ", expected " + std::to_string(data.m()) + "×" +
                                  std::to_string(data.n()));
    const double f = Objective(K, ctx);
    if (f < best_f) {
      best_f = f;
      r.K0 = K;
    }
  }
  const unsigned dim = static_cast<unsigned>(data.m() * data.n());
  nlopt_opt opt = nlopt_create(NLOPT_LN_NELDERMEAD, dim);
  std::vector<double> x(r.K0.data(), r.K0.data() + dim), step(dim);
  for (unsigned i = 0; i < dim; ++i) step[i] = options.initial_step * std::max(1.0, std::abs(x[i]));
  nlopt_set_min_objective(opt, NloptObjective, &ctx);
  nlopt_set_initial_step(opt, step.data());
  nlopt_set_xtol_abs1(opt, options.xtol_abs);
  const int remaining = std::max(1, options.max_evaluations - ctx.evaluations);
  nlopt_set_maxeval(opt, remaining);
  double f = 0.0;
  r.nlopt_result = static_cast<int>(nlopt_optimize(opt, x.data(), &f));
  nlopt_destroy(opt);
  r.evaluations = ctx.evaluations;
  if (r.best.certified()) {
    r.status = Status::kSolved;
    r.K = r.best.K;
    r.gamma = r.best.gamma;
    r.message = "best certified gain after " + std::to_string(r.evaluations) + " evaluations (NLopt code " +
                std::to_string(r.nlopt_result) + ")";
  } else {
    r.status = Status::kPrimalInfeasible;
    r.message = "no gain with a certificate found in " + std::to_string(r.evaluations) +
                " evaluations (a search result, not a proof of infeasibility)";
  }
  return r;
}

ParameterSearchResult MaxEpsilonLmi219(const Theorem21Data& data, const ParameterSearchOptions& options) {
  return Bisect(
      [&](double eps) {
        Theorem21Data d = data;
        d.epsilon = eps;
        return FromLmi219(SolveLmi219(d, options.lmi));
      },
      options, false, "lmi_2_19");
}

ParameterSearchResult MaxTauLmi219(const Theorem21Data& data, const ParameterSearchOptions& options) {
  return Bisect(
      [&](double tau) {
        Theorem21Data d = data;
        d.tau_max = tau;
        return FromLmi219(SolveLmi219(d, options.lmi));
      },
      options, true, "lmi_2_19");
}

ParameterSearchResult MaxEpsilonAnalysis(const Theorem21Data& data, const Eigen::Ref<const Eigen::MatrixXd>& K,
                                         const ParameterSearchOptions& options) {
  const Eigen::MatrixXd Kd = K;
  return Bisect(
      [&](double eps) {
        Theorem21Data d = data;
        d.epsilon = eps;
        return FromAnalysis(SolveAnalysisLmi(d, Kd, options.lmi));
      },
      options, false, "analysis");
}

ParameterSearchResult MaxTauAnalysis(const Theorem21Data& data, const Eigen::Ref<const Eigen::MatrixXd>& K,
                                     const ParameterSearchOptions& options) {
  const Eigen::MatrixXd Kd = K;
  return Bisect(
      [&](double tau) {
        Theorem21Data d = data;
        d.tau_max = tau;
        return FromAnalysis(SolveAnalysisLmi(d, Kd, options.lmi));
      },
      options, true, "analysis");
}

}  // namespace concord::design
