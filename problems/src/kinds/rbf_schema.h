#pragma once
// Shared schema pieces of Chapters 4 and 5 (private to concord_problems).

#include "concord/problems/schema.h"

namespace concord::problems::internal {

inline Schema RbfSchema() {
  Schema s("Gaussian RBF network: nodes centres evenly spaced in [lower, upper]");
  s.Int("nodes", "number of centres").Min(1).Required();
  s.Number("lower", "first centre").Required();
  s.Number("upper", "last centre").Required();
  s.Number("width", "Gaussian width w_i").Positive().Required();
  s.String("layout", "diagonal: c_k = s_k·(1, …, 1) (the usual reading, see docs/thesis_notes.md); grid: a full grid")
      .Choices({"diagonal", "grid"})
      .Default("diagonal");
  return s;
}

}  // namespace concord::problems::internal
