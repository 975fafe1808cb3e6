#pragma once
// The verdict on one thesis claim (thesis_claim.h), computed from the run's
// data and nothing else:
//
//  * reproduced     — the premises hold and Concord's value satisfies the
//                     relation to the printed value within the tolerance;
//  * refuted        — a premise has a refuting word (e.g. (2.19) proven
//                     infeasible), or Concord's value is there and breaks
//                     the relation; the evidence says by how much and where;
//  * not_comparable — a premise has another word (no definite answer), or
//                     Concord's value is absent, null, or of another shape
//                     or type than the printed one.
//
// `run` holds the run's data under the keys the claim paths start with:
// {"design": design report, "simulation": summary.json, "inspect": facts};
// a missing key is a missing section.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "concord/problems/thesis_claim.h"

namespace concord::problems {

enum class Verdict { kReproduced, kRefuted, kNotComparable };

std::string VerdictWord(Verdict v);  // "reproduced", "refuted", "not_comparable"

struct ClaimVerdict {
  ThesisClaim claim;
  Verdict verdict = Verdict::kNotComparable;
  nlohmann::json concord_value;  // what was found at claim.concord (null when absent)
  // One line: why this verdict, with the numbers (e.g. "max |Δ| = 3.1e-6 ≤ 5e-5",
  // "entry [1] = 1.196 > 1 + 0").
  std::string reason;
  // path → value for the premises and the evidence paths (null when absent).
  nlohmann::json evidence = nlohmann::json::object();

  nlohmann::json ToJson() const;
};

// The value at a claim path ("simulation.K", "design.thesis.lambdas[1]") in
// `run`, or nullptr when any step is missing.
const nlohmann::json* FindAtPath(const nlohmann::json& run, const std::string& path);

ClaimVerdict JudgeClaim(const ThesisClaim& claim, const nlohmann::json& run);
std::vector<ClaimVerdict> JudgeClaims(const std::vector<ThesisClaim>& claims, const nlohmann::json& run);

// The verdict of a scenario from its claims' verdicts: refuted if any is,
// else not_comparable if any is, else reproduced; "no_claims" when empty.
std::string ScenarioVerdictWord(const std::vector<ClaimVerdict>& verdicts);

}  // namespace concord::problems
