#include "concord/design/hysteresis_identification.h"

#include <ceres/ceres.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "concord/models/options_check.h"
#include "internal/validate_or_throw.h"

namespace concord::design {
namespace {

// û_k for θ = (a, c, H, u0), exact piecewise solution of (3.2) (see header).
template <class T>
void Simulate(const T* theta, const Eigen::Ref<const Eigen::VectorXd>& omega, T* out) {
  using std::exp;
  using std::expm1;
  const T& a = theta[0];
  const T& c = theta[1];
  const T& H = theta[2];
  T g = theta[3] - c * omega[0];
  out[0] = theta[3];
  for (Eigen::Index k = 0; k + 1 < omega.size(); ++k) {
    const double dw = omega[k + 1] - omega[k];
    if (dw != 0.0) {
      const double s = dw > 0 ? 1.0 : -1.0;
      const T one_minus_e = -expm1(-a * std::abs(dw));  // 1 − E
      g = g * (T(1.0) - one_minus_e) + (H - c) * s * one_minus_e / a;
    }
    out[k + 1] = c * omega[k + 1] + g;
  }
}

struct HysteresisResidual {
  const Eigen::VectorXd* omega;
  const Eigen::VectorXd* u;
  template <class T>
  bool operator()(const T* theta, T* r) const {
    Simulate(theta, *omega, r);
    for (Eigen::Index k = 0; k < u->size(); ++k) r[k] -= T((*u)[k]);
    return true;
  }
};

std::string Fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace

std::vector<double> SimulateBacklashHysteresis(const BacklashHysteresisParameters& p,
                                               const Eigen::Ref<const Eigen::VectorXd>& omega) {
  if (!(p.a > 0.0)) throw std::invalid_argument("SimulateBacklashHysteresis: expects a > 0, got " + Fmt(p.a));
  if (omega.size() == 0) throw std::invalid_argument("SimulateBacklashHysteresis: expects a non-empty omega");
  std::vector<double> out(omega.size());
  const double theta[4] = {p.a, p.c, p.H, p.u0};
  Simulate(theta, omega, out.data());
  return out;
}

Status HysteresisIdentificationOptions::Validate(std::string* why) const {
  return models::OptionsCheck("HysteresisIdentificationOptions", why)
      .Positive("min_a", min_a)
      .AtLeast("initial.a", initial.a, min_a)
      .Finite("initial.c", initial.c)
      .Finite("initial.H", initial.H)
      .Rule(!std::isinf(initial.u0), "initial.u0", "be finite or NaN (u(0) = the first logged u)", initial.u0)
      .NonNegative("function_tolerance", function_tolerance)
      .NonNegative("gradient_tolerance", gradient_tolerance)
      .NonNegative("parameter_tolerance", parameter_tolerance)
      .IntAtLeast("max_iterations", max_iterations, 1)
      .status();
}

std::string HysteresisIdentificationResult::Summary() const {
  std::ostringstream s;
  s.precision(8);
  s << StatusName(status) << ": a = " << estimate.a << " ± " << standard_deviation[0] << ", c = " << estimate.c << " ± "
    << standard_deviation[1] << ", H = " << estimate.H << " ± " << standard_deviation[2] << ", u0 = " << estimate.u0
    << " ± " << standard_deviation[3] << "; cost " << final_cost << " (from " << initial_cost << "), " << iterations
    << " iterations, " << samples << " samples, " << solve_time_s << " s";
  return s.str();
}

HysteresisIdentificationResult IdentifyBacklashHysteresis(const Eigen::Ref<const Eigen::VectorXd>& t,
                                                          const Eigen::Ref<const Eigen::VectorXd>& omega,
                                                          const Eigen::Ref<const Eigen::VectorXd>& u,
                                                          const HysteresisIdentificationOptions& options) {
  internal::ValidateOrThrow(options);
  const Eigen::Index m = t.size();
  if (omega.size() != m || u.size() != m) {
    throw std::invalid_argument("IdentifyBacklashHysteresis: expects t, omega, u of equal length, got " +
                                std::to_string(m) + ", " + std::to_string(omega.size()) + ", " +
                                std::to_string(u.size()));
  }
  if (m < 5)
    throw std::invalid_argument("IdentifyBacklashHysteresis: expects at least 5 samples, got " + std::to_string(m));
  if (!t.allFinite() || !omega.allFinite() || !u.allFinite()) {
    throw std::invalid_argument("IdentifyBacklashHysteresis: the record holds a non-finite value");
  }
  for (Eigen::Index k = 0; k + 1 < m; ++k) {
    if (!(t[k + 1] > t[k])) {
      throw std::invalid_argument("IdentifyBacklashHysteresis: times must increase, t[" + std::to_string(k + 1) +
                                  "] = " + Fmt(t[k + 1]) + " <= t[" + std::to_string(k) + "] = " + Fmt(t[k]));
    }
  }
  const auto start = std::chrono::steady_clock::now();
  const Eigen::VectorXd w = omega;
  const Eigen::VectorXd y = u;
  double theta[4] = {options.initial.a, options.initial.c, options.initial.H,
                     std::isnan(options.initial.u0) ? u[0] : options.initial.u0};

  ceres::Problem problem;
  auto* cost = new ceres::AutoDiffCostFunction<HysteresisResidual, ceres::DYNAMIC, 4>(new HysteresisResidual{&w, &y},
                                                                                      static_cast<int>(m));
  problem.AddResidualBlock(cost, nullptr, theta);
  problem.SetParameterLowerBound(theta, 0, options.min_a);

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.gradient_tolerance = options.gradient_tolerance;
  so.parameter_tolerance = options.parameter_tolerance;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  HysteresisIdentificationResult r;
  r.samples = static_cast<int>(m);
  r.iterations = static_cast<int>(summary.iterations.size()) - 1;
  r.initial_cost = summary.initial_cost;
  r.final_cost = summary.final_cost;
  r.residual_rms = std::sqrt(2.0 * summary.final_cost / static_cast<double>(m));
  r.message = summary.message;
  r.estimate = {theta[0], theta[1], theta[2], theta[3]};
  if (summary.termination_type == ceres::CONVERGENCE) {
    r.status = Status::kSolved;
  } else if (summary.termination_type == ceres::NO_CONVERGENCE) {
    r.status = Status::kIterationLimit;
  } else {
    r.status = Status::kNumericalFailure;
  }
  if (summary.IsSolutionUsable()) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.num_threads = 1;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks = {{theta, theta}};
    if (cov.Compute(blocks, &problem)) {
      double c4[16];
      cov.GetCovarianceBlock(theta, theta, c4);
      const double s2 = 2.0 * summary.final_cost / static_cast<double>(m - 4);
      r.covariance_available = true;
      for (int i = 0; i < 4; ++i) r.standard_deviation[i] = std::sqrt(std::max(0.0, c4[5 * i]) * s2);
    }
  }
  r.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

HysteresisRecord ReadHysteresisRecordCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<double> t, w, u;
  std::string line;
  int line_no = 0;
  bool first_content = true;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::vector<double> vals;
    std::stringstream ss(line);
    std::string cell;
    bool numeric = true;
    while (std::getline(ss, cell, ',')) {
      try {
        std::size_t used = 0;
        const double v = std::stod(cell, &used);
        if (cell.find_first_not_of(" \t", used) != std::string::npos) numeric = false;
        vals.push_back(v);
      } catch (const std::exception&) {
        numeric = false;
      }
    }
    if (!numeric) {
      if (first_content) {
        first_content = false;  // the header
        continue;
      }
      throw std::invalid_argument(path + ":" + std::to_string(line_no) + ": expects three numbers t,omega,u");
    }
    first_content = false;
    if (vals.size() != 3) {
      throw std::invalid_argument(path + ":" + std::to_string(line_no) + ": expects 3 columns t,omega,u, got " +
                                  std::to_string(vals.size()));
    }
    t.push_back(vals[0]);
    w.push_back(vals[1]);
    u.push_back(vals[2]);
  }
  HysteresisRecord r;
  r.t = Eigen::Map<Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size()));
  r.omega = Eigen::Map<Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
  r.u = Eigen::Map<Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(u.size()));
  return r;
}

}  // namespace concord::design
