// The command line's fixed words and exit codes (docs/style.md item 8), one
// table per sub-command: a contract other programs read, so every entry is
// asserted.

#include "concord/problems/command_line_contract.h"

#include <gtest/gtest.h>

namespace {

using concord::Status;
using namespace concord::problems;

TEST(CommandLineContract, WordsPerCommand) {
  struct Row {
    Status s;
    const char *sdp, *riccati, *design;
    int exit_code;
  };
  const Row rows[] = {
      {Status::kSolved, "optimal", "solved", "feasible", 0},
      {Status::kSolvedInaccurate, "inaccurate", "inaccurate", "inaccurate", 1},
      {Status::kPrimalInfeasible, "primal_infeasible", "numerical_failure", "infeasible", 0},
      {Status::kIllPosed, "ill_posed", "numerical_failure", "ill_posed", 0},
      {Status::kDualInfeasible, "dual_infeasible", "numerical_failure", "unbounded", 0},
      {Status::kNoStabilizingSolution, "numerical_failure", "no_stabilizing_solution", "numerical_failure", 0},
      {Status::kIterationLimit, "iteration_limit", "iteration_limit", "iteration_limit", 1},
      {Status::kNumericalFailure, "numerical_failure", "numerical_failure", "numerical_failure", 1},
      {Status::kInvalidInput, "invalid_input", "invalid_input", "invalid_input", 2},
  };
  for (const Row& r : rows) {
    EXPECT_EQ(StatusWordSdp(r.s), r.sdp) << concord::StatusName(r.s);
    EXPECT_EQ(StatusWordRiccati(r.s), r.riccati) << concord::StatusName(r.s);
    EXPECT_EQ(StatusWordDesign(r.s), r.design) << concord::StatusName(r.s);
    EXPECT_EQ(ExitCodeFor(r.s), r.exit_code) << concord::StatusName(r.s);
  }
}

}  // namespace
