#pragma once
// The command line's contract for solver statuses (docs/style.md item 8,
// docs/architecture.md): the fixed words each sub-command prints for a
// concord::Status, and its exit status. problems/ builds the JSON reports the
// command line prints (`concord design`, `concord reproduce`), so they live
// here, beside it, and not in models/ with the enum.
//
//   enum                     concord sdp          concord riccati            concord design (per condition)
//   kSolved                  optimal              solved                     feasible
//   kSolvedInaccurate        inaccurate           inaccurate                 inaccurate
//   kPrimalInfeasible        primal_infeasible    —                          infeasible
//   kIllPosed                ill_posed            —                          ill_posed
//   kDualInfeasible          dual_infeasible      —                          unbounded
//   kNoStabilizingSolution   —                    no_stabilizing_solution    —
//   kIterationLimit          iteration_limit      iteration_limit            iteration_limit
//   kNumericalFailure        numerical_failure    numerical_failure          numerical_failure
//   kInvalidInput            exit 2: invalid_input, a one-line reason on stderr

#include <string_view>

#include "concord/models/status.h"

namespace concord::problems {

std::string_view StatusWordSdp(Status s);      // `concord sdp`
std::string_view StatusWordRiccati(Status s);  // `concord riccati`
std::string_view StatusWordDesign(Status s);   // `concord design`, per condition
// The online QPs' diagnostics (the Python door): solved, inaccurate,
// infeasible, dual_infeasible, no_stabilizing_solution, iteration_limit,
// numerical_failure, invalid_input.
std::string_view StatusWordQp(Status s);

// 0 for a definite answer (optimum, solution, proof of infeasibility / no
// stabilising solution, or ill_posed: the SDP is on the boundary of
// feasibility at the solver's precision, which more iterations do not
// change), 1 for no definite answer, 2 for bad input.
int ExitCodeFor(Status s);

}  // namespace concord::problems
