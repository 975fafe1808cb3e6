#pragma once
// The thesis' printed values a scenario is judged against, as data: the
// optional `thesis_claims` list of a problem file (docs/problem_format.md).
// Each claim names where the thesis prints it (section, equation), what it
// says, the printed value (a number, a matrix, or yes/no), how Concord's
// number is compared with it (equal within a tolerance, at least, at most),
// and where Concord's number is in the run's data (claim_verdict.h judges
// it). Nothing here is a verdict: the verdict is computed from the run.
//
// Example (problems/data/thesis_ch6.yaml):
//   thesis_claims:
//     - id: lqr_gain
//       section: "6.4"
//       equation: "(6.27)"
//       statement: "the LQR consensus gain K of (6.25)-(6.27)"
//       matrix: [[0.2236, 0, 1.2030, 0], [0, 0.2236, 0, 1.2030]]
//       tolerance: 5.0e-5        # printed to four decimals
//       concord: simulation.K

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "concord/problems/problem.h"
#include "concord/problems/schema.h"

namespace concord::problems {

enum class ClaimRelation {
  kEquals,   // |Concord − printed| ≤ tolerance, entry by entry
  kAtLeast,  // Concord ≥ printed − tolerance, every entry
  kAtMost,   // Concord ≤ printed + tolerance, every entry
  kAbove,    // Concord > printed, every entry (a strict bound: tolerance 0)
  kBelow,    // Concord < printed, every entry (a strict bound: tolerance 0)
};

// What the claim presumes of the run before its number means anything, e.g.
// that (2.19) is feasible at the printed (ε, τ_M): the word at `path` must be
// `word`; a word in `refuted_by` (a definite answer, e.g. a checked proof of
// infeasibility) refutes the claim; any other word makes it not comparable.
struct ClaimPremise {
  std::string path;
  std::string word;
  std::vector<std::string> refuted_by;
};

struct ThesisClaim {
  std::string id;         // unique in the file
  std::string section;    // "2.4"
  std::string equation;   // "(2.19)", or ""
  std::string statement;  // what the thesis prints, one line
  // The printed value: a number, a matrix (list of rows), or a bool.
  nlohmann::json printed;
  ClaimRelation relation = ClaimRelation::kEquals;
  double tolerance = 0.0;  // absolute, in the value's unit
  // Where Concord's value is: `design.…` (the design report), `simulation.…`
  // (the simulation's summary.json) or `inspect.…` (the problem's facts);
  // dot-separated keys with [i] indices.
  std::string concord;
  std::vector<ClaimPremise> premises;
  std::vector<std::string> evidence;  // further paths shown beside the verdict
  // A list that names the entries of Concord's value (e.g. the λ of each
  // spectral radius): the reason says which one is worst ("… at lambdas = 4"). "" = none.
  std::string indexed_by;
  // The claim speaks of a run at least this long (simulation.horizon_s); a
  // shorter run (e.g. reproduce --set time.horizon_s=2) is not comparable. 0: any.
  double min_horizon_s = 0.0;
  std::string note;  // how the claim is read, when that needs saying
};

// The schema of one `thesis_claims` entry (for the problem schema).
Schema ThesisClaimSchema();
// The checks the schema cannot state: exactly one of value / matrix / holds,
// unique ids, a `concord` path that starts with design., simulation. or
// inspect., `holds` only with relation equals, tolerance 0 with above / below. Throws InputError naming the
// field (`thesis_claims[1].value`).
void CheckThesisClaims(const nlohmann::json& validated_claims);
// The claims of a validated problem (empty when it lists none).
std::vector<ThesisClaim> ThesisClaimsOf(const Problem& problem);

std::string ClaimRelationWord(ClaimRelation r);  // "equals", "at_least", "at_most", "above", "below"

}  // namespace concord::problems
