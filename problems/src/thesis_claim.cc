#include "concord/problems/thesis_claim.h"

#include <set>

#include "concord/problems/input_error.h"

namespace concord::problems {

namespace {

Field StringElement() {
  Field f;
  f.type = FieldType::kString;
  return f;
}

Schema PremiseSchema() {
  Schema s("what the claim presumes of the run: the word at `path` must be `word`");
  s.String("path", "where the word is (a claim path: design.…, simulation.…, inspect.…)").Required();
  s.String("word", "the word the claim presumes, e.g. feasible").Required();
  s.List("refuted_by", StringElement(),
         "words that refute the claim (definite answers, e.g. infeasible); any other word: not comparable")
      .Default(nlohmann::json::array());
  return s;
}

bool StartsWithSection(const std::string& path) {
  for (const char* prefix : {"design.", "simulation.", "inspect."})
    if (path.rfind(prefix, 0) == 0 && path.size() > std::string(prefix).size()) return true;
  return false;
}

ClaimRelation RelationOf(const std::string& word) {
  if (word == "at_least") return ClaimRelation::kAtLeast;
  if (word == "at_most") return ClaimRelation::kAtMost;
  if (word == "above") return ClaimRelation::kAbove;
  if (word == "below") return ClaimRelation::kBelow;
  return ClaimRelation::kEquals;
}

}  // namespace

std::string ClaimRelationWord(ClaimRelation r) {
  switch (r) {
    case ClaimRelation::kEquals:
      return "equals";
    case ClaimRelation::kAtLeast:
      return "at_least";
    case ClaimRelation::kAtMost:
      return "at_most";
    case ClaimRelation::kAbove:
      return "above";
    case ClaimRelation::kBelow:
      return "below";
  }
  return "?";
}

Schema ThesisClaimSchema() {
  Schema s("one value the thesis prints, and where Concord's value to judge it by is");
  s.String("id", "short name, unique in the file (e.g. lqr_gain)").Required();
  s.String("section", "thesis section that prints it, e.g. 2.4").Required();
  s.String("equation", "equation or figure number, e.g. (2.19)").Default("");
  s.String("statement", "what the thesis prints, one line").Required();
  s.Number("value", "the printed number (give exactly one of value, matrix, holds)").DefaultDoc("absent");
  s.Matrix("matrix", Dim(), Dim(), "the printed matrix, rows as lists (a vector as one row)").DefaultDoc("absent");
  s.Bool("holds", "the printed yes/no (an assumption or property the thesis states)").DefaultDoc("absent");
  s.String("relation", "how Concord's value must relate to the printed one (entry by entry)")
      .Choices({"equals", "at_least", "at_most", "above", "below"})
      .Default("equals");
  s.Number("tolerance", "absolute tolerance of the relation, in the value's unit (e.g. half the last printed digit)")
      .NonNegative()
      .Default(0.0);
  s.String("concord", "where Concord's value is: design.…, simulation.… or inspect.… (dot path, [i] indices)")
      .Required();
  s.ListOfMaps("premises", PremiseSchema(), "what must hold of the run for the value to mean anything")
      .Default(nlohmann::json::array());
  s.List("evidence", StringElement(), "further paths whose values are shown beside the verdict")
      .Default(nlohmann::json::array());
  s.String("indexed_by",
           "a list (design.…, simulation.…, inspect.…) naming the entries of Concord's value, e.g. the lambda of "
           "each spectral radius: the reason names the worst entry by it")
      .Default("");
  s.Number("min_horizon_s",
           "the claim speaks of a run at least this long (simulation.horizon_s); a shorter run is not comparable, s")
      .NonNegative()
      .Default(0.0);
  s.String("note", "how the claim is read, when that needs saying").Default("");
  return s;
}

void CheckThesisClaims(const nlohmann::json& claims) {
  if (!claims.is_array()) return;
  std::set<std::string> ids;
  for (size_t i = 0; i < claims.size(); ++i) {
    const nlohmann::json& c = claims[i];
    const std::string at = "thesis_claims[" + std::to_string(i) + "]";
    const int given = static_cast<int>(c.contains("value")) + static_cast<int>(c.contains("matrix")) +
                      static_cast<int>(c.contains("holds"));
    if (given != 1)
      throw InputError(at + ".value", "give exactly one of value, matrix, holds", std::to_string(given) + " of them");
    const std::string id = c.at("id").get<std::string>();
    if (!ids.insert(id).second) throw InputError(at + ".id", "must be unique in the file", "'" + id + "' again");
    const std::string concord = c.at("concord").get<std::string>();
    if (!StartsWithSection(concord))
      throw InputError(at + ".concord", "must start with design., simulation. or inspect.", "'" + concord + "'");
    if (c.contains("holds") && c.at("relation") != "equals")
      throw InputError(at + ".relation", "a yes/no claim (holds) compares with equals",
                       "'" + c.at("relation").get<std::string>() + "'");
    const std::string relation = c.at("relation").get<std::string>();
    if ((relation == "above" || relation == "below") && c.at("tolerance").get<double>() != 0.0)
      throw InputError(at + ".tolerance", "a strict bound (above, below) takes no tolerance", c.at("tolerance").dump());
    const nlohmann::json& premises = c.at("premises");
    for (size_t k = 0; k < premises.size(); ++k) {
      const std::string path = premises[k].at("path").get<std::string>();
      if (!StartsWithSection(path))
        throw InputError(at + ".premises[" + std::to_string(k) + "].path",
                         "must start with design., simulation. or inspect.", "'" + path + "'");
    }
    if (const std::string by = c.at("indexed_by").get<std::string>(); !by.empty() && !StartsWithSection(by))
      throw InputError(at + ".indexed_by", "must start with design., simulation. or inspect.", "'" + by + "'");
    const nlohmann::json& evidence = c.at("evidence");
    for (size_t k = 0; k < evidence.size(); ++k) {
      const std::string path = evidence[k].get<std::string>();
      if (!StartsWithSection(path))
        throw InputError(at + ".evidence[" + std::to_string(k) + "]",
                         "must start with design., simulation. or inspect.", "'" + path + "'");
    }
  }
}

std::vector<ThesisClaim> ThesisClaimsOf(const Problem& problem) {
  std::vector<ThesisClaim> out;
  if (!problem.tree.contains("thesis_claims")) return out;
  for (const nlohmann::json& c : problem.tree["thesis_claims"]) {
    ThesisClaim t;
    t.id = c.at("id").get<std::string>();
    t.section = c.at("section").get<std::string>();
    t.equation = c.value("equation", std::string());
    t.statement = c.at("statement").get<std::string>();
    t.printed = c.contains("value") ? c["value"] : c.contains("matrix") ? c["matrix"] : c["holds"];
    t.relation = RelationOf(c.value("relation", std::string("equals")));
    t.tolerance = c.value("tolerance", 0.0);
    t.concord = c.at("concord").get<std::string>();
    for (const nlohmann::json& p : c.value("premises", nlohmann::json::array())) {
      ClaimPremise premise;
      premise.path = p.at("path").get<std::string>();
      premise.word = p.at("word").get<std::string>();
      premise.refuted_by = p.value("refuted_by", std::vector<std::string>{});
      t.premises.push_back(std::move(premise));
    }
    t.evidence = c.value("evidence", std::vector<std::string>{});
    t.indexed_by = c.value("indexed_by", std::string());
    t.min_horizon_s = c.value("min_horizon_s", 0.0);
    t.note = c.value("note", std::string());
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace concord::problems
