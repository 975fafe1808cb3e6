#pragma once
// Identification of the backlash-like hysteresis (3.2),
//
//   du/dt = a |dω/dt| (c ω − u) + H dω/dt,
//
// from a logged record (t_k, ω_k, u_k), k = 0 … M−1: nonlinear least squares
// (Ceres, Levenberg–Marquardt with automatic derivatives) over θ = (a, c, H,
// u(0)),
//
//   minimise ½ Σ_k (û_k(θ) − u_k)²,
//
// with the ODE solved inside the residual. Between samples ω is taken as
// linear in t (the record holds nothing finer). (3.2) is rate-independent, so
// on a sample interval with Δω = ω_{k+1} − ω_k ≠ 0 the state g = u − cω obeys
// dg/dω = −a s g + (H − c), s = sgn(Δω), whose exact solution is the
// closed form (3.3) restarted at every sample (docs/thesis_notes.md: restart at each
// reversal of ω):
//
//   g_{k+1} = g_k E + (H − c) s (1 − E)/a,   E = e^{−a|Δω|},   u = cω + g;
//
// with Δω = 0, u stays. No time-stepping error enters; the only model error
// is the linear interpolation of ω between samples (it matters only at the
// reversals of ω, where the true extremum falls between samples).
//
// Standard deviations: σ̂² (JᵀJ)⁻¹ at the optimum (Ceres Covariance,
// dense SVD), σ̂² = 2·cost/(M − 4), the usual large-sample approximation
// for independent, equal-variance noise on u.

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "concord/models/status.h"

namespace concord::design {

struct BacklashHysteresisParameters {
  double a = 1.0;   // rate of approach to the lines (1/unit of ω), > 0
  double c = 1.0;   // slope of the lines
  double H = 0.0;   // slope of the branches at a reversal
  double u0 = 0.0;  // u(t_0)
};

// û_k of the model for the given record of ω (exact piecewise solution above).
// Throws std::invalid_argument when a ≤ 0 or ω is empty.
std::vector<double> SimulateBacklashHysteresis(const BacklashHysteresisParameters& p,
                                               const Eigen::Ref<const Eigen::VectorXd>& omega);

struct HysteresisIdentificationOptions {
  // Starting point; u0 = NaN starts u(0) at the first logged u.
  BacklashHysteresisParameters initial{1.0, 1.0, 0.0, std::numeric_limits<double>::quiet_NaN()};
  // a is kept ≥ this during the search (> 0).
  double min_a = 1e-8;
  // Ceres stopping rules: |Δcost|/cost ≤ function_tolerance, max-norm of the
  // gradient ≤ gradient_tolerance, ‖Δθ‖ ≤ parameter_tolerance·(‖θ‖ + tol),
  // or max_iterations iterations (then status kIterationLimit).
  double function_tolerance = 1e-15;
  double gradient_tolerance = 1e-14;
  double parameter_tolerance = 1e-13;
  int max_iterations = 500;

  // kInvalidInput naming the field when a rule is broken (message in *why).
  [[nodiscard]] Status Validate(std::string* why = nullptr) const;
};

struct HysteresisIdentificationResult {
  Status status = Status::kNumericalFailure;  // kSolved: Ceres converged; kIterationLimit; kNumericalFailure
  BacklashHysteresisParameters estimate;
  // Standard deviations of (a, c, H, u0); NaN when the covariance is singular.
  std::array<double, 4> standard_deviation = {
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  bool covariance_available = false;
  double initial_cost = std::numeric_limits<double>::quiet_NaN();  // ½ Σ r² at the start
  double final_cost = std::numeric_limits<double>::quiet_NaN();    // ½ Σ r² at the estimate
  double residual_rms = std::numeric_limits<double>::quiet_NaN();  // √(2 cost / M)
  int samples = 0;
  int iterations = 0;
  double solve_time_s = 0.0;
  std::string message;  // Ceres' termination message

  std::string Summary() const;
};

// Fits (a, c, H, u0) to the record. Throws std::invalid_argument for sizes
// that differ, fewer than 5 samples, non-finite values, times that do not
// increase, or options that fail Validate().
HysteresisIdentificationResult IdentifyBacklashHysteresis(const Eigen::Ref<const Eigen::VectorXd>& t,
                                                          const Eigen::Ref<const Eigen::VectorXd>& omega,
                                                          const Eigen::Ref<const Eigen::VectorXd>& u,
                                                          const HysteresisIdentificationOptions& options = {});

// A logged record read from CSV: three numeric columns per line, t, ω, u in
// that order unless an optional first line names them (`t`, `omega`, `u`, in
// any order: the columns are then mapped by name; another name is refused);
// blank lines and lines starting with '#' skipped. Subnormal numbers are read
// as the numbers they are. Throws io::InputError (a std::invalid_argument)
// naming the file and line: a file that cannot be read, control bytes, a
// wrong column count, a cell that is not a number, a non-finite number.
struct HysteresisRecord {
  Eigen::VectorXd t, omega, u;
};
HysteresisRecord ReadHysteresisRecordCsv(const std::string& path);
// The same from the file's text; `source` names it in messages.
HysteresisRecord ParseHysteresisRecordCsv(std::string_view text, const std::string& source = "<string>");

}  // namespace concord::design
