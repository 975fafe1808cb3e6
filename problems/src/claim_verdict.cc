#include "concord/problems/claim_verdict.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

namespace concord::problems {

namespace {

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// A number, or a list (of lists) of numbers, flattened row by row; the shape
// is {} for a number, {n} for a list, {r, c} for a list of equal-length lists.
struct Numbers {
  std::vector<double> values;
  std::vector<size_t> shape;
};

std::optional<Numbers> NumbersOf(const nlohmann::json& v) {
  Numbers n;
  if (v.is_number()) {
    n.values.push_back(v.get<double>());
    return n;
  }
  if (!v.is_array()) return std::nullopt;
  n.shape.push_back(v.size());
  bool nested = !v.empty() && v.front().is_array();
  if (nested) n.shape.push_back(v.front().size());
  for (const nlohmann::json& row : v) {
    if (nested) {
      if (!row.is_array() || row.size() != n.shape[1]) return std::nullopt;
      for (const nlohmann::json& e : row) {
        if (!e.is_number()) return std::nullopt;
        n.values.push_back(e.get<double>());
      }
    } else {
      if (!row.is_number()) return std::nullopt;
      n.values.push_back(row.get<double>());
    }
  }
  return n;
}

std::string Index(const Numbers& n, size_t k) {
  if (n.shape.empty()) return "";
  if (n.shape.size() == 1) return "[" + std::to_string(k) + "]";
  return "[" + std::to_string(k / n.shape[1]) + "][" + std::to_string(k % n.shape[1]) + "]";
}

std::string ShapeText(const Numbers& n) {
  if (n.shape.empty()) return "a number";
  if (n.shape.size() == 1) return "a list of " + std::to_string(n.shape[0]);
  return "a " + std::to_string(n.shape[0]) + "×" + std::to_string(n.shape[1]) + " matrix";
}

// Entry k of the printed value (a number applies to every entry of Concord's).
double PrintedAt(const Numbers& printed, size_t k) {
  return printed.shape.empty() ? printed.values[0] : printed.values[k];
}

void CompareNumbers(const ThesisClaim& c, const Numbers& printed, const Numbers& concord, const nlohmann::json* names,
                    ClaimVerdict& v) {
  const bool broadcast = printed.shape.empty() && c.relation != ClaimRelation::kEquals;
  if (!broadcast && printed.shape != concord.shape) {
    v.verdict = Verdict::kNotComparable;
    v.reason = "Concord's value is " + ShapeText(concord) + ", the printed one " + ShapeText(printed);
    return;
  }
  if (concord.values.empty()) {
    v.verdict = Verdict::kNotComparable;
    v.reason = "Concord's value is empty";
    return;
  }
  for (double x : concord.values)
    if (!std::isfinite(x)) {
      v.verdict = Verdict::kNotComparable;
      v.reason = "Concord's value is not finite";
      return;
    }
  // The worst entry: the largest violation of the relation (negative: the
  // smallest slack when every entry holds).
  size_t worst = 0;
  double worst_excess = -std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < concord.values.size(); ++k) {
    const double x = concord.values[k], p = PrintedAt(printed, k);
    double excess = 0.0;  // > 0: the relation fails (for a strict bound: ≥ 0 fails)
    switch (c.relation) {
      case ClaimRelation::kEquals:
        excess = std::abs(x - p) - c.tolerance;
        break;
      case ClaimRelation::kAtLeast:
        excess = (p - c.tolerance) - x;
        break;
      case ClaimRelation::kAtMost:
        excess = x - (p + c.tolerance);
        break;
      case ClaimRelation::kAbove:
        excess = p - x;
        break;
      case ClaimRelation::kBelow:
        excess = x - p;
        break;
    }
    if (excess > worst_excess) worst_excess = excess, worst = k;
  }
  const double x = concord.values[worst], p = PrintedAt(printed, worst);
  std::string at = Index(concord, worst);
  // Name the entry by the list that indexes it (a flat value's entry k is names[k]).
  if (names != nullptr && names->is_array() && concord.shape.size() == 1 && worst < names->size()) {
    const std::string key = c.indexed_by.substr(c.indexed_by.find_last_of('.') + 1);
    const nlohmann::json& name = (*names)[worst];
    at += " (" + key + " = " + (name.is_number() ? Num(name.get<double>()) : name.dump()) + ")";
  }
  const bool strict = c.relation == ClaimRelation::kAbove || c.relation == ClaimRelation::kBelow;
  const bool holds = strict ? worst_excess < 0 : worst_excess <= 0;
  v.verdict = holds ? Verdict::kReproduced : Verdict::kRefuted;
  const std::string of_many =
      concord.values.size() > 1 ? " of " + std::to_string(concord.values.size()) + " entries" : std::string();
  switch (c.relation) {
    case ClaimRelation::kEquals:
      v.reason = (concord.values.size() > 1 ? "max |Concord − printed| = " : "|Concord − printed| = ") +
                 Num(std::abs(x - p)) + (at.empty() ? "" : " at " + at) + (holds ? " ≤ " : " > ") + Num(c.tolerance) +
                 " (Concord " + Num(x) + ", printed " + Num(p) + ")";
      break;
    case ClaimRelation::kAtLeast:
      v.reason = "Concord " + (at.empty() ? std::string() : at + " ") + "= " + Num(x) + (holds ? " ≥ " : " < ") +
                 Num(p) + (c.tolerance > 0 ? " − " + Num(c.tolerance) : std::string()) +
                 (of_many.empty() ? "" : " (the smallest" + of_many + ")");
      break;
    case ClaimRelation::kAtMost:
      v.reason = "Concord " + (at.empty() ? std::string() : at + " ") + "= " + Num(x) + (holds ? " ≤ " : " > ") +
                 Num(p) + (c.tolerance > 0 ? " + " + Num(c.tolerance) : std::string()) +
                 (of_many.empty() ? "" : " (the largest" + of_many + ")");
      break;
    case ClaimRelation::kAbove:
      v.reason = "Concord " + (at.empty() ? std::string() : at + " ") + "= " + Num(x) + (holds ? " > " : " ≤ ") +
                 Num(p) + (of_many.empty() ? "" : " (the smallest" + of_many + ")");
      break;
    case ClaimRelation::kBelow:
      v.reason = "Concord " + (at.empty() ? std::string() : at + " ") + "= " + Num(x) + (holds ? " < " : " ≥ ") +
                 Num(p) + (of_many.empty() ? "" : " (the largest" + of_many + ")");
      break;
  }
}

// Splits "a.b[1][0].c" into keys and indices.
struct Step {
  std::string key;  // empty: an index
  size_t index = 0;
};

std::optional<std::vector<Step>> ParsePath(const std::string& path) {
  std::vector<Step> steps;
  size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '.') {
      ++i;
      continue;
    }
    if (path[i] == '[') {
      const size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) return std::nullopt;
      const std::string digits = path.substr(i + 1, close - i - 1);
      if (digits.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
      steps.push_back({"", static_cast<size_t>(std::stoul(digits))});
      i = close + 1;
      continue;
    }
    const size_t end = path.find_first_of(".[", i);
    steps.push_back({path.substr(i, end - i), 0});
    i = end == std::string::npos ? path.size() : end;
  }
  return steps;
}

}  // namespace

std::string VerdictWord(Verdict v) {
  switch (v) {
    case Verdict::kReproduced:
      return "reproduced";
    case Verdict::kRefuted:
      return "refuted";
    case Verdict::kNotComparable:
      return "not_comparable";
  }
  return "?";
}

const nlohmann::json* FindAtPath(const nlohmann::json& run, const std::string& path) {
  const std::optional<std::vector<Step>> steps = ParsePath(path);
  if (!steps) return nullptr;
  const nlohmann::json* at = &run;
  for (const Step& s : *steps) {
    if (!s.key.empty()) {
      if (!at->is_object() || !at->contains(s.key)) return nullptr;
      at = &(*at)[s.key];
    } else {
      if (!at->is_array() || s.index >= at->size()) return nullptr;
      at = &(*at)[s.index];
    }
  }
  return at;
}

nlohmann::json ClaimVerdict::ToJson() const {
  nlohmann::json j = {{"id", claim.id},
                      {"section", claim.section},
                      {"equation", claim.equation},
                      {"statement", claim.statement},
                      {"printed", claim.printed},
                      {"relation", ClaimRelationWord(claim.relation)},
                      {"tolerance", claim.tolerance},
                      {"concord_path", claim.concord},
                      {"min_horizon_s", claim.min_horizon_s},
                      {"concord", concord_value},
                      {"verdict", VerdictWord(verdict)},
                      {"reason", reason},
                      {"evidence", evidence}};
  if (!claim.note.empty()) j["note"] = claim.note;
  return j;
}

ClaimVerdict JudgeClaim(const ThesisClaim& claim, const nlohmann::json& run) {
  ClaimVerdict v;
  v.claim = claim;
  const auto value_at = [&](const std::string& path) {
    const nlohmann::json* found = FindAtPath(run, path);
    return found != nullptr ? *found : nlohmann::json(nullptr);
  };
  for (const ClaimPremise& p : claim.premises) v.evidence[p.path] = value_at(p.path);
  for (const std::string& path : claim.evidence) v.evidence[path] = value_at(path);
  v.concord_value = value_at(claim.concord);

  // A run shorter than the claim speaks of says nothing about it.
  if (claim.min_horizon_s > 0) {
    const nlohmann::json horizon = value_at("simulation.horizon_s");
    v.evidence["simulation.horizon_s"] = horizon;
    if (!horizon.is_number() || horizon.get<double>() < claim.min_horizon_s) {
      v.verdict = Verdict::kNotComparable;
      v.reason = "the claim is judged on a run of at least " + Num(claim.min_horizon_s) + " s; this one " +
                 (horizon.is_number() ? "covers " + Num(horizon.get<double>()) + " s" : "has no simulation");
      return v;
    }
  }
  // The premises first: a refuting word decides; another word leaves the claim open.
  for (const ClaimPremise& p : claim.premises) {
    const nlohmann::json word = value_at(p.path);
    const std::string text = word.is_string() ? word.get<std::string>() : word.is_null() ? "absent" : word.dump();
    if (word.is_string() && text == p.word) continue;
    if (word.is_string() && std::find(p.refuted_by.begin(), p.refuted_by.end(), text) != p.refuted_by.end()) {
      v.verdict = Verdict::kRefuted;
      v.reason = p.path + " is " + text + " (the claim presumes " + p.word + ")";
    } else {
      v.verdict = Verdict::kNotComparable;
      v.reason = p.path + " is " + text + ", not " + p.word + ": no definite answer to compare";
    }
    return v;
  }

  if (v.concord_value.is_null()) {
    v.verdict = Verdict::kNotComparable;
    v.reason = FindAtPath(run, claim.concord) == nullptr ? "the run has no " + claim.concord
                                                         : claim.concord + " is null (not finite or not computed)";
    return v;
  }
  if (claim.printed.is_boolean()) {
    if (!v.concord_value.is_boolean()) {
      v.verdict = Verdict::kNotComparable;
      v.reason = claim.concord + " is not yes/no";
      return v;
    }
    const bool same = v.concord_value.get<bool>() == claim.printed.get<bool>();
    v.verdict = same ? Verdict::kReproduced : Verdict::kRefuted;
    v.reason = std::string("Concord: ") + (v.concord_value.get<bool>() ? "holds" : "does not hold") +
               "; printed: " + (claim.printed.get<bool>() ? "holds" : "does not hold");
    return v;
  }
  const std::optional<Numbers> printed = NumbersOf(claim.printed);
  const std::optional<Numbers> concord = NumbersOf(v.concord_value);
  if (!printed || !concord) {
    v.verdict = Verdict::kNotComparable;
    v.reason = claim.concord + " is not a number or a matrix of numbers";
    return v;
  }
  const nlohmann::json* names = claim.indexed_by.empty() ? nullptr : FindAtPath(run, claim.indexed_by);
  CompareNumbers(claim, *printed, *concord, names, v);
  return v;
}

std::vector<ClaimVerdict> JudgeClaims(const std::vector<ThesisClaim>& claims, const nlohmann::json& run) {
  std::vector<ClaimVerdict> out;
  out.reserve(claims.size());
  for (const ThesisClaim& c : claims) out.push_back(JudgeClaim(c, run));
  return out;
}

std::string ScenarioVerdictWord(const std::vector<ClaimVerdict>& verdicts) {
  if (verdicts.empty()) return "no_claims";
  bool open = false;
  for (const ClaimVerdict& v : verdicts) {
    if (v.verdict == Verdict::kRefuted) return "refuted";
    open = open || v.verdict == Verdict::kNotComparable;
  }
  return open ? "not_comparable" : "reproduced";
}

}  // namespace concord::problems
