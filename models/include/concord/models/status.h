#pragma once
// The one status enum of the library (docs/style.md item 8). Every solver and
// controller reports one of these; backend details (e.g. Ipopt's own return
// code) are kept beside it in the result struct, never folded into it. The
// words the command line prints for them, and its exit codes, live with the
// command line's contract (concord/problems/command_line_contract.h).

#include <string_view>

namespace concord {

enum class Status {
  kSolved,                 // a definite answer to the requested accuracy
  kSolvedInaccurate,       // an answer, but not to the requested accuracy
  kPrimalInfeasible,       // proof (certificate) that no feasible point exists
  kIllPosed,               // SDP phase I: on the boundary of feasibility at the solver's precision — neither a
                           // strictly feasible point nor a certificate of infeasibility that passes its re-check
  kDualInfeasible,         // proof that the dual has no feasible point (unbounded primal)
  kNoStabilizingSolution,  // Riccati: no stabilising solution exists
  kIterationLimit,         // stopped by an iteration or time limit
  kNumericalFailure,       // the method broke down
  kInvalidInput,           // the caller's data broke a precondition
};

// The enum's own name ("kSolved", …), for logs and human-readable summaries.
std::string_view StatusName(Status s);

}  // namespace concord
