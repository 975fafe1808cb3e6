#include "concord/models/status.h"

namespace concord {

std::string_view StatusName(Status s) {
  switch (s) {
    case Status::kSolved:
      return "kSolved";
    case Status::kSolvedInaccurate:
      return "kSolvedInaccurate";
    case Status::kPrimalInfeasible:
      return "kPrimalInfeasible";
    case Status::kIllPosed:
      return "kIllPosed";
    case Status::kDualInfeasible:
      return "kDualInfeasible";
    case Status::kNoStabilizingSolution:
      return "kNoStabilizingSolution";
    case Status::kIterationLimit:
      return "kIterationLimit";
    case Status::kNumericalFailure:
      return "kNumericalFailure";
    case Status::kInvalidInput:
      return "kInvalidInput";
  }
  return "kNumericalFailure";
}

}  // namespace concord
