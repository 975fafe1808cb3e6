#pragma once
// The one status enum of the library (docs/style.md item 8). Every solver and
// controller reports one of these; backend details (e.g. Ipopt's own return
// code) are kept beside it in the result struct, never folded into it.

#include <string_view>

namespace concord {

enum class Status {
  kSolved,                  // a definite answer to the requested accuracy
  kSolvedInaccurate,        // an answer, but not to the requested accuracy
  kPrimalInfeasible,        // proof (certificate) that no feasible point exists
  kDualInfeasible,          // proof that the dual has no feasible point (unbounded primal)
  kNoStabilizingSolution,   // Riccati: no stabilising solution exists
  kIterationLimit,          // stopped by an iteration or time limit
  kNumericalFailure,        // the method broke down
  kInvalidInput,            // the caller's data broke a precondition
};

// Fixed words per command (a contract of the command line, docs/style.md item 8).
// `kInvalidInput` has no word: the command exits with status 2 instead.
std::string_view StatusWordSdp(Status s);       // `concord sdp`
std::string_view StatusWordRiccati(Status s);   // `concord riccati`
std::string_view StatusWordDesign(Status s);    // `concord design`, per condition
std::string_view StatusName(Status s);          // "kSolved", ... for logs

// Exit status of the command line for a solver status (docs/architecture.md):
// 0 for a definite answer (optimum, solution, or proof of infeasibility /
// no stabilising solution), 1 for no definite answer, 2 for bad input.
int ExitCodeFor(Status s);

}  // namespace concord
