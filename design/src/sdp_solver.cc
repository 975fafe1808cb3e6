#include "concord/design/sdp_solver.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "concord/models/options_check.h"
#include "internal/dual_projection.h"
#include "internal/ipopt_barrier.h"
#include "internal/sdp_barrier.h"
#include "internal/validate_or_throw.h"

namespace concord::design {
namespace {

using internal::IpoptCentring;
using internal::SdpBarrier;
using Blocks = std::vector<Eigen::MatrixXd>;
using Clock = std::chrono::steady_clock;

// Phase-I problem: variables (y, t), minimise t s.t. Σ y_i F_i + t I − F_0 ⪰ 0
// and t + τ ≥ 0 (an extra 1×1 diagonal block: keeps Ipopt's first steps from
// running t, and with it y, far out).
SdpProblem PhaseOneProblem(const SdpProblem& p, double tau) {
  SdpProblem q;
  q.block_sizes = p.block_sizes;
  q.block_sizes.push_back(-1);
  const int m = p.num_variables();
  const int nb = p.num_blocks();
  q.c = Eigen::VectorXd::Zero(m + 1);
  q.c(m) = 1.0;
  q.F = p.F;
  q.F[0].entries.push_back({nb, 0, 0, -tau});
  SdpMatrix I;
  for (int b = 0; b < nb; ++b) {
    for (int k = 0; k < std::abs(p.block_sizes[b]); ++k) I.entries.push_back({b, k, k, 1.0});
  }
  I.entries.push_back({nb, 0, 0, 1.0});
  q.F.push_back(I);
  return q;
}

enum class Exit { kTarget, kFeasibleFound, kPrimalInfeasible, kUnbounded, kIterationLimit, kFailure, kStalled };

// Phase II ends when its best point meets the optimal tolerances and this
// many barrier updates in a row have not improved it (control3/4: rounding
// in F_i•X grows as μ shrinks, and the retries that followed took ~90
// Newton steps without a better point).
constexpr int kStallUpdates = 3;

// The dual estimate at a point y of the path (barrier `bar` set at y, μ) with
// Newton step dN of f_μ there: X = μ(W − W D(dN) W) (W = F⁻¹, symmetrised),
// refined on the true residual F_i•X − c_i (phase II), projected onto
// F_i•X = c_i late on the path; *corrected tells whether that X is PSD to a
// tenth of the cone tolerance. Otherwise the estimate is μ W.
Blocks DualEstimate(const SdpProblem& p, internal::SdpBarrier& bar, const Eigen::VectorXd& dN, const Eigen::VectorXd& y,
                    double mu, bool phase1, const SdpSolverOptions& options,
                    std::unique_ptr<internal::DualProjection>& proj, bool* corrected) {
  const int m = p.num_variables();
  Blocks W = bar.InverseBlocks();
  Blocks WDW = bar.WDW(dN);
  Blocks XN(W.size());
  // Symmetrised: W D W is not exactly symmetric in floating point, and
  // near the end its asymmetry is far above the cone tolerance.
  for (size_t b = 0; b < W.size(); ++b) {
    XN[b] = mu * (W[b] - WDW[b]);
    XN[b] = 0.5 * (XN[b] + XN[b].transpose()).eval();
  }
  // Iterative refinement on the true residual r_i = F_i•X − c_i (the
  // corrected X is linear in the step: F_i•(μ W D(δ) W) = (Hδ)_i).
  if (!phase1 && dN.allFinite()) {
    Eigen::VectorXd r(m);
    for (int i = 1; i <= m; ++i) r(i - 1) = p.InnerProduct(i, XN) - p.c(i - 1);
    for (int pass = 0; pass < 6; ++pass) {
      const Eigen::VectorXd delta = bar.SolveHessian(r);
      if (!delta.allFinite()) break;
      const Blocks C = bar.WDW(delta);
      Blocks trial(XN.size());
      for (size_t b = 0; b < XN.size(); ++b) {
        trial[b] = XN[b] - mu * C[b];
        trial[b] = 0.5 * (trial[b] + trial[b].transpose()).eval();
      }
      Eigen::VectorXd r2(m);
      for (int i = 1; i <= m; ++i) r2(i - 1) = p.InnerProduct(i, trial) - p.c(i - 1);
      if (!(r2.norm() < r.norm())) break;
      XN = std::move(trial);
      r = r2;
    }
  }
  // PSD by eigenvalues (to a tenth of the cone tolerance): a Cholesky
  // test fails on PSD matrices whose spread of eigenvalues nears 1/ε.
  *corrected = dN.allFinite() && MinEigenvalue(XN) >= -0.1 * options.cone_tolerance;
  // Late on the path: least-squares projection onto F_i•X = c_i, kept
  // when X stays PSD to well within the cone tolerance.
  if (!phase1 && dN.allFinite() && mu * bar.degree() <= 1e-4 * (1.0 + std::abs(p.c.dot(y)))) {
    if (!proj) proj = std::make_unique<internal::DualProjection>(p);
    Blocks XP = XN;
    if (proj->Project(XP) && MinEigenvalue(XP) >= -0.1 * options.cone_tolerance) {
      XN = std::move(XP);
      *corrected = true;
    }
  }
  if (*corrected) {
    return XN;
  } else {
    for (auto& B : W) B *= mu;
    return W;
  }
}

// A certificate of primal infeasibility in the original problem's terms,
// built from a phase-I dual estimate (all blocks of the phase-I problem; the
// t ≥ −τ block is dropped): X is projected onto the PSD cone (eigenvalues
// clipped at 0, then, if the rebuilt matrix still has λ_min < 0 by rounding,
// shifted by 2|λ_min| I) and scaled to tr X = 1. It passes when
//   λ_min(X) ≥ 0,  F_0•X − ρ_0 > 0  and  ‖(F_i•X)_i‖₂ + ρ ≤ tol · (F_0•X − ρ_0),
// where ρ = 4ε‖(|F_i|•|X|)_i‖₂ and ρ_0 = 4ε |F_0|•|X| bound the rounding of
// the inner products (entrywise absolute values): so any other evaluation of
// F_i•X and F_0•X on the same X (the dense re-check of
// tests/design/chapter2_grid_test.cc) passes the unpadded rule
// ‖(F_i•X)_i‖₂ ≤ tol · F_0•X as well. Then for every y,
// F(y)•X = Σ y_i F_i•X − F_0•X ≤ ‖y‖₂‖(F_i•X)_i‖₂ − F_0•X < 0 whenever
// ‖y‖₂ < F_0•X / ‖(F_i•X)_i‖₂ (≥ 1/tol), so no such y has F(y) ⪰ 0.
struct Certificate {
  bool computed = false;  // X had positive trace and F_0•X > 0
  bool passes = false;
  double ratio = std::numeric_limits<double>::infinity();      // (‖(F_i•X)_i‖ + ρ) / (F_0•X − ρ_0)
  double residual = std::numeric_limits<double>::quiet_NaN();  // ‖(F_i•X)_i‖₂
  double f0 = std::numeric_limits<double>::quiet_NaN();        // F_0•X
  double rounding = std::numeric_limits<double>::quiet_NaN();  // ρ
  double lmin = std::numeric_limits<double>::quiet_NaN();      // λ_min(X)
  Blocks X;                                                    // tr X = 1
};

Certificate OriginalTermsCertificate(const SdpProblem& p, const Blocks& X1, double tol) {
  Certificate c;
  const int nb = p.num_blocks();
  const int m = p.num_variables();
  if (static_cast<int>(X1.size()) < nb) return c;
  // Cheap first test: F_0•X > 0 on the unprojected estimate.
  Blocks X(X1.begin(), X1.begin() + nb);
  for (const auto& B : X) {
    if (!B.allFinite()) return c;
  }
  if (!(p.InnerProduct(0, X) > 0.0)) return c;
  for (int b = 0; b < nb; ++b) {
    Eigen::MatrixXd& B = X[b];
    if (B.size() == 0) continue;
    if (p.block_sizes[b] < 0) {
      const Eigen::VectorXd d = B.diagonal().cwiseMax(0.0);
      B = d.asDiagonal();
      continue;
    }
    const Eigen::MatrixXd S = 0.5 * (B + B.transpose());
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
    if (es.info() != Eigen::Success) return c;
    const Eigen::VectorXd lam = es.eigenvalues().cwiseMax(0.0);
    B = es.eigenvectors() * lam.asDiagonal() * es.eigenvectors().transpose();
    B = 0.5 * (B + B.transpose()).eval();
  }
  auto normalise = [&X]() {
    double tr = 0.0;
    for (const auto& B : X) tr += B.trace();
    if (!(tr > 0.0) || !std::isfinite(tr)) return false;
    for (auto& B : X) B /= tr;
    return true;
  };
  if (!normalise()) return c;
  double lmin = MinEigenvalue(X);
  if (lmin < 0.0) {
    for (auto& B : X) B.diagonal().array() += -2.0 * lmin;
    if (!normalise()) return c;
    lmin = MinEigenvalue(X);
  }
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  auto abs_inner = [&](int i) {
    double s = 0.0;
    for (const SdpEntry& e : p.F[i].entries) {
      const Eigen::MatrixXd& B = X[e.block];
      s += std::abs(e.value) *
           (e.row == e.col ? std::abs(B(e.row, e.row)) : std::abs(B(e.row, e.col)) + std::abs(B(e.col, e.row)));
    }
    return s;
  };
  Eigen::VectorXd r(m), a(m);
  for (int i = 1; i <= m; ++i) {
    r(i - 1) = p.InnerProduct(i, X);
    a(i - 1) = abs_inner(i);
  }
  c.f0 = p.InnerProduct(0, X);
  c.residual = r.norm();
  c.rounding = 4.0 * kEps * a.norm();
  c.lmin = lmin;
  const double f0_low = c.f0 - 4.0 * kEps * abs_inner(0);
  if (!(c.f0 > 0.0) || !std::isfinite(c.residual)) return c;
  c.computed = true;
  c.ratio = f0_low > 0.0 ? (c.residual + c.rounding) / f0_low : std::numeric_limits<double>::infinity();
  c.passes = lmin >= 0.0 && f0_low > 0.0 && c.residual + c.rounding <= tol * f0_low;
  c.X = std::move(X);
  return c;
}

// ‖Σ|y_i||F_i| + |F_0|‖ (entrywise absolute values, off-diagonal entries
// counted twice): ε times this bounds the rounding in forming F(y).
double FScale(const SdpProblem& p, const Eigen::VectorXd& y) {
  const int m = p.num_variables();
  Blocks E(p.num_blocks());
  for (int b = 0; b < p.num_blocks(); ++b) {
    const int n = std::abs(p.block_sizes[b]);
    E[b] = Eigen::MatrixXd::Zero(n, n);
  }
  for (int i = 0; i <= m; ++i) {
    const double w = i == 0 ? 1.0 : std::abs(y(i - 1));
    for (const SdpEntry& e : p.F[i].entries) E[e.block](e.row, e.col) += w * std::abs(e.value);
  }
  double zscale = 0.0;
  for (const auto& B : E) zscale += 2.0 * B.squaredNorm();
  return std::sqrt(zscale);
}

struct Run {
  const SdpSolverOptions& opt;
  Clock::time_point start;
  SdpResult& res;
  IpoptCentring ipopt;
  Blocks X;  // last dual estimate
  bool x_corrected = false;
  std::string why;  // reason for kFailure / kIterationLimit
  double best_score = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_y;
  Blocks best_X;
  bool best_optimal = false;  // the best point meets the optimal tolerances
  int since_best = 0;         // phase-II barrier updates since the best point improved
  bool trace_ = std::getenv("CONCORD_SDP_TRACE") != nullptr;
  std::unique_ptr<internal::DualProjection> proj;  // built on first use (phase II)
  // Phase I: the original problem (the certificate is tested in its terms),
  // the largest λ_min(F(y)) of the phase-I points (y ∈ ℝᵐ, t dropped) and
  // the best certificate candidate (smallest ratio) seen over all runs.
  const SdpProblem* original = nullptr;
  double best_margin = -std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_margin_y;
  Certificate best_certificate;
  double f0_scale = 1.0;  // max(1, ‖F_0‖_F) of the original problem

  bool OutOfTime() const { return std::chrono::duration<double>(Clock::now() - start).count() > opt.time_limit_s; }

  // Path following on `p` (barrier `bar`) from strictly feasible y at μ.
  // phase1: stop at t < 0, detect the infeasibility certificate.
  Exit Follow(const SdpProblem& p, SdpBarrier& bar, Eigen::VectorXd& y, double& mu, bool phase1, double trace_base) {
    const int m = p.num_variables();
    const double cscale = 1.0 + p.c.lpNorm<Eigen::Infinity>();
    const double c1 = 1.0 + p.c.lpNorm<1>();
    double theta = opt.centring_decrement;
    bool centred = false, feasible_found = false;
    Eigen::VectorXd step;
    // Ends a centring at the first Ipopt iterate with Newton decrement ≤ θ
    // (phase I: also at the first iterate with t < 0).
    const std::function<bool(const Eigen::VectorXd&)> stop = [&](const Eigen::VectorXd& v) {
      if (phase1 && v(m - 1) < 0.0) return feasible_found = true;
      double dec = 0.0;
      if (!bar.SetPoint(v) || !bar.NewtonStep(step, dec)) return false;
      return centred = dec <= theta;
    };
    int retries = 0;
    int failures = 0;
    Eigen::VectorXd dN(m);
    for (;;) {
      if (res.outer_iterations >= opt.max_outer_iterations) {
        why = "outer iteration limit";
        return Exit::kIterationLimit;
      }
      if (res.iterations >= opt.max_newton_iterations) {
        why = "Newton iteration limit";
        return Exit::kIterationLimit;
      }
      if (OutOfTime()) {
        why = "time limit";
        return Exit::kIterationLimit;
      }
      if (!phase1 && best_optimal && since_best >= kStallUpdates) {
        why = "best point optimal, not improved in " + std::to_string(kStallUpdates) + " barrier updates";
        return Exit::kStalled;
      }
      if (!phase1) ++since_best;
      ++res.outer_iterations;
      bar.set_mu(mu);
      // Ipopt's own test (on ‖∇f_μ/μ‖_∞) only as a backstop: the decrement test ends a centring.
      const double tol = 1e-12 * (1.0 + cscale / mu);
      const int budget = std::max(1, std::min(opt.max_centring_iterations, opt.max_newton_iterations - res.iterations));
      centred = feasible_found = false;
      internal::CentringResult cr = ipopt.Centre(bar, y, tol, budget, stop);
      res.iterations += cr.iterations;
      if (phase1) res.phase1_iterations += cr.iterations;
      res.ipopt_status = cr.ipopt_status;
      res.ipopt_status_name = cr.ipopt_status_name;
      if (trace_) {
        std::fprintf(stderr, "[sdp]  centring ph%d mu %.3e: %d Ipopt iterations, %s%s\n", phase1 ? 1 : 2, mu,
                     cr.iterations, cr.ipopt_status_name.c_str(), feasible_found ? ", t < 0" : "");
      }
      if (feasible_found) return Exit::kFeasibleFound;
      if (!bar.SetPoint(y)) {
        why = "lost strict feasibility";
        return Exit::kFailure;
      }
      // Newton step for f_μ at y (cached from the last decrement test), corrected dual estimate.
      double decrement = 0.0;
      if (!bar.NewtonStep(dN, decrement)) {
        why = "Hessian not positive definite";
        return Exit::kFailure;
      }
      failures = decrement <= theta ? 0 : failures + 1;
      if (failures >= 3) {
        why = "Ipopt centring failed three times in a row (" + cr.ipopt_status_name + ")";
        return Exit::kFailure;
      }
      if (failures > 0 && decrement >= 1.0) {
        // Far from the centre after a whole Ipopt run (μ too small for the
        // start, e.g. gpp100 from y = 0): centre again at a larger μ.
        mu *= 10.0;
        continue;
      }
      X = DualEstimate(p, bar, dN, y, mu, phase1, opt, proj, &x_corrected);
      // Trace bound active? In both phases it only matters when it binds or
      // its multiplier μ/s spoils dual feasibility (F_i•X = c_i − μ trF_i/s at
      // the centre; in phase I, c_i = 0 is what a certificate needs): a bound
      // active along a zero-cost direction (gpp100, qap5, the phase-I problem
      // of any LMI with a recession direction, where the centre always has
      // s ≈ R/(n+1)) is kept, since growing it only moves the centre out and
      // worsens the conditioning of F(y).
      const bool bound_active = std::isfinite(bar.trace_bound()) && bar.slack_trace() < 0.1 * bar.trace_bound();
      // It is judged once the path is otherwise done (μ·n below the gap target).
      const bool path_done = mu * bar.degree() <= opt.target_gap * (1.0 + std::abs(p.c.dot(y)));
      // A bound that binds (s → 0 with μ, control4) is grown at once; so in
      // phase I (growing a merely active bound there sends the phase-I point,
      // and phase II's start, far out: 30-50 extra Newton steps on truss*).
      const bool bound_matters =
          bar.slack_trace() < 1e-3 * bar.trace_bound() ||
          (path_done && mu * bar.trace_F().norm() / bar.slack_trace() > 0.1 * opt.target_feasibility * c1);
      if (bound_active && bound_matters) {
        if (bar.trace_bound() < opt.trace_bound_max_factor * trace_base) {
          bar.set_trace_bound(bar.trace_bound() * opt.trace_bound_growth);
          continue;  // re-centre at the same μ
        }
        if (!phase1) {
          why = "trace bound active at its largest value";
          return Exit::kUnbounded;
        }
      }
      const double pobj = p.c.dot(y);
      const double dobj = p.InnerProduct(0, X);
      if (trace_) {
        std::fprintf(stderr,
                     "[sdp] ph%d it %3d mu %.3e ipopt %2d %-22s corr %d pobj %.10e dobj %.10e dec %.2e R %.1e s %.1e\n",
                     phase1 ? 1 : 2, res.outer_iterations, mu, cr.iterations, cr.ipopt_status_name.c_str(),
                     x_corrected ? 1 : 0, pobj, dobj, decrement, bar.trace_bound(), bar.slack_trace());
      }
      if (phase1) {
        // The point's margin in the original problem, and a certificate of
        // primal infeasibility from X, tested in the original problem's terms.
        const Eigen::VectorXd yo = y.head(m - 1);
        const double margin = MinEigenvalue(original->EvaluateF(yo));
        if (margin > best_margin) best_margin = margin, best_margin_y = yo;
        Certificate cert = OriginalTermsCertificate(*original, X, opt.infeasibility_tolerance);
        if (cert.passes) {
          res.primal_infeasibility_certificate = cert.X;
          best_certificate = std::move(cert);
          return Exit::kPrimalInfeasible;
        }
        if (cert.computed && cert.ratio < best_certificate.ratio) best_certificate = std::move(cert);
        // The phase-I path is done when its gap μ·n is below target_gap ·
        // max(|t|, phase1_boundary_tolerance · max(1, ‖F_0‖_F)): t is then the
        // phase-I optimum (under this trace bound, which the rule above has
        // stopped growing) to that accuracy, t > 0, and X is no certificate.
        // Further barrier updates only push μ to underflow (at the margin
        // 1e-8 of the Chapter 2 grid's (2.19): 800 Newton steps at μ ≈ 1e-24).
        if (mu * bar.degree() <= opt.target_gap * std::max(std::abs(pobj), opt.phase1_boundary_tolerance * f0_scale)) {
          char b[160];
          std::snprintf(b, sizeof b, "phase-I path converged at t = %.10g > 0 (μ·n = %.2g)", pobj, mu * bar.degree());
          why = b;
          return Exit::kStalled;
        }
      } else if (x_corrected) {
        const Blocks Z = bar.FBlocks();
        {
          const DimacsErrors d = ComputeDimacsErrors(p, y, Z, X);
          const double score = std::max({d.err[0], std::abs(d.err[4]), std::abs(d.err[5]), d.err[2]});
          // Only points whose F(y) is PD by its eigenvalues (a Cholesky
          // factor can exist for a matrix indefinite at rounding level).
          // The margin bounds the rounding in forming F(y) from the data:
          // ε·‖Σ|y_i||F_i| + |F_0|‖_F (entrywise absolute values).
          const double zscale = FScale(p, y);
          if (!(score >= best_score) && MinEigenvalue(Z) > 2.2e-16 * zscale) {
            best_score = score, best_y = y, best_X = X;
            best_optimal = d.Within(opt.optimal_tolerance, opt.cone_tolerance);
            since_best = 0;
          }
        }
        double xz = 0.0;
        for (size_t b = 0; b < Z.size(); ++b) xz += (X[b].array() * Z[b].array()).sum();
        const double denom = 1.0 + std::abs(pobj) + std::abs(dobj);
        if (xz / denom <= opt.target_gap && std::abs(pobj - dobj) / denom <= opt.target_gap) {
          Eigen::VectorXd r(m);
          for (int i = 1; i <= m; ++i) r(i - 1) = p.InnerProduct(i, X) - p.c(i - 1);
          if (r.norm() / c1 <= opt.target_feasibility) return Exit::kTarget;
          // Feasibility lags (e.g. the trace-bound term): centre harder.
          if (++retries > 4) {
            why = "dual feasibility not reached";
            return Exit::kFailure;
          }
          theta *= 0.1;
          continue;
        }
      }
      if (mu < 1e-300 || !std::isfinite(pobj)) {
        why = "barrier parameter underflow";
        return Exit::kFailure;
      }
      // Predictor along the central-path tangent from y + Δ.
      const Eigen::VectorXd dc = -bar.SolveHessian(p.c);  // H at y
      Eigen::VectorXd yc = y + dN;
      if (!dN.allFinite() || !bar.SetPoint(yc)) {
        yc = y;
        bar.SetPoint(yc);
      }
      const double amax = bar.MaxStep(dc, 1.0);
      double beta = std::min(1.0 - opt.min_mu_ratio, opt.step_fraction * amax);
      if (beta < 1.0 - opt.max_mu_ratio) {
        // Short predictor: plain reduction, Ipopt re-centres from yc.
        beta = 1.0 - opt.max_mu_ratio;
        y = yc;
      } else {
        Eigen::VectorXd yp = yc + beta * dc;
        if (bar.SetPoint(yp)) {
          y = yp;
        } else {
          y = yc;
        }
      }
      mu *= (1.0 - beta);
      bar.SetPoint(y);
    }
  }
};

void FillPoint(const SdpProblem& p, const Eigen::VectorXd& y, const Blocks& X, SdpResult& res) {
  res.y = y;
  res.Z = p.EvaluateF(y);
  res.X = X;
  res.primal_objective = p.c.dot(y);
  res.dual_objective = p.InnerProduct(0, X);
  res.dimacs = ComputeDimacsErrors(p, y, res.Z, res.X);
  res.dimacs_valid = true;
}

}  // namespace

Status SdpSolverOptions::Validate(std::string* why) const {
  return models::OptionsCheck("SdpSolverOptions", why)
      .Positive("target_feasibility", target_feasibility)
      .Positive("target_gap", target_gap)
      .Positive("optimal_tolerance", optimal_tolerance)
      .Positive("cone_tolerance", cone_tolerance)
      .Positive("inaccurate_tolerance", inaccurate_tolerance)
      .InRange("centring_decrement", centring_decrement, 0.0, false, 1.0, false)
      .Positive("trace_bound_factor", trace_bound_factor)
      .Positive("phase1_retry_trace_bound_factor", phase1_retry_trace_bound_factor)
      .Positive("infeasibility_tolerance", infeasibility_tolerance)
      .Positive("phase1_boundary_tolerance", phase1_boundary_tolerance)
      .PositiveOrInfinity("time_limit_s", time_limit_s)
      .InRange("step_fraction", step_fraction, 0.0, false, 1.0, false)
      .InRange("max_mu_ratio", max_mu_ratio, 0.0, false, 1.0, false)
      .InRange("min_mu_ratio", min_mu_ratio, 0.0, false, max_mu_ratio, true)
      .AtLeast("trace_bound_growth", trace_bound_growth, 1.0, /*strict=*/true)
      .AtLeast("trace_bound_max_factor", trace_bound_max_factor, trace_bound_factor)
      .IntAtLeast("max_centring_iterations", max_centring_iterations, 1)
      .IntAtLeast("max_outer_iterations", max_outer_iterations, 1)
      .IntAtLeast("max_newton_iterations", max_newton_iterations, 1)
      .status();
}

std::string SdpResult::Summary() const {
  std::ostringstream os;
  os << StatusName(status) << ": cᵀy = " << primal_objective << ", F0•X = " << dual_objective;
  if (dimacs_valid) {
    os << ", DIMACS [";
    for (int k = 0; k < 6; ++k) os << (k ? " " : "") << dimacs.err[k];
    os << "]";
  }
  os << ", " << iterations << " Newton steps (" << phase1_iterations << " phase I), " << outer_iterations
     << " barrier updates, " << solve_time_s << " s, Ipopt " << ipopt_status_name;
  if (!message.empty()) os << " — " << message;
  return os.str();
}

namespace {

SdpResult SolveSdpImpl(const SdpProblem& problem, const SdpSolverOptions& options, bool check_unbounded);

// Solves  minimise cᵀd  s.t.  Σ d_i F_i ⪰ 0,  tr(Σ d_i F_i) ≤ 1  (an SDP of the
// same form with an extra 1×1 diagonal block). A point with cᵀd < 0 at which
// Σ d_i F_i is PSD proves that no X is feasible (X ⪰ 0 and F_i•X = c_i would
// give 0 ≤ (Σ d_i F_i)•X = cᵀd < 0). Returns d scaled to cᵀd = −1.
bool FindRecessionDirection(const SdpProblem& problem, const SdpSolverOptions& options, Eigen::VectorXd& d,
                            double& lmin_rel, int& iterations) {
  const int m = problem.num_variables();
  const int nb = problem.num_blocks();
  SdpProblem q;
  q.block_sizes = problem.block_sizes;
  q.block_sizes.push_back(-1);
  q.c = problem.c;
  q.F.assign(m + 1, SdpMatrix{});
  q.F[0].entries.push_back({nb, 0, 0, -1.0});
  for (int i = 1; i <= m; ++i) {
    q.F[i] = problem.F[i];
    double tr = 0.0;
    for (const SdpEntry& e : problem.F[i].entries) {
      if (e.row == e.col) tr += e.value;
    }
    if (tr != 0.0) q.F[i].entries.push_back({nb, 0, 0, -tr});
  }
  SdpSolverOptions o = options;
  const SdpResult r = SolveSdpImpl(q, o, false);
  iterations = r.iterations;
  if (r.y.size() != m) return false;
  const double cd = problem.c.dot(r.y);
  if (!(cd < -options.infeasibility_tolerance * (1.0 + problem.c.lpNorm<1>()))) return false;
  d = r.y / -cd;
  const Blocks D = problem.EvaluateLinear(d);
  double nrm = 0.0;
  for (const auto& B : D) nrm += B.squaredNorm();
  nrm = std::sqrt(nrm);
  if (!(nrm > 0.0)) return false;
  const double lmin = MinEigenvalue(D);
  lmin_rel = lmin / nrm;
  return lmin >= -options.infeasibility_tolerance * nrm;
}

}  // namespace

SdpResult SolveSdp(const SdpProblem& problem, const SdpSolverOptions& options) {
  problem.Validate();
  internal::ValidateOrThrow(options);
  return SolveSdpImpl(problem, options, true);
}

namespace {

SdpResult SolveSdpImpl(const SdpProblem& problem, const SdpSolverOptions& options, bool check_unbounded) {
  SdpResult res;
  Run run{options,
          Clock::now(),
          res,
          IpoptCentring{},
          {},
          false,
          {},
          std::numeric_limits<double>::infinity(),
          {},
          {},
          false,
          0,
          std::getenv("CONCORD_SDP_TRACE") != nullptr,
          nullptr,
          &problem,
          -std::numeric_limits<double>::infinity(),
          {},
          {},
          1.0};
  const int m = problem.num_variables();
  {
    double f0_norm2 = 0.0;
    for (const SdpEntry& en : problem.F[0].entries) f0_norm2 += (en.row == en.col ? 1.0 : 2.0) * en.value * en.value;
    run.f0_scale = std::max(1.0, std::sqrt(f0_norm2));
  }
  auto finish = [&]() {
    res.solve_time_s = std::chrono::duration<double>(Clock::now() - run.start).count();
    return res;
  };
  if (m == 0) {
    res.message = "no variables";
    res.status = Status::kInvalidInput;
    throw std::invalid_argument("SolveSdp expects at least one variable (m ≥ 1), got m = 0");
  }

  // ---- Phase I: a strictly feasible y.
  Eigen::VectorXd y = Eigen::VectorXd::Zero(m);
  double phase1_base = 0.0;  // trace scale of the phase-I start (0: no phase I)
  SdpBarrier bar(problem);
  if (!bar.SetPoint(y)) {
    const double lmin = MinEigenvalue(problem.EvaluateF(y));
    Eigen::VectorXd z = Eigen::VectorXd::Zero(m + 1);
    z(m) = 1.1 * std::max(0.0, -lmin) + 1.0;
    const SdpProblem p1 = PhaseOneProblem(problem, z(m));
    const Eigen::VectorXd z0 = z;
    // First with the phase-II trace scale; when that run fails (neither a
    // feasible point nor a certificate), once more from the start with the
    // small bound of phase1_retry_trace_bound_factor.
    Exit e = Exit::kFailure;
    for (const double factor : {options.trace_bound_factor, options.phase1_retry_trace_bound_factor}) {
      SdpBarrier bar1(p1);
      z = z0;
      bar1.SetPoint(z);
      double tr0 = 0.0;
      for (const auto& B : bar1.FBlocks()) tr0 += B.trace();
      const double base1 = std::max(1.0, tr0);
      phase1_base = base1;
      bar1.set_trace_bound(factor * base1);
      if (!bar1.SetPoint(z)) {
        res.message = "phase I start not strictly feasible";
        return finish();
      }
      double mu1 = z(m) / p1.total_dimension();
      e = run.Follow(p1, bar1, z, mu1, true, base1);
      res.mu = mu1;
      // A converged phase-I path (kStalled) is not retried: a smaller trace
      // bound only raises the phase-I optimum t > 0.
      if (e == Exit::kFeasibleFound || e == Exit::kPrimalInfeasible || e == Exit::kStalled) break;
      ++res.phase1_restarts;
      if (run.OutOfTime()) break;
    }
    if (e == Exit::kPrimalInfeasible) {
      // The certificate passed OriginalTermsCertificate (tr X = 1, λ_min(X)
      // ≥ 0, ‖(F_i•X)_i‖₂ + ρ ≤ tol · (F_0•X − ρ_0)): no y with ‖y‖₂ < R =
      // F_0•X / ‖(F_i•X)_i‖₂ has F(y) ⪰ 0.
      const Certificate& c = run.best_certificate;
      res.status = Status::kPrimalInfeasible;
      char numbers[240];
      std::snprintf(numbers, sizeof numbers,
                    "no y with ‖y‖₂ < %.3g has F(y) ⪰ 0 (certificate X: tr X = 1, λ_min(X) = %.3g, ‖(F_i•X)_i‖ = "
                    "%.3g (rounding %.2g), F_0•X = %.3g)",
                    c.residual > 0.0 ? c.f0 / c.residual : std::numeric_limits<double>::infinity(), c.lmin, c.residual,
                    c.rounding, c.f0);
      res.message = "phase I: " + std::string(numbers);
      return finish();
    }
    if (e != Exit::kFeasibleFound) {
      // Neither a strictly feasible point nor a certificate. When phase I
      // broke down (not a limit) with a point whose margin λ_min(F(y)) is
      // within phase1_boundary_tolerance · max(1, ‖F_0‖_F) of 0, the LMI is
      // on the boundary of feasibility at the solver's precision: kIllPosed,
      // with both sides' best evidence in the message.
      const double scale = run.f0_scale;
      const bool limit = e == Exit::kIterationLimit;
      const bool boundary =
          !limit && std::isfinite(run.best_margin) && run.best_margin >= -options.phase1_boundary_tolerance * scale;
      const std::string how = e == Exit::kTarget ? std::string("stalled at t ≥ 0") : run.why;
      if (boundary) {
        const Certificate& c = run.best_certificate;
        char point[200], cert[320];
        std::snprintf(point, sizeof point, "the best y has λ_min(F(y)) = %.3g, ‖y‖₂ = %.3g, rounding of F(y) %.2g",
                      run.best_margin, run.best_margin_y.norm(), 2.2e-16 * FScale(problem, run.best_margin_y));
        if (c.computed) {
          std::snprintf(cert, sizeof cert,
                        "the best dual X (tr X = 1, λ_min(X) = %.3g) has (‖(F_i•X)_i‖ + rounding) / F_0•X = (%.3g + "
                        "%.2g) / %.3g = %.3g > %.3g",
                        c.lmin, c.residual, c.rounding, c.f0, c.ratio, options.infeasibility_tolerance);
        } else {
          std::snprintf(cert, sizeof cert, "no dual X had F_0•X > 0");
        }
        res.status = Status::kIllPosed;
        res.message =
            "phase I: ill-posed, on the boundary of feasibility at the solver's precision — no strictly "
            "feasible point (" +
            std::string(point) + ") and no certificate of infeasibility (" + cert + "); phase I ended: " + how;
        return finish();
      }
      res.status = limit ? Status::kIterationLimit : Status::kNumericalFailure;
      res.message = "phase I found no strictly feasible point (" + how + ")";
      return finish();
    }
    y = z.head(m);
    if (!bar.SetPoint(y)) {
      res.status = Status::kNumericalFailure;
      res.message = "phase I point not strictly feasible";
      return finish();
    }
  }

  // ---- Phase II. The phase-I dual estimate belongs to the other problem
  // (one block more): it must never be reported for this one.
  run.X.clear();
  run.x_corrected = false;
  double tr0 = 0.0;
  for (const auto& B : bar.FBlocks()) tr0 += B.trace();
  // The trace scale of the problem: from the phase-I start when phase I ran
  // (its end point may be far out), else from F(0).
  const double base = phase1_base > 0.0 ? std::max(phase1_base, std::min(tr0, 10.0 * phase1_base)) : std::max(1.0, tr0);
  bar.set_trace_bound(options.trace_bound_factor * base);
  while (!bar.SetPoint(y) && bar.trace_bound() < options.trace_bound_max_factor * base) {
    bar.set_trace_bound(bar.trace_bound() * 10.0);
  }
  if (!bar.SetPoint(y)) bar.set_trace_bound(10.0 * options.trace_bound_factor * base), bar.SetPoint(y);
  Eigen::VectorXd a(m);
  bar.BarrierGradient(a);
  double mu = a.squaredNorm() > 0.0 ? problem.c.dot(a) / a.squaredNorm() : 0.0;
  const double mu_floor = (1.0 + std::abs(problem.c.dot(y))) / problem.total_dimension();
  if (!(mu > 1e-3 * mu_floor)) mu = mu_floor;
  const Exit e = run.Follow(problem, bar, y, mu, false, base);
  res.mu = mu;
  if (e == Exit::kTarget || run.best_X.empty()) {
    if (!run.X.empty()) FillPoint(problem, y, run.X, res);
  } else {
    FillPoint(problem, run.best_y, run.best_X, res);  // the best corrected point seen on the path
  }
  // A point that meets the optimal tolerances is a near-feasible primal-dual
  // pair with a tiny gap: the primal cannot be unbounded, so the search for
  // a recession direction (a whole second solve) is skipped.
  const bool solved = res.dimacs_valid && res.dimacs.Within(options.optimal_tolerance, options.cone_tolerance);
  if (check_unbounded && e != Exit::kTarget && !solved) {
    // The run ended without an optimum: look for a proof of unboundedness.
    Eigen::VectorXd d;
    double lmin_rel = 0.0;
    int extra = 0;
    const bool found = FindRecessionDirection(problem, options, d, lmin_rel, extra);
    res.iterations += extra;
    if (found) {
      res.Z.clear();
      res.X.clear();
      res.dual_objective = std::numeric_limits<double>::quiet_NaN();
      res.dimacs = DimacsErrors{};
      res.dimacs_valid = false;
      res.status = Status::kDualInfeasible;
      res.dual_infeasibility_certificate = d;
      res.y = y;
      res.primal_objective = problem.c.dot(y);
      res.message = "primal unbounded: d with Σ d_i F_i ⪰ 0 (λ_min/‖·‖_F = " + std::to_string(lmin_rel) +
                    "), cᵀd = −1, so no feasible X exists";
      return finish();
    }
  }
  if (res.dimacs_valid && res.dimacs.Within(options.optimal_tolerance, options.cone_tolerance)) {
    res.status = Status::kSolved;
  } else if (res.dimacs_valid && res.dimacs.Within(options.inaccurate_tolerance, options.inaccurate_tolerance)) {
    res.status = Status::kSolvedInaccurate;
    res.message =
        e == Exit::kTarget ? "targets met by the internal test, DIMACS errors above the optimal tolerance" : run.why;
  } else {
    res.status = e == Exit::kIterationLimit ? Status::kIterationLimit : Status::kNumericalFailure;
    res.message = run.why;
  }
  return finish();
}

}  // namespace

}  // namespace concord::design
