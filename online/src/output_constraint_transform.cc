#include "concord/online/output_constraint_transform.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace concord::online {

Status OutputConstraintTransformOptions::Validate(std::string* message) const {
  std::ostringstream why;
  if (!std::isfinite(ka) || !std::isfinite(kb) || !std::isfinite(ka_bar) || !std::isfinite(kb_bar)) {
    why << "OutputConstraintTransformOptions: ka = " << ka << ", kb = " << kb << ", ka_bar = " << ka_bar
        << ", kb_bar = " << kb_bar << " must all be finite";
  } else if (!(ka + kb > 0.0)) {
    why << "OutputConstraintTransformOptions: the set −ka < x < kb is empty (ka = " << ka << ", kb = " << kb
        << "; needs ka + kb > 0)";
  } else if (!(ka * ka - ka_bar > 0.0)) {
    why << "OutputConstraintTransformOptions.ka_bar = " << ka_bar << " breaks (4.5): needs ka² = " << ka * ka
        << " > ka_bar";
  } else if (!(kb * kb - kb_bar > 0.0)) {
    why << "OutputConstraintTransformOptions.kb_bar = " << kb_bar << " breaks (4.5): needs kb² = " << kb * kb
        << " > kb_bar";
  }
  if (why.tellp() == 0) return Status::kSolved;
  if (message != nullptr) *message = why.str();
  return Status::kInvalidInput;
}

Status OutputConstraintTransform::Setup(const OutputConstraintTransformOptions& options, std::string* message) {
  const Status s = options.Validate(message);
  if (s != Status::kSolved) {
    core_ = TimeVaryingConstraintTransform();  // not set up
    return s;
  }
  options_ = options;
  bounds_ = {.ka = options.ka, .kb = options.kb, .ka_dot = 0.0, .kb_dot = 0.0};
  // The gaps of (4.5) are strictly positive; accept any positive gap.
  const double gap = std::min(
      {options.ka + options.kb, options.ka * options.ka - options.ka_bar, options.kb * options.kb - options.kb_bar});
  return core_.Setup({.ka_bar = options.ka_bar, .kb_bar = options.kb_bar, .min_gap = gap}, message);
}

}  // namespace concord::online
