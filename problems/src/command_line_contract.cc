#include "concord/problems/command_line_contract.h"

namespace concord::problems {

std::string_view StatusWordSdp(Status s) {
  switch (s) {
    case Status::kSolved:
      return "optimal";
    case Status::kSolvedInaccurate:
      return "inaccurate";
    case Status::kPrimalInfeasible:
      return "primal_infeasible";
    case Status::kIllPosed:
      return "ill_posed";
    case Status::kDualInfeasible:
      return "dual_infeasible";
    case Status::kNoStabilizingSolution:
      return "numerical_failure";
    case Status::kIterationLimit:
      return "iteration_limit";
    case Status::kNumericalFailure:
      return "numerical_failure";
    case Status::kInvalidInput:
      return "invalid_input";
  }
  return "numerical_failure";
}

std::string_view StatusWordRiccati(Status s) {
  switch (s) {
    case Status::kSolved:
      return "solved";
    case Status::kSolvedInaccurate:
      return "inaccurate";
    case Status::kNoStabilizingSolution:
      return "no_stabilizing_solution";
    case Status::kIterationLimit:
      return "iteration_limit";
    case Status::kPrimalInfeasible:
    case Status::kIllPosed:
    case Status::kDualInfeasible:
    case Status::kNumericalFailure:
      return "numerical_failure";
    case Status::kInvalidInput:
      return "invalid_input";
  }
  return "numerical_failure";
}

std::string_view StatusWordQp(Status s) {
  switch (s) {
    case Status::kSolved:
      return "solved";
    case Status::kSolvedInaccurate:
      return "inaccurate";
    case Status::kPrimalInfeasible:
      return "infeasible";
    case Status::kIllPosed:
      return "numerical_failure";
    case Status::kDualInfeasible:
      return "dual_infeasible";
    case Status::kNoStabilizingSolution:
      return "no_stabilizing_solution";
    case Status::kIterationLimit:
      return "iteration_limit";
    case Status::kNumericalFailure:
      return "numerical_failure";
    case Status::kInvalidInput:
      return "invalid_input";
  }
  return "numerical_failure";
}

std::string_view StatusWordDesign(Status s) {
  switch (s) {
    case Status::kSolved:
      return "feasible";
    case Status::kSolvedInaccurate:
      return "inaccurate";
    case Status::kPrimalInfeasible:
      return "infeasible";
    case Status::kIllPosed:
      return "ill_posed";
    case Status::kDualInfeasible:
      return "unbounded";
    case Status::kIterationLimit:
      return "iteration_limit";
    case Status::kNoStabilizingSolution:
    case Status::kNumericalFailure:
      return "numerical_failure";
    case Status::kInvalidInput:
      return "invalid_input";
  }
  return "numerical_failure";
}

int ExitCodeFor(Status s) {
  switch (s) {
    case Status::kSolved:
    case Status::kPrimalInfeasible:
    case Status::kIllPosed:
    case Status::kDualInfeasible:
    case Status::kNoStabilizingSolution:
      return 0;
    case Status::kInvalidInput:
      return 2;
    default:
      return 1;
  }
}

}  // namespace concord::problems
