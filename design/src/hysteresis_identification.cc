#include "concord/design/hysteresis_identification.h"

#include <ceres/ceres.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "concord/io/input_error.h"
#include "concord/io/input_file.h"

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

namespace {

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

// A cell that is a number, or false. ERANGE with a finite value is an
// underflow: a subnormal number (or 0), which is the number written.
bool ParseCell(const std::string& cell, double* v) {
  if (cell.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size();
}

}  // namespace

HysteresisRecord ReadHysteresisRecordCsv(const std::string& path) {
  return ParseHysteresisRecordCsv(io::ReadInputFile(path, "identification record"), path);
}

HysteresisRecord ParseHysteresisRecordCsv(std::string_view text, const std::string& path) {
  static const char* const kNames[3] = {"t", "omega", "u"};
  io::CheckText(text, path);
  std::vector<double> cols[3];
  int column_of[3] = {0, 1, 2};  // file column of t, omega, u
  std::istringstream in{std::string(text)};
  std::string line;
  int line_no = 0;
  bool first_content = true;
  auto fail = [&](const std::string& what) {
    const std::string where = path + ":" + std::to_string(line_no);
    throw io::InputError::At(where, where + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::vector<std::string> cells = Cells(line);
    double v[3] = {0, 0, 0};
    bool numeric = cells.size() == 3;
    for (size_t k = 0; numeric && k < 3; ++k) numeric = ParseCell(cells[k], &v[k]);
    if (first_content && !numeric) {
      // The header (optional): the names t, omega, u, in any order.
      first_content = false;
      if (cells.size() != 3)
        fail("a header names the 3 columns t, omega, u, got " + std::to_string(cells.size()) + " names");
      bool seen[3] = {false, false, false};
      for (int k = 0; k < 3; ++k) {
        int which = -1;
        for (int q = 0; q < 3; ++q)
          if (cells[k] == kNames[q]) which = q;
        if (which < 0) fail("unknown column '" + cells[k] + "' in the header (the columns are t, omega, u)");
        if (seen[which]) fail("column '" + cells[k] + "' named twice in the header");
        seen[which] = true;
        column_of[which] = k;
      }
      continue;
    }
    first_content = false;
    if (cells.size() != 3) fail("expects 3 columns t,omega,u, got " + std::to_string(cells.size()));
    for (int q = 0; q < 3; ++q) {
      const std::string& cell = cells[column_of[q]];
      double x = 0.0;
      if (!ParseCell(cell, &x)) fail("column " + std::string(kNames[q]) + ": expects a number, got '" + cell + "'");
      if (!std::isfinite(x))
        fail("column " + std::string(kNames[q]) +
             ": must be finite (NaN, Inf and numbers too large for a double "
             "are not), got '" +
             cell + "'");
      cols[q].push_back(x);
    }
  }
  HysteresisRecord r;
  r.t = Eigen::Map<Eigen::VectorXd>(cols[0].data(), static_cast<Eigen::Index>(cols[0].size()));
  r.omega = Eigen::Map<Eigen::VectorXd>(cols[1].data(), static_cast<Eigen::Index>(cols[1].size()));
  r.u = Eigen::Map<Eigen::VectorXd>(cols[2].data(), static_cast<Eigen::Index>(cols[2].size()));
  return r;
}

}  // namespace concord::design
