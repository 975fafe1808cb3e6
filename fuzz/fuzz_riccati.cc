// The Riccati JSON reader (problems/riccati_case.h) and, for a case that
// reads and is small, the solver it feeds: bad input is an input error, and
// a solve returns a status (with X finite when it says solved).

#include "concord/design/riccati.h"
#include "concord/problems/riccati_case.h"
#include "fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  concord::fuzz::ExpectOnlyInputErrors([&] {
    const concord::problems::RiccatiCase c = concord::problems::ParseRiccatiCase(concord::fuzz::Text(data, size), {}, "fuzz.json");
    FUZZ_CHECK(c.A.rows() == c.A.cols() && c.B.rows() == c.A.rows(), "sizes are checked");
    if (c.A.rows() > 6) return;
    const concord::design::RiccatiResult r =
        c.discrete ? concord::design::SolveDiscreteAlgebraicRiccati(c.A, c.B, c.Q, c.R, c.S, c.E)
                   : concord::design::SolveContinuousAlgebraicRiccati(c.A, c.B, c.Q, c.R, c.S, c.E);
    if (r.status == concord::Status::kSolved) FUZZ_CHECK(r.X.allFinite(), "a solution is finite");
  });
  return 0;
}
