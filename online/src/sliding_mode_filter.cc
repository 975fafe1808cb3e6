#include "concord/online/sliding_mode_filter.h"

#include <cassert>
#include <cmath>
#include <sstream>

namespace concord::online {
namespace {

bool PositiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

void CheckStage(const SlidingModeFilterStage& s, const char* name, std::ostringstream& why) {
  if (why.tellp() != 0) return;
  if (!PositiveFinite(s.rho)) {
    why << "SlidingModeFilterOptions." << name << ".rho = " << s.rho << " must be finite and > 0";
  } else if (!PositiveFinite(s.k)) {
    why << "SlidingModeFilterOptions." << name << ".k = " << s.k << " must be finite and > 0";
  } else if (!PositiveFinite(s.beta)) {
    why << "SlidingModeFilterOptions." << name << ".beta = " << s.beta << " must be finite and > 0";
  }
}

}  // namespace

Status SlidingModeFilterOptions::Validate(std::string* message) const {
  std::ostringstream why;
  if (size < 1) why << "SlidingModeFilterOptions.size = " << size << " must be ≥ 1";
  CheckStage(stage1, "stage1", why);
  CheckStage(stage2, "stage2", why);
  if (why.tellp() == 0) return Status::kSolved;
  if (message != nullptr) *message = why.str();
  return Status::kInvalidInput;
}

Status SlidingModeFilter::Setup(const SlidingModeFilterOptions& options, std::string* message) {
  set_up_ = false;
  const Status s = options.Validate(message);
  if (s != Status::kSolved) return s;
  options_ = options;
  set_up_ = true;
  return Status::kSolved;
}

void SlidingModeFilter::Derivative(const Eigen::Ref<const Eigen::VectorXd>& alpha,
                                   const Eigen::Ref<const Eigen::VectorXd>& xi1,
                                   const Eigen::Ref<const Eigen::VectorXd>& xi2, Eigen::Ref<Eigen::VectorXd> xi1_dot,
                                   Eigen::Ref<Eigen::VectorXd> xi2_dot) const {
  assert(alpha.size() == xi1.size() && xi1.size() == xi2.size() && xi1_dot.size() == xi1.size() &&
         xi2_dot.size() == xi1.size());
  const SlidingModeFilterStage& s1 = options_.stage1;
  const SlidingModeFilterStage& s2 = options_.stage2;
  const double e1 = (xi1 - alpha).norm();
  const double c1 = 1.0 / s1.rho + s1.k / (e1 + s1.beta);
  xi1_dot = -c1 * (xi1 - alpha);
  const double e2 = (xi2 - xi1_dot).norm();
  const double c2 = 1.0 / s2.rho + s2.k / (e2 + s2.beta);
  xi2_dot = -c2 * (xi2 - xi1_dot);
}

}  // namespace concord::online
