#include "concord/design/theorem_2_1_tradeoff.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "concord/models/options_check.h"
#include "internal/validate_or_throw.h"

namespace concord::design {
namespace {

// At this normalised infeasibility the condition is strictly feasible by a
// margin the certificate's strict margin (1e-8) cannot undo.
constexpr double kFeasibleBelow = -1e-6;
constexpr double kFailedSolve = 1e6;  // s when the infeasibility SDP itself fails

struct Search {
  const Theorem21Data* data;
  const MaxEpsilonOptions* o;
  int* sdp;
  int m, n;
  double epsilon = 0.0;
};

Theorem21Data At(const Theorem21Data& data, double epsilon) {
  Theorem21Data d = data;
  d.epsilon = epsilon;
  return d;
}

double Infeasibility(unsigned dim, const double* x, double* grad, void* p) {
  (void)dim;
  (void)grad;  // derivative-free
  Search& s = *static_cast<Search*>(p);
  const Eigen::MatrixXd K = Eigen::Map<const Eigen::MatrixXd>(x, s.m, s.n);
  ++*s.sdp;
  const double v = AnalysisInfeasibility(At(*s.data, s.epsilon), K, s.o->lmi);
  return std::isfinite(v) ? v : kFailedSolve;
}

TradeoffPoint Certify(const Theorem21Data& data, const Eigen::MatrixXd& K, double epsilon, const Theorem21Options& lmi,
                      int* sdp) {
  TradeoffPoint p;
  p.tau_max = data.tau_max;
  p.epsilon = epsilon;
  p.K = K;
  ++*sdp;
  p.certificate = SolveAnalysisLmi(At(data, epsilon), K, lmi);
  p.gamma = p.certificate.gamma;
  return p;
}

// A certified point at ε: the gain `from` when it certifies ε, else the first
// gain the infeasibility search finds with s < 0 (then certified by the
// analysis solve); uncertified when neither.
TradeoffPoint FindAt(const Theorem21Data& data, const Eigen::MatrixXd& from, double epsilon, const MaxEpsilonOptions& o,
                     int* sdp) {
  TradeoffPoint p = Certify(data, from, epsilon, o.lmi, sdp);
  if (p.certified()) return p;
  Search s{&data, &o, sdp, data.m(), data.n(), epsilon};
  const unsigned dim = static_cast<unsigned>(s.m * s.n);
  std::vector<double> x(from.data(), from.data() + dim), step(dim);
  for (unsigned i = 0; i < dim; ++i) step[i] = o.initial_step * std::max(1.0, std::abs(x[i]));
  nlopt_opt opt = nlopt_create(NLOPT_LN_NELDERMEAD, dim);
  nlopt_set_min_objective(opt, Infeasibility, &s);
  nlopt_set_initial_step(opt, step.data());
  nlopt_set_xtol_abs1(opt, o.xtol_abs);
  nlopt_set_stopval(opt, kFeasibleBelow);
  nlopt_set_maxeval(opt, o.evaluations_per_probe);
  double f = 0.0;
  (void)nlopt_optimize(opt, x.data(), &f);
  nlopt_destroy(opt);
  if (!(f < 0.0)) return p;
  return Certify(data, Eigen::Map<const Eigen::MatrixXd>(x.data(), s.m, s.n), epsilon, o.lmi, sdp);
}

void CheckStarts(const Theorem21Data& data, const std::vector<Eigen::MatrixXd>& starts, const char* who) {
  if (starts.empty()) throw std::invalid_argument(std::string(who) + ": no start gain given");
  for (const Eigen::MatrixXd& K : starts)
    if (K.rows() != data.m() || K.cols() != data.n() || !K.allFinite())
      throw std::invalid_argument(std::string(who) + ": a start gain has size " + std::to_string(K.rows()) + "×" +
                                  std::to_string(K.cols()) + " or a non-finite entry, expected a finite " +
                                  std::to_string(data.m()) + "×" + std::to_string(data.n()));
}

}  // namespace

Status MaxEpsilonOptions::Validate(std::string* why) const {
  std::string inner;
  return models::OptionsCheck("MaxEpsilonOptions", why)
      .Nested("lmi", lmi.Validate(&inner), inner)
      .NonNegative("lower", lower)
      .AtLeast("upper", upper, lower, /*strict=*/true)
      .Rule(upper < 1.0, "upper", "be < 1 (the threshold of (2.10))", upper)
      .Positive("tolerance", tolerance)
      .IntAtLeast("max_probes", max_probes, 1)
      .IntAtLeast("evaluations_per_probe", evaluations_per_probe, 1)
      .Positive("initial_step", initial_step)
      .Positive("xtol_abs", xtol_abs)
      .status();
}

Status TradeoffOptions::Validate(std::string* why) const {
  std::string a, b;
  models::OptionsCheck check("TradeoffOptions", why);
  check.Nested("max_epsilon", max_epsilon.Validate(&a), a)
      .Nested("gamma_search", gamma_search.Validate(&b), b)
      .IntAtLeast("epsilon_points", epsilon_points, 1)
      .IntAtLeast("tau_grid.size()", static_cast<int>(tau_grid.size()), 1);
  for (size_t i = 0; i < tau_grid.size(); ++i) {
    check.Positive("tau_grid[" + std::to_string(i) + "]", tau_grid[i]);
    if (i > 0) check.AtLeast("tau_grid[" + std::to_string(i) + "]", tau_grid[i], tau_grid[i - 1], /*strict=*/true);
  }
  return check.status();
}

MaxEpsilonResult SearchMaxEpsilonGain(const Theorem21Data& data, const std::vector<Eigen::MatrixXd>& starts,
                                      const MaxEpsilonOptions& o) {
  data.Validate();
  internal::ValidateOrThrow(o);
  CheckStarts(data, starts, "SearchMaxEpsilonGain");
  MaxEpsilonResult r;
  int sdp = 0;
  // The lower end: the start with the smallest γ there, else what the search finds from the first.
  TradeoffPoint best;
  for (const Eigen::MatrixXd& K : starts) {
    TradeoffPoint p = Certify(data, K, o.lower, o.lmi, &sdp);
    if (p.certified() && (!best.certified() || p.gamma < best.gamma)) best = std::move(p);
  }
  if (!best.certified()) best = FindAt(data, starts.front(), o.lower, o, &sdp);
  r.probes = 1;
  if (!best.certified()) {
    r.status = Status::kPrimalInfeasible;
    r.point = best;
    r.first_uncertified = o.lower;
    r.evaluations = sdp;
    r.message = "no gain certified at the lower end epsilon = " + std::to_string(o.lower) + " (a search result)";
    return r;
  }
  // Bisection on ε: the upper end first, then halves.
  double lo = o.lower, hi = o.upper;
  bool first = true;
  while (r.probes < o.max_probes && (first || hi - lo > o.tolerance * std::max(1.0, lo))) {
    const double eps = first ? hi : 0.5 * (lo + hi);
    ++r.probes;
    TradeoffPoint p = FindAt(data, best.K, eps, o, &sdp);
    if (p.certified()) {
      best = std::move(p);
      lo = eps;
      if (first) break;  // certified at the upper end of the range
    } else {
      hi = eps;
    }
    first = false;
  }
  r.status = Status::kSolved;
  r.point = best;
  r.first_uncertified = lo < hi ? hi : std::numeric_limits<double>::quiet_NaN();
  r.evaluations = sdp;
  r.message = "largest certified epsilon found after " + std::to_string(r.probes) + " probes and " +
              std::to_string(sdp) + " SDP solves (a search result, not a proof that no larger epsilon is certifiable)";
  return r;
}

TradeoffFront ComputeTradeoffFront(const Theorem21Data& data, const std::vector<Eigen::MatrixXd>& starts,
                                   const TradeoffOptions& o) {
  data.Validate();
  internal::ValidateOrThrow(o);
  CheckStarts(data, starts, "ComputeTradeoffFront");
  TradeoffFront f;
  std::vector<Eigen::MatrixXd> seeds = starts;
  const TradeoffPoint* previous = nullptr;
  for (double tau : o.tau_grid) {
    Theorem21Data d = data;
    d.tau_max = tau;
    MaxEpsilonOptions mo = o.max_epsilon;
    // A larger τ_M never certifies a larger ε for the same K: the previous point caps this one.
    if (previous != nullptr && previous->certified())
      mo.upper = std::min(mo.upper, std::max(mo.lower + mo.tolerance, previous->epsilon * (1.0 + mo.tolerance)));
    const MaxEpsilonResult r = SearchMaxEpsilonGain(d, seeds, mo);
    f.evaluations += r.evaluations;
    f.over_tau.push_back(r.point);
    f.over_tau.back().tau_max = tau;
    if (r.point.certified()) seeds.insert(seeds.begin(), r.point.K);
    previous = &f.over_tau.back();
  }
  // γ(ε) at data.tau_max, from its max-ε point.
  f.along_epsilon_tau_max = data.tau_max;
  TradeoffPoint top;
  for (const TradeoffPoint& p : f.over_tau)
    if (p.tau_max == data.tau_max) top = p;
  if (!top.certified()) {
    const MaxEpsilonResult r = SearchMaxEpsilonGain(data, seeds, o.max_epsilon);
    f.evaluations += r.evaluations;
    top = r.point;
  }
  if (!top.certified()) return f;
  Eigen::MatrixXd previous_K = top.K;
  for (int j = 1; j <= o.epsilon_points; ++j) {
    const double eps = top.epsilon * j / o.epsilon_points;
    const Theorem21Data d = At(data, eps);
    const GainSearchResult g = SearchTheorem21Gain(d, {previous_K, top.K}, o.gamma_search);
    f.evaluations += g.evaluations;
    TradeoffPoint p;
    if (g.certified()) {
      p.tau_max = data.tau_max;
      p.epsilon = eps;
      p.K = g.K;
      p.gamma = g.gamma;
      p.certificate = g.best;
    } else {
      int sdp = 0;  // the max-ε gain certifies every smaller ε
      p = Certify(data, top.K, eps, o.max_epsilon.lmi, &sdp);
      f.evaluations += sdp;
    }
    if (p.certified()) previous_K = p.K;
    f.along_epsilon.push_back(std::move(p));
  }
  // A gain certified at ε_{j+1} certifies every smaller ε with no larger γ
  // (feasibility is monotone in ε): where the search found a smaller γ further
  // up, that gain serves the point below too, so γ(ε) is non-decreasing.
  for (int j = static_cast<int>(f.along_epsilon.size()) - 2; j >= 0; --j) {
    const TradeoffPoint& up = f.along_epsilon[j + 1];
    TradeoffPoint& here = f.along_epsilon[j];
    if (!up.certified() || (here.certified() && here.gamma <= up.gamma)) continue;
    int sdp = 0;
    TradeoffPoint q = Certify(data, up.K, here.epsilon, o.max_epsilon.lmi, &sdp);
    f.evaluations += sdp;
    if (q.certified() && (!here.certified() || q.gamma < here.gamma)) here = std::move(q);
  }
  return f;
}

int KneeIndex(const std::vector<TradeoffPoint>& points) {
  double eps_max = 0.0, g_min = std::numeric_limits<double>::infinity(), g_max = -g_min;
  int largest = -1;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].certified()) continue;
    if (largest < 0 || points[i].epsilon > eps_max) {
      eps_max = points[i].epsilon;
      largest = static_cast<int>(i);
    }
    g_min = std::min(g_min, points[i].gamma);
    g_max = std::max(g_max, points[i].gamma);
  }
  if (largest < 0 || !(g_max > g_min) || !(eps_max > 0.0)) return largest;
  int knee = largest;
  double best = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].certified()) continue;
    const double score = points[i].epsilon / eps_max - (points[i].gamma - g_min) / (g_max - g_min);
    if (score > best) {
      best = score;
      knee = static_cast<int>(i);
    }
  }
  return knee;
}

}  // namespace concord::design
